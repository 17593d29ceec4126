//! `kinematics.*`, `drive.*`, `motor.*`, `linkage.*`: the motor + mechanism node's part.

use serde::{Deserialize, Serialize};

use crate::check::{non_negative, positive, within};
use crate::error::ConfigError;

/// How the flapping angles follow the crank angle λ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum KinematicsMode {
    /// γ1 = A1 sin λ, γ2 = γ_fold + A2 sin(λ − Ω).
    Harmonic,
    /// Exact loop closure of the 4-bar (inner) and 5-bar (outer) linkage.
    Linkage,
}

/// Flapping kinematics targets (paper Table 2 nominal by default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct KinematicsParams {
    /// `harmonic` or `linkage`. Default `harmonic` (the paper's studies prescribe A1, A2, Ω).
    pub mode: KinematicsMode,
    /// Flapping frequency f, Hz (nominal 6). Imposed in `ideal` drive, the set point in `speed`.
    pub frequency_hz: f64,
    /// Inner-section amplitude A1, deg (nominal 30).
    pub amplitude_inner_deg: f64,
    /// Outer-section amplitude A2 relative to the inner section, deg (nominal 30).
    pub amplitude_outer_deg: f64,
    /// Phase Ω of the outer section behind the inner one, deg (nominal 180).
    pub phase_deg: f64,
    /// Mean fold angle γ_fold of the outer section, deg (nominal 0: straight wing).
    pub fold_deg: f64,
}

impl Default for KinematicsParams {
    fn default() -> Self {
        Self {
            mode: KinematicsMode::Harmonic,
            frequency_hz: 6.0,
            amplitude_inner_deg: 30.0,
            amplitude_outer_deg: 30.0,
            phase_deg: 180.0,
            fold_deg: 0.0,
        }
    }
}

impl KinematicsParams {
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        within("kinematics.frequency_hz", self.frequency_hz, 0.05, 100.0)?;
        within(
            "kinematics.amplitude_inner_deg",
            self.amplitude_inner_deg,
            0.0,
            80.0,
        )?;
        within(
            "kinematics.amplitude_outer_deg",
            self.amplitude_outer_deg,
            0.0,
            80.0,
        )?;
        within("kinematics.phase_deg", self.phase_deg, -360.0, 360.0)?;
        within("kinematics.fold_deg", self.fold_deg, -80.0, 80.0)?;
        Ok(())
    }
}

/// What drives the crank.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DriveMode {
    /// λ̇ = 2πf imposed (a flow source): the paper's nominal case.
    Ideal,
    /// Motor voltage from `drive.voltage_v` and the voltage command topic.
    Voltage,
    /// PI control of crank speed to hold `kinematics.frequency_hz`, voltage limited to the supply.
    Speed,
}

/// Drive of the crank.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DriveParams {
    /// `ideal`, `voltage` or `speed`. Default `ideal`.
    pub mode: DriveMode,
    /// Motor terminal voltage in `voltage` mode until a command arrives, V. Default 7.4 (2S Li-Po).
    pub voltage_v: f64,
    /// Supply limit |V| ≤ this; commands beyond it are rejected, V. Default 11.1 (3S Li-Po).
    pub supply_limit_v: f64,
    /// Proportional gain of the speed loop, V per rad/s of crank speed error. Default 0.5.
    pub speed_kp_v_per_radps: f64,
    /// Integral gain of the speed loop, V per rad of crank angle error. Default 20.
    pub speed_ki_v_per_rad: f64,
}

impl Default for DriveParams {
    fn default() -> Self {
        Self {
            mode: DriveMode::Ideal,
            voltage_v: 7.4,
            supply_limit_v: 11.1,
            speed_kp_v_per_radps: 0.5,
            speed_ki_v_per_rad: 20.0,
        }
    }
}

impl DriveParams {
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        positive("drive.supply_limit_v", self.supply_limit_v)?;
        within(
            "drive.voltage_v",
            self.voltage_v,
            -self.supply_limit_v,
            self.supply_limit_v,
        )?;
        non_negative("drive.speed_kp_v_per_radps", self.speed_kp_v_per_radps)?;
        non_negative("drive.speed_ki_v_per_rad", self.speed_ki_v_per_rad)?;
        Ok(())
    }
}

