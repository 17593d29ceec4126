//! `ornithopter step` and `ornithopter run --auto-step`: the measured step of a case, as the
//! command prints it, writes it and runs at it.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{assert_exit, bin, Scratch};

/// Smooth loads (no stall reachable): a case whose steps all converge at second order.
const SMOOTH: &str = "aero.stall_angle_deg=60";

/// The JSON's answer is what its own rows imply: the coarsest step from which every row on
/// (coarse to fine) has its worst deviation within the tolerance, recomputed here from the
/// rows; the printed line names the same step, and the ladder is the study's seven steps,
/// 2 ms halved to 31.25 µs.
#[test]
fn step_reports_the_coarsest_step_after_which_all_pass() {
    let json = Scratch::file("step", "json");
    let o = bin()
        .args(["step", "--set", SMOOTH, "--tolerance", "0.0005", "--json"])
        .arg(&json)
        .output()
        .unwrap();
    assert_exit(&o, 0, "step");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let rows = report["ladder"]["rows"].as_array().unwrap();
    let steps: Vec<f64> = rows.iter().map(|r| r["step_s"].as_f64().unwrap()).collect();
    assert_eq!(
        steps,
        [2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5, 3.125e-5]
    );
    let mut want = None;
    for r in rows {
        want = match r["worst_all"].as_f64().unwrap() <= 5e-4 {
            true => want.or(r["step_s"].as_f64()),
            false => None,
        };
    }
    let got = report["ladder"]["largest_within_s"].as_f64();
    assert_eq!(got, want);
    let h = got.expect("a smooth case has a step within 0.05 %");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains(&format!("largest step within 0.0005: sim.step_s={h} ")),
        "{stdout}"
    );
}

/// `run --auto-step` runs at the step it reports: the CSV's time column advances by exactly
/// that step (the rows are the step boundaries), and it is the step `ornithopter step`
/// finds at the default 0.1 %.
#[test]
fn auto_step_runs_at_the_measured_step() {
    let csv = Scratch::file("auto-step", "csv");
    let o = bin()
        .args([
            "run",
            "--auto-step",
            "--duration",
            "0.5",
            "--set",
            SMOOTH,
            "--csv",
        ])
        .arg(&csv)
        .output()
        .unwrap();
    assert_exit(&o, 0, "run --auto-step");
    let stderr = String::from_utf8_lossy(&o.stderr);
    let h: f64 = stderr
        .split("--auto-step: sim.step_s = ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no step reported: {stderr}"));
    let text = std::fs::read_to_string(&csv).unwrap();
    let times: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(times.len(), (0.5 / h).round() as usize + 1);
    for (k, t) in times.iter().enumerate() {
        assert!(
            (t - k as f64 * h).abs() < 1e-12,
            "row {k}: t = {t}, h = {h}"
        );
    }
    let step = bin().args(["step", "--set", SMOOTH]).output().unwrap();
    assert_exit(&step, 0, "step");
    assert!(String::from_utf8_lossy(&step.stdout).contains(&format!("sim.step_s={h} ")));
}

/// A tolerance outside (0, 1) is bad input: exit status 2, the option and its rule named.
#[test]
fn a_tolerance_outside_zero_to_one_is_refused() {
    for bad in ["0", "1", "-0.01", "NaN"] {
        let o = bin()
            .args(["step", &format!("--tolerance={bad}")])
            .output()
            .unwrap();
        assert_exit(&o, 2, bad);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(stderr.contains(&format!("--tolerance {bad}")), "{stderr}");
        assert!(stderr.contains("above 0 and below 1"), "{stderr}");
    }
}
