//! `/{side}/wing`: strips, stall and torsion modes on DDS.
//!
//! Step k: wait for the flow bond of k (`/{side}/wing/joint_states`) and the body odometry
//! of k; answer with the hinge efforts, the wrench on the body and the wing state of k;
//! advance to k+1 — as [`ornithopter_lockstep::Engine`] calls [`Wing`].

use ornithopter_config::Config;
use ornithopter_msgs::ros::msg::WingState as WingStateMsg;
use ornithopter_msgs::Side;
use ornithopter_wing::Wing;
use ros2_interfaces_jazzy::geometry_msgs::msg::WrenchStamped;
use ros2_interfaces_jazzy::nav_msgs::msg::Odometry;
use ros2_interfaces_jazzy::sensor_msgs::msg::JointState;

use crate::convert;
use crate::runtime::{Input, NodeError, Runtime, Stepper};
use crate::topics::{self, name};
use crate::transport::Out;

/// The wing node's state between calls.
pub struct WingNode {
    side: Side,
    wing: Wing,
    step: u64,
    joint_rx: Input<JointState>,
    odom_rx: Input<Odometry>,
    hinge_tx: Out<JointState>,
    wrench_tx: Out<WrenchStamped>,
    state_tx: Out<WingStateMsg>,
}

impl WingNode {
    /// Builds the wing of `side` and its endpoints on `rt`.
    pub fn new(side: Side, cfg: &Config, rt: &mut Runtime) -> Result<Self, NodeError> {
        let wing = Wing::new(side, cfg)?;
        let h = rt.h_ns;
        let dds = &mut rt.dds;
        Ok(Self {
            side,
            wing,
            step: 0,
            joint_rx: Input::new(dds, &topics::joint_state(), &name::joint_states(side), h)?,
            odom_rx: Input::new(dds, &topics::odometry(), name::ODOM, h)?,
            hinge_tx: dds.writer(&topics::joint_state(), &name::hinge_efforts(side))?,
            wrench_tx: dds.writer(&topics::wrench(), &name::wrench(side))?,
            state_tx: dds.writer(&topics::wing_state(), &name::wing_state(side))?,
        })
    }
}

impl Stepper for WingNode {
    fn try_step(&mut self, rt: &mut Runtime) -> Result<bool, NodeError> {
        let k = self.step;
        let node = rt.name().to_string();
        if !self.joint_rx.ready(&node, k)? || !self.odom_rx.ready(&node, k)? {
            return Ok(false);
        }
        let (Some(joint), Some(odom)) = (self.joint_rx.take(), self.odom_rx.take()) else {
            return Ok(false);
        };
        let flow = convert::joint_flow(&joint).ok_or_else(|| NodeError::Malformed {
            node: node.clone(),
            topic: self.joint_rx.topic().to_string(),
            what: "position and velocity need [γ1, γ2, λ]".into(),
        })?;
        let odometry = convert::odometry(&odom);
        let out = self.wing.respond(&flow, &odometry);
        rt.publish(&self.hinge_tx, convert::hinge_state(self.side, &out.hinge))?;
        rt.publish(&self.wrench_tx, convert::wrench_stamped(&out.wrench))?;
        rt.publish(&self.state_tx, WingStateMsg::from(out.state))?;
        self.wing.advance(rt.h_ns)?;
        rt.complete(k)?;
        self.step += 1;
        Ok(true)
    }
}
