//! Exact loop closure of the hybrid 4-bar (inner section) / 5-bar (outer section) linkage
//! (paper eq 2-24), in the flapping plane: x spanwise outboard, y up, crank centre at the origin.
//!
//! - Crank pins: A1 = r1·ê(θ), A2 = r2·ê(θ + φp), with ê(θ) = (cos θ, sin θ) and the crank's
//!   angle θ = σ·(λ + λ0): σ = +1 turning forward (counterclockwise), −1 in reverse
//!   (`linkage.crank_direction`), so that a reversed crank runs the same loops backwards.
//! - Root hinge H = (−e, h). The inner coupler d1 joins A1 to B1 = H + l1·ê(γ1) on the inner
//!   section: B1 is an intersection of the circles (H, l1) and (A1, d1).
//! - Mid hinge M = H + L1·ê(γ1). The outer coupler d2 joins A2 to B2 = M + l2·ê(γ1 + γ2 + β)
//!   on an arm of the outer section at angle β from its span line (β = 0: the paper's eq 19,
//!   B2 on the section line): B2 is an intersection of the circles (M, l2) and (A2, d2).
//!
//! Each intersection has two assembly branches; the branch is fixed at construction and kept
//! for every λ, so the angles are continuous. λ0 is the crank's datum: chosen so that the
//! fundamental harmonic of γ1 is A1·sin λ, as in the harmonic mode (it shifts no physics).
//! All the algebra runs on [`Jet`]s, so ∂γ/∂λ and ∂²γ/∂λ² come out exact to rounding.

use std::f64::consts::{PI, TAU};

use ornithopter_config::CrankDirection;

use crate::jet::{Jet, Jet2};
use crate::pose::Pose;

/// Link lengths and ground geometry (the `linkage.*` config values, SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// Crank pin radii [r1, r2], m.
    pub crank_radius_m: [f64; 2],
    /// Angle φp of the outer pin ahead of the inner one, rad.
    pub pin_phase_rad: f64,
    /// Coupler lengths [d1, d2], m.
    pub coupler_m: [f64; 2],
    /// Pin distances [l1 from the root hinge, l2 from the mid hinge], m.
    pub rocker_m: [f64; 2],
    /// Angle β of the outer pin's arm from the outer section's span line, rad.
    pub outer_arm_angle_rad: f64,
    /// Ground offset e (root hinge at x = −e), m.
    pub ground_e_m: f64,
    /// Ground offset h (root hinge at y = h), m.
    pub ground_h_m: f64,
    /// Inner section length L1 (root hinge to mid hinge), m.
    pub inner_length_m: f64,
    /// The crank's sense of rotation (σ = +1 forward, −1 reverse).
    pub crank_direction: CrankDirection,
}

impl Geometry {
    /// σ: +1 for a crank turning forward, −1 in reverse.
    fn crank_sign(&self) -> f64 {
        match self.crank_direction {
            CrankDirection::Forward => 1.0,
            CrankDirection::Reverse => -1.0,
        }
    }
}

/// Why a geometry does not make a working linkage.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ClosureError {
    /// Loop `index` (0 inner, 1 outer) does not close, or passes within
    /// [`MIN_TRANSMISSION_RAD`] of a toggle, at crank angle `lambda_rad`.
    #[error(
        "the {} loop does not close with a transmission angle of at least 5° at crank angle \
         {:.1}°",
        loop_name(*index),
        lambda_rad.to_degrees()
    )]
    NoClosure {
        /// 0 for the inner (4-bar) loop, 1 for the outer (5-bar) loop.
        index: usize,
        /// Crank angle where it fails, rad.
        lambda_rad: f64,
    },
}

/// "inner (4-bar)" for loop 0, "outer (5-bar)" otherwise.
pub(crate) fn loop_name(index: usize) -> &'static str {
    if index == 0 {
        "inner (4-bar)"
    } else {
        "outer (5-bar)"
    }
}

/// Smallest transmission angle (between coupler and arm) accepted anywhere in the cycle, rad.
/// Near 0 or π the loop is at a toggle: ∂γ/∂λ grows without bound. 5°.
pub const MIN_TRANSMISSION_RAD: f64 = 5.0 * PI / 180.0;

/// Crank angles sampled per revolution for the closure check and the harmonic analysis.
pub const SAMPLES: usize = 720;

