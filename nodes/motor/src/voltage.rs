//! The `voltage` drive over one coupling step by the fixed-step exponential integrator
//! (module `etd`), on the state (λ, λ̇, e) with the current I replaced by its deviation from
//! the quasi-steady current, e = I − p, p = (V − Kv·ωm)/ra (V held over the step), and the four
//! energy accounts as quadratures.
//!
//! Why the change of variable: in (I, λ̇) the armature equation La·İ = V − ra·I − Kv·N·λ̇
//! couples the stiff current to the crank rate through the large Kv·N/La, and the scheme's
//! stage values of λ̇ are only second-order accurate, so I (a small difference of V/ra and
//! Kv·ωm/ra) would carry an O(h³) error. In e the equation reads ė = −a·e + n, a = ra/La,
//! n = (Kv·N/ra)·λ̈: the stiff part is purely linear and its forcing small and slow, and I is
//! rebuilt from the fourth-order λ̇. The transformation is exact.
//!
//! The accounts ∫V·I dt and ∫ra·I² dt are rewritten the same way, because e carries a fast
//! part ∝ e^{−a·t} (the hinge efforts, linear over each step, still jump at every step start by
//! their second difference, so λ̈ and n jump) that a
//! polynomial quadrature over a sub-step of a·h ≫ 1 misses. From ė = −a·e + n,
//! ∫e dt = (∫n dt − Δe)/a and, integrating by parts with ṗ = −n,
//! ∫p·e dt = (∫n·(p − e) dt − Δ(p·e))/a. So the integrands are V·(p + n/a) and
//! ra·(p² + e² + 2·n·(p − e)/a), which hold no fast part to first order, plus the boundary terms
//! −V·Δe/a and −2·ra·Δ(p·e)/a over the whole step (they telescope over the sub-steps). Both
//! are identities of the model, not approximations. ∫B·ωm² dt and −∫Q·γ̇ dt are quadratures
//! of the smooth crank motion.

use crate::drive::{ix, Dynamics, Motor};
use crate::etd::Exponential;
use crate::ode::{OdeFailure, State};
use crate::table::Slopes;

/// Index of e in the integrated state (λ, λ̇, e).
const STIFF: usize = 2;

/// The exponential integrator of this state, sub-steps of at most `max_substep_s`.
pub(crate) fn integrator(motor: &Motor, max_substep_s: f64) -> Exponential {
    Exponential::new(
        STIFF,
        motor.resistance_ohm / motor.inductance_h,
        max_substep_s,
    )
}

/// Integrates `y` (the drivetrain state) over `span_s` under `dynamics` with V = its
/// controller's `voltage_v`. The speed-loop integral is left unchanged (no loop in `voltage`).
pub(crate) fn advance(
    integrator: &mut Exponential,
    dynamics: &Dynamics,
    y: &mut State,
    span_s: f64,
) -> Result<(), OdeFailure> {
    step::<true>(integrator, dynamics, y, span_s)
}

/// Moves λ, λ̇ and I over `span_s` as [`advance`] does, by the integrator's second-order
/// scheme ([`Exponential::predict`]), and leaves the energy accounts behind: for a state
/// whose flows are read and then thrown away (the exchange step's prediction).
pub(crate) fn predict(
    integrator: &mut Exponential,
    dynamics: &Dynamics,
    y: &mut State,
    span_s: f64,
) -> Result<(), OdeFailure> {
    step::<false>(integrator, dynamics, y, span_s)
}

/// [`advance`] (`FULL`) or [`predict`].
#[inline(always)]
fn step<const FULL: bool>(
    integrator: &mut Exponential,
    dynamics: &Dynamics,
    y: &mut State,
    span_s: f64,
) -> Result<(), OdeFailure> {
    let m = dynamics.motor;
    let volts = dynamics.controller.voltage_v;
    let (r, n_gear, kt, b) = (
        m.resistance_ohm,
        m.gear_ratio,
        m.torque_constant,
        m.friction,
    );
    let a = r / m.inductance_h;
    // Reciprocals once per step: the closure below runs 4 times per sub-step.
    let (inv_a, inv_r) = (1.0 / a, 1.0 / r);
    let emf = m.back_emf * n_gear;
    let gain = emf * inv_r;
    let quasi_steady = |w: f64| (volts - emf * w) * inv_r;
    let p0 = quasi_steady(y[ix::RATE]);
    let e0 = y[ix::CURRENT] - p0;
    let mut x = [y[ix::LAMBDA], y[ix::RATE], e0];
    let mut acc = [0.0; 4];
    let mut rate = |tau: f64, x: &[f64; 3]| {
        let q = dynamics.q_at(tau);
        let [lambda, w, dev] = *x;
        let Slopes {
            gamma_d,
            inertia: j,
            inertia_d: dj,
        } = dynamics.table.slopes(lambda);
        let p = quasi_steady(w);
        let i = p + dev;
        let wm = n_gear * w;
        let q_gen = q[0] * gamma_d[0] + q[1] * gamma_d[1];
        let accel = (n_gear * (kt * i - b * wm) + q_gen - 0.5 * dj * w * w) / j;
        let n = gain * accel;
        (
            [w, accel, -a * dev + n],
            [
                volts * (p + n * inv_a),
                r * (p * p + dev * dev + 2.0 * n * (p - dev) * inv_a),
                b * wm * wm,
                -q_gen * w,
            ],
        )
    };
    let result = if FULL {
        integrator.integrate(&mut rate, &mut x, &mut acc, span_s)
    } else {
        integrator.predict(&mut rate, &mut x, span_s)
    };
    let p1 = quasi_steady(x[1]);
    let e1 = x[STIFF];
    y[ix::LAMBDA] = x[0];
    y[ix::RATE] = x[1];
    y[ix::CURRENT] = p1 + e1;
    if !FULL {
        return result;
    }
    y[ix::E_IN] += acc[0] - volts * (e1 - e0) * inv_a;
    y[ix::E_RES] += acc[1] - 2.0 * r * (p1 * e1 - p0 * e0) * inv_a;
    y[ix::E_FRIC] += acc[2];
    y[ix::W_FLAP] += acc[3];
    result
}
