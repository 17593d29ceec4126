//! `body.*`, `tail.*`: the body node's part.

use serde::{Deserialize, Serialize};

use crate::check::{non_negative, positive, within};
use crate::error::ConfigError;

/// Which rigid-body degrees of freedom move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BodyMode {
    /// V and ω held (wind tunnel): every parametric study of the paper.
    Fixed,
    /// Full 6-DOF.
    Free,
    /// x, z and pitch only.
    Longitudinal,
}

/// Rigid body and its parasite drag.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BodyParams {
    /// `fixed` (default), `free` or `longitudinal`.
    pub mode: BodyMode,
    /// Mass m, kg. Default 0.4 (1 m ornithopters weigh 0.3-0.5 kg).
    pub mass_kg: f64,
    /// Roll inertia Jx, kg·m². Default 4.5e-3 (the 1.22 m model's 7.5e-3 scaled by m·span²).
    pub inertia_xx_kgm2: f64,
    /// Pitch inertia Jy, kg·m². Default 7.2e-3 (12e-3 scaled likewise).
    pub inertia_yy_kgm2: f64,
    /// Yaw inertia Jz, kg·m². Default 7.2e-3 (12e-3 scaled likewise).
    pub inertia_zz_kgm2: f64,
    /// Parasite drag area Cd·A of the fuselage, m². Default 3e-3.
    pub drag_area_m2: f64,
    /// Initial altitude in the world frame (ENU z), m. Default 10.
    pub initial_altitude_m: f64,
}

impl Default for BodyParams {
    fn default() -> Self {
        Self {
            mode: BodyMode::Fixed,
            mass_kg: 0.4,
            inertia_xx_kgm2: 4.5e-3,
            inertia_yy_kgm2: 7.2e-3,
            inertia_zz_kgm2: 7.2e-3,
            drag_area_m2: 3e-3,
            initial_altitude_m: 10.0,
        }
    }
}

impl BodyParams {
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        positive("body.mass_kg", self.mass_kg)?;
        positive("body.inertia_xx_kgm2", self.inertia_xx_kgm2)?;
        positive("body.inertia_yy_kgm2", self.inertia_yy_kgm2)?;
        positive("body.inertia_zz_kgm2", self.inertia_zz_kgm2)?;
        non_negative("body.drag_area_m2", self.drag_area_m2)?;
        within(
            "body.initial_altitude_m",
            self.initial_altitude_m,
            -1e5,
            1e5,
        )?;
        Ok(())
    }
}

/// Horizontal tail (eq 54-55), a lift-only flat plate at (−`arm_m`, 0, 0) from the CG: the
/// paper gives it no drag and none is modelled.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TailParams {
    /// Tail on or off. Default true.
    pub enabled: bool,
    /// Distance l_tail of the tail behind the CG, m. Default 0.3 (paper).
    pub arm_m: f64,
    /// Tail area S_tail, m². Default 0.008 (paper).
    pub area_m2: f64,
    /// Elevator deflection δe, deg: positive adds tail angle of attack (more tail lift, a
    /// nose-down +My in REP-103). Default 0 (paper).
    pub elevator_deg: f64,
    /// c_lmax of eq 55 (L = ½ρ c_lmax q sin 2α S). Default 1.0 (flat plate).
    pub cl_max: f64,
}

impl Default for TailParams {
    fn default() -> Self {
        Self {
            enabled: true,
            arm_m: 0.3,
            area_m2: 0.008,
            elevator_deg: 0.0,
            cl_max: 1.0,
        }
    }
}

impl TailParams {
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        non_negative("tail.arm_m", self.arm_m)?;
        non_negative("tail.area_m2", self.area_m2)?;
        within("tail.elevator_deg", self.elevator_deg, -45.0, 45.0)?;
        positive("tail.cl_max", self.cl_max)?;
        Ok(())
    }
}
