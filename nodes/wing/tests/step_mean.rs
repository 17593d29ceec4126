//! The step mean of the stall jump (`aero.stall_sampling: step_mean`, docs/convergence.md
//! "Stall crossings inside a step"): the same h → 0 limit as sampling the jump at the step's
//! instant, reached at second order instead of first.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::f64::consts::TAU;

use ornithopter_config::{AeroParams, Config, StallSampling, TorsionMode};
use ornithopter_msgs::Side;
use ornithopter_wing::stall::StallCurves;
use ornithopter_wing::Wing;

/// α(t) = α_m + A·sin(2πt + φ0) over one unit period: 0.05 + 0.5·sin(2πt + 0.3) rad, which
/// crosses the 12° stall angle four times, at other grid positions for every N.
fn alpha(t: f64) -> f64 {
    0.05 + 0.5 * (TAU * t + 0.3).sin()
}

/// ∫₀¹ g(α(t)) dt, exactly to rounding: the period is cut at the four stall crossings, where
/// α(t) = ±α_s has the closed-form roots t = (asin((±α_s − α_m)/A) − φ0)/2π and their
/// mirror images about the crest, and each smooth piece is integrated by Gauss–Legendre with
/// 5 nodes on 400 panels (error far below 1e-12 for these analytic integrands).
fn exact_mean(g: impl Fn(f64) -> f64, stall_rad: f64) -> f64 {
    let (am, amp, ph) = (0.05, 0.5, 0.3);
    let mut cuts = vec![0.0, 1.0];
    for level in [stall_rad, -stall_rad] {
        let s = ((level - am) / amp).asin();
        for theta in [s, std::f64::consts::PI - s] {
            cuts.push((theta - ph).rem_euclid(TAU) / TAU);
        }
    }
    cuts.sort_by(f64::total_cmp);
    let nodes = [
        (0.0, 128.0 / 225.0),
        (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
        (0.906_179_845_938_664, 0.236_926_885_056_189_1),
    ];
    let mut sum = 0.0;
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let panels = 400;
        let dh = (b - a) / panels as f64;
        for p in 0..panels {
            let mid = a + (p as f64 + 0.5) * dh;
            for (x, wt) in nodes {
                sum += 0.5 * dh * wt * g(alpha(mid + 0.5 * dh * x));
            }
        }
    }
    sum
}

/// Largest |error|·N² over the step counts `ns` of the periodic sum (1/N)·Σ g_k against
/// the exact mean.
fn scaled_error(ns: &[usize], exact: f64, sample: impl Fn(usize) -> f64) -> f64 {
    ns.iter()
        .map(|&n| (sample(n) - exact).abs() * (n * n) as f64)
        .fold(0.0, f64::max)
}