/// A checked linkage: geometry, assembly branches and crank datum.
#[derive(Debug, Clone, PartialEq)]
pub struct Linkage {
    geometry: Geometry,
    /// Branch signs [σ1, σ2] of the two circle intersections.
    branch: [f64; 2],
    /// Reference directions of the pivot→pin vectors (keeps atan2 away from its cut), as
    /// (angle rad, sin, cos).
    reference: [(f64, f64, f64); 2],
    /// Crank datum λ0, rad.
    datum_rad: f64,
}

/// The raw closure at one crank angle: the pose and the two cosines of the transmission angle.
struct Closure {
    pose: Pose,
    cos_transmission: [f64; 2],
}

impl Linkage {
    /// Assembles `geometry` on the branches whose mean angles are nearest `target_mean_rad`
    /// ([γ1, γ2]); fails if either loop misses closure somewhere in the cycle.
    pub fn new(geometry: Geometry, target_mean_rad: [f64; 2]) -> Result<Self, ClosureError> {
        let mut best: Option<(f64, Linkage)> = None;
        let mut first_err = None;
        for s1 in [1.0, -1.0] {
            for s2 in [1.0, -1.0] {
                match Self::assemble(geometry, [s1, s2], 2) {
                    Ok(l) => {
                        let (m1, _, _) = l.harmonics(0);
                        let (m2, _, _) = l.harmonics(1);
                        let d = (m1 - target_mean_rad[0]).abs() + (m2 - target_mean_rad[1]).abs();
                        if best.as_ref().is_none_or(|(bd, _)| d < *bd) {
                            best = Some((d, l));
                        }
                    }
                    Err(e) => {
                        first_err.get_or_insert(e);
                    }
                }
            }
        }
        match (best, first_err) {
            (Some((_, l)), _) => Ok(l),
            (None, Some(e)) => Err(e),
            (None, None) => unreachable!("four branches were tried"),
        }
    }

    /// Assembles on the given branches, checks closure of the first `loops` loops (1: the
    /// inner one only, 2: both) over a cycle and sets the datum.
    pub(crate) fn assemble(
        geometry: Geometry,
        branch: [f64; 2],
        loops: usize,
    ) -> Result<Self, ClosureError> {
        let g = &geometry;
        // Reference directions from the λ = 0 pin positions (any fixed direction near the
        // actual ones works; these are within a crank radius of them).
        let h = (-g.ground_e_m, g.ground_h_m);
        let ref1 = (-h.1).atan2(-h.0);
        let m = (h.0 + g.inner_length_m, h.1);
        let ref2 = (-m.1).atan2(-m.0);
        let mut l = Linkage {
            geometry,
            branch,
            reference: [ref1, ref2].map(|r| (r, r.sin(), r.cos())),
            datum_rad: 0.0,
        };
        for i in 0..SAMPLES {
            let lambda = TAU * i as f64 / SAMPLES as f64;
            let c = l.close(lambda);
            for (index, cm) in c.cos_transmission.iter().enumerate().take(loops) {
                let bad = !cm.is_finite() || cm.abs() > MIN_TRANSMISSION_RAD.cos();
                if bad || !c.pose.gamma[index].v.is_finite() {
                    return Err(ClosureError::NoClosure {
                        index,
                        lambda_rad: lambda,
                    });
                }
            }
        }
        let (_, a1, b1) = l.harmonics(0);
        l.datum_rad = -a1.atan2(b1);
        Ok(l)
    }

    /// The geometry.
    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    /// Assembly branch signs [σ1, σ2].
    pub fn branch(&self) -> [f64; 2] {
        self.branch
    }

    /// Crank datum λ0, rad.
    pub fn datum_rad(&self) -> f64 {
        self.datum_rad
    }

    /// The pose at crank angle `lambda_rad`.
    pub fn pose(&self, lambda_rad: f64) -> Pose {
        self.close(lambda_rad).pose
    }

    /// Loop-closure residuals |B1 − A1| − d1 and |B2 − A2| − d2 at `lambda_rad`, m.
    pub fn residual_m(&self, lambda_rad: f64) -> [f64; 2] {
        let p = self.pose(lambda_rad);
        let Some(c) = p.couplers else {
            return [f64::NAN; 2];
        };
        let g = &self.geometry;
        [0, 1].map(|k| {
            let v = c[k][1] - c[k][0];
            (v.x.v * v.x.v + v.y.v * v.y.v).sqrt() - g.coupler_m[k]
        })
    }

