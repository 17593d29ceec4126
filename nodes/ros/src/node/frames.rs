//! Reassembles the [`StepFrame`] of each step from the topics (the aggregator's and the
//! recorder's view of the suite): every bond and report of step k, left before right.

use ornithopter_msgs::ros::msg::{BodyState, MotorState, WingState};
use ornithopter_msgs::{self as bonds, Side, StepFrame, WingOutput};
use ros2_interfaces_jazzy::geometry_msgs::msg::WrenchStamped;
use ros2_interfaces_jazzy::nav_msgs::msg::Odometry;
use ros2_interfaces_jazzy::sensor_msgs::msg::JointState;

use crate::convert;
use crate::runtime::{Input, NodeError, Runtime};
use crate::topics::{self, name};

/// The readers of every per-step topic.
pub struct FrameInputs {
    joints: [Input<JointState>; 2],
    motors: [Input<MotorState>; 2],
    odom: Input<Odometry>,
    body: Input<BodyState>,
    hinges: [Input<JointState>; 2],
    wrenches: [Input<WrenchStamped>; 2],
    wing_states: [Input<WingState>; 2],
}

fn pair<T>(mut f: impl FnMut(Side) -> Result<T, NodeError>) -> Result<[T; 2], NodeError> {
    Ok([f(Side::Left)?, f(Side::Right)?])
}

fn malformed(node: &str, topic: &str, what: &str) -> NodeError {
    NodeError::Malformed {
        node: node.to_string(),
        topic: topic.to_string(),
        what: what.to_string(),
    }
}

impl FrameInputs {
    /// Subscribes to every per-step topic on `rt`.
    pub fn new(rt: &mut Runtime) -> Result<Self, NodeError> {
        let h = rt.h_ns;
        let dds = &mut rt.dds;
        Ok(Self {
            joints: pair(|s| {
                Ok(Input::new(
                    dds,
                    &topics::joint_state(),
                    &name::joint_states(s),
                    h,
                )?)
            })?,
            motors: pair(|s| {
                Ok(Input::new(
                    dds,
                    &topics::motor_state(),
                    &name::motor_state(s),
                    h,
                )?)
            })?,
            odom: Input::new(dds, &topics::odometry(), name::ODOM, h)?,
            body: Input::new(dds, &topics::body_state(), name::BODY_STATE, h)?,
            hinges: pair(|s| {
                Ok(Input::new(
                    dds,
                    &topics::joint_state(),
                    &name::hinge_efforts(s),
                    h,
                )?)
            })?,
            wrenches: pair(|s| Ok(Input::new(dds, &topics::wrench(), &name::wrench(s), h)?))?,
            wing_states: pair(|s| {
                Ok(Input::new(
                    dds,
                    &topics::wing_state(),
                    &name::wing_state(s),
                    h,
                )?)
            })?,
        })
    }

    /// The frame of step `k` once every part of it has arrived.
    pub fn frame(&mut self, node: &str, k: u64, h_ns: i64) -> Result<Option<StepFrame>, NodeError> {
        for i in 0..2 {
            if !self.joints[i].ready(node, k)?
                || !self.motors[i].ready(node, k)?
                || !self.hinges[i].ready(node, k)?
                || !self.wrenches[i].ready(node, k)?
                || !self.wing_states[i].ready(node, k)?
            {
                return Ok(None);
            }
        }
        if !self.odom.ready(node, k)? || !self.body.ready(node, k)? {
            return Ok(None);
        }
        let mut frame = StepFrame {
            stamp_ns: k as i64 * h_ns,
            ..StepFrame::default()
        };
        for i in 0..2 {
            let joint = self.joints[i]
                .take()
                .ok_or_else(|| malformed(node, "", "lost sample"))?;
            frame.joints[i] = convert::joint_flow(&joint).ok_or_else(|| {
                malformed(
                    node,
                    self.joints[i].topic(),
                    "position and velocity need 3 joints",
                )
            })?;
            let motor = self.motors[i]
                .take()
                .ok_or_else(|| malformed(node, "", "lost sample"))?;
            frame.motors[i] = bonds::MotorState::from(motor);
            let hinge = self.hinges[i]
                .take()
                .ok_or_else(|| malformed(node, "", "lost sample"))?;
            let wrench = self.wrenches[i]
                .take()
                .ok_or_else(|| malformed(node, "", "lost sample"))?;
            let state = self.wing_states[i]
                .take()
                .ok_or_else(|| malformed(node, "", "lost sample"))?;
            frame.wings[i] = WingOutput {
                hinge: convert::hinge_effort(&hinge).ok_or_else(|| {
                    malformed(node, self.hinges[i].topic(), "effort needs [Q1, Q2]")
                })?,
                wrench: convert::wrench(&wrench),
                state: bonds::WingState::from(state),
            };
            frame.voltage_v[i] = frame.motors[i].voltage_v;
        }
        let odom = self
            .odom
            .take()
            .ok_or_else(|| malformed(node, "", "lost sample"))?;
        frame.odometry = convert::odometry(&odom);
        let body = self
            .body
            .take()
            .ok_or_else(|| malformed(node, "", "lost sample"))?;
        frame.body = bonds::BodyState::from(body);
        Ok(Some(frame))
    }
}