/// A section whose α follows `alpha` through a unit period of N steps, its cd (even, a
/// jump of Cdmax·(Cd0 + Cd_stall) − Cd0 = 0.12 at ±α_s) and cl (a jump of a0·α_s − cl_stall
/// = 0.14) averaged over the period.
///
/// Derivation: sampling a function with a jump J at t* on a grid of step h = 1/N gives the
/// periodic sum an error J·h·(u − ½)-ish, u the position of t* in its step: first order,
/// erratic in N. The step mean loads the step around t_k with the fraction θ of
/// [t_k − h/2, t_k + h/2] that α spends below α_s, α taken linear through the step from
/// its backward difference; for a function piecewise constant in time that sum is exact,
/// and with α's curvature the crossing moves by O(h²), so each jump leaves an error
/// J·O(h²); the smooth pieces add the O(h²) of the midpoint-like sum. So |error|·N² stays
/// bounded as N grows: the largest over N = 1600-3200 is at most twice the largest over
/// N = 100-200 (a first-order error would grow it about 16 times). Sampling at the instant
/// (`coefficients`) fails this check by that factor; the test prints both.
#[test]
fn the_step_mean_of_a_jump_converges_at_second_order_to_the_exact_mean() {
    let c = StallCurves::new(&AeroParams::default());
    let coarse = [100, 113, 127, 139, 151, 163, 181, 200];
    let fine = [1600, 1811, 2017, 2213, 2411, 2633, 2887, 3200];
    for (name, pick) in [("cd", 1usize), ("cl", 0)] {
        let g = |a: f64| {
            let (l, d) = c.coefficients(a);
            [l, d][pick]
        };
        let exact = exact_mean(g, c.stall_angle_rad);
        let at = |i: usize, n: usize| alpha(i as f64 / n as f64);
        let mean = |n: usize| {
            (0..n)
                .map(|i| {
                    let (l, d, _) = c.coefficients_step_mean(at(i, n), at(i + n - 1, n));
                    [l, d][pick]
                })
                .sum::<f64>()
                / n as f64
        };
        let point = |n: usize| (0..n).map(|i| g(at(i, n))).sum::<f64>() / n as f64;
        let (mean_coarse, mean_fine) = (
            scaled_error(&coarse, exact, mean),
            scaled_error(&fine, exact, mean),
        );
        let (point_coarse, point_fine) = (
            scaled_error(&coarse, exact, point),
            scaled_error(&fine, exact, point),
        );
        println!(
            "{name}: exact {exact:.15}; |error|·N² at N 100-200 / 1600-3200: step mean \
             {mean_coarse:.3e} / {mean_fine:.3e}, at the instant {point_coarse:.3e} / \
             {point_fine:.3e}"
        );
        assert!(
            mean_fine <= 3.0 * mean_coarse,
            "{name}: step mean not second order: {mean_coarse:e} → {mean_fine:e}"
        );
        assert!(
            mean_fine / 3200.0f64.powi(2) < 1e-5,
            "{name}: {mean_fine:e}"
        );
    }
}

/// A rigid or modal wing flapping at 5 Hz in the wind tunnel, its mean Fx over the third
/// cycle from rest at N steps per cycle.
fn third_cycle_fx(cfg: &Config, n: i64) -> f64 {
    let period_ns = (1e9 / cfg.kinematics.frequency_hz).round() as i64;
    let h = period_ns / n;
    assert_eq!(h * n, period_ns);
    let mut wing = Wing::new(Side::Left, cfg).unwrap();
    let mut sum = 0.0;
    for k in 0..=3 * n {
        let t = k * h;
        let out = wing.respond(
            &common::harmonic_flow(cfg, t),
            &common::fixed_odometry(cfg.flight.speed_mps, t),
        );
        // The trapezoidal rule: the cycle is not yet periodic (the first mode still rings).
        let weight = if k == 2 * n || k == 3 * n { 0.5 } else { 1.0 };
        if k >= 2 * n {
            sum += weight * out.wrench.force_n[0];
        }
        wing.advance(h).unwrap();
    }
    sum / n as f64
}

