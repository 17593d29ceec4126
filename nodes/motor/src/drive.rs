//! The DC motor (eq 1), gear and crank dynamics, and the three drive modes.
//!
//! Electrical: La·İ = V − ra·I − Kv·ωm, ωm = N·λ̇.
//! Crank: Jeff(λ)·λ̈ + ½·Jeff′(λ)·λ̇² = N·(Kt·I − B·ωm) + Q1·∂γ1/∂λ + Q2·∂γ2/∂λ.
//! Multiplying the first by I and the second by λ̇ and adding gives (for Kt = Kv) the balance
//! d/dt(½La·I² + ½Jeff·λ̇²) = V·I − ra·I² − B·ωm² + (Q1·γ̇1 + Q2·γ̇2),
//! which the energy accounts integrate term by term.

use ornithopter_config::{Config, DriveMode};

use crate::ode::{State, DIM};
use crate::table::{Sample, Slopes, Table};

/// Indices into the integrated state.
pub(crate) mod ix {
    /// Crank angle λ, rad.
    pub const LAMBDA: usize = 0;
    /// Crank rate λ̇, rad/s.
    pub const RATE: usize = 1;
    /// Armature current I, A.
    pub const CURRENT: usize = 2;
    /// Speed loop's integral of the crank-rate error, rad.
    pub const INTEGRAL: usize = 3;
    /// ∫V·I dt, J.
    pub const E_IN: usize = 4;
    /// ∫ra·I² dt, J.
    pub const E_RES: usize = 5;
    /// ∫B·ωm² dt, J.
    pub const E_FRIC: usize = 6;
    /// −∫(Q1·γ̇1 + Q2·γ̇2) dt, J.
    pub const W_FLAP: usize = 7;
}

/// Motor and gear constants (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motor {
    /// ra, Ω.
    pub resistance_ohm: f64,
    /// La, H.
    pub inductance_h: f64,
    /// Kt, N·m/A.
    pub torque_constant: f64,
    /// Kv, V·s/rad.
    pub back_emf: f64,
    /// B at the rotor, N·m·s/rad.
    pub friction: f64,
    /// N = ωm / λ̇.
    pub gear_ratio: f64,
}

impl Motor {
    /// From `motor.*`.
    pub fn from_config(cfg: &Config) -> Self {
        let m = &cfg.motor;
        Self {
            resistance_ohm: m.resistance_ohm,
            inductance_h: m.inductance_h,
            torque_constant: m.torque_constant_nm_per_a,
            back_emf: m.back_emf_v_per_radps,
            friction: m.friction_nms_per_rad,
            gear_ratio: m.gear_ratio,
        }
    }
}

/// The voltage law of the `voltage` and `speed` modes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controller {
    /// Drive mode.
    pub mode: DriveMode,
    /// Commanded terminal voltage (`voltage` mode), V.
    pub voltage_v: f64,
    /// |V| limit of the speed loop, V.
    pub supply_limit_v: f64,
    /// Speed loop proportional gain, V per rad/s.
    pub kp: f64,
    /// Speed loop integral gain, V per rad.
    pub ki: f64,
    /// Crank rate set point 2πf, rad/s.
    pub rate_ref_radps: f64,
}

impl Controller {
    /// From `drive.*` and `kinematics.frequency_hz`.
    pub fn from_config(cfg: &Config) -> Self {
        let d = &cfg.drive;
        Self {
            mode: d.mode,
            voltage_v: d.voltage_v,
            supply_limit_v: d.supply_limit_v,
            kp: d.speed_kp_v_per_radps,
            ki: d.speed_ki_v_per_rad,
            rate_ref_radps: std::f64::consts::TAU * cfg.kinematics.frequency_hz,
        }
    }

    /// (terminal voltage, rate of the integral state) at state `y`.
    ///
    /// Speed mode: V = sat(Kp·e + Ki·z), e = 2πf − λ̇, ż = e, with λ_ref = 2πf·t so that z is
    /// the crank angle error λ_ref − λ while the loop is unsaturated. Anti-windup by
    /// conditional integration: z stops while the output is saturated and e pushes further.
    pub fn voltage(&self, y: &State) -> (f64, f64) {
        match self.mode {
            DriveMode::Speed => {
                let e = self.rate_ref_radps - y[ix::RATE];
                let raw = self.kp * e + self.ki * y[ix::INTEGRAL];
                let lim = self.supply_limit_v;
                let v = raw.clamp(-lim, lim);
                let winding = (raw > lim && e > 0.0) || (raw < -lim && e < 0.0);
                (v, if winding { 0.0 } else { e })
            }
            DriveMode::Voltage | DriveMode::Ideal => (self.voltage_v, 0.0),
        }
    }
}

