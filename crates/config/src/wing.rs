//! `wing.*`, `aero.*`: the wing node's part.

use serde::{Deserialize, Serialize};

use crate::check::{non_negative, positive, within};
use crate::error::ConfigError;

/// Elastic twist model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TorsionMode {
    /// No twist.
    Rigid,
    /// Three clamped-free torsion modes (eq 63-66).
    Modal,
}

/// How strip lift and drag are projected onto body axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Projection {
    /// With the inflow angle φ (docs/model.md "Aerodynamics"; physical).
    Inflow,
    /// With the angle of attack α (paper eq 48-50, for reproduction).
    Paper,
}

/// When the stall jump of eq 45-46 is seen: at the step's instant, or as the fraction of the
/// step spent attached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StallSampling {
    /// Each strip's branch is the one of its α at the step (the jump lands on the next step
    /// boundary: cycle means first order in the step).
    Point,
    /// Each strip's coefficients are the mean of the two branches weighted by the fraction
    /// of the step interval [t − h/2, t + h/2] its α spends below the stall angle, with α
    /// taken linear through the step from its backward difference; where no strip crosses
    /// the stall angle, the same numbers as `point` (docs/convergence.md "Stall crossings
    /// inside a step": second order, the same h → 0 limit as `point`). A lagged separation
    /// relaxes towards that fraction instead of the static 1 or 0; a smooth transition has no
    /// jump, and is sampled at the instant.
    StepMean,
}

/// Half-wing geometry, mass and torsion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WingParams {
    /// Inner section length L1, m. Default 0.25 (half of the 0.5 m half-span).
    pub inner_length_m: f64,
    /// Outer section length L2, m. Default 0.25.
    pub outer_length_m: f64,
    /// Inner section chord (5 strips), m. Default 0.2 (paper 2.3.1).
    pub inner_chord_m: f64,
    /// Outer section chords, root to tip, each for two of its 10 strips, m.
    /// Default (0.2, 0.25, 0.2, 0.15, 0.1) (paper 2.3.1).
    pub outer_chords_m: [f64; 5],
    /// Leading edge (elastic axis) ahead of the body CG, m: eq 52's d. Default 0.02.
    pub leading_edge_ahead_of_cg_m: f64,
    /// Root hinge distance from the body centre plane, m. Default 0.03 (half the body width).
    pub root_offset_m: f64,
    /// Mass of the inner section (uniform along its span), kg. Default 0.012.
    pub inner_mass_kg: f64,
    /// Mass of the outer section (uniform along its span), kg. Default 0.008.
    pub outer_mass_kg: f64,
    /// `rigid` or `modal`. Default `modal`.
    pub torsion: TorsionMode,
    /// Torsional rigidity GJ of the leading-edge beam, N·m². Default 0.25: the paper's
    /// "25 N·cm²" read as 25e-2 N·m², so that its 5-100 range maps to 0.05-1 N·m²
    /// (see docs/parameters.md).
    pub torsional_stiffness_nm2: f64,
    /// Polar mass moment of inertia per length ρIp about the leading edge, kg·m. Default 1e-4.
    pub torsional_inertia_kgm: f64,
    /// Modal damping ratio ζ of every torsion mode. Default 0.05.
    pub torsion_damping_ratio: f64,
}

impl Default for WingParams {
    fn default() -> Self {
        Self {
            inner_length_m: 0.25,
            outer_length_m: 0.25,
            inner_chord_m: 0.2,
            outer_chords_m: [0.2, 0.25, 0.2, 0.15, 0.1],
            leading_edge_ahead_of_cg_m: 0.02,
            root_offset_m: 0.03,
            inner_mass_kg: 0.012,
            outer_mass_kg: 0.008,
            torsion: TorsionMode::Modal,
            torsional_stiffness_nm2: 0.25,
            torsional_inertia_kgm: 1e-4,
            torsion_damping_ratio: 0.05,
        }
    }
}

impl WingParams {
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        positive("wing.inner_length_m", self.inner_length_m)?;
        positive("wing.outer_length_m", self.outer_length_m)?;
        positive("wing.inner_chord_m", self.inner_chord_m)?;
        for (i, c) in self.outer_chords_m.iter().enumerate() {
            positive(&format!("wing.outer_chords_m[{i}]"), *c)?;
        }
        within(
            "wing.leading_edge_ahead_of_cg_m",
            self.leading_edge_ahead_of_cg_m,
            -1.0,
            1.0,
        )?;
        within("wing.root_offset_m", self.root_offset_m, 0.0, 1.0)?;
        non_negative("wing.inner_mass_kg", self.inner_mass_kg)?;
        non_negative("wing.outer_mass_kg", self.outer_mass_kg)?;
        positive("wing.torsional_stiffness_nm2", self.torsional_stiffness_nm2)?;
        positive("wing.torsional_inertia_kgm", self.torsional_inertia_kgm)?;
        within(
            "wing.torsion_damping_ratio",
            self.torsion_damping_ratio,
            0.0,
            2.0,
        )?;
        Ok(())
    }

    /// Half-span b = L1 + L2, m.
    pub fn half_span_m(&self) -> f64 {
        self.inner_length_m + self.outer_length_m
    }
}

