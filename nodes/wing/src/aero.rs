//! Quasi-steady strip loads (eq 42-53 as docs/model.md "Aerodynamics" states them).
//!
//! Per strip, in the body frame: relative air w = −(V + ω × r + v_flap); U = −w·x̂ (chordwise,
//! from leading to trailing edge), W = w·n̂ (through the wing, > 0 on the downstroke);
//! the spanwise part of w is dropped. φ = atan2(W, U), q = ½ρ(U² + W²),
//! α = α0 + θt + φ. dL = q·c·ds·cl(α), dD = q·c·ds·cd(α), and
//! - `inflow` projection (physical): dT = dL·sin φ − dD·cos φ, dN = dL·cos φ + dD·sin φ, with
//!   sin φ = W/|w|, cos φ = U/|w| (no trig);
//! - `paper` projection (eq 48-50 as printed): the same with α in place of φ.
//!
//! dF = dT·x̂ + dN·n̂ acts at the strip's quarter-chord point r; the body gets F = ΣdF,
//! M = Σ r × dF; the mechanism Q1 = Σ dF·∂r/∂γ1, Q2 = Σ_outer dF·∂r/∂γ2; the torsion modes
//! fj = Σ tᵢ·φj(sᵢ) with tᵢ = −(c/4)·dNᵢ, the strip's torque about the leading edge, nose-up
//! positive (the normal force acts c/4 behind the elastic axis).

use nalgebra::Vector3;
use ornithopter_config::{Config, Projection};
use ornithopter_msgs::{JointFlow, Odometry, INNER_STRIPS, STRIPS, TORSION_MODES};

use crate::geometry::StripTable;
use crate::stall::StallCurves;
use crate::trig::{atan2, wrap_full_turn};

/// Air, incidence and section model shared by the strips.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroModel {
    /// Section coefficients (eq 45-46).
    pub curves: StallCurves,
    /// Projection of lift and drag onto the body axes.
    pub projection: Projection,
    /// Air density ρ, kg/m³.
    pub air_density_kgpm3: f64,
    /// Incidence α0 of the wing chord (eq 43), rad.
    pub incidence_rad: f64,
}

impl AeroModel {
    /// From the `aero.*` and `flight.*` sections.
    pub fn new(cfg: &Config) -> Self {
        Self {
            curves: StallCurves::new(&cfg.aero),
            projection: cfg.aero.projection,
            air_density_kgpm3: cfg.flight.air_density_kgpm3,
            incidence_rad: cfg.flight.incidence_deg.to_radians(),
        }
    }
}

/// Per-strip detail of the last evaluation (diagnostics and tests), root to tip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripLoads {
    /// Quarter-chord point r from the CG, body frame, m.
    pub position_m: [Vector3<f64>; STRIPS],
    /// Flapping velocity v_flap of r, m/s.
    pub flap_velocity_mps: [Vector3<f64>; STRIPS],
    /// Air load dF on the strip, body frame, N.
    pub force_n: [Vector3<f64>; STRIPS],
    /// Inflow angle φ, rad.
    pub inflow_rad: [f64; STRIPS],
    /// Angle of attack α = α0 + θt + φ wrapped into (−π, π], rad.
    pub alpha_rad: [f64; STRIPS],
    /// Dynamic pressure q, Pa.
    pub dynamic_pressure_pa: [f64; STRIPS],
    /// Torque about the leading edge, nose-up positive, N·m.
    pub torque_nm: [f64; STRIPS],
}

impl Default for StripLoads {
    fn default() -> Self {
        let z = [Vector3::zeros(); STRIPS];
        Self {
            position_m: z,
            flap_velocity_mps: z,
            force_n: z,
            inflow_rad: [0.0; STRIPS],
            alpha_rad: [0.0; STRIPS],
            dynamic_pressure_pa: [0.0; STRIPS],
            torque_nm: [0.0; STRIPS],
        }
    }
}

/// Sums of one evaluation (all zero by default).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoadTotals {
    /// F = Σ dF, body frame, N.
    pub force_n: Vector3<f64>,
    /// M = Σ r × dF about the CG, body frame, N·m.
    pub torque_nm: Vector3<f64>,
    /// [Q1, Q2], N·m.
    pub hinge_nm: [f64; 2],
    /// Modal forcing fj = Σ tᵢ·φj(sᵢ), N·m.
    pub modal_force_nm: [f64; TORSION_MODES],
}

