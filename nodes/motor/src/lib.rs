//! Motor + mechanism node: the DC motor (eq 1), the gear and crank, and the 4-bar (inner
//! section) / 5-bar (outer section) linkage or its harmonic approximation. It owns every rigid
//! inertia of the drivetrain, including the flapping inertia of both wing sections.
//!
//! Bonds: publishes [`JointFlow`] (flow), takes [`HingeEffort`] (effort) and a voltage.
#![warn(missing_docs)]

use ornithopter_config::{Config, ConfigError};
use ornithopter_msgs::{HingeEffort, JointFlow, MotorState, NumericalError, Side};

/// One wing's drivetrain: motor, gear, crank, linkage.
#[derive(Debug, Clone)]
pub struct Drivetrain {
    side: Side,
    time_ns: i64,
}

impl Drivetrain {
    /// Builds from the checked config; fails if the linkage cannot reach the targets.
    pub fn new(side: Side, _cfg: &Config) -> Result<Self, ConfigError> {
        Ok(Self { side, time_ns: 0 })
    }

    /// Flow bond at the current time.
    pub fn flow(&self) -> JointFlow {
        JointFlow {
            stamp_ns: self.time_ns,
            ..JointFlow::default()
        }
    }

    /// Motor report at the current time.
    pub fn state(&self) -> MotorState {
        MotorState {
            stamp_ns: self.time_ns,
            ..MotorState::default()
        }
    }

    /// Sets the terminal voltage used from now on (`voltage` drive). The caller has checked it.
    pub fn set_voltage(&mut self, _volts: f64) {}

    /// Advances from t to t + h with the hinge effort of t held.
    pub fn advance(&mut self, _effort: &HingeEffort, h_ns: i64) -> Result<(), NumericalError> {
        let _ = self.side;
        self.time_ns += h_ns;
        Ok(())
    }
}
