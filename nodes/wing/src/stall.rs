//! Flat-plate section coefficients with stall: eq 45 (lift) and eq 46 (drag), as printed.
//!
//! For 0 ≤ α < α_stall: cl = a0·α, cd = Cdmax·(1 − cos 2α)/2 + Cd0.
//! For α_stall ≤ α ≤ π/2: cl = (π/2 − α)·cl_stall/(π/2 − α_stall),
//! cd = Cdmax·[(1 − cos 2α)/2 + Cd0 + Cd_stall].
//!
//! Extension to every angle:
//! - cl is odd and cd even in α (a flat plate is symmetric about its chord line), so the
//!   branches are chosen with |α| against α_stall. The boundary |α| = α_stall belongs to the
//!   stalled branch (eq 45 writes `α ≥ α_stall`; eq 46 leaves the equality open).
//! - A flat plate is also symmetric front to back: reversing the relative wind (α → α + π)
//!   reverses the force, which the strip formulas produce exactly when cl and cd are
//!   π-periodic (the lift and drag directions both flip with the wind). So α is first wrapped
//!   into (−π/2, π/2]. Both curves are continuous across the wrap: cl(±π/2) = 0 and
//!   cd(±π/2) = Cdmax·(1 + Cd0 + Cd_stall).
//!
//! Eq 46 as printed multiplies Cd0 and Cd_stall by Cdmax above stall, so cd jumps at the stall
//! angle by Cdmax·(Cd0 + Cd_stall) − Cd0 (0.12 with the defaults) and reaches
//! Cdmax·(1 + Cd0 + Cd_stall) = 2.14 at 90°, a little above the 1.9-2.0 of flat-plate tests.
//! cl jumps at stall from a0·α_stall (0.94 with the defaults) to cl_stall (0.8): the abrupt
//! loss of lift of a thin plate whose leading-edge separation bubble bursts.

use std::f64::consts::FRAC_PI_2;

use ornithopter_config::AeroParams;

use crate::trig::{sin_within_half_turn, wrap_half_turn};

/// The attached and stalled branches of eq 45-46 at one angle, and |α|.
#[derive(Debug, Clone, Copy)]
struct Branches {
    abs: f64,
    cl_att: f64,
    cd_att: f64,
    cl_st: f64,
    cd_st: f64,
}

/// The two coefficient curves of eq 45-46 with their constants.
///
/// Defaults (config `aero.*`) and why:
/// - a0 = 4.5 /rad: the 2-D thin-plate slope 2π corrected for aspect ratio with
///   a = 2π/(1 + 2/AR); AR = (1 m)²/0.19 m² ≈ 5.3 gives 4.5.
/// - α_stall = 12°, cl_stall = 0.8: thin flat plates at Re 1e4-1e5 stall at 10-15° and keep
///   cl ≈ 0.8 just beyond (below a0·α_stall = 0.94, so lift drops at stall).
/// - Cd0 = 0.02: skin friction of a thin plate at Re ~ 1e5 (2 × 0.01 laminar-transitional).
/// - Cd_stall = 0.05: extra separation drag once stalled.
/// - Cdmax = 2: normal-force coefficient of a flat plate at 90° (measured 1.9-2.0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StallCurves {
    /// Lift slope a0 below stall, 1/rad.
    pub lift_slope_per_rad: f64,
    /// Stall angle α_stall, rad.
    pub stall_angle_rad: f64,
    /// Lift coefficient just after stall.
    pub cl_stall: f64,
    /// Friction drag coefficient Cd0.
    pub cd0: f64,
    /// Separation drag coefficient Cd_stall.
    pub cd_stall: f64,
    /// Cdmax of eq 46.
    pub cd_max: f64,
    /// Post-stall lift slope magnitude cl_stall/(π/2 − α_stall), 1/rad (precomputed).
    post_stall_slope_per_rad: f64,
    /// Start |α| and width of the smooth transition, rad (width 0: the jump as printed).
    blend_start_rad: f64,
    blend_width_rad: f64,
}