/// One section's part of an evaluation: its frame and the affine coefficients of U and W
/// along it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Section {
    /// Leading-edge point at s = 0 from the CG: H (inner) or H + L1·ê(γ1) (outer), m.
    pub origin: [f64; 3],
    /// ê of the section (y, z).
    pub e: [f64; 2],
    /// n̂ of the section (y, z).
    pub n: [f64; 2],
    /// U = u0 + s·u1, m/s and 1/s.
    pub u0: f64,
    pub u1: f64,
    /// W = w0 + s·w1 + q·w2 (q = c/4), m/s, 1/s, 1/s.
    pub w0: f64,
    pub w1: f64,
    pub w2: f64,
    /// v_flap = flap_base·n̂(γ1) + s·flap_rate·n̂ (flap_base = 0 inner, L1·γ̇1 outer), m/s.
    pub flap_base: f64,
    /// γ̇ of the section's own normal: γ̇1 inner, γ̇1 + γ̇2 outer, rad/s.
    pub flap_rate: f64,
}

/// Load sums of one section: Σ dT, Σ dN, Σ s·dT, Σ s·dN, Σ q·dN (N, N, N·m, N·m, N·m).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Sums {
    pub dt: f64,
    pub dn: f64,
    pub s_dt: f64,
    pub s_dn: f64,
    pub q_dn: f64,
}

/// The two sections of one evaluation and what the sums need besides.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    /// Inner and outer section.
    pub sections: [Section; 2],
    /// n̂(γ1) (y, z), for the outer section's flapping velocity.
    pub n_inner: [f64; 2],
    /// n̂1·n̂2 = cos γ2.
    pub cos_fold: f64,
    /// ½ρ, kg/m³.
    pub half_rho: f64,
}

/// Aerodynamic state of one strip (the same arithmetic in every evaluation path).
#[derive(Debug, Clone, Copy)]
pub(crate) struct StripPoint {
    /// U² + W², m²/s².
    pub w2: f64,
    /// φ, rad.
    pub phi: f64,
    /// α = α0 + θt + φ (not wrapped), rad.
    pub alpha: f64,
    /// dT, dN, N.
    pub dt: f64,
    pub dn: f64,
    /// |w| = √(U² + W²), m/s.
    pub speed: f64,
    /// Static attached fraction x0(α) (lagged separation), the step mean's weight θ
    /// (step mean), 1 otherwise.
    pub attached_static: f64,
}

/// How one strip's coefficients are formed from its α.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Weight {
    /// The quasi-steady curves at α ([`StallCurves::coefficients`]).
    Static,
    /// A lagged separation at attached fraction x, with the strip's α one step earlier, rad,
    /// where there is one ([`StallCurves::coefficients_lagged_step`]).
    Lagged(f64, Option<f64>),
    /// The step mean from α one step earlier, rad ([`StallCurves::coefficients_step_mean`]).
    StepMean(f64),
}

/// The loads of one strip at arm `s` and quarter chord `q` with area `chord·width` and twist
/// `twist` on section `sec`, its coefficients formed as `weight` says.
#[inline(always)]
pub(crate) fn strip_point(
    model: &AeroModel,
    paper: bool,
    sec: &Section,
    half_rho: f64,
    (s, q, chord, width): (f64, f64, f64, f64),
    twist: f64,
    weight: Weight,
) -> StripPoint {
    let u = sec.u0 + s * sec.u1; // U = −w·x̂
    let wn = sec.w0 + s * sec.w1 + q * sec.w2; // W = w·n̂
    let w2 = u * u + wn * wn;
    let speed = w2.sqrt();
    let phi = atan2(wn, u);
    let alpha = model.incidence_rad + twist + phi;
    let (cl, cd, attached_static) = match weight {
        Weight::Static => {
            let (cl, cd) = model.curves.coefficients(alpha);
            (cl, cd, 1.0)
        }
        Weight::Lagged(x, None) => model.curves.coefficients_lagged(alpha, x),
        Weight::Lagged(x, Some(prev)) => model.curves.coefficients_lagged_step(alpha, prev, x),
        Weight::StepMean(prev) => model.curves.coefficients_step_mean(alpha, prev),
    };
    let half_rho_area = half_rho * chord * width; // ½ρ·c·ds
    let (dt, dn) = if paper {
        let qa = half_rho_area * w2; // q·c·ds
        let (sa, ca) = alpha.sin_cos();
        (qa * (cl * sa - cd * ca), qa * (cl * ca + cd * sa))
    } else {
        // q·c·ds·(cl sin φ − cd cos φ) with sin φ = W/|w|, cos φ = U/|w|:
        // ½ρ·c·ds·|w|·(cl W − cd U), no division and no trig.
        let kq = half_rho_area * speed;
        (kq * (cl * wn - cd * u), kq * (cl * u + cd * wn))
    };
    StripPoint {
        w2,
        phi,
        alpha,
        dt,
        dn,
        speed,
        attached_static,
    }
}

