//! Fixed-step exponential Runge–Kutta integrator (Krogstad's fourth-order ETD scheme) for a
//! state with one stiff linear component.
//!
//! The drivetrain's only stiff part is the armature: La·İ = V − ra·I − Kv·ωm has the rate
//! −a·I with a = ra/La (15 000 1/s by default) against the much slower crank. Writing
//! ẏ = −a·I·ê_I + N(y), the variation-of-constants formula over a sub-step h,
//! y(h) = e^{−a·h·ê_I}·y(0) + ∫₀ʰ e^{−a(h−s)·ê_I}·N(y(s)) ds, is discretised with the φ-function
//! weights of Krogstad (Hochbruck & Ostermann, "Exponential integrators", Acta Numerica 2010,
//! §2.3): the linear decay is exact for any a·h, so the sub-step is set by the mechanics
//! alone. For the components without a linear part (z = 0: φ1 = 1, φ2 = ½, φ3 = ⅙) the weights
//! are those of the classical Runge–Kutta method, so λ, λ̇ and the energy accounts are
//! integrated by RK4 with the same stages. The local error is O(h⁵) in the smooth forcing N,
//! independent of a.
//!
//! Tableau (c = 0, ½, ½, 1; φk,j = φk(cj·z), z = −a·h; each weight times h):
//! a21 = ½φ1,2; a31 = ½φ1,3 − φ2,3, a32 = φ2,3; a41 = φ1 − 2φ2, a43 = 2φ2;
//! b1 = φ1 − 3φ2 + 4φ3, b2 = b3 = 2φ2 − 4φ3, b4 = 4φ3 − φ2.

use crate::ode::OdeFailure;

/// The sub-step weights of one step size for the stiff component (the others use RK4).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Weights {
    /// Sub-step they were computed for, s.
    h_s: f64,
    /// e^{z/2}, e^{z}.
    decay_half: f64,
    decay: f64,
    /// Stage and final weights (times h), for N of the stiff component.
    a21: f64,
    a31: f64,
    a32: f64,
    a41: f64,
    a43: f64,
    b1: f64,
    b23: f64,
    b4: f64,
}

impl Weights {
    fn new(h_s: f64, rate_per_s: f64) -> Self {
        let z = -rate_per_s * h_s;
        let [p1h, p2h, _] = phi(0.5 * z);
        let [p1, p2, p3] = phi(z);
        Self {
            h_s,
            decay_half: (0.5 * z).exp(),
            decay: z.exp(),
            a21: h_s * 0.5 * p1h,
            a31: h_s * (0.5 * p1h - p2h),
            a32: h_s * p2h,
            a41: h_s * (p1 - 2.0 * p2),
            a43: h_s * 2.0 * p2,
            b1: h_s * (p1 - 3.0 * p2 + 4.0 * p3),
            b23: h_s * (2.0 * p2 - 4.0 * p3),
            b4: h_s * (4.0 * p3 - p2),
        }
    }
}

/// The weights of the second-order scheme ([`Exponential::predict`]) for one sub-step.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Weights2 {
    /// Sub-step they were computed for, s.
    h_s: f64,
    /// e^{z}.
    decay: f64,
    /// h·φ1(z), h·φ2(z).
    p1: f64,
    p2: f64,
}

impl Weights2 {
    fn new(h_s: f64, rate_per_s: f64) -> Self {
        let z = -rate_per_s * h_s;
        let [p1, p2, _] = phi(z);
        Self {
            h_s,
            decay: z.exp(),
            p1: h_s * p1,
            p2: h_s * p2,
        }
    }
}

/// φ1, φ2, φ3 at z ≤ 0: φk(z) = Σₙ zⁿ/(n+k)!, i.e. φ1 = (e^z − 1)/z, φk+1 = (φk − 1/k!)/z.
/// The series for |z| < 1 (25 terms: remainder < 1/25! ≈ 6e-26), the recursion beyond (it loses
/// at most a factor ~4 to cancellation at |z| = 1).
fn phi(z: f64) -> [f64; 3] {
    if z.abs() < 1.0 {
        let mut out = [0.0; 3];
        for (k, o) in out.iter_mut().enumerate() {
            // Σ_{n=0}^{24} zⁿ/(n+k+1)!, Horner from the top term.
            let mut s = 0.0;
            for n in (0..25).rev() {
                s = s * z / (n + k + 2) as f64 + 1.0;
            }
            let fact: f64 = (1..=k + 1).map(|i| i as f64).product();
            *o = s / fact;
        }
        out
    } else {
        let p1 = z.exp_m1() / z;
        let p2 = (p1 - 1.0) / z;
        let p3 = (p2 - 0.5) / z;
        [p1, p2, p3]
    }
}

