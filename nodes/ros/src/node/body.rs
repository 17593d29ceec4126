//! `/body`: the rigid body, gravity, tail and fuselage drag on DDS.
//!
//! Step k: publish the odometry (flow bond to the wings) and body state of k and, at the
//! telemetry rate, `/tf` odom → base_link; wait for both wing wrenches of k; advance to
//! k+1 — as [`ornithopter_lockstep::Engine`] calls [`Body`].

use ornithopter_body::Body;
use ornithopter_config::Config;
use ornithopter_msgs::ros::msg::BodyState as BodyStateMsg;
use ornithopter_msgs::Side;
use ros2_interfaces_jazzy::geometry_msgs::msg::WrenchStamped;
use ros2_interfaces_jazzy::nav_msgs::msg::Odometry;
use ros2_interfaces_jazzy::tf2_msgs::msg::TFMessage;

use crate::convert;
use crate::node::motor::TELEMETRY_PERIOD_NS;
use crate::runtime::{telemetry_due, Input, NodeError, Runtime, Stepper};
use crate::topics::{self, name};
use crate::transport::Out;

/// The body node's state between calls.
pub struct BodyNode {
    body: Body,
    step: u64,
    published: bool,
    wrench_rx: [Input<WrenchStamped>; 2],
    odom_tx: Out<Odometry>,
    state_tx: Out<BodyStateMsg>,
    tf_tx: Out<TFMessage>,
}

impl BodyNode {
    /// Builds the body and its endpoints on `rt`.
    pub fn new(cfg: &Config, rt: &mut Runtime) -> Result<Self, NodeError> {
        let body = Body::new(cfg)?;
        let h = rt.h_ns;
        let dds = &mut rt.dds;
        Ok(Self {
            body,
            step: 0,
            published: false,
            wrench_rx: [
                Input::new(dds, &topics::wrench(), &name::wrench(Side::Left), h)?,
                Input::new(dds, &topics::wrench(), &name::wrench(Side::Right), h)?,
            ],
            odom_tx: dds.writer(&topics::odometry(), name::ODOM)?,
            state_tx: dds.writer(&topics::body_state(), name::BODY_STATE)?,
            tf_tx: dds.writer(&topics::tf(), name::TF)?,
        })
    }
}

impl Stepper for BodyNode {
    fn try_step(&mut self, rt: &mut Runtime) -> Result<bool, NodeError> {
        let k = self.step;
        let node = rt.name().to_string();
        if !self.published {
            if !rt.granted(k) {
                return Ok(false);
            }
            let odometry = self.body.odometry();
            let state = self.body.state();
            rt.publish(&self.odom_tx, convert::odometry_msg(&odometry))?;
            rt.publish(&self.state_tx, BodyStateMsg::from(state))?;
            if telemetry_due(k, rt.h_ns, TELEMETRY_PERIOD_NS) {
                let transforms = vec![convert::body_transform(&odometry)];
                self.tf_tx.publish_lossy(&node, TFMessage { transforms })?;
            }
            self.published = true;
            return Ok(true);
        }
        let [l, r] = &mut self.wrench_rx;
        if !l.ready(&node, k)? || !r.ready(&node, k)? {
            return Ok(false);
        }
        let (Some(wl), Some(wr)) = (l.take(), r.take()) else {
            return Ok(false);
        };
        self.body
            .advance(&[convert::wrench(&wl), convert::wrench(&wr)], rt.h_ns)?;
        rt.complete(k)?;
        self.step += 1;
        self.published = false;
        Ok(true)
    }
}
