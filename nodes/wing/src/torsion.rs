//! Three clamped-free torsion modes of the leading-edge beam (eq 56-66, docs/model.md "Elastic torsion").
//!
//! θt(s, t) = Σj Yj(t)·φj(s), φj(s) = sin(αj·s), αj = (2j − 1)π/(2b), and for each mode
//!   mj·Ÿj + cj·Ẏj + kj·Yj = fj(t) = Σ_strips tᵢ·φj(sᵢ),
//!   mj = ρIp·b/2 (kg·m²), kj = GJ·αj²·b/2 (N·m), cj = 2ζ·√(kj·mj) (N·m·s),
//! since ∫₀ᵇ sin²(αj s) ds = ∫₀ᵇ cos²(αj s) ds = b/2 (2αj·b is an odd multiple of π). The
//! undamped frequencies are ωj = √(kj/mj) = αj·√(GJ/ρIp) (eq 64).
//!
//! # Integration
//! Over one coupling step [t_k, t_k + h] the forcing is taken linear, f(τ) = f0 + f1·τ (the
//! wing passes f0 = f(t_k) and f1 = its backward difference), and each oscillator is propagated
//! **exactly** for that forcing: x(h) = E·(Y0, Ẏ0, f0, f1) with E a block of the matrix
//! exponential of the augmented linear system (Y, Ẏ, f, ḟ, ∫Y). The exponential is computed
//! once per step size, in time scaled by ωj (every entry of the scaled matrix is 0, ±1 or −2ζ),
//! by scaling and squaring a Taylor series; this is exact to rounding for any ζ in [0, 2]
//! (under-, critically and over-damped) and any ωj·h, so mode 3 at several hundred Hz is as
//! stable and accurate as mode 1. The only approximation is the linear forcing model.
//!
//! # Energy accounts
//! Per step and mode, with the exact solution inside the step:
//! - aero work W = ∫ f·Ẏ dτ = f(h)·Y(h) − f0·Y0 − f1·∫Y dτ (by parts; ∫Y from the exponential),
//! - damping loss D = cj·∫ Ẏ² dτ, a quadratic form in (Y0, Ẏ0, f0, f1) whose Gram matrix is
//!   integrated once per step size by composite 5-point Gauss-Legendre quadrature on
//!   sub-intervals short enough for the rule's error to be far below rounding,
//!
//! so E(t) − E(0) = W − D holds to rounding (≈ 1e-13 relative over many steps): the energy
//! balance closes exactly for the forcing model used. W is the work of that linear forcing, not
//! of the quasi-steady torque re-evaluated inside the step; the two differ by the coupling
//! error, O(h²) (see the convergence test in `tests/torsion.rs`).

use ornithopter_config::WingParams;
use ornithopter_msgs::TORSION_MODES;

use crate::geometry::modal_wavenumber_per_m;

/// Constants of one torsion mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeConstants {
    /// Generalised mass mj = ρIp·b/2, kg·m².
    pub mass_kgm2: f64,
    /// Generalised stiffness kj = GJ·αj²·b/2, N·m (per rad of Yj).
    pub stiffness_nm: f64,
    /// Generalised damping cj = 2ζ·√(kj·mj), N·m·s.
    pub damping_nms: f64,
    /// Damping ratio ζ.
    pub damping_ratio: f64,
    /// Undamped natural frequency ωj = αj·√(GJ/ρIp), rad/s (eq 64).
    pub natural_frequency_radps: f64,
}

impl ModeConstants {
    /// Mode `m` (zero-based, j = m + 1) of the `wing.*` beam.
    pub fn new(m: usize, wing: &WingParams) -> Self {
        let b = wing.half_span_m();
        let alpha = modal_wavenumber_per_m(m, b);
        let mass = wing.torsional_inertia_kgm * b / 2.0;
        let stiffness = wing.torsional_stiffness_nm2 * alpha * alpha * b / 2.0;
        let zeta = wing.torsion_damping_ratio;
        Self {
            mass_kgm2: mass,
            stiffness_nm: stiffness,
            damping_nms: 2.0 * zeta * (stiffness * mass).sqrt(),
            damping_ratio: zeta,
            natural_frequency_radps: alpha
                * (wing.torsional_stiffness_nm2 / wing.torsional_inertia_kgm).sqrt(),
        }
    }
}