impl StallCurves {
    /// From the `aero.*` section (angles converted to radians).
    pub fn new(aero: &AeroParams) -> Self {
        Self::from_values(
            aero.lift_slope_per_rad,
            aero.stall_angle_deg.to_radians(),
            aero.cl_stall,
            aero.cd0,
            aero.cd_stall,
            aero.cd_max,
        )
        .with_blend(aero.stall_blend_deg.to_radians())
    }

    /// The same curves joined by a C¹ transition of `width_rad` centred on α_stall: for
    /// s = (|α| − α_stall + w/2)/w in (0, 1) the coefficients are (1 − b)·attached + b·stalled
    /// with b = 3s² − 2s³, both branches evaluated at α. Width 0 keeps the jump of eq 45-46.
    pub fn with_blend(mut self, width_rad: f64) -> Self {
        self.blend_width_rad = width_rad.max(0.0);
        self.blend_start_rad = self.stall_angle_rad - 0.5 * self.blend_width_rad;
        self
    }

    /// From explicit values; `stall_angle_rad` must lie in (0, π/2).
    pub fn from_values(
        lift_slope_per_rad: f64,
        stall_angle_rad: f64,
        cl_stall: f64,
        cd0: f64,
        cd_stall: f64,
        cd_max: f64,
    ) -> Self {
        Self {
            lift_slope_per_rad,
            stall_angle_rad,
            cl_stall,
            cd0,
            cd_stall,
            cd_max,
            post_stall_slope_per_rad: cl_stall / (FRAC_PI_2 - stall_angle_rad),
            blend_start_rad: stall_angle_rad,
            blend_width_rad: 0.0,
        }
    }

    /// (cl, cd) at the angle of attack `alpha_rad` (any value; wrapped with period π).
    #[inline]
    pub fn coefficients(&self, alpha_rad: f64) -> (f64, f64) {
        let a = wrap_half_turn(alpha_rad);
        if self.blend_width_rad > 0.0 {
            self.coefficients_lane::<true>(a)
        } else {
            self.coefficients_lane::<false>(a)
        }
    }

    /// Whether the transition of [`with_blend`](Self::with_blend) is on (width > 0).
    #[inline]
    pub(crate) fn is_blended(&self) -> bool {
        self.blend_width_rad > 0.0
    }

    /// (cl, cd) at `a` already in (−π/2, π/2], with selects in place of branches (one lane
    /// of the vectorised strip loop; [`coefficients`](Self::coefficients) calls it too).
    /// `BLEND` must equal [`is_blended`](Self::is_blended).
    #[inline(always)]
    pub(crate) fn coefficients_lane<const BLEND: bool>(&self, a: f64) -> (f64, f64) {
        let Branches {
            abs,
            cl_att,
            cd_att,
            cl_st,
            cd_st,
        } = self.branches(a);
        if BLEND {
            let s = (abs - self.blend_start_rad) / self.blend_width_rad;
            let b = s * s * (3.0 - 2.0 * s);
            let cl_mix = cl_att + b * (cl_st - cl_att);
            let cd_mix = cd_att + b * (cd_st - cd_att);
            let (before, after) = (s <= 0.0, s >= 1.0);
            let cl = if before {
                cl_att
            } else if after {
                cl_st
            } else {
                cl_mix
            };
            let cd = if before {
                cd_att
            } else if after {
                cd_st
            } else {
                cd_mix
            };
            (cl, cd)
        } else {
            let attached = abs < self.stall_angle_rad;
            (
                if attached { cl_att } else { cl_st },
                if attached { cd_att } else { cd_st },
            )
        }
    }

    /// (cl, cd, x0) at `alpha_rad` for the attached fraction `attached` ∈ [0, 1] of a
    /// strip whose separation lags (`aero.separation_lag_chords` > 0, docs/model.md
    /// "Aerodynamics", D18): cl = cl_st + x·(cl_att − cl_st), the same for cd, both
    /// branches of eq 45-46 at α; x0 is the static attached fraction at α, the value x
    /// relaxes to: 1 below the stall angle and 0 from it on (the jump), or 1 − b with the
    /// transition's weight b of [`with_blend`](Self::with_blend). With x = x0 these are the
    /// quasi-steady curves (to rounding).
    #[inline]
    pub fn coefficients_lagged(&self, alpha_rad: f64, attached: f64) -> (f64, f64, f64) {
        let a = wrap_half_turn(alpha_rad);
        self.coefficients_lagged_d(a, 0.0, attached)
    }

