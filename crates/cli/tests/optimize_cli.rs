//! `ornithopter optimize` end to end: bad specs exit 2; the optimum file is a parameter
//! file that `run` accepts and that holds the varied value inside its box.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{assert_exit, bin};

#[test]
fn bad_specs_exit_2() {
    for args in [
        &["--vary", "kinematics.frequency_hz=4:2"][..],
        &[
            "--vary",
            "kinematics.frequency_hz=2:4",
            "--require",
            "lift>=1",
        ][..],
        &["--vary", "kinematics.mode=0:1"][..],
        &["--vary", "nosuch.key=0:1"][..],
    ] {
        let o = bin()
            .args(["optimize", "--maximize", "thrust", "--out", "/dev/null"])
            .args(args)
            .output()
            .unwrap();
        assert_exit(&o, 2, &format!("{args:?}"));
    }
}

/// A few runs on one variable: the file reads back as a config with f in [2, 3] and the
/// other parameters at their defaults, and `ornithopter run FILE` accepts it.
#[test]
fn writes_a_loadable_optimum() {
    let path = common::Scratch::file("opt", "yaml");
    let o = bin()
        .args(["optimize", "--maximize", "thrust", "--max-evals", "5"])
        .args([
            "--set",
            "sim.step_s=0.001",
            "--vary",
            "kinematics.frequency_hz=2:3",
            "--out",
        ])
        .arg(&path)
        .output()
        .unwrap();
    assert_exit(&o, 0, "optimize");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.contains("/**:") && text.contains("ros__parameters:"),
        "{text}"
    );
    let cfg = ornithopter_config::Config::from_yaml_str(
        &text,
        None,
        &ornithopter_config::Overrides::new(),
    )
    .unwrap();
    let f = cfg.kinematics.frequency_hz;
    assert!((2.0..=3.0).contains(&f), "{f}");
    let defaults = ornithopter_config::Config::default();
    assert_eq!(cfg.wing, defaults.wing);
    assert_eq!(cfg.sim.step_s, 0.001);
    let o = bin()
        .arg("run")
        .arg(&path)
        .args(["-q", "--duration", "0.6"])
        .output()
        .unwrap();
    assert_exit(&o, 0, "run");
}
