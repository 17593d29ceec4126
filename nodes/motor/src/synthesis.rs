//! Linkage from the config (the listed lengths, or lengths synthesised for the kinematics
//! targets), and the harmonic approximation's error against it.
//!
//! Synthesis: with the ground offsets e, h and the arm lengths l1, l2 (and the outer arm angle β)
//! fixed, choose
//! - the inner pin radius r1 and coupler d1 so that γ1's fundamental has amplitude A1 and its
//!   mean is 0 (2 equations, 2 unknowns);
//! - the outer pin position on the crank, (r2·cos φp, r2·sin φp) in Cartesian form (smooth
//!   even where r2 → 0), and the coupler d2 so that γ2's mean is γ_fold and its fundamental is
//!   A2·sin(λ − Ω) relative to γ1's A1·sin λ (3 equations, 3 unknowns).
//!
//! Each is a damped Newton iteration with a forward-difference Jacobian on the Fourier
//! coefficients of the exact loop closure (see [`Linkage::harmonics`]).

use ornithopter_config::{Config, ConfigError};

use crate::harmonic::Harmonic;
use crate::linkage::{ClosureError, Geometry, Linkage};

/// Convergence of the synthesis: the targets are met to this, rad (1e-9 rad ≈ 6e-8°).
pub const SYNTHESIS_TOL_RAD: f64 = 1e-9;
/// Newton iterations allowed per loop.
const MAX_ITER: usize = 40;

impl Geometry {
    /// The `linkage.*` lengths of the config.
    pub fn from_config(cfg: &Config) -> Self {
        let l = &cfg.linkage;
        Self {
            crank_radius_m: [l.crank_radius_inner_m, l.crank_radius_outer_m],
            pin_phase_rad: l.pin_phase_deg.to_radians(),
            coupler_m: [l.coupler_inner_m, l.coupler_outer_m],
            rocker_m: [l.rocker_inner_m, l.rocker_outer_m],
            outer_arm_angle_rad: l.rocker_outer_angle_deg.to_radians(),
            ground_e_m: l.ground_offset_e_m,
            ground_h_m: l.ground_offset_h_m,
            inner_length_m: cfg.wing.inner_length_m,
            crank_direction: l.crank_direction,
        }
    }
}

/// Kinematics targets of the synthesis: the harmonic mode's A1, A2, Ω and γ_fold, rad, which
/// the linkage's fundamentals and means are fitted to.
pub type Targets = Harmonic;

/// Which target the synthesis could not reach.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SynthesisError {
    /// No inner loop closes with the inner amplitude (index 0) or the outer loop with the
    /// outer targets (index 1), starting from the listed ground geometry.
    #[error(
        "no {} linkage reaches the kinematics targets from the listed ground geometry",
        crate::linkage::loop_name(*index)
    )]
    Unreachable {
        /// 0 inner loop, 1 outer loop.
        index: usize,
    },
}

/// Fundamental (amplitude, phase-free) measures of one geometry on fixed branches.
fn inner_residual(l: &Linkage, t: &Targets) -> [f64; 2] {
    let (m, a, b) = l.harmonics(0);
    [a.hypot(b) - t.amplitude_inner_rad, m]
}

fn outer_residual(l: &Linkage, t: &Targets) -> [f64; 3] {
    let (m, a, b) = l.harmonics(1);
    // A2·sin(λ − Ω) = A2·cos Ω·sin λ − A2·sin Ω·cos λ.
    [
        a + t.amplitude_outer_rad * t.phase_rad.sin(),
        b - t.amplitude_outer_rad * t.phase_rad.cos(),
        m - t.fold_rad,
    ]
}

/// Damped Newton on `N` unknowns: `eval(x)` is `None` where the linkage does not close.
fn newton<const N: usize>(
    mut x: [f64; N],
    scale: [f64; N],
    eval: &mut impl FnMut(&[f64; N]) -> Option<[f64; N]>,
) -> Option<[f64; N]> {
    let norm = |r: &[f64; N]| r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut r = eval(&x)?;
    for _ in 0..MAX_ITER {
        if norm(&r) < SYNTHESIS_TOL_RAD {
            return Some(x);
        }
        // Forward-difference Jacobian, column j from a step of 1e-7 of the unknown's scale.
        let mut jac = [[0.0; N]; N];
        for j in 0..N {
            let mut xp = x;
            let dx = 1e-7 * scale[j];
            xp[j] += dx;
            let rp = eval(&xp)?;
            for i in 0..N {
                jac[i][j] = (rp[i] - r[i]) / dx;
            }
        }
        let step = solve(jac, r.map(|v| -v))?;
        // Backtrack until the linkage closes and the residual drops.
        let mut t = 1.0;
        loop {
            let mut xn = x;
            for j in 0..N {
                xn[j] += t * step[j];
            }
            if let Some(rn) = eval(&xn) {
                if norm(&rn) < norm(&r) {
                    x = xn;
                    r = rn;
                    break;
                }
            }
            t *= 0.5;
            if t < 1e-4 {
                return None;
            }
        }
    }
    (norm(&r) < SYNTHESIS_TOL_RAD).then_some(x)
}

