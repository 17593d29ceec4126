//! `/{side}/wing`: strips, stall and torsion modes on DDS.
//!
//! Exchange step n: wait for the mechanism's flow window of n
//! (`/{side}/motor/flow_window`) and the body's odometry window of n; answer every step of
//! the window ([`respond_window`]) and publish the effort window
//! (`/{side}/wing/effort_window`: efforts, wrenches, wing states and the flows they answer),
//! then the standard `/{side}/wing/hinge_efforts`, `/{side}/wing/wrench` and
//! `/{side}/wing/state` of the window's first step (`docs/coupling.md`).

use ornithopter_config::Config;
use ornithopter_lockstep::respond_window;
use ornithopter_msgs::ros::msg::{BondWindow, WingState as WingStateMsg};
use ornithopter_msgs::window::{self, EffortSample, Kind};
use ornithopter_msgs::{JointFlow, Odometry, Side, WingOutput};
use ornithopter_wing::{snapshot::WingSnapshot, Wing};
use ros2_interfaces_jazzy::geometry_msgs::msg::WrenchStamped;
use ros2_interfaces_jazzy::sensor_msgs::msg::JointState;

use crate::checkpoint;
use crate::convert;
use crate::runtime::{malformed_window, Input, NodeError, Runtime, Stepper};
use crate::topics::{self, name};
use crate::transport::Out;

/// The wing node's state between calls.
pub struct WingNode {
    side: Side,
    wing: Wing,
    exchange: u64,
    flow_rx: Input<BondWindow>,
    odom_rx: Input<BondWindow>,
    effort_tx: Out<BondWindow>,
    hinge_tx: Out<JointState>,
    wrench_tx: Out<WrenchStamped>,
    state_tx: Out<WingStateMsg>,
    flows: Vec<JointFlow>,
    odometry: Vec<Odometry>,
    outputs: Vec<WingOutput>,
    samples: Vec<EffortSample>,
    /// The wing's state at step 0.
    initial: WingSnapshot,
}

impl WingNode {
    /// Builds the wing of `side` and its endpoints on `rt`.
    pub fn new(side: Side, cfg: &Config, rt: &mut Runtime) -> Result<Self, NodeError> {
        let wing = Wing::new(side, cfg)?;
        let big_h = rt.schedule.exchange_ns();
        let dds = &mut rt.dds;
        let window = topics::bond_window();
        let reader = topics::bond_window_reader();
        Ok(Self {
            side,
            initial: wing.save_state(),
            wing,
            exchange: 0,
            flow_rx: Input::new(dds, &reader, &name::flow_window(side), big_h)?,
            odom_rx: Input::new(dds, &reader, name::ODOM_WINDOW, big_h)?,
            effort_tx: dds.writer(&window, &name::effort_window(side))?,
            hinge_tx: dds.writer(&topics::joint_state(), &name::hinge_efforts(side))?,
            wrench_tx: dds.writer(&topics::wrench(), &name::wrench(side))?,
            state_tx: dds.writer(&topics::wing_state(), &name::wing_state(side))?,
            flows: Vec::new(),
            odometry: Vec::new(),
            outputs: Vec::new(),
            samples: Vec::new(),
        })
    }
}

impl Stepper for WingNode {
    fn try_step(&mut self, rt: &mut Runtime) -> Result<bool, NodeError> {
        let n = self.exchange;
        let sch = rt.schedule;
        let node = rt.name().to_string();
        if sch.len(n) == 0 || !self.flow_rx.ready(rt, n)? || !self.odom_rx.ready(rt, n)? {
            return Ok(false);
        }
        let (Some(flow), Some(odom)) = (self.flow_rx.take(), self.odom_rx.take()) else {
            return Ok(false);
        };
        window::decode(&flow, Kind::Flow, sch.h_ns, &mut self.flows)
            .map_err(|e| malformed_window(&node, self.flow_rx.topic(), e))?;
        window::decode(&odom, Kind::Odometry, sch.h_ns, &mut self.odometry)
            .map_err(|e| malformed_window(&node, self.odom_rx.topic(), e))?;
        let len = sch.len(n);
        if self.flows.len() != len || self.odometry.len() != len {
            return Err(NodeError::Malformed {
                node,
                topic: self.flow_rx.topic().to_string(),
                what: format!(
                    "windows of {} flows and {} odometry samples, {len} expected",
                    self.flows.len(),
                    self.odometry.len()
                ),
            });
        }
        self.outputs.clear();
        respond_window(
            &mut self.wing,
            &sch,
            n,
            &self.flows,
            &self.odometry,
            &mut self.outputs,
        )?;
        self.samples.clear();
        self.samples
            .extend((0..len).map(|j| (self.outputs[j], self.flows[j], self.odometry[j])));
        let k0 = sch.first_step(n);
        rt.publish_window(
            &self.effort_tx,
            window::encode(Kind::Effort, k0, sch.h_ns, &self.samples),
        )?;
        let first = self.outputs[0];
        self.hinge_tx
            .publish_lossy(&node, convert::hinge_state(self.side, &first.hinge))?;
        self.wrench_tx
            .publish_lossy(&node, convert::wrench_stamped(&first.wrench))?;
        self.state_tx
            .publish_lossy(&node, WingStateMsg::from(first.state))?;
        rt.complete(k0 + len as u64 - 1)?;
        self.exchange += 1;
        Ok(true)
    }

    fn save(&self, rt: &Runtime) -> Result<Option<Vec<u8>>, NodeError> {
        Ok(Some(checkpoint::encode(
            rt.name(),
            &self.wing.save_state(),
        )?))
    }

    fn restore(
        &mut self,
        rt: &mut Runtime,
        saved: Option<&[u8]>,
        resume: u64,
    ) -> Result<(), NodeError> {
        let state = checkpoint::decode_or(rt.name(), saved, &self.initial)?;
        self.wing.restore_state(&state);
        self.exchange = rt.schedule.exchange_of(resume);
        self.flow_rx.restart_at(self.exchange);
        self.odom_rx.restart_at(self.exchange);
        Ok(())
    }
}