/// Largest `aero.separation_lag_chords`: an order of magnitude above the measured time
/// constants of separation (1-4 chord transit times, docs/parameters.md).
const MAX_SEPARATION_LAG_CHORDS: f64 = 20.0;

/// Flat-plate strip aerodynamics with stall (eq 45-46).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AeroParams {
    /// `inflow` (default, docs/model.md departure D1) or `paper` (eq 48-50 as printed).
    pub projection: Projection,
    /// Lift slope a0 below stall, 1/rad. Default 4.5 (flat plate at aspect ratio ≈ 5).
    pub lift_slope_per_rad: f64,
    /// Stall angle α_stall, deg. Default 12 (flat plates at Re 1e4-1e5 stall near 10-15°).
    pub stall_angle_deg: f64,
    /// Lift coefficient just after stall, cl_stall. Default 0.8.
    pub cl_stall: f64,
    /// Friction drag coefficient Cd0. Default 0.02.
    pub cd0: f64,
    /// Separation drag coefficient Cd_stall above stall. Default 0.05.
    pub cd_stall: f64,
    /// Cd_max of eq 46 (flat plate at 90°). Default 2.
    pub cd_max: f64,
    /// Width of a smooth (C¹) transition between the attached and stalled branches of eq
    /// 45-46, centred on the stall angle, deg. Default 0: the jumps as printed. A few degrees
    /// make the loads continuous, so the coupling error becomes second order in the step
    /// (docs/convergence.md): for fast studies with a larger `sim.step_s`.
    pub stall_blend_deg: f64,
    /// Dynamic stall: time constant of the flow separation, in chord transit times c/|w|
    /// (|w| the strip's relative air speed). Each strip's attached fraction x relaxes towards
    /// its static value x0(α) (1 below the stall angle, 0 above, the transition's weight with
    /// `stall_blend_deg`) as τ·ẋ = x0 − x, τ = lag·c/|w|, and the coefficients are
    /// x·attached + (1 − x)·stalled (docs/model.md "Aerodynamics", departure D18). Default 0: quasi-steady,
    /// eq 45-46 as printed.
    pub separation_lag_chords: f64,
    /// `step_mean` (default) or `point`: how a strip whose α crosses the stall angle inside a
    /// step is loaded ([`StallSampling`]; the same model in the limit, `step_mean` at second
    /// order in the step, `point` at first). With `separation_lag_chords` > 0 both are the
    /// same (the lagged separation averages its own jumps over each step); with
    /// `stall_blend_deg` > 0 nothing jumps and both are the same.
    pub stall_sampling: StallSampling,
}

impl Default for AeroParams {
    fn default() -> Self {
        Self {
            projection: Projection::Inflow,
            lift_slope_per_rad: 4.5,
            stall_angle_deg: 12.0,
            cl_stall: 0.8,
            cd0: 0.02,
            cd_stall: 0.05,
            cd_max: 2.0,
            stall_blend_deg: 0.0,
            separation_lag_chords: 0.0,
            stall_sampling: StallSampling::StepMean,
        }
    }
}

impl AeroParams {
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        positive("aero.lift_slope_per_rad", self.lift_slope_per_rad)?;
        within("aero.stall_angle_deg", self.stall_angle_deg, 1.0, 89.0)?;
        non_negative("aero.cl_stall", self.cl_stall)?;
        non_negative("aero.cd0", self.cd0)?;
        non_negative("aero.cd_stall", self.cd_stall)?;
        positive("aero.cd_max", self.cd_max)?;
        non_negative("aero.stall_blend_deg", self.stall_blend_deg)?;
        within(
            "aero.separation_lag_chords",
            self.separation_lag_chords,
            0.0,
            MAX_SEPARATION_LAG_CHORDS,
        )?;
        let half = 0.5 * self.stall_blend_deg;
        if half >= self.stall_angle_deg || self.stall_angle_deg + half >= 90.0 {
            return Err(ConfigError::invalid(
                "aero.stall_blend_deg",
                self.stall_blend_deg,
                format!(
                    "the transition must lie inside (0°, 90°): half its width below aero.stall_angle_deg = {} and above 90° − aero.stall_angle_deg",
                    self.stall_angle_deg
                ),
            ));
        }
        Ok(())
    }
}