/// Everything the right-hand side needs, with the hinge efforts linear over the step:
/// Q(τ) = `q_nm` + `q_rate_nmps`·τ, τ the time since the step's start.
pub(crate) struct Dynamics<'a> {
    /// γ(λ) and Jeff(λ), tabulated.
    pub table: &'a Table,
    pub motor: &'a Motor,
    pub controller: &'a Controller,
    pub q_nm: [f64; 2],
    pub q_rate_nmps: [f64; 2],
}

impl Dynamics<'_> {
    /// The hinge efforts τ s into the step, N·m.
    #[inline]
    pub fn q_at(&self, tau_s: f64) -> [f64; 2] {
        [
            self.q_nm[0] + self.q_rate_nmps[0] * tau_s,
            self.q_nm[1] + self.q_rate_nmps[1] * tau_s,
        ]
    }

    /// ẏ at `y`, τ = `tau_s` s into the step.
    pub fn rate(&self, tau_s: f64, y: &State) -> State {
        let q = self.q_at(tau_s);
        let m = self.motor;
        let Slopes {
            gamma_d,
            inertia: j,
            inertia_d: dj,
        } = self.table.slopes(y[ix::LAMBDA]);
        let w = y[ix::RATE];
        let i = y[ix::CURRENT];
        let wm = m.gear_ratio * w;
        let (v, dz) = self.controller.voltage(y);
        let q_gen = q[0] * gamma_d[0] + q[1] * gamma_d[1];
        let torque = m.gear_ratio * (m.torque_constant * i - m.friction * wm);
        let mut d = [0.0; DIM];
        d[ix::LAMBDA] = w;
        d[ix::RATE] = (torque + q_gen - 0.5 * dj * w * w) / j;
        d[ix::CURRENT] = (v - m.resistance_ohm * i - m.back_emf * wm) / m.inductance_h;
        d[ix::INTEGRAL] = dz;
        d[ix::E_IN] = v * i;
        d[ix::E_RES] = m.resistance_ohm * i * i;
        d[ix::E_FRIC] = m.friction * wm * wm;
        d[ix::W_FLAP] = -q_gen * w;
        d
    }
}

/// Inverse model of the `ideal` drive: the current that holds λ̈ = 0 at rate `w` against the
/// held efforts, from the crank equation:
/// I = (½·Jeff′·λ̇² − Q·γ′) / (N·Kt) + B·ωm / Kt, with `gradients` = [γ1′, γ2′, Jeff′]
/// ([`Table::gradients`], or [`gradients`] of a sample).
pub(crate) fn ideal_current(gradients: [f64; 3], motor: &Motor, q_nm: [f64; 2], w: f64) -> f64 {
    let [g1, g2, dj] = gradients;
    let q_gen = q_nm[0] * g1 + q_nm[1] * g2;
    (0.5 * dj * w * w - q_gen) / (motor.gear_ratio * motor.torque_constant)
        + motor.friction * motor.gear_ratio * w / motor.torque_constant
}

/// [γ1′, γ2′, Jeff′] of a full sample (the values [`Table::gradients`] gives at its λ).
pub(crate) fn gradients(sample: &Sample) -> [f64; 3] {
    [sample.gamma[0].d, sample.gamma[1].d, sample.inertia.d]
}

/// dI/dλ of [`ideal_current`] (for La·İ = La·λ̇·dI/dλ in the reported voltage):
/// (½·Jeff″·λ̇² − Q·γ″) / (N·Kt), with Jeff″ the second derivative of the tabulated Jeff.
pub(crate) fn ideal_current_slope(sample: &Sample, motor: &Motor, q_nm: [f64; 2], w: f64) -> f64 {
    let q_gen_rate = q_nm[0] * sample.gamma[0].dd + q_nm[1] * sample.gamma[1].dd;
    (0.5 * sample.inertia.dd * w * w - q_gen_rate) / (motor.gear_ratio * motor.torque_constant)
}
