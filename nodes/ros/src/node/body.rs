//! `/body`: the rigid body, gravity, tail and fuselage drag on DDS.
//!
//! Exchange step n: predict the odometry of the window and publish it
//! (`/body/odom_window`); wait for both wings' effort windows of n; complete the window
//! with their wrenches and publish the record (`/body/record`), the standard `/body/odom`
//! and `/body/state` of the window's first step and, at the telemetry rate, `/tf`
//! odom → base_link — as [`ornithopter_lockstep::Engine`] runs the body (`docs/coupling.md`).

use ornithopter_body::snapshot::BodySnapshot;
use ornithopter_body::Body;
use ornithopter_config::Config;
use ornithopter_lockstep::{BodyPort, PortState};
use ornithopter_msgs::ros::msg::{BodyState as BodyStateMsg, BondWindow};
use ornithopter_msgs::window::{self, EffortSample, Kind};
use ornithopter_msgs::{Odometry, Side, Wrench};
use ros2_interfaces_jazzy::nav_msgs::msg::Odometry as RosOdometry;
use ros2_interfaces_jazzy::tf2_msgs::msg::TFMessage;

use crate::checkpoint;
use crate::convert;
use crate::node::motor::TELEMETRY_PERIOD_NS;
use crate::runtime::{malformed_window, telemetry_in_window, Input, NodeError, Runtime, Stepper};
use crate::topics::{self, name};
use crate::transport::Out;

/// The body node's state between calls.
pub struct BodyNode {
    port: BodyPort,
    exchange: u64,
    published: bool,
    effort_rx: [Input<BondWindow>; 2],
    odom_window_tx: Out<BondWindow>,
    record_tx: Out<BondWindow>,
    odom_tx: Out<RosOdometry>,
    state_tx: Out<BodyStateMsg>,
    tf_tx: Out<TFMessage>,
    odometry: Vec<Odometry>,
    answers: [Vec<EffortSample>; 2],
    wrenches: Vec<[Wrench; 2]>,
    /// The body's state at step 0.
    initial: PortState<BodySnapshot>,
}

impl BodyNode {
    /// Builds the body and its endpoints on `rt`.
    pub fn new(cfg: &Config, rt: &mut Runtime) -> Result<Self, NodeError> {
        let schedule = rt.schedule;
        let port = BodyPort::new(Body::new(cfg)?, &schedule);
        let initial = port.save_state();
        let big_h = schedule.exchange_ns();
        let dds = &mut rt.dds;
        let window = topics::bond_window();
        let reader = topics::bond_window_reader();
        Ok(Self {
            initial,
            port,
            exchange: 0,
            published: false,
            effort_rx: [
                Input::new(dds, &reader, &name::effort_window(Side::Left), big_h)?,
                Input::new(dds, &reader, &name::effort_window(Side::Right), big_h)?,
            ],
            odom_window_tx: dds.writer(&window, name::ODOM_WINDOW)?,
            record_tx: dds.writer(&window, name::BODY_RECORD)?,
            odom_tx: dds.writer(&topics::odometry(), name::ODOM)?,
            state_tx: dds.writer(&topics::body_state(), name::BODY_STATE)?,
            tf_tx: dds.writer(&topics::tf(), name::TF)?,
            odometry: Vec::new(),
            answers: [Vec::new(), Vec::new()],
            wrenches: Vec::new(),
        })
    }

    fn complete(&mut self, rt: &mut Runtime, n: u64) -> Result<(), NodeError> {
        let node = rt.name().to_string();
        let sch = rt.schedule;
        let k0 = sch.first_step(n);
        let len = sch.len(n);
        for i in 0..2 {
            let Some(msg) = self.effort_rx[i].take() else {
                return Ok(());
            };
            window::decode(&msg, Kind::Effort, sch.h_ns, &mut self.answers[i])
                .map_err(|e| malformed_window(&node, self.effort_rx[i].topic(), e))?;
            if self.answers[i].len() != len {
                return Err(NodeError::Malformed {
                    node,
                    topic: self.effort_rx[i].topic().to_string(),
                    what: format!("{} steps, {len} expected", self.answers[i].len()),
                });
            }
        }
        self.wrenches.clear();
        self.wrenches.extend(
            self.answers[0]
                .iter()
                .zip(&self.answers[1])
                .map(|(l, r)| [l.0.wrench, r.0.wrench]),
        );
        let record = self.port.complete(&sch, n, &self.wrenches)?;
        let msg = window::encode(Kind::BodyRecord, k0, sch.h_ns, record);
        let (odom, state) = record[0];
        rt.publish_window(&self.record_tx, msg)?;
        self.odom_tx
            .publish_lossy(&node, convert::odometry_msg(&odom))?;
        self.state_tx
            .publish_lossy(&node, BodyStateMsg::from(state))?;
        if telemetry_in_window(&sch, n, TELEMETRY_PERIOD_NS) {
            let transforms = vec![convert::body_transform(&odom)];
            self.tf_tx.publish_lossy(&node, TFMessage { transforms })?;
        }
        rt.complete(k0 + len as u64 - 1)?;
        Ok(())
    }
}

impl Stepper for BodyNode {
    fn try_step(&mut self, rt: &mut Runtime) -> Result<bool, NodeError> {
        let n = self.exchange;
        let sch = rt.schedule;
        let len = sch.len(n);
        if len == 0 {
            return Ok(false);
        }
        if !self.published {
            if !rt.granted(sch.first_step(n) + len as u64 - 1) {
                return Ok(false);
            }
            self.odometry.clear();
            self.port.predict(&sch, n, &mut self.odometry)?;
            let msg = window::encode(Kind::Odometry, sch.first_step(n), sch.h_ns, &self.odometry);
            rt.publish_window(&self.odom_window_tx, msg)?;
            self.published = true;
            return Ok(true);
        }
        let [l, r] = &mut self.effort_rx;
        if !l.ready(rt, n)? || !r.ready(rt, n)? {
            return Ok(false);
        }
        self.complete(rt, n)?;
        self.exchange += 1;
        self.published = false;
        Ok(true)
    }

    fn save(&self, rt: &Runtime) -> Result<Option<Vec<u8>>, NodeError> {
        Ok(Some(checkpoint::encode(
            rt.name(),
            &self.port.save_state(),
        )?))
    }

    fn restore(
        &mut self,
        rt: &mut Runtime,
        saved: Option<&[u8]>,
        resume: u64,
    ) -> Result<(), NodeError> {
        let node = rt.name().to_string();
        let state = checkpoint::decode_or(&node, saved, &self.initial)?;
        self.port
            .restore_state(&state)
            .map_err(|error| NodeError::State { node, error })?;
        self.exchange = rt.schedule.exchange_of(resume);
        self.published = false;
        for input in &mut self.effort_rx {
            input.restart_at(self.exchange);
        }
        Ok(())
    }
}