/// Exact one-step propagator of one mode for a given step, in physical units.
///
/// Inputs p = (Y0, Ẏ0, f0, f1) in rad, rad/s, N·m, N·m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepPropagator {
    /// Step h, s.
    pub step_s: f64,
    /// Rows giving Y(h), Ẏ(h) and ∫₀ʰ Y dτ as linear forms in p.
    pub rows: [[f64; 4]; 3],
    /// D = pᵀ·G·p = cj·∫₀ʰ Ẏ² dτ, J (symmetric).
    pub loss_gram: [[f64; 4]; 4],
}

type Mat5 = [[f64; 5]; 5];

impl StepPropagator {
    /// Builds the propagator of `mode` over `step_s` > 0.
    pub fn new(mode: &ModeConstants, step_s: f64) -> Self {
        let w = mode.natural_frequency_radps;
        let a = scaled_matrix(mode.damping_ratio);
        let e = expm(&a, w * step_s);
        // Physical ↔ scaled: u = (Y, Ẏ/ω, f/k, ḟ/(kω), ω∫Y).
        let k = mode.stiffness_nm;
        let in_scale = [1.0, 1.0 / w, 1.0 / k, 1.0 / (k * w)];
        let out_scale = [1.0, w, 1.0 / w];
        let out_rows = [0usize, 1, 4];
        let mut rows = [[0.0; 4]; 3];
        for (r, row) in rows.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = out_scale[r] * e[out_rows[r]][c] * in_scale[c];
            }
        }
        // Gram matrix of u2 = Ẏ/ω over scaled time [0, ω h]: ∫Ẏ² dτ = ω·∫u2² dt'.
        // The fastest rate in u2² is 2ρ, ρ = max(1, ζ + √(ζ² − 1)) the largest |eigenvalue|
        // of the scaled oscillator; sub-intervals of 0.1/ρ keep 2ρ·dt ≤ 0.2, where the
        // 5-point rule's error, ~0.2¹⁰·(5!)⁴/(11·(10!)³) ≈ 4e-20, is far below rounding.
        let zeta = mode.damping_ratio;
        let rho = (zeta + (zeta * zeta - 1.0).max(0.0).sqrt()).max(1.0);
        let t_end = w * step_s;
        let n_sub = ((t_end * rho / 0.1).ceil() as usize).max(1);
        let dt = t_end / n_sub as f64;
        let e_dt = expm(&a, dt);
        let node_rows = GAUSS5.map(|(x, _)| expm(&a, 0.5 * dt * (1.0 + x))[1]);
        let mut e_start = identity();
        let mut gram = [[0.0; 4]; 4];
        for _ in 0..n_sub {
            for (node_row, (_, wq)) in node_rows.iter().zip(GAUSS5.iter()) {
                // Row 1 of E(t_start + τq) = E(τq)·E(t_start).
                let mut row = [0.0; 5];
                for (c, v) in row.iter_mut().enumerate() {
                    *v = (0..5).map(|k| node_row[k] * e_start[k][c]).sum();
                }
                for i in 0..4 {
                    for j in 0..4 {
                        gram[i][j] += 0.5 * dt * wq * row[i] * row[j];
                    }
                }
            }
            e_start = mat_mul(&e_dt, &e_start);
        }
        let c = mode.damping_nms;
        let mut loss_gram = [[0.0; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                loss_gram[i][j] = c * w * in_scale[i] * gram[i][j] * in_scale[j];
            }
        }
        Self {
            step_s,
            rows,
            loss_gram,
        }
    }

    /// Propagates one step: returns (Y(h), Ẏ(h), aero work W, damping loss D).
    #[inline]
    pub fn apply(&self, y: f64, ydot: f64, f0: f64, f1: f64) -> (f64, f64, f64, f64) {
        let p = [y, ydot, f0, f1];
        let dot = |r: &[f64; 4]| r[0] * p[0] + r[1] * p[1] + r[2] * p[2] + r[3] * p[3];
        let y1 = dot(&self.rows[0]);
        let ydot1 = dot(&self.rows[1]);
        let int_y = dot(&self.rows[2]);
        let work = (f0 + f1 * self.step_s) * y1 - f0 * y - f1 * int_y;
        let g = &self.loss_gram;
        let mut loss = 0.0;
        for i in 0..4 {
            loss += g[i][i] * p[i] * p[i];
            for j in (i + 1)..4 {
                loss += 2.0 * g[i][j] * p[i] * p[j];
            }
        }
        (y1, ydot1, work, loss)
    }
}

