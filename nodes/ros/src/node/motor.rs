//! `/{side}/motor`: the drivetrain (motor, gear, crank, mechanism) on DDS.
//!
//! Step k: apply a pending voltage command (logged with k), publish the flow bond
//! (`/{side}/wing/joint_states`), the motor state and, at the telemetry rate, `/tf` of the
//! wing sections; wait for the wing's hinge efforts of k; advance to k+1 — the calls and
//! their order of [`ornithopter_lockstep::Engine`].

use ornithopter_config::Config;
use ornithopter_lockstep::check_voltage;
use ornithopter_motor::Drivetrain;
use ornithopter_msgs::ros::msg::MotorState as MotorStateMsg;
use ornithopter_msgs::Side;
use ros2_interfaces_jazzy::sensor_msgs::msg::JointState;
use ros2_interfaces_jazzy::std_msgs::msg::Float64;
use ros2_interfaces_jazzy::tf2_msgs::msg::TFMessage;

use crate::convert;
use crate::runtime::{telemetry_due, Input, NodeError, Runtime, Stepper};
use crate::topics::{self, name};
use crate::transport::{In, Out};

/// Sim-time period of `/tf` and other telemetry nobody waits for, ns (100 Hz of sim time).
pub const TELEMETRY_PERIOD_NS: i64 = 10_000_000;

/// The motor node's state between calls.
pub struct MotorNode {
    side: Side,
    drivetrain: Drivetrain,
    supply_limit_v: f64,
    root_m: [f64; 2],
    inner_length_m: f64,
    step: u64,
    published: bool,
    pending_v: Option<f64>,
    last_drain: std::time::Instant,
    voltage_rx: In<Float64>,
    hinge_rx: Input<JointState>,
    joint_tx: Out<JointState>,
    state_tx: Out<MotorStateMsg>,
    tf_tx: Out<TFMessage>,
    /// (step, volts) of every applied command.
    pub applied: Vec<(u64, f64)>,
}

impl MotorNode {
    /// Builds the drivetrain of `side` and its endpoints on `rt`.
    pub fn new(side: Side, cfg: &Config, rt: &mut Runtime) -> Result<Self, NodeError> {
        let drivetrain = Drivetrain::new(side, cfg)?;
        let h = rt.h_ns;
        let dds = &mut rt.dds;
        Ok(Self {
            side,
            drivetrain,
            supply_limit_v: cfg.drive.supply_limit_v,
            root_m: [cfg.wing.leading_edge_ahead_of_cg_m, cfg.wing.root_offset_m],
            inner_length_m: cfg.wing.inner_length_m,
            step: 0,
            published: false,
            pending_v: None,
            last_drain: std::time::Instant::now(),
            voltage_rx: dds.reader(&topics::voltage_cmd(), &name::voltage_cmd(side))?,
            hinge_rx: Input::new(dds, &topics::joint_state(), &name::hinge_efforts(side), h)?,
            joint_tx: dds.writer(&topics::joint_state(), &name::joint_states(side))?,
            state_tx: dds.writer(&topics::motor_state(), &name::motor_state(side))?,
            tf_tx: dds.writer(&topics::tf(), name::TF)?,
            applied: Vec::new(),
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
}

impl Stepper for MotorNode {
    fn try_step(&mut self, rt: &mut Runtime) -> Result<bool, NodeError> {
        let k = self.step;
        if !self.published {
            if !rt.granted(k) {
                return Ok(false);
            }
            let node = rt.name().to_string();
            // At most every millisecond of wall time: each look at the (usually empty)
            // command reader costs a system call.
            if self.last_drain.elapsed() >= std::time::Duration::from_millis(1) {
                self.drain_commands(&node)?;
                self.last_drain = std::time::Instant::now();
            }
            if let Some(v) = self.pending_v.take() {
                self.drivetrain.set_voltage(v);
                self.applied.push((k, v));
                tracing::info!(
                    node,
                    step = k,
                    volts = v,
                    "voltage command applied at step {k}"
                );
            }
            let flow = self.drivetrain.flow();
            let state = self.drivetrain.state();
            rt.publish(&self.joint_tx, convert::joint_state(self.side, &flow))?;
            rt.publish(&self.state_tx, MotorStateMsg::from(state))?;
            if telemetry_due(k, rt.h_ns, TELEMETRY_PERIOD_NS) {
                let transforms =
                    convert::wing_transforms(self.side, &flow, self.root_m, self.inner_length_m)
                        .to_vec();
                self.tf_tx.publish_lossy(&node, TFMessage { transforms })?;
            }
            self.published = true;
            return Ok(true);
        }
        let node = rt.name().to_string();
        let Some(msg) = self.hinge_rx.peek(&node, k)? else {
            return Ok(false);
        };
        let effort = convert::hinge_effort(msg).ok_or_else(|| NodeError::Malformed {
            node: node.clone(),
            topic: self.hinge_rx.topic().to_string(),
            what: "effort needs [Q1, Q2]".into(),
        })?;
        self.hinge_rx.take();
        self.drivetrain.advance(&effort, rt.h_ns)?;
        rt.complete(k)?;
        self.step += 1;
        self.published = false;
        Ok(true)
    }
}
