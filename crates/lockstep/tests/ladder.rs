//! The error-controlled step (`ladder`): its arithmetic on exact synthetic data, and its answer
//! on a real case checked against a run it did not use.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ornithopter_config::{Config, Overrides};
use ornithopter_lockstep::ladder::{self, judge, LadderError, LadderSpec};

fn config(items: &[&str]) -> Config {
    Config::from_overrides(&Overrides::parse_all(items).expect("overrides")).expect("config")
}

/// Cycle means m(h) = L + C·h² (h in ms), three cycles with different L, every metric with
/// its own C, on the steps 2, 1, 0.5, 0.25 ms. Derivation of what `judge` must give: the
/// differences of the three finest are d1 = m(0.5) − m(1) = −¾C and d2 = m(0.25) − m(0.5) =
/// −(3/16)C, so d1/d2 = 4 and the order is 2; the limit m(¼) + (m(¼) − m(½))/(2² − 1) =
/// L + C/16 − C/16 = L exactly (to rounding). With C = 1.2e-3·|L_fx| for the forces, a step's
/// deviation is 1.2e-3·h²: 4.8e-3 at 2 ms and 1.2e-3 at 1 ms (both above 1e-3), 3e-4 at
/// 0.5 ms, 7.5e-5 at 0.25 ms, so the answer is 0.5 ms.
#[test]
fn richardson_recovers_an_exact_second_order_limit() {
    let limits = [
        [1.0, 0.0, 10.0, 2.0, 0.2],
        [1.1, 0.01, 10.5, 2.1, 0.21],
        [0.9, -0.01, 9.5, 1.9, 0.19],
    ];
    // Per metric: forces scaled by |L_fx|, the rest by themselves, all 1.2e-3 at 1 ms
    // relative; the powers and η with smaller constants.
    let coeff = |lim: &[f64; 5]| {
        [
            1.2e-3 * lim[0],
            0.6e-3 * lim[0],
            0.5e-3 * lim[2],
            0.9e-3 * lim[3],
            0.3e-3 * lim[4],
        ]
    };
    let runs: Vec<(f64, Vec<[f64; 5]>)> = [2e-3, 1e-3, 5e-4, 2.5e-4]
        .iter()
        .map(|&h| {
            let h_ms = h * 1e3;
            let cycles = limits
                .iter()
                .map(|lim| {
                    let c = coeff(lim);
                    std::array::from_fn(|i| lim[i] + c[i] * h_ms * h_ms)
                })
                .collect();
            (h, cycles)
        })
        .collect();
    let judged = judge(&runs, 1e-3).unwrap();
    for p in judged.order {
        assert!((p - 2.0).abs() < 1e-9, "order {p}");
    }
    for (i, l) in judged.limit_mean.iter().enumerate() {
        let want = limits.iter().map(|c| c[i]).sum::<f64>() / 3.0;
        assert!((l - want).abs() < 1e-13, "metric {i}: {l} vs {want}");
    }
    let worst: Vec<f64> = judged.rows.iter().map(|r| r.worst_all).collect();
    for (w, want) in worst.iter().zip([4.8e-3, 1.2e-3, 3e-4, 7.5e-5]) {
        assert!((w - want).abs() < 1e-12, "{worst:?}");
    }
    assert_eq!(judged.largest_within_s, Some(5e-4));
}

/// The answer is the coarsest step after which every finer step passes too: a coarse step
/// that happens to pass (a deviation that changes sign between steps, as a stall crossing's
/// can) does not count when a finer one fails. Rows 2 ms (passes), 1 ms (fails), 0.5 and
/// 0.25 ms (pass) → 0.5 ms. And where the differences do not shrink (noise at the finest
/// steps) the order is taken as 1, the cautious end.
#[test]
fn a_coarse_step_counts_only_if_every_finer_one_passes() {
    let row = |dev: f64| vec![[1.0 + dev, 0.0, 10.0 * (1.0 + dev), 2.0, 0.2]];
    // The last difference (+1e-6) has the other sign than the one before (−3.001e-3):
    // d1/d2 < 0, no shrinking difference, order 1, limit 1 + 1e-6.
    let runs = vec![
        (2e-3, row(5e-4)),
        (1e-3, row(3e-3)),
        (5e-4, row(-1e-6)),
        (2.5e-4, row(0.0)),
    ];
    let judged = judge(&runs, 1e-3).unwrap();
    assert_eq!(judged.order[0], 1.0);
    assert_eq!(judged.largest_within_s, Some(5e-4));
    assert!(matches!(
        judge(&runs[..2], 1e-3),
        Err(LadderError::TooFewSteps(2))
    ));
}

/// On the nominal case with smooth loads (the stall angle moved out of reach: the scheme's
/// own second order, docs/convergence.md), the ladder of 4, 2, 1, 0.5 ms observes order 2 in
/// mean Fx, and its answer holds against a reference it never ran: the cycle means at the
/// answer differ from those of a run at 1/16 of the answer step by at most the tolerance
/// plus the reference's own error, which for order 2 is 1/256 of the answer's (so 1.01 ×).
#[test]
fn the_answer_holds_against_an_independent_fine_run() {
    let cfg = config(&["aero.stall_angle_deg=60"]);
    let tolerance = 5e-4;
    let spec = LadderSpec {
        steps_s: vec![4e-3, 2e-3, 1e-3, 5e-4],
        tolerance,
        ..LadderSpec::for_case(&cfg)
    };
    let judged = ladder::measure(&cfg, &spec, &mut |h, e| panic!("{h}: {e}")).unwrap();
    assert!(
        (judged.order[0] - 2.0).abs() < 0.1,
        "order {:?}",
        judged.order
    );
    let h = judged
        .largest_within_s
        .expect("a step within the tolerance");
    assert!(
        h > 5e-4,
        "the answer {h} s is the finest step: no test of it"
    );
    let at = ladder::cycle_means(&cfg, h, &spec).unwrap();
    let reference = ladder::cycle_means(&cfg, h / 16.0, &spec).unwrap();
    for (a, r) in at.iter().zip(&reference) {
        for i in 0..5 {
            let scale = if i < 2 { r[0].abs() } else { r[i].abs() };
            let dev = (a[i] - r[i]).abs() / scale;
            assert!(dev <= 1.01 * tolerance, "metric {i}: {dev:.3e} at {h} s");
        }
    }
}
