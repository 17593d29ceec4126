//! `/{side}/motor`: the drivetrain (motor, gear, crank, mechanism) on DDS.
//!
//! Exchange step n: apply a pending voltage command (logged with its step), predict the flows
//! of the window and publish them (`/{side}/motor/flow_window`); wait for the wing's effort
//! window of n; complete the window with those efforts and publish the record
//! (`/{side}/motor/record`), the standard `/{side}/wing/joint_states` and
//! `/{side}/motor/state` of the window's first step and, at the telemetry rate, `/tf` — the
//! calls and their order of [`ornithopter_lockstep::Engine`] (`docs/coupling.md`).

use ornithopter_config::Config;
use std::collections::VecDeque;

use ornithopter_lockstep::{check_voltage, MechanismPort, PortState};
use ornithopter_motor::snapshot::DrivetrainState;
use ornithopter_motor::Drivetrain;
use ornithopter_msgs::ros::msg::{BondWindow, MotorState as MotorStateMsg};
use ornithopter_msgs::window::{self, EffortSample, Kind};
use ornithopter_msgs::{HingeEffort, JointFlow, Side};
use ros2_interfaces_jazzy::sensor_msgs::msg::JointState;
use ros2_interfaces_jazzy::std_msgs::msg::Float64;
use ros2_interfaces_jazzy::tf2_msgs::msg::TFMessage;

use crate::checkpoint;
use crate::convert;
use crate::runtime::{malformed_window, telemetry_in_window, Input, NodeError, Runtime, Stepper};
use crate::topics::{self, name};
use crate::transport::{In, Out};

/// Sim-time period of `/tf` and other telemetry nobody waits for, ns (100 Hz of sim time).
pub const TELEMETRY_PERIOD_NS: i64 = 10_000_000;

/// The motor node's state between calls.
pub struct MotorNode {
    side: Side,
    port: MechanismPort,
    supply_limit_v: f64,
    root_m: [f64; 2],
    inner_length_m: f64,
    exchange: u64,
    published: bool,
    pending_v: Option<f64>,
    last_drain: std::time::Instant,
    voltage_rx: In<Float64>,
    effort_rx: Input<BondWindow>,
    flow_tx: Out<BondWindow>,
    record_tx: Out<BondWindow>,
    joint_tx: Out<JointState>,
    state_tx: Out<MotorStateMsg>,
    tf_tx: Out<TFMessage>,
    flows: Vec<JointFlow>,
    answers: Vec<EffortSample>,
    efforts: Vec<HingeEffort>,
    /// (step, volts) of every applied command.
    pub applied: Vec<(u64, f64)>,
    /// Commands applied after the checkpoint rolled back to, to apply again at their steps.
    replay: VecDeque<(u64, f64)>,
    /// The drivetrain's state at step 0.
    initial: PortState<DrivetrainState>,
}

impl MotorNode {
    /// Builds the drivetrain of `side` and its endpoints on `rt`.
    pub fn new(side: Side, cfg: &Config, rt: &mut Runtime) -> Result<Self, NodeError> {
        let schedule = rt.schedule;
        let port = MechanismPort::new(Drivetrain::new(side, cfg)?, &schedule);
        let initial = port.save_state();
        let big_h = schedule.exchange_ns();
        let dds = &mut rt.dds;
        Ok(Self {
            side,
            port,
            supply_limit_v: cfg.drive.supply_limit_v,
            root_m: [cfg.wing.leading_edge_ahead_of_cg_m, cfg.wing.root_offset_m],
            inner_length_m: cfg.wing.inner_length_m,
            exchange: 0,
            published: false,
            pending_v: None,
            last_drain: std::time::Instant::now(),
            voltage_rx: dds.reader(&topics::voltage_cmd(), &name::voltage_cmd(side))?,
            effort_rx: Input::new(
                dds,
                &topics::bond_window_reader(),
                &name::effort_window(side),
                big_h,
            )?,
            flow_tx: dds.writer(&topics::bond_window(), &name::flow_window(side))?,
            record_tx: dds.writer(&topics::bond_window(), &name::motor_record(side))?,
            joint_tx: dds.writer(&topics::joint_state(), &name::joint_states(side))?,
            state_tx: dds.writer(&topics::motor_state(), &name::motor_state(side))?,
            tf_tx: dds.writer(&topics::tf(), name::TF)?,
            flows: Vec::new(),
            answers: Vec::new(),
            efforts: Vec::new(),
            applied: Vec::new(),
            replay: VecDeque::new(),
            initial,
        })
    }

