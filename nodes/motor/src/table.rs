//! The mechanism and its inertia tabulated over one crank turn, for the integrator's inner loop.
//!
//! The exact closure ([`crate::linkage`]) costs about a dozen transcendental functions on jets
//! per crank angle; the right-hand side of the crank equation needs it several times per
//! sub-step. γ1, γ2 and Jeff are 2π-periodic in λ, so they are sampled once at start-up at
//! `NODES` equally spaced crank angles, with their first and second λ-derivatives, and
//! evaluated by quintic Hermite interpolation on each interval: the degree-5 polynomial that
//! matches f, f′, f″ at both ends. Its error is f⁽⁶⁾(ξ)·t³(1−t)³·Δλ⁶/720 ≤ f⁽⁶⁾·Δλ⁶/46080, and
//! its derivatives' errors are O(Δλ⁵) and O(Δλ⁴) (the test `tabulated_pose_matches_the_exact_closure`
//! bounds all three against the exact closure).
//!
//! The table's Jeff′ and Jeff″ are the derivatives of the interpolated Jeff itself, so the
//! tabulated crank equation is the Lagrange equation of the tabulated kinetic energy ½·Jeff·λ̇²
//! and keeps the energy balance exactly. The γ jets come from the closure's jets; Jeff′ from
//! the inertia's jets, Jeff″ (needed only as end data) from a central difference of Jeff′ over
//! ±`FD_RAD` (error ~1e-10 relative, which enters the interpolant multiplied by ≤ Δλ²/60).

use std::f64::consts::TAU;

use crate::inertia::Inertia;
use crate::jet::Jet;
use crate::kinematics::Mechanism;

/// Intervals per crank turn.
pub const NODES: usize = 512;
/// Half-width of the central difference that gives Jeff″ at the nodes, rad.
const FD_RAD: f64 = 1e-5;

/// The tabulated quantities at one crank angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// [γ1, γ2] with ∂/∂λ and ∂²/∂λ², rad, rad/rad, rad/rad².
    pub gamma: [Jet; 2],
    /// Jeff with ∂/∂λ and ∂²/∂λ², kg·m², kg·m²/rad, kg·m²/rad².
    pub inertia: Jet,
}

/// What the crank equation needs at one crank angle: ∂γ1/∂λ, ∂γ2/∂λ, Jeff and ∂Jeff/∂λ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slopes {
    /// [∂γ1/∂λ, ∂γ2/∂λ], rad/rad.
    pub gamma_d: [f64; 2],
    /// Jeff, kg·m².
    pub inertia: f64,
    /// ∂Jeff/∂λ, kg·m²/rad.
    pub inertia_d: f64,
}

/// One quantity on one interval: the quintic in t ∈ [0, 1] and its two derivatives (already
/// scaled to λ: the coefficients of f′ carry 1/Δλ and those of f″ 1/Δλ²).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Quintic {
    v: [f64; 6],
    d: [f64; 5],
    dd: [f64; 4],
}

impl Quintic {
    fn new(c: [f64; 6]) -> Self {
        let (i1, i2) = (1.0 / STEP_RAD, 1.0 / (STEP_RAD * STEP_RAD));
        Self {
            v: c,
            d: [1, 2, 3, 4, 5].map(|i| i as f64 * c[i] * i1),
            dd: [2, 3, 4, 5].map(|i| (i * (i - 1)) as f64 * c[i] * i2),
        }
    }

    #[inline]
    fn value(&self, t: f64) -> f64 {
        let c = &self.v;
        ((((c[5] * t + c[4]) * t + c[3]) * t + c[2]) * t + c[1]) * t + c[0]
    }

    #[inline]
    fn slope(&self, t: f64) -> f64 {
        let c = &self.d;
        (((c[4] * t + c[3]) * t + c[2]) * t + c[1]) * t + c[0]
    }

    #[inline]
    fn curvature(&self, t: f64) -> f64 {
        let c = &self.dd;
        ((c[3] * t + c[2]) * t + c[1]) * t + c[0]
    }

    #[inline]
    fn jet(&self, t: f64) -> Jet {
        Jet {
            v: self.value(t),
            d: self.slope(t),
            dd: self.curvature(t),
        }
    }
}

/// Quintic Hermite tables of γ1, γ2 and Jeff over one crank turn.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Per interval: γ1, γ2, Jeff.
    coeffs: Vec<[Quintic; 3]>,
}

/// Interval width Δλ, rad (exact: a power-of-two division of `TAU`).
const STEP_RAD: f64 = TAU / NODES as f64;