/// Gaussian elimination with partial pivoting; `None` if singular.
fn solve<const N: usize>(mut a: [[f64; N]; N], mut b: [f64; N]) -> Option<[f64; N]> {
    for c in 0..N {
        let p = (c..N).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() < 1e-300 || !a[p][c].is_finite() {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        let pivot = a[c];
        for i in c + 1..N {
            let f = a[i][c] / pivot[c];
            for (aik, pk) in a[i].iter_mut().zip(pivot.iter()).skip(c) {
                *aik -= f * pk;
            }
            b[i] -= f * b[c];
        }
    }
    let mut x = [0.0; N];
    for c in (0..N).rev() {
        let s: f64 = (c + 1..N).map(|k| a[c][k] * x[k]).sum();
        x[c] = (b[c] - s) / a[c][c];
    }
    Some(x)
}

/// Chooses r1, d1, the outer pin (r2, φp) and d2 of `base` for the targets `t`.
///
/// The Newton iterations start from a guess that is exact only for small motions, so a
/// large amplitude or fold can defeat them where a linkage exists. Then the synthesis
/// follows the targets scaled by s (amplitudes and fold times s, the phase kept) from the
/// largest s = 2⁻ᵏ (k = 1..[`CONTINUATION_HALVINGS`]) the direct start reaches up to s = 1,
/// each step started from the last solution on its assembly branches, the step halved on a
/// failure down to [`MIN_CONTINUATION_STEP`]. Targets the direct start reaches never take
/// that path, so their linkage is the direct one.
pub fn synthesize(base: Geometry, t: &Targets) -> Result<Linkage, SynthesisError> {
    match newton_from(base, t, None) {
        Ok((l, _)) => Ok(l),
        Err(e) => continued(base, t).ok_or(e),
    }
}

/// Most halvings of the targets tried for a start of the continuation ([`synthesize`]).
pub const CONTINUATION_HALVINGS: i32 = 4;
/// Smallest continuation step in s ([`synthesize`]): 1/64.
pub const MIN_CONTINUATION_STEP: f64 = 1.0 / 64.0;

/// A converged synthesis: the inner (r1, d1), the outer pin and coupler (p, q, d2) and the
/// assembly branches, the start of the next continuation step.
type Solution = ([f64; 2], [f64; 3], [f64; 2]);

/// `t` with both amplitudes and the fold times `s`, the phase kept.
fn scaled(t: &Targets, s: f64) -> Targets {
    Targets {
        amplitude_inner_rad: s * t.amplitude_inner_rad,
        amplitude_outer_rad: s * t.amplitude_outer_rad,
        phase_rad: t.phase_rad,
        fold_rad: s * t.fold_rad,
    }
}

/// The continuation of [`synthesize`] from scaled-down targets; `None` if it stalls.
fn continued(base: Geometry, t: &Targets) -> Option<Linkage> {
    let (mut s, mut last) = (1..=CONTINUATION_HALVINGS).find_map(|k| {
        let s = 0.5f64.powi(k);
        newton_from(base, &scaled(t, s), None)
            .ok()
            .map(|(_, x)| (s, x))
    })?;
    let mut step = s;
    loop {
        let next = (s + step).min(1.0);
        match newton_from(base, &scaled(t, next), Some(last)) {
            // The last step's targets are `t` itself (scaled by exactly 1).
            Ok((l, _)) if next == 1.0 => return Some(l),
            Ok((_, x)) => {
                s = next;
                last = x;
                step = (2.0 * step).min(0.25);
            }
            Err(_) => {
                step *= 0.5;
                if step < MIN_CONTINUATION_STEP {
                    return None;
                }
            }
        }
    }
}

/// The Newton synthesis from the small-motion guess, or from `warm` (a solution for nearby
/// targets, on whose branches it stays).
fn newton_from(
    base: Geometry,
    t: &Targets,
    warm: Option<Solution>,
) -> Result<(Linkage, Solution), SynthesisError> {
    let mut g = base;
    let h = (-g.ground_e_m, g.ground_h_m);
    let l = g.rocker_m;
    // Inner start: r1 = l1·sin A1, d1 = |B1| at γ1 = 0 (coupler from the crank centre).
    let b1 = (h.0 + l[0], h.1);
    let x0 = [l[0] * t.amplitude_inner_rad.sin(), b1.0.hypot(b1.1)];
    let at_inner = |x: &[f64; 2], g: &Geometry| {
        let mut gi = *g;
        gi.crank_radius_m[0] = x[0];
        gi.coupler_m[0] = x[1];
        gi
    };
    // Fix the branches at the start points: the inner one with the mean of γ1 nearest 0, the
    // outer one (pin at the crank centre, d2 the reference distance) nearest γ_fold.
    let unreachable = |index| SynthesisError::Unreachable { index };
    let pick = |g: Geometry, loops: usize, index: usize, target: f64, fixed: f64| {
        [1.0, -1.0]
            .into_iter()
            .filter_map(|s| {
                let b = if index == 0 { [s, 1.0] } else { [fixed, s] };
                let l = Linkage::assemble(g, b, loops).ok()?;
                Some(((l.harmonics(index).0 - target).abs(), s))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, s)| s)
    };
    let x0 = warm.map_or(x0, |w| w.0);
    let s1 = match warm {
        Some(w) => w.2[0],
        None => pick(at_inner(&x0, &g), 1, 0, 0.0, 0.0).ok_or(unreachable(0))?,
    };
    let mut branch = [s1, 1.0];
    let mut eval_inner = |x: &[f64; 2]| {
        let branch = [s1, 1.0];
        if x[0] <= 0.0 || x[1] <= 0.0 {
            return None;
        }
        let l = Linkage::assemble(at_inner(x, &g), branch, 1).ok()?;
        Some(inner_residual(&l, t))
    };
    let x = newton(x0, [l[0], x0[1]], &mut eval_inner).ok_or(unreachable(0))?;
    g = at_inner(&x, &g);
    branch[1] = match warm {
        Some(w) => w.2[1],
        None => pick(outer_start(g, t), 2, 1, t.fold_rad, s1).ok_or(unreachable(1))?,
    };
    // Outer: unknowns (p, q, d2), pin at r2·ê(φp) = (p, q) in the crank frame.
    let s = outer_start(g, t);
    let y0 = warm.map_or([0.0, 0.0, s.coupler_m[1]], |w| w.1);
    let at_outer = |y: &[f64; 3]| {
        let mut go = g;
        go.crank_radius_m[1] = y[0].hypot(y[1]);
        go.pin_phase_rad = y[1].atan2(y[0]);
        go.coupler_m[1] = y[2];
        go
    };
    let mut eval_outer = |y: &[f64; 3]| {
        let l = Linkage::assemble(at_outer(y), branch, 2).ok()?;
        Some(outer_residual(&l, t))
    };
    let mut y = newton(y0, [l[1], l[1], y0[2]], &mut eval_outer).ok_or(unreachable(1))?;
    // A pin within a nanometre of the crank centre is at the centre (no defined phase): the
    // parallelogram case, where the outer section keeps its attitude with no crank stroke.
    if y[0].hypot(y[1]) < 1e-9 {
        y[0] = 0.0;
        y[1] = 0.0;
    }
    let l = Linkage::assemble(at_outer(&y), branch, 2).map_err(|_| unreachable(1))?;
    Ok((l, (x, y, branch)))
}

/// `g` with the outer pin at the crank centre and d2 set so that γ2 = γ_fold at γ1 = 0.
fn outer_start(g: Geometry, t: &Targets) -> Geometry {
    let mut s = g;
    let (mx, my) = (-g.ground_e_m + g.inner_length_m, g.ground_h_m);
    let psi = t.fold_rad + g.outer_arm_angle_rad;
    let (bx, by) = (
        mx + g.rocker_m[1] * psi.cos(),
        my + g.rocker_m[1] * psi.sin(),
    );
    s.crank_radius_m[1] = 0.0;
    s.coupler_m[1] = bx.hypot(by);
    s
}

impl Linkage {
    /// The linkage of the config: synthesised for the kinematics targets when
    /// `linkage.synthesize` is set, else the listed lengths, checked for closure.
    pub fn from_config(cfg: &Config) -> Result<Self, ConfigError> {
        let g = Geometry::from_config(cfg);
        let t = Targets::from_config(cfg);
        let rule = "the linkage must close with a transmission angle of at least 5° over the \
                    whole crank revolution";
        if cfg.linkage.synthesize {
            return synthesize(g, &t).map_err(|SynthesisError::Unreachable { index }| {
                if index == 0 {
                    ConfigError::invalid(
                        "kinematics.amplitude_inner_deg",
                        cfg.kinematics.amplitude_inner_deg,
                        format!("unreachable by the inner 4-bar linkage: {rule}"),
                    )
                } else {
                    ConfigError::invalid(
                        "kinematics.amplitude_outer_deg",
                        cfg.kinematics.amplitude_outer_deg,
                        format!(
                            "unreachable with phase_deg = {} and fold_deg = {} by the outer \
                             5-bar linkage: {rule}",
                            cfg.kinematics.phase_deg, cfg.kinematics.fold_deg
                        ),
                    )
                }
            });
        }
        Linkage::new(g, [0.0, t.fold_rad]).map_err(
            |ClosureError::NoClosure { index, lambda_rad }| {
                let (key, value) = if index == 0 {
                    ("linkage.coupler_inner_m", g.coupler_m[0])
                } else {
                    ("linkage.coupler_outer_m", g.coupler_m[1])
                };
                ConfigError::invalid(
                    key,
                    value,
                    format!("{rule} (fails at λ = {:.1}°)", lambda_rad.to_degrees()),
                )
            },
        )
    }

    /// max over a cycle of |γ_link − γ_harm| / A for [γ1, γ2], where γ_harm is the harmonic
    /// mode's law for the same targets (the linkage's datum aligns the fundamentals). A zero
    /// amplitude target reports the absolute error in rad.
    pub fn harmonic_error(&self, t: &Targets) -> [f64; 2] {
        let n = crate::linkage::SAMPLES;
        let mut e = [0.0f64; 2];
        for i in 0..n {
            let lam = std::f64::consts::TAU * i as f64 / n as f64;
            let p = self.pose(lam);
            let h1 = t.amplitude_inner_rad * lam.sin();
            let h2 = t.fold_rad + t.amplitude_outer_rad * (lam - t.phase_rad).sin();
            let rel = |d: f64, a: f64| if a > 0.0 { d.abs() / a } else { d.abs() };
            e[0] = e[0].max(rel(p.gamma[0].v - h1, t.amplitude_inner_rad));
            e[1] = e[1].max(rel(p.gamma[1].v - h2, t.amplitude_outer_rad));
        }
        e
    }
}

#[cfg(test)]
mod tests {
    // A test module: a failed unwrap is a failed test.
    #![allow(clippy::unwrap_used, clippy::expect_used)]

    use super::*;
    use ornithopter_config::Overrides;

    fn built_in() -> Geometry {
        Geometry::from_config(&Config::from_overrides(&Overrides::default()).unwrap())
    }

    fn targets(a1_deg: f64, a2_deg: f64, fold_deg: f64) -> Targets {
        Targets {
            amplitude_inner_rad: a1_deg.to_radians(),
            amplitude_outer_rad: a2_deg.to_radians(),
            phase_rad: std::f64::consts::PI,
            fold_rad: fold_deg.to_radians(),
        }
    }

    /// Largest residual of both loops' targets, rad.
    fn residual(l: &Linkage, t: &Targets) -> f64 {
        let r = inner_residual(l, t).into_iter().chain(outer_residual(l, t));
        r.fold(0.0, |m, v| m.max(v.abs()))
    }

    /// The built-in geometry folds its outer section by 30° at A2 = 0 (a constant angle on
    /// the flapping inner section), but the Newton start, exact only for small motions (the
    /// outer pin on the crank centre), does not converge to it; from the targets halved (A1
    /// and the fold 15°), where it does, the continuation reaches them with both loops'
    /// targets met to the synthesis tolerance and the branches of the halved linkage, the
    /// ones the direct start picks at a 20° fold (the sweep of Fig. 22 stays on one
    /// assembly).
    #[test]
    fn continuation_reaches_a_fold_the_direct_start_misses() {
        let t = targets(30.0, 0.0, 30.0);
        assert!(newton_from(built_in(), &t, None).is_err(), "direct start");
        let l = synthesize(built_in(), &t).unwrap();
        assert!(residual(&l, &t) < SYNTHESIS_TOL_RAD, "{}", residual(&l, &t));
        let direct = newton_from(built_in(), &targets(30.0, 0.0, 20.0), None).unwrap();
        assert_eq!(l.branch(), direct.0.branch());
    }

    /// Where the direct start converges the continuation lands on the same linkage: the
    /// targets fix the five lengths locally (a converged Newton has a regular Jacobian) and the
    /// path keeps the branches, so the nominal design by either route agrees to 1e-9 m; and
    /// targets no linkage reaches (an inner amplitude of 80°, past the coupler's toggle)
    /// stay an error.
    #[test]
    fn continuation_lands_on_the_direct_linkage() {
        let t = targets(30.0, 30.0, 0.0);
        let direct = newton_from(built_in(), &t, None).unwrap().0;
        let cont = continued(built_in(), &t).unwrap();
        assert_eq!(direct.branch(), cont.branch());
        let (a, b) = (direct.geometry(), cont.geometry());
        for (x, y) in [
            (a.crank_radius_m[0], b.crank_radius_m[0]),
            (a.coupler_m[0], b.coupler_m[0]),
            (a.crank_radius_m[1], b.crank_radius_m[1]),
            (a.coupler_m[1], b.coupler_m[1]),
        ] {
            assert!((x - y).abs() < 1e-9, "{x} vs {y}");
        }
        assert!(synthesize(built_in(), &targets(80.0, 30.0, 0.0)).is_err());
    }
}