/// The three propagators in lanes (index [row][column][mode], mode 4 padding), so that one
/// step of all modes is one vectorisable loop; each lane performs [`StepPropagator::apply`]'s
/// operations in its order, so the results are the same bits.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PropagatorLanes {
    step_s: [f64; 4],
    rows: [[[f64; 4]; 4]; 3],
    gram: [[[f64; 4]; 4]; 4],
}

impl PropagatorLanes {
    fn new(p: &[StepPropagator; TORSION_MODES]) -> Self {
        let mut l = Self {
            step_s: [0.0; 4],
            rows: [[[0.0; 4]; 4]; 3],
            gram: [[[0.0; 4]; 4]; 4],
        };
        for (j, pj) in p.iter().enumerate() {
            l.step_s[j] = pj.step_s;
            for r in 0..3 {
                for c in 0..4 {
                    l.rows[r][c][j] = pj.rows[r][c];
                }
            }
            for r in 0..4 {
                for c in 0..4 {
                    l.gram[r][c][j] = pj.loss_gram[r][c];
                }
            }
        }
        l
    }

    /// [`StepPropagator::apply`] of every mode at once: (Y(h), Ẏ(h), W, D) per lane.
    #[inline]
    fn apply(&self, p: [[f64; 4]; 4]) -> [[f64; 4]; 4] {
        let mut out = [[0.0; 4]; 4];
        for j in 0..4 {
            let dot = |r: &[[f64; 4]; 4]| {
                r[0][j] * p[0][j] + r[1][j] * p[1][j] + r[2][j] * p[2][j] + r[3][j] * p[3][j]
            };
            let y1 = dot(&self.rows[0]);
            let ydot1 = dot(&self.rows[1]);
            let int_y = dot(&self.rows[2]);
            let (y, f0, f1) = (p[0][j], p[2][j], p[3][j]);
            let work = (f0 + f1 * self.step_s[j]) * y1 - f0 * y - f1 * int_y;
            let g = &self.gram;
            let mut loss = 0.0;
            for a in 0..4 {
                loss += g[a][a][j] * p[a][j] * p[a][j];
                for b in (a + 1)..4 {
                    loss += 2.0 * g[a][b][j] * p[a][j] * p[b][j];
                }
            }
            out[0][j] = y1;
            out[1][j] = ydot1;
            out[2][j] = work;
            out[3][j] = loss;
        }
        out
    }
}

/// 5-point Gauss-Legendre nodes and weights on [−1, 1].
const GAUSS5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// d/dt' of u = (Y, Ẏ/ω, f/k, ḟ/(kω), ω∫Y) with t' = ω·t:
/// u0' = u1, u1' = −u0 − 2ζu1 + u2, u2' = u3, u3' = 0, u4' = u0.
fn scaled_matrix(zeta: f64) -> Mat5 {
    let mut a = [[0.0; 5]; 5];
    a[0][1] = 1.0;
    a[1][0] = -1.0;
    a[1][1] = -2.0 * zeta;
    a[1][2] = 1.0;
    a[2][3] = 1.0;
    a[4][0] = 1.0;
    a
}

fn identity() -> Mat5 {
    let mut m = [[0.0; 5]; 5];
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    m
}

fn mat_mul(x: &Mat5, y: &Mat5) -> Mat5 {
    let mut z = [[0.0; 5]; 5];
    for i in 0..5 {
        for k in 0..5 {
            let xik = x[i][k];
            for j in 0..5 {
                z[i][j] += xik * y[k][j];
            }
        }
    }
    z
}