/// Brushed DC motor with gearbox (eq 1), one per wing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotorParams {
    /// Armature resistance ra, Ω. Default 1.5.
    pub resistance_ohm: f64,
    /// Armature inductance La, H. Default 1e-4 (L/R = 67 µs).
    pub inductance_h: f64,
    /// Torque constant Kt, N·m/A. Default 5e-3.
    pub torque_constant_nm_per_a: f64,
    /// Back-EMF constant Kv, V·s/rad. Must equal Kt (in SI the electromechanical
    /// conversion Kt·I·ωm = Kv·ωm·I is lossless only then; the energy audit relies on it).
    /// Default 5e-3.
    pub back_emf_v_per_radps: f64,
    /// Rotor inertia Jm, kg·m². Default 5e-7.
    pub rotor_inertia_kgm2: f64,
    /// Viscous friction B at the rotor, N·m·s/rad. Default 1e-7.
    pub friction_nms_per_rad: f64,
    /// Gear ratio N = ωm / λ̇. Default 30.
    pub gear_ratio: f64,
    /// Crank (main gear) inertia about its axle, kg·m². Default 2e-6.
    pub crank_inertia_kgm2: f64,
}

impl Default for MotorParams {
    fn default() -> Self {
        Self {
            resistance_ohm: 1.5,
            inductance_h: 1e-4,
            torque_constant_nm_per_a: 5e-3,
            back_emf_v_per_radps: 5e-3,
            rotor_inertia_kgm2: 5e-7,
            friction_nms_per_rad: 1e-7,
            gear_ratio: 30.0,
            crank_inertia_kgm2: 2e-6,
        }
    }
}

impl MotorParams {
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        positive("motor.resistance_ohm", self.resistance_ohm)?;
        positive("motor.inductance_h", self.inductance_h)?;
        positive(
            "motor.torque_constant_nm_per_a",
            self.torque_constant_nm_per_a,
        )?;
        positive("motor.back_emf_v_per_radps", self.back_emf_v_per_radps)?;
        let kt = self.torque_constant_nm_per_a;
        if (self.back_emf_v_per_radps - kt).abs() > 1e-9 * kt {
            return Err(ConfigError::invalid(
                "motor.back_emf_v_per_radps",
                self.back_emf_v_per_radps,
                "must equal motor.torque_constant_nm_per_a (SI units: an ideal DC machine converts power without loss only when Kv = Kt)",
            ));
        }
        positive("motor.rotor_inertia_kgm2", self.rotor_inertia_kgm2)?;
        non_negative("motor.friction_nms_per_rad", self.friction_nms_per_rad)?;
        positive("motor.gear_ratio", self.gear_ratio)?;
        non_negative("motor.crank_inertia_kgm2", self.crank_inertia_kgm2)?;
        Ok(())
    }
}

/// Which way the crank of the 4-bar / 5-bar linkage turns while the wing flaps forward in
/// time: the paper's eq 2-24 leave its sense open (a motor runs either way), and turning it
/// back runs every linkage stroke backwards, swapping a quick downstroke for a quick upstroke.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CrankDirection {
    /// The crank pins at angle λ + λ0, counterclockwise in the flapping plane (x spanwise
    /// outboard, y up: a pin passes the outboard side going up), as eq 2 reads with λ̇ > 0.
    Forward,
    /// The crank pins at angle −(λ + λ0): the same mechanism with the motor turned back.
    Reverse,
}