/// Fixed-step exponential integrator of `N` states (component `stiff` with the linear decay)
/// and `M` quadratures (integrals of functions of the state, accumulated with the same RK4
/// weights and never fed back), with a cache of the weights of the last sub-step.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Exponential {
    /// Index of the stiff component.
    pub stiff: usize,
    /// Its linear decay rate a, 1/s.
    pub rate_per_s: f64,
    /// Largest sub-step, s: each call takes ⌈span / max⌉ equal sub-steps.
    pub max_substep_s: f64,
    /// Sub-steps taken since construction.
    pub taken: u64,
    weights: Option<Weights>,
    weights2: Option<Weights2>,
}

impl Exponential {
    /// An integrator for component `stiff` with decay rate `rate_per_s`.
    pub(crate) fn new(stiff: usize, rate_per_s: f64, max_substep_s: f64) -> Self {
        Self {
            stiff,
            rate_per_s,
            max_substep_s,
            taken: 0,
            weights: None,
            weights2: None,
        }
    }

    /// ⌈span / max⌉ equal sub-steps of `span_s`: their count and length, s. The 1e-9 keeps an
    /// exact multiple (0.5 ms / 0.25 ms) from rounding up a sub-step.
    fn substeps(&self, span_s: f64) -> (u64, f64) {
        let n = (span_s / self.max_substep_s * (1.0 - 1e-9)).ceil().max(1.0);
        (n as u64, span_s / n)
    }

