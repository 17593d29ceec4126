//! The parameter file of the ornithopter suite.
//!
//! One ROS 2 parameter file (`/**: ros__parameters:` at the top) holds every parameter of
//! every node. This crate owns its schema (one struct per section, units in the key names,
//! documented defaults), reads it, applies `--set key=value` / `-p key:=value` overrides and
//! validates it once into a [`Config`] that the nodes take as checked input.
//!
//! Errors name the key by its full dotted path, the offending value and the rule.
#![warn(missing_docs)]

mod body;
mod error;
mod flight;
mod kinematics;
mod load;
mod sim;
mod wing;

pub use body::{BodyMode, BodyParams, TailParams};
pub use error::ConfigError;
pub use flight::FlightParams;
pub use kinematics::{
    DriveMode, DriveParams, KinematicsMode, KinematicsParams, LinkageParams, MotorParams,
};
pub use load::{parse_override, Overrides};
pub use sim::{Coupling, SimParams, AUTO_EXCHANGE_STEP_S, MAX_STEPS_PER_EXCHANGE};
pub use wing::{AeroParams, Projection, TorsionMode, WingParams};

use serde::{Deserialize, Serialize};

/// Every parameter of the suite, as read from `config/ornithopter.yaml`.
///
/// Each section maps to a dotted key prefix: `sim.step_s`, `wing.torsional_stiffness_nm2`...
/// A `Config` that exists has passed [`Config::validate`]: nodes may rely on its ranges.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    /// Lock-step clock and run control.
    pub sim: SimParams,
    /// Flight condition: speed, incidence, air.
    pub flight: FlightParams,
    /// Flapping kinematics of the mechanism.
    pub kinematics: KinematicsParams,
    /// How the crank is driven.
    pub drive: DriveParams,
    /// DC motor and gear (eq 1).
    pub motor: MotorParams,
    /// Link lengths of the 4-bar / 5-bar mechanism (eq 2-24).
    pub linkage: LinkageParams,
    /// Wing geometry, mass and torsion (eq 56-66).
    pub wing: WingParams,
    /// Quasi-steady strip aerodynamics with stall (eq 42-50).
    pub aero: AeroParams,
    /// Rigid body (eq 25-37) and body drag.
    pub body: BodyParams,
    /// Horizontal tail (eq 54-55).
    pub tail: TailParams,
}

impl Config {
    /// Checks every range and cross-field rule; the first broken rule is returned.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.sim.validate()?;
        self.flight.validate()?;
        self.kinematics.validate()?;
        self.drive.validate()?;
        self.motor.validate()?;
        self.linkage.validate()?;
        self.wing.validate()?;
        self.aero.validate()?;
        self.body.validate()?;
        self.tail.validate()?;
        // Cross-section rules.
        let period_s = 1.0 / self.kinematics.frequency_hz;
        if self.sim.step_s > period_s / 10.0 {
            return Err(ConfigError::invalid(
                "sim.step_s",
                self.sim.step_s,
                format!(
                    "must be at most a tenth of the flapping period ({:.6} s at kinematics.frequency_hz = {})",
                    period_s / 10.0,
                    self.kinematics.frequency_hz
                ),
            ));
        }
        if self.drive.voltage_v > self.drive.supply_limit_v {
            return Err(ConfigError::invalid(
                "drive.voltage_v",
                self.drive.voltage_v,
                format!(
                    "must not exceed drive.supply_limit_v = {}",
                    self.drive.supply_limit_v
                ),
            ));
        }
        Ok(())
    }

    /// Reads a parameter file's text, applies the overrides in order, and validates.
    ///
    /// `node` selects node-specific entries (e.g. `/left/motor`) that are merged over the
    /// `/**` wildcard entry; `None` reads the wildcard entry only.
    pub fn from_yaml_str(
        text: &str,
        node: Option<&str>,
        overrides: &Overrides,
    ) -> Result<Self, ConfigError> {
        load::from_yaml_str(text, node, overrides)
    }

    /// The defaults with the overrides applied, validated (no file).
    pub fn from_overrides(overrides: &Overrides) -> Result<Self, ConfigError> {
        load::from_yaml_str("/**:\n  ros__parameters: {}\n", None, overrides)
    }

    /// Step of the lock-step in integer nanoseconds.
    pub fn step_ns(&self) -> i64 {
        self.sim.step_ns()
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(key: &str, value: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::invalid(key, value, "must be finite and > 0"))
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(key: &str, value: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ConfigError::invalid(key, value, "must be finite and >= 0"))
    }
}

/// Checks that `value` is finite and within `[lo, hi]`.
pub(crate) fn within(key: &str, value: f64, lo: f64, hi: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            key,
            value,
            format!("must be finite and within [{lo}, {hi}]"),
        ))
    }
}