    fn drain_commands(&mut self, node: &str) -> Result<(), NodeError> {
        while let Some(cmd) = self.voltage_rx.take(node)? {
            match check_voltage(cmd.data, self.supply_limit_v) {
                Ok(v) => self.pending_v = Some(v),
                Err(e) => tracing::warn!(node, "voltage command rejected, simulation goes on: {e}"),
            }
        }
        Ok(())
    }

    /// Applies a pending command, predicts and publishes the flow window of `n`.
    fn predict(&mut self, rt: &mut Runtime, n: u64) -> Result<(), NodeError> {
        let node = rt.name().to_string();
        let sch = rt.schedule;
        let k0 = sch.first_step(n);
        // At most every millisecond of wall time: each look at the (usually empty)
        // command reader costs a system call.
        if self.last_drain.elapsed() >= std::time::Duration::from_millis(1) {
            self.drain_commands(&node)?;
            self.last_drain = std::time::Instant::now();
        }
        // After a rollback the commands of the replayed steps first, at their steps; a new
        // command waits until they are all applied again.
        let command = match self.replay.front() {
            Some(&(k, v)) if k <= k0 => {
                self.replay.pop_front();
                Some(v)
            }
            Some(_) => None,
            None => self.pending_v.take(),
        };
        if let Some(v) = command {
            self.port.set_voltage(v);
            self.applied.push((k0, v));
            rt.checkpoints()?.append_command(k0, v)?;
            tracing::info!(
                node,
                step = k0,
                volts = v,
                "voltage command applied at step {k0}"
            );
        }
        self.flows.clear();
        self.port.predict(&sch, n, &mut self.flows)?;
        let msg = window::encode(Kind::Flow, k0, sch.h_ns, &self.flows);
        rt.publish_window(&self.flow_tx, msg)?;
        Ok(())
    }

    /// Completes window `n` with the wing's answer and publishes the record and telemetry.
    fn complete(&mut self, rt: &mut Runtime, n: u64, answer: &BondWindow) -> Result<(), NodeError> {
        let node = rt.name().to_string();
        let sch = rt.schedule;
        let k0 = sch.first_step(n);
        window::decode(answer, Kind::Effort, sch.h_ns, &mut self.answers)
            .map_err(|e| malformed_window(&node, self.effort_rx.topic(), e))?;
        if self.answers.len() != sch.len(n) {
            return Err(NodeError::Malformed {
                node,
                topic: self.effort_rx.topic().to_string(),
                what: format!(
                    "{} steps in the window of step {k0}, {} expected",
                    self.answers.len(),
                    sch.len(n)
                ),
            });
        }
        self.efforts.clear();
        self.efforts.extend(self.answers.iter().map(|a| a.0.hinge));
        let record = self.port.complete(&sch, n, &self.efforts)?;
        let msg = window::encode(Kind::MotorRecord, k0, sch.h_ns, record);
        let (flow, state) = record[0];
        rt.publish_window(&self.record_tx, msg)?;
        self.joint_tx
            .publish_lossy(&node, convert::joint_state(self.side, &flow))?;
        self.state_tx
            .publish_lossy(&node, MotorStateMsg::from(state))?;
        if telemetry_in_window(&sch, n, TELEMETRY_PERIOD_NS) {
            let transforms =
                convert::wing_transforms(self.side, &flow, self.root_m, self.inner_length_m)
                    .to_vec();
            self.tf_tx.publish_lossy(&node, TFMessage { transforms })?;
        }
        rt.complete(k0 + sch.len(n) as u64 - 1)?;
        Ok(())
    }
}

impl Stepper for MotorNode {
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
            self.predict(rt, n)?;
            self.published = true;
            return Ok(true);
        }
        if !self.effort_rx.ready(rt, n)? {
            return Ok(false);
        }
        let Some(answer) = self.effort_rx.take() else {
            return Ok(false);
        };
        self.complete(rt, n, &answer)?;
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
        self.effort_rx.restart_at(self.exchange);
        let journal = rt.checkpoints()?.commands()?;
        let (before, after): (Vec<_>, Vec<_>) = journal.into_iter().partition(|c| c.0 < resume);
        if !after.is_empty() {
            rt.checkpoints()?.rewrite_commands(&before)?;
        }
        self.applied = before;
        self.replay = after.into();
        Ok(())
    }
}