/// exp(a·t) by scaling and squaring: t·‖a‖∞ is halved until ≤ 1/2, then a 20-term Taylor
/// series (remainder < 0.5²¹/21! ≈ 1e-26) and as many squarings.
fn expm(a: &Mat5, t: f64) -> Mat5 {
    let norm = a
        .iter()
        .map(|r| r.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
        * t.abs();
    let mut squarings = 0u32;
    let mut scale = t;
    let mut n = norm;
    while n > 0.5 {
        n *= 0.5;
        scale *= 0.5;
        squarings += 1;
    }
    let mut x = [[0.0; 5]; 5];
    for (i, r) in a.iter().enumerate() {
        for (j, v) in r.iter().enumerate() {
            x[i][j] = v * scale;
        }
    }
    let mut sum = identity();
    let mut term = identity();
    for k in 1..=20 {
        term = mat_mul(&term, &x);
        for row in term.iter_mut() {
            for v in row.iter_mut() {
                *v /= k as f64;
            }
        }
        for i in 0..5 {
            for j in 0..5 {
                sum[i][j] += term[i][j];
            }
        }
    }
    for _ in 0..squarings {
        sum = mat_mul(&sum, &sum);
    }
    sum
}

/// What a run changes in [`ModalTorsion`] (the checkpoint state; the mode constants and
/// propagators follow from the config).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TorsionState {
    /// Modal coordinates Yj, rad.
    pub modal_rad: [f64; TORSION_MODES],
    /// Modal rates Ẏj, rad/s.
    pub modal_rate_radps: [f64; TORSION_MODES],
    /// ∫ Σ cj·Ẏj² dt, J.
    pub damping_loss_j: f64,
    /// ∫ Σ fj·Ẏj dt, J.
    pub aero_work_j: f64,
}

/// The three modes with their state and energy accounts.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalTorsion {
    modes: [ModeConstants; TORSION_MODES],
    modal_rad: [f64; TORSION_MODES],
    modal_rate_radps: [f64; TORSION_MODES],
    damping_loss_j: f64,
    aero_work_j: f64,
    step_ns: i64,
    propagators: [StepPropagator; TORSION_MODES],
    lanes: PropagatorLanes,
}

impl ModalTorsion {
    /// At rest, with the propagators precomputed for `step_ns` (> 0).
    pub fn new(wing: &WingParams, step_ns: i64) -> Self {
        let modes = [0, 1, 2].map(|m| ModeConstants::new(m, wing));
        let h = step_ns as f64 * 1e-9;
        let propagators = modes.map(|m| StepPropagator::new(&m, h));
        Self {
            modes,
            modal_rad: [0.0; TORSION_MODES],
            modal_rate_radps: [0.0; TORSION_MODES],
            damping_loss_j: 0.0,
            aero_work_j: 0.0,
            step_ns,
            propagators,
            lanes: PropagatorLanes::new(&propagators),
        }
    }

    /// Mode constants, j = 1..3.
    pub fn modes(&self) -> &[ModeConstants; TORSION_MODES] {
        &self.modes
    }

    /// Modal coordinates Yj, rad.
    pub fn modal_rad(&self) -> &[f64; TORSION_MODES] {
        &self.modal_rad
    }

    /// Modal rates Ẏj, rad/s.
    pub fn modal_rate_radps(&self) -> &[f64; TORSION_MODES] {
        &self.modal_rate_radps
    }

    /// Sets the modal state (initial conditions); the energy accounts are kept.
    pub fn set_state(&mut self, modal_rad: [f64; TORSION_MODES], rate_radps: [f64; TORSION_MODES]) {
        self.modal_rad = modal_rad;
        self.modal_rate_radps = rate_radps;
    }

    /// The run-dependent state: modal coordinates, rates and the two energy accounts.
    pub fn accounts(&self) -> TorsionState {
        TorsionState {
            modal_rad: self.modal_rad,
            modal_rate_radps: self.modal_rate_radps,
            damping_loss_j: self.damping_loss_j,
            aero_work_j: self.aero_work_j,
        }
    }