    /// [`coefficients_lagged`](Self::coefficients_lagged) of a strip whose α was `prev_rad`
    /// one step earlier (any values, wrapped with period π like the step mean's): the same,
    /// but where α, taken linear through the step, passes 0 inside [a − |d|/2, a + |d|/2]
    /// the stalled lift is its mean over that interval
    /// (`stalled_lift_lane`): the stalled branch of eq 45, odd in
    /// α, jumps by 2·cl_stall·(π/2)/(π/2 − α_stall) at α = 0, which a separated fraction
    /// 1 − x > 0 carries into the loads (the quasi-steady curves never reach that branch
    /// there). Sampled at the instant, that jump makes the cycle means first order in h.
    #[inline]
    pub fn coefficients_lagged_step(
        &self,
        alpha_rad: f64,
        prev_rad: f64,
        attached: f64,
    ) -> (f64, f64, f64) {
        let (a, d) = wrapped_with_change(alpha_rad, prev_rad);
        self.coefficients_lagged_d(a, d, attached)
    }

    fn coefficients_lagged_d(&self, a: f64, d: f64, attached: f64) -> (f64, f64, f64) {
        if self.blend_width_rad > 0.0 {
            self.coefficients_lagged_lane::<true>(a, d, attached)
        } else {
            self.coefficients_lagged_lane::<false>(a, d, attached)
        }
    }

    /// [`coefficients_lagged_step`](Self::coefficients_lagged_step) at `a` already in
    /// (−π/2, π/2] and its change `d` over one step in (−π/2, π/2] (0: at the instant), with
    /// selects in place of branches (one lane of the vectorised strip loop). `BLEND` must
    /// equal [`is_blended`](Self::is_blended).
    #[inline(always)]
    pub(crate) fn coefficients_lagged_lane<const BLEND: bool>(
        &self,
        a: f64,
        d: f64,
        attached: f64,
    ) -> (f64, f64, f64) {
        let b = self.branches(a);
        let cl_st = self.stalled_lift_lane(a, d, b.cl_st);
        (
            cl_st + attached * (b.cl_att - cl_st),
            b.cd_st + attached * (b.cd_att - b.cd_st),
            self.static_fraction_lane::<BLEND>(b.abs),
        )
    }

    /// The stalled branch's lift over [a − h, a + h], h = |d|/2: `cl_st` (its value at `a`)
    /// where the interval does not contain 0 in its interior, else its mean there,
    /// k·∫(π/2 − |α|)·sign α dα / 2h = k·a·(π/2 − h)/h with k = cl_stall/(π/2 − α_stall)
    /// (∫ from a − h to 0 of −(π/2 + α) plus ∫ from 0 to a + h of (π/2 − α) is
    /// 2a·(π/2 − h)); it meets the branch's value where an end reaches 0. Selects only.
    #[inline(always)]
    pub(crate) fn stalled_lift_lane(&self, a: f64, d: f64, cl_st: f64) -> f64 {
        let half = 0.5 * d.abs();
        let straddles = a - half < 0.0 && a + half > 0.0;
        let mean = self.post_stall_slope_per_rad * a * (FRAC_PI_2 - half) / half;
        if straddles {
            mean
        } else {
            cl_st
        }
    }

    /// The static attached fraction x0 at `alpha_rad` (any value; wrapped with period π): 1
    /// below the stall angle, 0 from it on, 1 − b across the transition of
    /// [`with_blend`](Self::with_blend).
    pub fn attached_static(&self, alpha_rad: f64) -> f64 {
        let abs = wrap_half_turn(alpha_rad).abs();
        if self.blend_width_rad > 0.0 {
            self.static_fraction_lane::<true>(abs)
        } else {
            self.static_fraction_lane::<false>(abs)
        }
    }