/// Section frames and the affine coefficients of U and W at the flows `joint` and `odom`.
///
/// Along a section every strip point is r = P + s·ê − q·x̂ (P the section's leading-edge
/// origin with P_x = d, s the arm along the section, q = c/4), so U and W are affine in s and
/// q. With V·n̂ = vy·ny + vz·nz, ω·(ê × n̂) = side·ωx, ω·(x̂ × n̂) = ωz·ny − ωy·nz (ê, n̂ have
/// no x part) and v_flap·n̂ = s·γ̇ (inner) or L1·γ̇1·(n̂1·n̂2) + s·(γ̇1 + γ̇2) (outer):
/// - U = [vx + ωy·Pz − ωz·Py] + s·[ωy·ez − ωz·ey],
/// - W = −(V·n̂ + ω·(P × n̂) + s·side·ωx − q·(ωz·ny − ωy·nz) + v_flap·n̂).
#[inline(always)]
pub(crate) fn frame(
    table: &StripTable,
    model: &AeroModel,
    joint: &JointFlow,
    odom: &Odometry,
) -> Frame {
    let f = table.frames(joint.gamma_rad);
    let sign = table.side_sign;
    let [g1dot, g2dot] = joint.dgamma_radps;
    let [vx, vy, vz] = odom.velocity_mps;
    let [wx, wy, wz] = odom.angular_velocity_radps;
    let h = table.hinge_m;
    let l1 = table.inner_length_m;
    let cos_fold = f.n_inner.y * f.n_outer.y + f.n_inner.z * f.n_outer.z; // n̂1·n̂2 = cos γ2

    let section = |origin: [f64; 3], e: Vector3<f64>, n: Vector3<f64>, base: f64, rate: f64| {
        let (py, pz, d) = (origin[1], origin[2], origin[0]);
        let (ny, nz) = (n.y, n.z);
        let p_cross_n_dot_w = wx * (py * nz - pz * ny) + wy * (-d * nz) + wz * (d * ny);
        Section {
            origin,
            e: [e.y, e.z],
            n: [ny, nz],
            u0: vx + wy * pz - wz * py,
            u1: wy * e.z - wz * e.y,
            w0: -(vy * ny + vz * nz + p_cross_n_dot_w + base * cos_fold),
            w1: -(sign * wx + rate),
            w2: wz * ny - wy * nz,
            flap_base: base,
            flap_rate: rate,
        }
    };
    let outer_origin = [h.x, h.y + l1 * f.e_inner.y, h.z + l1 * f.e_inner.z];
    Frame {
        sections: [
            section([h.x, h.y, h.z], f.e_inner, f.n_inner, 0.0, g1dot),
            section(
                outer_origin,
                f.e_outer,
                f.n_outer,
                l1 * g1dot,
                g1dot + g2dot,
            ),
        ],
        n_inner: [f.n_inner.y, f.n_inner.z],
        cos_fold,
        half_rho: 0.5 * model.air_density_kgpm3,
    }
}

/// Body wrench and hinge efforts from the section sums.
///
/// With dF = dT·x̂ + dN·n̂ and ê × n̂ = side·x̂, the section's moment Σ r × dF is
/// (P × x̂)·ΣdT + (P × n̂)·ΣdN + (ê × x̂)·Σs·dT + side·x̂·Σs·dN + (n̂ × x̂)·Σq·dN; its hinge
/// efforts are dF·∂r/∂γ1 = dN·s (inner) or dN·(L1·n̂1·n̂2 + s) (outer), dF·∂r/∂γ2 = dN·s
/// (outer).
#[inline]
pub(crate) fn totals(
    table: &StripTable,
    fr: &Frame,
    sums: &[Sums; 2],
    modal: [f64; TORSION_MODES],
) -> LoadTotals {
    let sign = table.side_sign;
    let mut force = Vector3::zeros();
    let mut torque = Vector3::zeros();
    for (sec, sm) in fr.sections.iter().zip(sums.iter()) {
        let [px, py, pz] = sec.origin;
        let [ey, ez] = sec.e;
        let [ny, nz] = sec.n;
        force += Vector3::new(sm.dt, sm.dn * ny, sm.dn * nz);
        torque += Vector3::new(
            (py * nz - pz * ny) * sm.dn + sign * sm.s_dn,
            pz * sm.dt - px * nz * sm.dn + ez * sm.s_dt + nz * sm.q_dn,
            -py * sm.dt + px * ny * sm.dn - ey * sm.s_dt - ny * sm.q_dn,
        );
    }
    let [inner, outer] = sums;
    LoadTotals {
        force_n: force,
        torque_nm: torque,
        hinge_nm: [
            inner.s_dn + table.inner_length_m * fr.cos_fold * outer.dn + outer.s_dn,
            outer.s_dn,
        ],
        modal_force_nm: modal,
    }
}