/// The wing through its own steps (respond at t_k, advance to t_k + h; no coupling), rigid
/// and with its torsion modes: the third cycle's mean Fx from rest (trapezoidal rule) at N
/// steps per cycle, against the step mean's own at N = 32 000.
///
/// Derivation: as in the section test above, the step mean leaves each stall crossing an
/// error J·O(h²) where sampling at the instant leaves J·O(h); the torsion modes are moved
/// exactly for a forcing linear over the step (its slope the backward difference), which is
/// second order for smooth forcing, and the step mean's forcing, which ramps through a
/// crossing, has the impulse of the jump exactly (the ramp's samples with that
/// extrapolation integrate to J·(t_{k+2} − t*) over the two steps it spans). So |error|·N²
/// stays bounded, though erratic (the constant depends on where the crossings fall in their
/// steps; measured over N = 250-8000: between −0.5 and 2 N rigid, 0 and 0.8 N modal): its
/// largest over N = 2000-4000 (0.05-0.1 ms at 5 Hz) is at most three times its largest over
/// N = 250-500 (0.4-0.8 ms), where a first-order error grows it about eight times. Sampling
/// at the instant fails the check (4.8 and 12.6 times; the test prints both); the limits of the two
/// agree to the instant's error at N = 16 000 (the same model).
#[test]
fn a_flapping_wing_with_the_step_mean_converges_at_second_order() {
    let coarse = [250, 256, 320, 400, 500];
    let fine = [2000, 2500, 2560, 3125, 3200, 4000];
    for torsion in [TorsionMode::Rigid, TorsionMode::Modal] {
        let mut cfg = Config::default();
        cfg.kinematics.frequency_hz = 5.0;
        cfg.wing.torsion = torsion;
        let mut mean_cfg = cfg.clone();
        mean_cfg.aero.stall_sampling = StallSampling::StepMean;
        let limit = third_cycle_fx(&mean_cfg, 32_000);
        let scaled = |c: &Config, ns: &[i64]| {
            ns.iter()
                .map(|&n| (third_cycle_fx(c, n) - limit).abs() * (n * n) as f64)
                .fold(0.0, f64::max)
        };
        let (mean_coarse, mean_fine) = (scaled(&mean_cfg, &coarse), scaled(&mean_cfg, &fine));
        let (point_coarse, point_fine) = (scaled(&cfg, &coarse), scaled(&cfg, &fine));
        let point_limit = third_cycle_fx(&cfg, 16_000);
        println!(
            "{torsion:?}: limit {limit:.12} N (instant at N = 16000: {point_limit:.12}); \
             |error|·N² at N 250-500 / 2000-4000: step mean {mean_coarse:.3e} / \
             {mean_fine:.3e}, at the instant {point_coarse:.3e} / {point_fine:.3e}"
        );
        assert!(
            mean_fine <= 3.0 * mean_coarse,
            "{torsion:?}: step mean not second order: {mean_coarse:e} → {mean_fine:e}"
        );
        let point_error = point_fine / 4000.0f64.powi(2);
        assert!(
            (point_limit - limit).abs() <= point_error,
            "{torsion:?}: the limits differ by {:e} (instant's error {point_error:e})",
            point_limit - limit
        );
    }
}

/// Where no strip's α comes near the stall angle, the step mean is sampling at the instant:
/// its weight is exactly 1 or 0 and it takes the branch itself, not 0 + 1·branch. With the
/// stall angle at 80° (never reached) 2000 steps of the modal wing give every output the
/// same bits under both settings, quasi-steady and with a lagged separation (whose static
/// fraction is then 1 throughout); so does a 4° transition at the default 12° (nothing
/// jumps: the step mean does not apply), and so does a lagged separation at 12°: its loads
/// follow the continuous fraction x, and its relaxation averages the static fraction over
/// each step by itself, whatever the sampling (`Wing::advance`). At 12° with the jump and no
/// lag they differ (the option is not inert).
#[test]
fn without_a_stall_crossing_the_step_mean_is_the_instant_to_the_bit() {
    let run = |sets: (f64, f64, f64), sampling: StallSampling| {
        let mut cfg = Config::default();
        (
            cfg.aero.stall_angle_deg,
            cfg.aero.separation_lag_chords,
            cfg.aero.stall_blend_deg,
        ) = sets;
        cfg.aero.stall_sampling = sampling;
        let mut wing = Wing::new(Side::Right, &cfg).unwrap();
        let h = cfg.step_ns();
        (0..2000)
            .map(|k| {
                let t = k * h;
                let out = wing.respond(
                    &common::harmonic_flow(&cfg, t),
                    &common::fixed_odometry(cfg.flight.speed_mps, t),
                );
                wing.advance(h).unwrap();
                format!("{out:?} {:?}", wing.separation())
            })
            .collect::<Vec<_>>()
    };
    let both = |sets| {
        (
            run(sets, StallSampling::Point),
            run(sets, StallSampling::StepMean),
        )
    };
    for sets in [
        (80.0, 0.0, 0.0),
        (80.0, 1.5, 0.0),
        (12.0, 0.0, 4.0),
        (12.0, 1.5, 0.0),
    ] {
        let (point, mean) = both(sets);
        assert_eq!(point, mean, "{sets:?}");
    }
    let (point, mean) = both((12.0, 0.0, 0.0));
    assert_ne!(point, mean);
}
