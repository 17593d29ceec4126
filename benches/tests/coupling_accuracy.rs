//! The exchange-step coupling against the per-step exchange (`docs/coupling.md`).
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ornithopter_benches::coupling::{cases, config, errors, run, QUANTITIES};
use ornithopter_config::{Config, Coupling, Overrides};
use ornithopter_lockstep::{run_embedded, Control};
use ornithopter_msgs::StepFrame;

const H_S: f64 = 0.125e-3;

/// Accuracy requirement at the default steps and scheme (H automatic = 2 ms at the default
/// h = 0.5 ms, `correct`, order 2): for the nominal case, voltage drive + linkage + modal
/// torsion, the free body and the full model (all of them), every cycle mean (Fx, Fz, My, P_flap, P_elec, η) of cycles
/// 7-12 stays within 1e-3 of its cycle rms (η: of |η|) of the per-step exchange at the same h,
/// and the drivetrain energy audit closes to 1e-6.
///
/// Why it can fail: the predictor-corrector error is that of the wings seeing predicted
/// flows, δγ̇ ≈ (h²/Jeff)·Σ δQ over the window with δQ the extrapolation error of the
/// efforts (O(H³) for order 2); an error in the scheme (e.g. the correction pass using the
/// predicted efforts, or the windows overlapping) shows up at 1e-3-1e-2 (see the
/// `extrapolate` rows of the table in docs/coupling.md).
#[test]
fn default_exchange_step_keeps_cycle_means_within_a_thousandth() {
    let defaults = Config::default();
    assert_eq!(defaults.sim.coupling, Coupling::Correct);
    let (h, m) = (defaults.sim.step_s, defaults.sim.steps_per_exchange());
    assert_eq!((h, m), (0.5e-3, 4), "the default H is 2 ms at h = 0.5 ms");
    for (name, sets) in cases() {
        let reference = run(&config(&sets, h, 1, Coupling::Correct, 2).unwrap()).unwrap();
        let got = run(&config(&sets, h, m, Coupling::Correct, 2).unwrap()).unwrap();
        let e = errors(&reference, &got);
        for (q, err) in QUANTITIES.iter().zip(e) {
            assert!(err < 1e-3, "{name}: {q} off by {err:.2e} of its rms");
        }
        assert!(
            got.audit_residual < 1e-6,
            "{name}: audit {}",
            got.audit_residual
        );
        assert!(
            got.coupling_energy.abs() < 1e-6,
            "{name}: coupling energy {}",
            got.coupling_energy
        );
    }
}

fn frames(sets: &[&str], m: u64, coupling: Coupling) -> Vec<StepFrame> {
    let mut cfg = config(sets, H_S, m, coupling, 2).unwrap();
    cfg.sim.duration_s = 0.3;
    let mut out = Vec::new();
    run_embedded(&cfg, &mut |f| {
        out.push(*f);
        Control::Continue
    })
    .unwrap();
    out
}

/// Exactness where the flows do not depend on the efforts: with the `ideal` drive and the
/// fixed body the mechanisms' and the body's flows are functions of time alone, so the
/// predicted flows are the flows, and `correct` integrates each node with the same inputs in
/// the same order as the per-step exchange: every frame is bit for bit the same for any M,
/// including a window that does not divide the run (M = 7 with 2401 frames). With the
/// voltage drive the flows do depend on the efforts, so the frames differ (which this test
/// also checks, so the comparison can fail).
#[test]
fn correct_is_bit_exact_where_flows_do_not_depend_on_efforts() {
    let reference = frames(&[], 1, Coupling::Correct);
    assert_eq!(reference.len(), 2401);
    for m in [2, 7, 16, 64] {
        assert!(frames(&[], m, Coupling::Correct) == reference, "M = {m}");
    }
    let voltage = ["drive.mode=voltage"];
    assert!(frames(&voltage, 16, Coupling::Correct) != frames(&voltage, 1, Coupling::Correct));
}

/// The coupling energy is the hinge-bond work the wings' efforts did along the flows the
/// wings were given, less the work the mechanisms did. With the per-step exchange both are
/// −Σ Q_k·Δγ_k of the same samples (the mechanism integrates −Q_k·γ̇ over the step with Q_k
/// held, which is −Q_k·Δγ_k to the integrator's tolerance), so it vanishes to ≈ 1e-12 of the
/// energy in; with `extrapolate` the mechanism works against the extrapolated efforts and the
/// term is of the order of the extrapolation error (> 1e-5 at H = 2 ms).
#[test]
fn coupling_energy_vanishes_for_the_per_step_exchange_and_not_for_extrapolation() {
    let sets = ["drive.mode=voltage", "kinematics.mode=linkage"];
    let per_step = run(&config(&sets, H_S, 1, Coupling::Correct, 2).unwrap()).unwrap();
    assert!(
        per_step.coupling_energy.abs() < 1e-10,
        "{}",
        per_step.coupling_energy
    );
    let loose = run(&config(&sets, H_S, 16, Coupling::Extrapolate, 0).unwrap()).unwrap();
    assert!(
        loose.coupling_energy.abs() > 1e-5,
        "{}",
        loose.coupling_energy
    );
    assert!(loose.audit_residual < 1e-6);
}

/// A bad exchange step is refused naming the key and the rule.
#[test]
fn exchange_step_must_be_a_multiple_of_the_step() {
    for (v, rule) in [
        ("0.0003", "integer multiple"),
        ("0.0001", "integer multiple"),
        ("1.0", "at most 256"),
    ] {
        let err = Config::from_overrides(
            &Overrides::parse_all(&[&format!("sim.exchange_step_s={v}")]).unwrap(),
        )
        .unwrap_err()
        .to_string();
        assert!(
            err.contains("sim.exchange_step_s") && err.contains(rule),
            "{err}"
        );
    }
}
