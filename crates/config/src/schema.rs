//! [`Config`]: every section of the parameter file, and the rules across sections.

use serde::{Deserialize, Serialize};

use crate::body::{BodyParams, TailParams};
use crate::error::ConfigError;
use crate::flight::FlightParams;
use crate::kinematics::{DriveParams, KinematicsParams, LinkageParams, MotorParams};
use crate::sim::SimParams;
use crate::wing::{AeroParams, WingParams};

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

    /// Step of the lock-step in integer nanoseconds.
    pub fn step_ns(&self) -> i64 {
        self.sim.step_ns()
    }
}