    /// Puts back a state of [`ModalTorsion::accounts`] (the modes and propagators stay).
    pub fn restore_accounts(&mut self, state: &TorsionState) {
        self.modal_rad = state.modal_rad;
        self.modal_rate_radps = state.modal_rate_radps;
        self.damping_loss_j = state.damping_loss_j;
        self.aero_work_j = state.aero_work_j;
    }

    /// ½Σ(mj·Ẏj² + kj·Yj²), J.
    pub fn energy_j(&self) -> f64 {
        let mut e = 0.0;
        for (m, (y, v)) in self
            .modes
            .iter()
            .zip(self.modal_rad.iter().zip(self.modal_rate_radps.iter()))
        {
            e += 0.5 * (m.mass_kgm2 * v * v + m.stiffness_nm * y * y);
        }
        e
    }

    /// ∫ Σ cj·Ẏj² dt since construction, J.
    pub fn damping_loss_j(&self) -> f64 {
        self.damping_loss_j
    }

    /// ∫ Σ fj·Ẏj dt since construction (work of the air on the twist), J.
    pub fn aero_work_j(&self) -> f64 {
        self.aero_work_j
    }

    /// Advances by `step_ns` > 0 with modal forcing f(τ) = `force_nm` + `force_rate_nmps`·τ.
    /// The propagators are rebuilt only when the step changes.
    pub fn step(
        &mut self,
        force_nm: &[f64; TORSION_MODES],
        force_rate_nmps: &[f64; TORSION_MODES],
        step_ns: i64,
    ) {
        if step_ns != self.step_ns {
            let h = step_ns as f64 * 1e-9;
            self.propagators = self.modes.map(|m| StepPropagator::new(&m, h));
            self.lanes = PropagatorLanes::new(&self.propagators);
            self.step_ns = step_ns;
        }
        let mut p = [[0.0; 4]; 4];
        p[0][..TORSION_MODES].copy_from_slice(&self.modal_rad);
        p[1][..TORSION_MODES].copy_from_slice(&self.modal_rate_radps);
        p[2][..TORSION_MODES].copy_from_slice(force_nm);
        p[3][..TORSION_MODES].copy_from_slice(force_rate_nmps);
        let [y, v, w, d] = self.lanes.apply(p);
        self.modal_rad.copy_from_slice(&y[..TORSION_MODES]);
        self.modal_rate_radps.copy_from_slice(&v[..TORSION_MODES]);
        for (wj, dj) in w.iter().zip(d.iter()).take(TORSION_MODES) {
            self.aero_work_j += wj;
            self.damping_loss_j += dj;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The three modes in lanes give `StepPropagator::apply`'s bits: each lane performs the
    /// same operations in the same order (no fused multiply-add), over random states,
    /// forcings and steps from 10 µs to 5 ms.
    #[test]
    fn lanes_apply_gives_the_scalar_bits() {
        let wing = WingParams::default();
        let modes = [0, 1, 2].map(|m| ModeConstants::new(m, &wing));
        let mut x: u64 = 5;
        let mut uniform = |lo: f64, hi: f64| {
            x = x
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            lo + (hi - lo) * ((x >> 11) as f64 / (1u64 << 53) as f64)
        };
        for step_s in [1e-5, 1.25e-4, 1e-3, 5e-3] {
            let props = modes.map(|m| StepPropagator::new(&m, step_s));
            let lanes = PropagatorLanes::new(&props);
            for _ in 0..2000 {
                let mut p = [[0.0; 4]; 4];
                for row in p.iter_mut() {
                    for v in row.iter_mut().take(TORSION_MODES) {
                        *v = uniform(-50.0, 50.0);
                    }
                }
                let got = lanes.apply(p);
                for (j, pj) in props.iter().enumerate() {
                    let want = pj.apply(p[0][j], p[1][j], p[2][j], p[3][j]);
                    let want = [want.0, want.1, want.2, want.3].map(f64::to_bits);
                    let got = [got[0][j], got[1][j], got[2][j], got[3][j]].map(f64::to_bits);
                    assert_eq!(got, want, "mode {j}, h = {step_s}");
                }
            }
        }
    }
}
