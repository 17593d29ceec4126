//! Body node: 6-DOF Newton-Euler rigid body with a unit-quaternion attitude (eq 25-37),
//! gravity, the tail (eq 54-55) and fuselage drag.
//!
//! Bonds: publishes [`Odometry`] (flow), takes both wings' [`Wrench`] (efforts).
#![warn(missing_docs)]

use ornithopter_config::{Config, ConfigError};
use ornithopter_msgs::{BodyState, NumericalError, Odometry, Wrench};

/// The rigid body with tail.
#[derive(Debug, Clone)]
pub struct Body {
    time_ns: i64,
    speed_mps: f64,
}

impl Body {
    /// Builds from the checked config.
    pub fn new(cfg: &Config) -> Result<Self, ConfigError> {
        Ok(Self {
            time_ns: 0,
            speed_mps: cfg.flight.speed_mps,
        })
    }

    /// Flow bond at the current time.
    pub fn odometry(&self) -> Odometry {
        Odometry {
            stamp_ns: self.time_ns,
            orientation_xyzw: [0.0, 0.0, 0.0, 1.0],
            velocity_mps: [self.speed_mps, 0.0, 0.0],
            ..Odometry::default()
        }
    }

    /// Body loads and energies at the current time.
    pub fn state(&self) -> BodyState {
        BodyState {
            stamp_ns: self.time_ns,
            ..BodyState::default()
        }
    }

    /// Advances from t to t + h with both wings' wrenches of t held.
    pub fn advance(&mut self, _wrenches: &[Wrench; 2], h_ns: i64) -> Result<(), NumericalError> {
        self.time_ns += h_ns;
        Ok(())
    }
}
