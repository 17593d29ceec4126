//! `ornithopter study`: one named study end to end, and a bad study name.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{assert_exit, bin};

/// `--only fig15` runs Table 2's frequency range (11 points, 2:8:0.6) into its own resumable
/// sweep directory, copies its figure up and writes the summary with the timing line.
#[test]
fn one_study_writes_its_sweep_figure_and_summary() {
    let out = common::Scratch::new("study");
    let o = bin()
        .args([
            "study",
            "table2",
            "-q",
            "--set",
            "sim.step_s=0.001",
            "--only",
            "fig15",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_exit(&o, 0, "study");
    let csv = std::fs::read_to_string(out.join("fig15_frequency/sweep.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 12);
    assert!(
        lines[1].starts_with("2,") && lines[11].starts_with("8,"),
        "{csv}"
    );
    assert!(std::fs::read(out.join("fig15_frequency.png"))
        .unwrap()
        .starts_with(b"\x89PNG"));
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(
        summary.contains("Fig. 15") && summary.contains("points/s"),
        "{summary}"
    );
    assert!(!out.join("fig14_torsional_stiffness").exists());
}

#[test]
fn unknown_study_exits_2() {
    let o = bin()
        .args([
            "study",
            "table2",
            "--only",
            "fig99",
            "--out",
            "/nonexistent/x",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("fig15_frequency"));
}