/// Link lengths of the hybrid 4-bar / 5-bar mechanism (eq 2-24), in the flapping plane.
///
/// The crank turns about the origin; the wing root hinge sits at (−e, h) from it (x spanwise
/// outboard, y up). With `synthesize: true` (default) r1, d1, r2, φp and d2 are replaced at
/// start-up by the synthesis helper's choice for the kinematics targets; e, h, l1, l2 and the
/// arm angle are always taken as listed. The defaults listed are that choice for the nominal
/// targets (A1 = A2 = 30°, Ω = 180°, fold 0), see docs/parameters.md.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LinkageParams {
    /// Choose r1, d1, r2, φp, d2 from the kinematics targets. Default true.
    pub synthesize: bool,
    /// The crank's sense of rotation, `forward` or `reverse` ([`CrankDirection`]). Default
    /// `forward`.
    pub crank_direction: CrankDirection,
    /// Crank pin radius r1 of the inner coupler, m. Default 0.010081 (synthesised: A1 = 30°
    /// needs r1 ≈ l1·sin 30°).
    pub crank_radius_inner_m: f64,
    /// Crank pin radius r2 of the outer coupler, m (0: pinned on the crank axis). Default 0
    /// (synthesised: for A2 = A1, Ω = 180° the outer loop is a parallelogram that keeps the
    /// outer section's attitude with no crank stroke).
    pub crank_radius_outer_m: f64,
    /// Angle φp of the outer pin ahead of the inner pin on the crank, deg. Default 0 (undefined
    /// for r2 = 0).
    pub pin_phase_deg: f64,
    /// Inner coupler length d1, m. Default 0.070565 (synthesised: γ1 has zero mean).
    pub coupler_inner_m: f64,
    /// Outer coupler length d2, m. Default 0.25 (synthesised: = L1, the parallelogram).
    pub coupler_outer_m: f64,
    /// Distance l1 of the inner coupler's pin from the root hinge along the inner section, m.
    /// Default 0.02 (a short rocker arm inside the fuselage fairing).
    pub rocker_inner_m: f64,
    /// Distance l2 of the outer coupler's pin from the mid hinge, on an arm of the outer
    /// section, m. Default 0.074 = |(e, h)|: with the arm parallel to the hinge-to-crank line
    /// the outer loop is a parallelogram.
    pub rocker_outer_m: f64,
    /// Angle β of that arm from the outer section's span line, about body x (up positive), deg.
    /// 0 puts the pin on the section line (the paper's eq 19, which has a toggle where the
    /// coupler lines up with the section). Default −71.075355584 = atan2(−h, e): the arm points
    /// down, parallel to the hinge-to-crank line, and meets the coupler near 90°.
    pub rocker_outer_angle_deg: f64,
    /// Horizontal offset e of the root hinge from the crank centre (hinge at x = −e), m.
    /// Default 0.024 (crank just outboard of the hinge: with l1 = 0.02 the inner coupler stands
    /// nearly square to the rocker, which keeps the harmonic error near 4 %).
    pub ground_offset_e_m: f64,
    /// Vertical offset h of the root hinge above the crank centre, m. Default 0.07 (a coupler
    /// d1 ≈ 7·r1 long, whose angularity adds little distortion to γ1).
    pub ground_offset_h_m: f64,
    /// Mass of the inner coupler d1 (uniform rod), kg. Default 2e-3.
    pub coupler_inner_mass_kg: f64,
    /// Mass of the outer coupler d2 (uniform rod), kg. Default 3e-3.
    pub coupler_outer_mass_kg: f64,
}

impl Default for LinkageParams {
    fn default() -> Self {
        Self {
            synthesize: true,
            crank_direction: CrankDirection::Forward,
            crank_radius_inner_m: 0.010081306,
            crank_radius_outer_m: 0.0,
            pin_phase_deg: 0.0,
            coupler_inner_m: 0.070564886,
            coupler_outer_m: 0.25,
            rocker_inner_m: 0.02,
            rocker_outer_m: 0.074,
            rocker_outer_angle_deg: -71.075355584,
            ground_offset_e_m: 0.024,
            ground_offset_h_m: 0.07,
            coupler_inner_mass_kg: 2e-3,
            coupler_outer_mass_kg: 3e-3,
        }
    }
}

impl LinkageParams {
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        positive("linkage.crank_radius_inner_m", self.crank_radius_inner_m)?;
        non_negative("linkage.crank_radius_outer_m", self.crank_radius_outer_m)?;
        within("linkage.pin_phase_deg", self.pin_phase_deg, -360.0, 360.0)?;
        positive("linkage.coupler_inner_m", self.coupler_inner_m)?;
        positive("linkage.coupler_outer_m", self.coupler_outer_m)?;
        positive("linkage.rocker_inner_m", self.rocker_inner_m)?;
        positive("linkage.rocker_outer_m", self.rocker_outer_m)?;
        within(
            "linkage.rocker_outer_angle_deg",
            self.rocker_outer_angle_deg,
            -180.0,
            180.0,
        )?;
        within(
            "linkage.ground_offset_e_m",
            self.ground_offset_e_m,
            -1.0,
            1.0,
        )?;
        within(
            "linkage.ground_offset_h_m",
            self.ground_offset_h_m,
            -1.0,
            1.0,
        )?;
        non_negative("linkage.coupler_inner_mass_kg", self.coupler_inner_mass_kg)?;
        non_negative("linkage.coupler_outer_mass_kg", self.coupler_outer_mass_kg)?;
        Ok(())
    }
}
