//! The wing wrench taken linear over each step (backward difference of the last two steps):
//! exact for a wrench linear in time, second order for a curved one, where holding it was
//! first order; kept across a checkpoint.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{body_at, vacuum, wrenches};

/// Body x velocity after `t_end` s of a force along body x given by `force(t)` (split between
/// the wings), sampled at each step's start, on a vacuum body at rest (no rotation, so body
/// x stays world x).
fn velocity_after(force: impl Fn(f64) -> f64, h_ns: i64, t_end: f64) -> f64 {
    let cfg = vacuum(&["body.mass_kg=0.5"]);
    let mut body = body_at(&cfg, [0.0; 3], [0.0; 3], [0.0, 0.0, 0.0, 1.0], [0.0; 3]);
    let steps = (t_end * 1e9 / h_ns as f64).round() as i64;
    for k in 0..steps {
        let f = 0.5 * force(k as f64 * h_ns as f64 * 1e-9);
        body.advance(
            &wrenches([f, 0.0, 0.0], [0.0; 3], [f, 0.0, 0.0], [0.0; 3]),
            h_ns,
        )
        .unwrap();
    }
    body.odometry().velocity_mps[0]
}

/// F(t) = a + b·t from rest gives m·V(t) = a·t + b·t²/2. From the second step on the
/// backward difference is b exactly and RK4 integrates a force linear in τ without error;
/// the first step holds F(0) = a, which leaves b·h²/2 of impulse behind for good. So
/// m·V(T) = a·T + b·T²/2 − b·h²/2 to rounding, where the hold of every step would lose
/// b·h·T/2 (first order). a = 0.3 N, b = 2 N/s, m = 0.5 kg, h = 0.5 ms, T = 1 s: the hold's
/// loss would be 5e-4 N·s, the first step's is 2.5e-7 N·s, the rounding about 1e-15.
#[test]
fn a_wrench_linear_in_time_is_integrated_exactly() {
    let (a, b, m, h, t) = (0.3, 2.0, 0.5, 5e-4, 1.0);
    let v = velocity_after(|s| a + b * s, 500_000, t);
    let want = (a * t + 0.5 * b * t * t - 0.5 * b * h * h) / m;
    assert!(
        (v - want).abs() < 1e-12,
        "v {v}, want {want}, off by {}",
        v - want
    );
}

/// F(t) = sin(ω t) from rest, m·V(T) = (1 − cos ωT)/ω. The linear extrapolation over each
/// step errs by O(h²·F''), so the error of V(T) is second order: halving h divides it by
/// about 4 (3.5 to 4.5 over 2, 1, 0.5 ms at ω = 2π·6 rad/s, T = 1 s); a hold would divide
/// it by 2.
#[test]
fn a_curved_wrench_converges_at_second_order() {
    let (w, t, m) = (2.0 * std::f64::consts::PI * 6.0, 1.0, 0.5);
    let exact = (1.0 - (w * t).cos()) / w / m;
    let errors: Vec<f64> = [2_000_000, 1_000_000, 500_000]
        .iter()
        .map(|&h| (velocity_after(|s| (w * s).sin(), h, t) - exact).abs())
        .collect();
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((3.5..4.5).contains(&ratio), "errors {errors:?}");
    }
}

/// The backward difference's earlier point is part of the state: a body saved after some
/// steps of a varying wrench and restored into a fresh body continues to the same bits as
/// the original (a restart that lost it would hold the first step after it).
#[test]
fn the_earlier_wrench_survives_a_checkpoint() {
    let cfg = vacuum(&[]);
    let start = |cfg| {
        body_at(
            cfg,
            [1.0, 0.0, 0.0],
            [0.0, 0.2, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [0.0; 3],
        )
    };
    let load = |k: i64| {
        let s = k as f64 * 1e-3;
        wrenches(
            [s, 0.1, -s],
            [0.0, s * s, 0.0],
            [s, -0.1, -s],
            [0.0, s * s, 0.0],
        )
    };
    let mut a = start(&cfg);
    for k in 0..10 {
        a.advance(&load(k), 500_000).unwrap();
    }
    let saved = a.save_state();
    let mut b = start(&cfg);
    b.restore_state(&saved);
    for k in 10..20 {
        a.advance(&load(k), 500_000).unwrap();
        b.advance(&load(k), 500_000).unwrap();
    }
    assert_eq!(a.save_state(), b.save_state());
    assert!(saved.last_wing.is_some());
}