    /// Integrates `y` over `span_s` under `f(t, y) -> (ẏ, q̇)`, t the time since the span's
    /// start (s), and adds ∫q̇ dt to `quad`. The rate ẏ is the full one: the stiff
    /// component's −a·y_stiff is split off here. The stages are at t = t_j + c·h,
    /// c = 0, ½, ½, 1 (the scheme is of fourth order for a forcing that depends on time).
    pub(crate) fn integrate<const N: usize, const M: usize>(
        &mut self,
        f: &mut impl FnMut(f64, &[f64; N]) -> ([f64; N], [f64; M]),
        y: &mut [f64; N],
        quad: &mut [f64; M],
        span_s: f64,
    ) -> Result<(), OdeFailure> {
        let (n, h) = self.substeps(span_s);
        let w = match self.weights {
            Some(w) if w.h_s == h => w,
            _ => {
                let w = Weights::new(h, self.rate_per_s);
                self.weights = Some(w);
                w
            }
        };
        for j in 0..n {
            self.substep(f, j as f64 * h, y, quad, &w);
        }
        self.taken += n;
        if y.iter().chain(quad.iter()).all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(OdeFailure::NonFinite)
        }
    }

    /// Integrates `y` over `span_s` by the second-order exponential Runge–Kutta scheme of
    /// Cox and Matthews (ETD2RK; Hochbruck & Ostermann 2010, §2.3, its two-stage method with
    /// c2 = 1), in the same sub-steps as [`Exponential::integrate`], for a state whose flows are
    /// read and then thrown away (the exchange step's prediction, `docs/coupling.md`). With
    /// N the rate less the stiff decay, each sub-step is
    /// u = e^{z}·y + h·φ1(z)·N(y), y' = u + h·φ2(z)·(N(u) − N(y)) on the stiff component and
    /// Heun's method on the others (φ1 = 1, φ2 = ½ at z = 0), the stages at the sub-step's
    /// start and end: two evaluations of `f` instead
    /// of four, local error O(h³) in the smooth forcing, the decay exact for any a·h. The
    /// quadratures `f` returns are not integrated; `taken` does not count these sub-steps.
    pub(crate) fn predict<const N: usize, const M: usize>(
        &mut self,
        f: &mut impl FnMut(f64, &[f64; N]) -> ([f64; N], [f64; M]),
        y: &mut [f64; N],
        span_s: f64,
    ) -> Result<(), OdeFailure> {
        let (n, h) = self.substeps(span_s);
        let w = match self.weights2 {
            Some(w) if w.h_s == h => w,
            _ => {
                let w = Weights2::new(h, self.rate_per_s);
                self.weights2 = Some(w);
                w
            }
        };
        let (s, a) = (self.stiff, self.rate_per_s);
        for j in 0..n {
            let t = j as f64 * h;
            let (mut k1, _) = f(t, y);
            let n1 = k1[s] + a * y[s];
            let mut u = *y;
            for i in 0..N {
                u[i] += h * k1[i];
            }
            u[s] = w.decay * y[s] + w.p1 * n1;
            let (k2, _) = f(t + h, &u);
            let n2 = k2[s] + a * u[s];
            for i in 0..N {
                k1[i] = y[i] + 0.5 * h * (k1[i] + k2[i]);
            }
            k1[s] = u[s] + w.p2 * (n2 - n1);
            *y = k1;
        }
        if y.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(OdeFailure::NonFinite)
        }
    }

    #[inline]
    fn substep<const N: usize, const M: usize>(
        &self,
        f: &mut impl FnMut(f64, &[f64; N]) -> ([f64; N], [f64; M]),
        t: f64,
        y: &mut [f64; N],
        quad: &mut [f64; M],
        w: &Weights,
    ) {
        let (s, a, h) = (self.stiff, self.rate_per_s, w.h_s);
        // N = ẏ + a·y on the stiff component, ẏ elsewhere.
        let mut eval = |c: f64, y: &[f64; N]| {
            let (mut k, q) = f(t + c * h, y);
            k[s] += a * y[s];
            (k, q)
        };
        let (k1, q1) = eval(0.0, y);
        let mut y2 = *y;
        for i in 0..N {
            y2[i] += 0.5 * h * k1[i];
        }
        y2[s] = w.decay_half * y[s] + w.a21 * k1[s];
        let (k2, q2) = eval(0.5, &y2);
        let mut y3 = *y;
        for i in 0..N {
            y3[i] += 0.5 * h * k2[i];
        }
        y3[s] = w.decay_half * y[s] + w.a31 * k1[s] + w.a32 * k2[s];
        let (k3, q3) = eval(0.5, &y3);
        let mut y4 = *y;
        for i in 0..N {
            y4[i] += h * k3[i];
        }
        y4[s] = w.decay * y[s] + w.a41 * k1[s] + w.a43 * k3[s];
        let (k4, q4) = eval(1.0, &y4);
        let stiff = w.decay * y[s] + w.b1 * k1[s] + w.b23 * (k2[s] + k3[s]) + w.b4 * k4[s];
        for i in 0..N {
            y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        y[s] = stiff;
        for i in 0..M {
            quad[i] += h / 6.0 * (q1[i] + 2.0 * (q2[i] + q3[i]) + q4[i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// φ functions: the series and the recursion agree at the switch |z| = 1 (to 1e-14), and
    /// φ1(z) = (e^z − 1)/z, φ2(−2) = (e^{−2} − 1 + 2)/4, φ3(−2) = (e^{−2} − 1 + 2 − 2)/(−8).
    #[test]
    fn phi_functions_match_closed_forms() {
        let below = phi(-1.0 + f64::EPSILON);
        let e = (-1.0f64).exp();
        let exact = [1.0 - e, e, 0.5 - e];
        for k in 0..3 {
            assert!((below[k] - exact[k]).abs() < 1e-13, "{k}: {below:?}");
        }
        let p = phi(-2.0);
        let e2 = (-2.0f64).exp();
        assert!((p[0] - (e2 - 1.0) / -2.0).abs() < 1e-15);
        assert!((p[1] - (e2 + 1.0) / 4.0).abs() < 1e-15);
        assert!((p[2] - (e2 - 1.0) / -8.0).abs() < 1e-15);
    }

    /// Linear forcing of the stiff component, ẏ0 = −a·y0 + b·y1 with y1 = cos t written as the
    /// oscillator ẏ1 = −y2, ẏ2 = y1: exact y0 = b/(a² + 1)·(a·cos t + sin t − a·e^{−at}). With
    /// a = 1e4 and sub-steps of a·h = 20 (explicit RK4 is unstable beyond 2.8) the solution at
    /// t = 1 matches to 1e-9 of its amplitude b/a = 1: the decay is exact, the rest is the
    /// scheme's quadrature of the forcing (measured 4.8e-10; 5.0e-11 at half the step, so the
    /// order is above 3 even at a·h = 10-20). The quadrature of y1 = cos t gives sin 1 to
    /// RK4's error (7e-14).
    #[test]
    fn stiff_linear_decay_is_exact_for_any_step() {
        let (a, b) = (1e4, 1e4);
        let mut e = Exponential::new(0, a, 2e-3);
        let mut y = [0.0, 1.0, 0.0];
        let mut f = |_t: f64, y: &[f64; 3]| ([-a * y[0] + b * y[1], -y[2], y[1]], [y[1]]);
        let mut q = [0.0];
        e.integrate(&mut f, &mut y, &mut q, 1.0).unwrap();
        let t: f64 = 1.0;
        let exact = b / (a * a + 1.0) * (a * t.cos() + t.sin() - a * (-a * t).exp());
        assert!((y[0] - exact).abs() < 1e-9, "{} vs {exact}", y[0]);
        assert!((q[0] - t.sin()).abs() < 1e-12, "{}", q[0]);
        assert_eq!(e.taken, 500);
    }
}
