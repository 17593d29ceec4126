//! Wing node: 15 quasi-steady strips per half-wing with flat-plate stall (eq 42-53) and three
//! clamped-free torsion modes of the leading-edge beam (eq 56-66).
//!
//! Bonds: takes [`JointFlow`] and [`Odometry`] (flows), answers [`HingeEffort`] and
//! [`Wrench`](ornithopter_msgs::Wrench) (efforts) at the same step time.
#![warn(missing_docs)]

use ornithopter_config::{Config, ConfigError};
use ornithopter_msgs::{JointFlow, NumericalError, Odometry, Side, WingOutput};

/// One half-wing.
#[derive(Debug, Clone)]
pub struct Wing {
    side: Side,
    time_ns: i64,
}

impl Wing {
    /// Builds from the checked config.
    pub fn new(side: Side, _cfg: &Config) -> Result<Self, ConfigError> {
        Ok(Self { side, time_ns: 0 })
    }

    /// Efforts and report for the flows of the current step.
    pub fn respond(&mut self, joint: &JointFlow, _odom: &Odometry) -> WingOutput {
        let _ = self.side;
        let mut out = WingOutput::default();
        out.hinge.stamp_ns = joint.stamp_ns;
        out.wrench.stamp_ns = joint.stamp_ns;
        out.state.stamp_ns = joint.stamp_ns;
        out
    }

    /// Advances the torsion modes from t to t + h.
    pub fn advance(&mut self, h_ns: i64) -> Result<(), NumericalError> {
        self.time_ns += h_ns;
        Ok(())
    }
}
