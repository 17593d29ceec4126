//! `flight.*`: the flight condition.

use serde::{Deserialize, Serialize};

use crate::check::{positive, within};
use crate::error::ConfigError;

/// Flight condition shared by the wing, body and tail.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlightParams {
    /// Forward speed V along body x, m/s (paper nominal 6). Initial speed in free flight.
    pub speed_mps: f64,
    /// Wing incidence α0 (eq 43), deg (paper nominal 0).
    pub incidence_deg: f64,
    /// Air density ρa, kg/m³. Default 1.225 (ISA sea level; the paper gives none).
    pub air_density_kgpm3: f64,
    /// Gravity, m/s². Default 9.80665.
    pub gravity_mps2: f64,
}

impl Default for FlightParams {
    fn default() -> Self {
        Self {
            speed_mps: 6.0,
            incidence_deg: 0.0,
            air_density_kgpm3: 1.225,
            gravity_mps2: 9.80665,
        }
    }
}

impl FlightParams {
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        within("flight.speed_mps", self.speed_mps, 0.0, 100.0)?;
        within("flight.incidence_deg", self.incidence_deg, -45.0, 45.0)?;
        positive("flight.air_density_kgpm3", self.air_density_kgpm3)?;
        within("flight.gravity_mps2", self.gravity_mps2, 0.0, 100.0)?;
        Ok(())
    }
}