/// Evaluates every strip at the flows `joint` and `odom` with the strip twists `twist_rad`,
/// writes the detail into `loads` and returns the sums. No allocation.
///
/// The scalar reference path, strip by strip: U and W from the affine coefficients of `frame`,
/// the loads summed per section in strip order (root to tip) and turned into the wrench and
/// the hinge efforts by `totals`. The vectorised path ([`crate::lanes`]) gives the same
/// bits. The strip-by-strip kinematics is [`StripTable::kinematics`]; tests check the two agree.
pub fn evaluate(
    table: &StripTable,
    model: &AeroModel,
    joint: &JointFlow,
    odom: &Odometry,
    twist_rad: &[f64; STRIPS],
    loads: &mut StripLoads,
) -> LoadTotals {
    evaluate_weighted(
        table,
        model,
        (joint, odom),
        twist_rad,
        Weights::Static,
        loads,
    )
}

/// [`evaluate`] with the coefficients formed as `weights` says (a lagged separation, the
/// step mean of the stall jump, or the quasi-steady curves).
pub fn evaluate_weighted(
    table: &StripTable,
    model: &AeroModel,
    flows: (&JointFlow, &Odometry),
    twist_rad: &[f64; STRIPS],
    weights: Weights<'_>,
    loads: &mut StripLoads,
) -> LoadTotals {
    let mut alpha = [0.0; STRIPS];
    let t = strips(
        table,
        model,
        flows,
        twist_rad,
        Some(&mut *loads),
        weights,
        &mut alpha,
    );
    loads.alpha_rad = alpha;
    t
}

/// How the strips of one evaluation form their coefficients.
#[derive(Debug)]
pub enum Weights<'a> {
    /// The quasi-steady curves.
    Static,
    /// The lagged separation: reads `attached`, fills `attached_static` and `speed_mps`.
    Lagged(&'a mut Separation),
    /// The step mean from every strip's α one step earlier, rad (as `respond` reported it;
    /// wrapped with period π where used).
    StepMean(&'a [f64; STRIPS]),
}

impl<'a> Weights<'a> {
    /// The weights of a wing with its lagged separation `separation` (if any) and the α of
    /// one step earlier `step_mean_prev_rad` (if it samples the stall jump by its step mean):
    /// a lagged separation comes first (it averages its own jumps over the step, from the α
    /// history in `separation`, whatever the sampling).
    pub fn new(
        separation: Option<&'a mut Separation>,
        step_mean_prev_rad: Option<&'a [f64; STRIPS]>,
    ) -> Self {
        match (separation, step_mean_prev_rad) {
            (Some(sep), _) => Weights::Lagged(sep),
            (None, Some(prev)) => Weights::StepMean(prev),
            (None, None) => Weights::Static,
        }
    }

    /// Strip `i`'s weight.
    #[inline(always)]
    pub(crate) fn of(&self, i: usize) -> Weight {
        match self {
            Weights::Static => Weight::Static,
            Weights::Lagged(sep) => {
                Weight::Lagged(sep.attached[i], sep.prev_alpha_rad.map(|p| p[i]))
            }
            Weights::StepMean(prev) => Weight::StepMean(prev[i]),
        }
    }
}

/// The separation state of the lagged stall model across one evaluation: the attached
/// fraction x of every strip (input), and what the evaluation finds for the wing's `advance`
/// (output): each strip's static fraction x0(α) and relative air speed |w|.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Separation {
    /// Attached fraction x ∈ [0, 1] the loads use, root to tip.
    pub attached: [f64; STRIPS],
    /// Static attached fraction x0(α) of the last evaluation.
    pub attached_static: [f64; STRIPS],
    /// |w| of the last evaluation, m/s.
    pub speed_mps: [f64; STRIPS],
    /// Input: every strip's α one step before this evaluation, rad, as that one reported it
    /// (`None` before the first step): the loads average the stalled lift over the step
    /// where α passes 0 ([`StallCurves::coefficients_lagged_step`]).
    #[serde(default)]
    pub prev_alpha_rad: Option<[f64; STRIPS]>,
}

