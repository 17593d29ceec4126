//! The hinge efforts taken linear over each step (backward difference of the last two steps)
//! by the `voltage` and `speed` drives: the coupling to a time-varying load is second order
//! in h, where holding the effort of the step's start was first order.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::config;
use ornithopter_motor::Drivetrain;
use ornithopter_msgs::{HingeEffort, Side};

/// The crank angle after 0.2 s of the load Q(t) = (Q1 sin ωt, Q2 cos ωt), ω = 2π·12 rad/s
/// (the flapping's second harmonic), sampled at every step's start, at the step `h_ns`.
fn crank_angle_after(mode: &str, h_ns: i64) -> f64 {
    let cfg = config(&[&format!("drive.mode={mode}")]);
    let mut d = Drivetrain::new(Side::Left, &cfg).unwrap();
    let w = 2.0 * std::f64::consts::PI * 12.0;
    let steps = 200_000_000 / h_ns;
    for k in 0..steps {
        let t = (k * h_ns) as f64 * 1e-9;
        let q = HingeEffort {
            stamp_ns: k * h_ns,
            q_nm: [-0.4 * (w * t).sin(), 0.15 * (w * t).cos()],
        };
        d.advance(&q, h_ns).unwrap();
    }
    d.flow().lambda_rad
}

/// Against a run at 1/32 of the coarsest step, the crank angle's error falls about four
/// times per halving of h over 1, 0.5 and 0.25 ms (ratios 3 to 5), in the `voltage` and the
/// `speed` drive: second order. With the effort held over each step the impulse of every
/// step is off by ½h·Q̇h, the crank rate by O(h) and the ratio would be about 2. (The
/// drives' own schemes are of fourth and fifth order; the reference's coupling error is
/// 1/256 of the finest's.)
#[test]
fn a_varying_hinge_load_couples_at_second_order() {
    for mode in ["voltage", "speed"] {
        let reference = crank_angle_after(mode, 31_250);
        let errors: Vec<f64> = [1_000_000, 500_000, 250_000]
            .iter()
            .map(|&h| (crank_angle_after(mode, h) - reference).abs())
            .collect();
        for pair in errors.windows(2) {
            let ratio = pair[0] / pair[1];
            assert!((3.0..5.0).contains(&ratio), "{mode}: errors {errors:?}");
        }
    }
}