    /// Mean, cos- and sin-coefficient of the fundamental of γ_index over one revolution
    /// (rectangle rule on `SAMPLES` points: exact for trigonometric polynomials of degree
    /// below `SAMPLES` − 1, spectrally accurate for the smooth γ(λ)), rad.
    pub fn harmonics(&self, index: usize) -> (f64, f64, f64) {
        let (mut m, mut a, mut b) = (0.0, 0.0, 0.0);
        for i in 0..SAMPLES {
            let lambda = TAU * i as f64 / SAMPLES as f64;
            let g = self.pose(lambda).gamma[index].v;
            let (s, c) = lambda.sin_cos();
            m += g;
            a += g * c;
            b += g * s;
        }
        let n = SAMPLES as f64;
        (m / n, 2.0 * a / n, 2.0 * b / n)
    }

    fn close(&self, lambda_rad: f64) -> Closure {
        let g = &self.geometry;
        let crank = Jet::variable(lambda_rad)
            .offset(self.datum_rad)
            .scale(g.crank_sign());
        let a1 = Jet2::polar(g.crank_radius_m[0], crank);
        let a2 = Jet2::polar(g.crank_radius_m[1], crank.offset(g.pin_phase_rad));
        let hinge = Jet2::constant(-g.ground_e_m, g.ground_h_m);
        // Inner loop: B1 on circle (H, l1) and circle (A1, d1).
        let (gamma1, cos1) = intersect(
            hinge,
            g.rocker_m[0],
            a1,
            g.coupler_m[0],
            self.branch[0],
            self.reference[0],
        );
        let (s1, c1) = gamma1.sin_cos();
        let along = |len: f64| Jet2 {
            x: c1.scale(len),
            y: s1.scale(len),
        };
        let b1 = hinge + along(g.rocker_m[0]);
        let mid = hinge + along(g.inner_length_m);
        // Outer loop: B2 on circle (M, l2) and circle (A2, d2); ψ = γ1 + γ2 + β.
        let (psi, cos2) = intersect(
            mid,
            g.rocker_m[1],
            a2,
            g.coupler_m[1],
            self.branch[1],
            self.reference[1],
        );
        let b2 = mid + Jet2::polar(g.rocker_m[1], psi);
        let gamma2 = wrap(psi - gamma1 - Jet::constant(g.outer_arm_angle_rad));
        Closure {
            pose: Pose {
                gamma: [wrap(gamma1), gamma2],
                couplers: Some([[a1, b1], [a2, b2]]),
            },
            cos_transmission: [cos1, cos2],
        }
    }
}

/// Angle θ of the arm (pivot P, length l) whose tip B lies at distance d from the pin Q, on
/// branch σ; and cos of the transmission angle at B. Uses the triangle P-B-Q: the angle at P
/// between PQ and PB is acos((l² + |PQ|² − d²)/(2·l·|PQ|)).
fn intersect(
    pivot: Jet2,
    l: f64,
    pin: Jet2,
    d: f64,
    sigma: f64,
    reference: (f64, f64, f64),
) -> (Jet, f64) {
    let pq = pin - pivot;
    let dist2 = pq.norm2();
    let dist = dist2.sqrt();
    let cos_p = (dist2.offset(l * l - d * d)) * dist.recip().scale(0.5 / l);
    let to_pin = direction_near(pq, reference);
    let theta = to_pin + cos_p.acos().scale(sigma);
    let cos_b = (l * l + d * d - dist2.v) / (2.0 * l * d);
    (theta, cos_b)
}

/// The angle of `v`, continuous for directions within ±π of `reference` = (angle, sin, cos).
fn direction_near(v: Jet2, (reference, s, c): (f64, f64, f64)) -> Jet {
    // v rotated by −reference.
    let x = v.x.scale(c) + v.y.scale(s);
    let y = v.y.scale(c) - v.x.scale(s);
    y.atan2(x).offset(reference)
}

/// Shifts an angle by a multiple of 2π into (−π, π].
fn wrap(a: Jet) -> Jet {
    let k = ((a.v - PI) / TAU).ceil();
    a.offset(-k * TAU)
}