impl Default for Separation {
    /// Fully attached (the wing starts at rest in attached flow).
    fn default() -> Self {
        Self {
            attached: [1.0; STRIPS],
            attached_static: [1.0; STRIPS],
            speed_mps: [0.0; STRIPS],
            prev_alpha_rad: None,
        }
    }
}

/// [`evaluate`] without the per-strip detail, only α of every strip wrapped into (−π, π]:
/// what the wing's `respond` needs, on the scalar path. Never inlined, so that instruction
/// counts can be taken on this function alone (`benches/benches/realtime.rs`).
#[inline(never)]
pub fn evaluate_totals(
    table: &StripTable,
    model: &AeroModel,
    joint: &JointFlow,
    odom: &Odometry,
    twist_rad: &[f64; STRIPS],
    alpha_out: &mut [f64; STRIPS],
) -> LoadTotals {
    let flows = (joint, odom);
    strips(
        table,
        model,
        flows,
        twist_rad,
        None,
        Weights::Static,
        alpha_out,
    )
}

/// [`evaluate_totals`] with the coefficients formed as `weights` says: what the wing's
/// `respond` runs on the scalar strip loop (the lanes: `lanes::evaluate_weighted`).
pub fn evaluate_totals_weighted(
    table: &StripTable,
    model: &AeroModel,
    flows: (&JointFlow, &Odometry),
    twist_rad: &[f64; STRIPS],
    weights: Weights<'_>,
    alpha_out: &mut [f64; STRIPS],
) -> LoadTotals {
    // One copy of the strip loop per kind, each knowing its kind (no match per strip).
    let (t, a) = (twist_rad, alpha_out);
    match weights {
        Weights::Static => strips(table, model, flows, t, None, Weights::Static, a),
        Weights::Lagged(s) => strips(table, model, flows, t, None, Weights::Lagged(s), a),
        Weights::StepMean(p) => strips(table, model, flows, t, None, Weights::StepMean(p), a),
    }
}

#[inline(always)]
fn strips(
    table: &StripTable,
    model: &AeroModel,
    (joint, odom): (&JointFlow, &Odometry),
    twist_rad: &[f64; STRIPS],
    mut loads: Option<&mut StripLoads>,
    mut weights: Weights<'_>,
    alpha_out: &mut [f64; STRIPS],
) -> LoadTotals {
    let fr = frame(table, model, joint, odom);
    let paper = model.projection == Projection::Paper;
    let mut modal = [0.0; TORSION_MODES];
    let mut sums = [Sums::default(); 2];
    for (i, (st, &twist)) in table.strips.iter().zip(twist_rad.iter()).enumerate() {
        let k = usize::from(i >= INNER_STRIPS);
        let (sec, sm) = (&fr.sections[k], &mut sums[k]);
        let (s, q) = (st.s_m, 0.25 * st.chord_m);
        let p = strip_point(
            model,
            paper,
            sec,
            fr.half_rho,
            (s, q, st.chord_m, st.width_m),
            twist,
            weights.of(i),
        );
        if let Weights::Lagged(x) = &mut weights {
            x.attached_static[i] = p.attached_static;
            x.speed_mps[i] = p.speed;
        }
        let (dt, dn) = (p.dt, p.dn);
        sm.dt += dt;
        sm.dn += dn;
        sm.s_dt += s * dt;
        sm.s_dn += s * dn;
        sm.q_dn += q * dn;
        for (m, lever) in modal.iter_mut().zip(st.modal_lever_m.iter()) {
            *m += dn * lever;
        }
        alpha_out[i] = wrap_full_turn(p.alpha);

        if let Some(loads) = loads.as_deref_mut() {
            let [ey, ez] = sec.e;
            let [ny, nz] = sec.n;
            let flap = sec.flap_rate * s;
            loads.position_m[i] = Vector3::new(
                sec.origin[0] - q,
                sec.origin[1] + s * ey,
                sec.origin[2] + s * ez,
            );
            loads.flap_velocity_mps[i] = Vector3::new(
                0.0,
                sec.flap_base * fr.n_inner[0] + flap * ny,
                sec.flap_base * fr.n_inner[1] + flap * nz,
            );
            loads.force_n[i] = Vector3::new(dt, dn * ny, dn * nz);
            loads.inflow_rad[i] = p.phi;
            loads.dynamic_pressure_pa[i] = fr.half_rho * p.w2;
            loads.torque_nm[i] = -q * dn;
        }
    }
    totals(table, &fr, &sums, modal)
}