    /// The mean of the static attached fraction x0 over the coming step of a strip whose α
    /// is `alpha_rad` now and was `prev_rad` one step earlier (any values, wrapped with period
    /// π), with α taken linear through both and on: α runs over [a, a + d], d = a − a_prev.
    /// With the jump, the fraction of that interval with |α| below the stall angle
    /// (`step_mean_weight_lane` about its middle), exact for
    /// the linear α; with a transition, x0 at its middle a + d/2 (the midpoint rule, error
    /// O(d²)). What the lagged separation relaxes to over the step (`Wing::advance`).
    pub fn attached_static_ahead(&self, alpha_rad: f64, prev_rad: f64) -> f64 {
        let (a, d) = wrapped_with_change(alpha_rad, prev_rad);
        let middle = wrap_half_turn(a + 0.5 * d);
        if self.blend_width_rad > 0.0 {
            self.static_fraction_lane::<true>(middle.abs())
        } else {
            self.step_mean_weight_lane(middle, d)
        }
    }

    /// The attached weight θ of a strip whose α, taken linear through the step, runs over
    /// [a − |d|/2, a + |d|/2] (`a` at the step's instant in (−π/2, π/2], `d` its change over
    /// one step): the fraction of that interval with |α| < α_stall. Exactly 1 where the whole
    /// interval is attached and exactly 0 where none of it is (for d = 0: the point test of
    /// [`coefficients`](Self::coefficients), the boundary stalled). Selects, no branches.
    #[inline(always)]
    pub(crate) fn step_mean_weight_lane(&self, a: f64, d: f64) -> f64 {
        let width = d.abs();
        let half = 0.5 * width;
        let (low, high) = (a - half, a + half);
        let s = self.stall_angle_rad;
        let inside = high < s && low > -s;
        let outside = low >= s || high <= -s;
        // Plain selects (no NaN rules): NaN lanes are redone by the scalar code anyway.
        let top = if high < s { high } else { s };
        let bottom = if low > -s { low } else { -s };
        let partial = (top - bottom) / width;
        let partial = if partial < 1.0 { partial } else { 1.0 };
        if inside {
            1.0
        } else if outside || partial <= 0.0 {
            0.0
        } else {
            partial
        }
    }

    /// (cl, cd) with the step mean of the two branches (`aero.stall_sampling: step_mean`,
    /// [`step_mean_weight_lane`](Self::step_mean_weight_lane)), and the weight: θ·attached +
    /// (1 − θ)·stalled, both branches at `a`; where θ is 0 or 1 the branch itself, so the
    /// same bits as [`coefficients_lane`](Self::coefficients_lane) without a blend.
    #[inline(always)]
    pub(crate) fn coefficients_step_mean_lane(&self, a: f64, d: f64) -> (f64, f64, f64) {
        let b = self.branches(a);
        let theta = self.step_mean_weight_lane(a, d);
        let cl_mix = b.cl_st + theta * (b.cl_att - b.cl_st);
        let cd_mix = b.cd_st + theta * (b.cd_att - b.cd_st);
        let (all, none) = (theta == 1.0, theta == 0.0);
        let cl = if all {
            b.cl_att
        } else if none {
            b.cl_st
        } else {
            cl_mix
        };
        let cd = if all {
            b.cd_att
        } else if none {
            b.cd_st
        } else {
            cd_mix
        };
        (cl, cd, theta)
    }

    /// θ of [`coefficients_step_mean`](Self::coefficients_step_mean) alone (no branch is
    /// evaluated).
    #[inline]
    pub fn step_mean_weight(&self, alpha_rad: f64, prev_rad: f64) -> f64 {
        let (a, d) = wrapped_with_change(alpha_rad, prev_rad);
        self.step_mean_weight_lane(a, d)
    }