impl Table {
    /// Samples the exact mechanism and inertia at the nodes.
    pub fn new(mechanism: &Mechanism, inertia: &Inertia) -> Self {
        let node = |k: usize| -> [Jet; 3] {
            let lambda = STEP_RAD * k as f64;
            let pose = mechanism.pose(lambda);
            let (j, dj) = inertia.effective(&pose);
            let slope = |l: f64| inertia.effective(&mechanism.pose(l)).1;
            let ddj = (slope(lambda + FD_RAD) - slope(lambda - FD_RAD)) / (2.0 * FD_RAD);
            [
                pose.gamma[0],
                pose.gamma[1],
                Jet {
                    v: j,
                    d: dj,
                    dd: ddj,
                },
            ]
        };
        let data: Vec<[Jet; 3]> = (0..NODES).map(node).collect();
        let coeffs = (0..NODES)
            .map(|k| {
                let (a, b) = (&data[k], &data[(k + 1) % NODES]);
                [0, 1, 2].map(|q| Quintic::new(hermite5(a[q], b[q], STEP_RAD)))
            })
            .collect();
        Self { coeffs }
    }

    /// The interval and local coordinate t ∈ [0, 1) of `lambda_rad`.
    #[inline]
    fn locate(&self, lambda_rad: f64) -> (&[Quintic; 3], f64) {
        let x = lambda_rad * (1.0 / STEP_RAD);
        // floor(x) by truncation (libm's floor is a call on baseline x86-64); |x| ≪ 2⁶³.
        let mut k = x as i64;
        if (k as f64) > x {
            k -= 1;
        }
        let t = x - k as f64;
        (&self.coeffs[k.rem_euclid(NODES as i64) as usize], t)
    }

    /// The interpolated γ jets and Jeff jet at crank angle `lambda_rad`.
    #[inline]
    pub fn sample(&self, lambda_rad: f64) -> Sample {
        let (c, t) = self.locate(lambda_rad);
        Sample {
            gamma: [c[0].jet(t), c[1].jet(t)],
            inertia: c[2].jet(t),
        }
    }

    /// [∂γ1/∂λ, ∂γ2/∂λ, ∂Jeff/∂λ] (the same interpolant as [`Table::sample`], a third of its
    /// work): what the `ideal` drive's current needs at its quadrature nodes.
    #[inline]
    pub fn gradients(&self, lambda_rad: f64) -> [f64; 3] {
        let (c, t) = self.locate(lambda_rad);
        [c[0].slope(t), c[1].slope(t), c[2].slope(t)]
    }

    /// Only what the crank equation needs (the same interpolant as [`Table::sample`]).
    #[inline]
    pub fn slopes(&self, lambda_rad: f64) -> Slopes {
        let (c, t) = self.locate(lambda_rad);
        Slopes {
            gamma_d: [c[0].slope(t), c[1].slope(t)],
            inertia: c[2].value(t),
            inertia_d: c[2].slope(t),
        }
    }
}

/// Coefficients in t = u/Δ of the quintic matching the jets `a` at t = 0 and `b` at t = 1.
fn hermite5(a: Jet, b: Jet, step: f64) -> [f64; 6] {
    let (a0, a1, a2) = (a.v, step * a.d, 0.5 * step * step * a.dd);
    let r0 = b.v - a0 - a1 - a2;
    let r1 = step * b.d - a1 - 2.0 * a2;
    let r2 = step * step * b.dd - 2.0 * a2;
    [
        a0,
        a1,
        a2,
        10.0 * r0 - 4.0 * r1 + 0.5 * r2,
        -15.0 * r0 + 7.0 * r1 - r2,
        6.0 * r0 - 3.0 * r1 + 0.5 * r2,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The quintic Hermite reproduces any polynomial of degree ≤ 5 exactly: for
    /// f = 1 + 2λ − λ² + 0.5λ³ − 3λ⁴ + 7λ⁵ on one interval, value and both derivatives at an
    /// interior point match the closed form to rounding.
    #[test]
    fn quintic_is_reproduced() {
        let p = [1.0, 2.0, -1.0, 0.5, -3.0, 7.0];
        let f = |x: f64| Jet {
            v: p.iter().rev().fold(0.0, |s, c| s * x + c),
            d: (1..6).rev().fold(0.0, |s, i| s * x + i as f64 * p[i]),
            dd: (2..6)
                .rev()
                .fold(0.0, |s, i| s * x + (i * (i - 1)) as f64 * p[i]),
        };
        let x0 = 0.3;
        let c = hermite5(f(x0), f(x0 + STEP_RAD), STEP_RAD);
        let t = 0.37;
        let got = Quintic::new(c).jet(t);
        let want = f(x0 + t * STEP_RAD);
        assert!((got.v - want.v).abs() < 1e-14);
        assert!((got.d - want.d).abs() < 1e-12);
        assert!((got.dd - want.dd).abs() < 1e-9);
    }
}