    /// (cl, cd, θ) of a strip whose α was `prev_rad` one step earlier and is `alpha_rad` now
    /// (`aero.stall_sampling: step_mean`, any values: both wrapped with period π, and their
    /// difference d too, since a strip whose α passes ±90° changes by less than a quarter
    /// turn per step). θ is the fraction of [a − |d|/2, a + |d|/2] below the stall angle
    /// (exactly 1 or 0 where that interval does not reach it); the coefficients are
    /// θ·attached + (1 − θ)·stalled with both branches at α, or the branch itself where θ is
    /// 1 or 0 (the numbers of [`coefficients`](Self::coefficients) then, to the bit).
    #[inline]
    pub fn coefficients_step_mean(&self, alpha_rad: f64, prev_rad: f64) -> (f64, f64, f64) {
        let (a, d) = wrapped_with_change(alpha_rad, prev_rad);
        self.coefficients_step_mean_lane(a, d)
    }

    /// Both branches of eq 45-46 at `a` in (−π/2, π/2] (what every evaluation starts from).
    #[inline(always)]
    fn branches(&self, a: f64) -> Branches {
        let abs = a.abs();
        let sin_a = sin_within_half_turn(a);
        let sin2 = sin_a * sin_a; // (1 − cos 2α)/2
        Branches {
            abs,
            cl_att: self.lift_slope_per_rad * a,
            cd_att: self.cd_max * sin2 + self.cd0,
            cl_st: ((FRAC_PI_2 - abs) * self.post_stall_slope_per_rad).copysign(a),
            cd_st: self.cd_max * (sin2 + self.cd0 + self.cd_stall),
        }
    }

    /// x0 at |α| = `abs` ∈ [0, π/2] (selects, no branches).
    #[inline(always)]
    fn static_fraction_lane<const BLEND: bool>(&self, abs: f64) -> f64 {
        if BLEND {
            let s = ((abs - self.blend_start_rad) / self.blend_width_rad).clamp(0.0, 1.0);
            1.0 - s * s * (3.0 - 2.0 * s)
        } else if abs < self.stall_angle_rad {
            1.0
        } else {
            0.0
        }
    }

    /// Lift coefficient alone (eq 45).
    pub fn cl(&self, alpha_rad: f64) -> f64 {
        self.coefficients(alpha_rad).0
    }

    /// Drag coefficient alone (eq 46).
    pub fn cd(&self, alpha_rad: f64) -> f64 {
        self.coefficients(alpha_rad).1
    }
}

/// α `alpha_rad` wrapped into (−π/2, π/2] (the plate's period π) and its change since
/// `prev_rad` one step earlier, wrapped the same way (a strip's α changes by less than a
/// quarter turn per step, also where it passes ±90°): what the step mean and the lagged
/// separation's step rules start from.
#[inline]
fn wrapped_with_change(alpha_rad: f64, prev_rad: f64) -> (f64, f64) {
    let a = wrap_half_turn(alpha_rad);
    (a, wrap_half_turn(a - wrap_half_turn(prev_rad)))
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;
    use crate::trig::wrap_full_turn;

    fn defaults() -> StallCurves {
        StallCurves::new(&AeroParams::default())
    }

    /// π-periodicity: coefficients at α and α ± π agree to rounding of the wrap (the
    /// argument loses ~1 ulp of π ≈ 4e-16 rad, times slopes ≤ a0).
    #[test]
    fn period_pi() {
        let c = defaults();
        for i in 0..100 {
            let a = -1.5 + 0.03 * i as f64;
            let (l, d) = c.coefficients(a);
            for k in [-2.0, -1.0, 1.0, 3.0] {
                let (lk, dk) = c.coefficients(a + k * PI);
                assert!((lk - l).abs() < 1e-14 && (dk - d).abs() < 1e-14, "{a} {k}");
            }
        }
        assert_eq!(wrap_half_turn(FRAC_PI_2), FRAC_PI_2);
        assert!((wrap_half_turn(-FRAC_PI_2) - FRAC_PI_2).abs() < 1e-15);
        assert!((wrap_full_turn(3.0 * PI) - PI).abs() < 1e-15);
        assert!((wrap_full_turn(-1.5 * PI) - 0.5 * PI).abs() < 1e-15);
    }
}
