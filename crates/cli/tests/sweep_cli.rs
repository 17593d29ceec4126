//! `ornithopter sweep` end to end: bad input, failed points, resume, equality with `run`.
//!
//! Points use f = 2 Hz and h = 1 ms (short runs); the physics is the default model.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::path::Path;
use std::process::{Command, Output};

use ornithopter::sweep::columns;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ornithopter"))
}

fn scratch(name: &str) -> common::Scratch {
    common::Scratch::new(&format!("sweep-{name}"))
}

fn sweep(out: &Path, extra: &[&str]) -> Output {
    let mut c = bin();
    c.args(["sweep", "-q", "--set", "sim.step_s=0.001", "--out"])
        .arg(out)
        .args(extra);
    c.output().unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Rows of sweep.csv as field lists (no quoted fields in these tests' rows but the reason,
/// which has no commas here), header first.
fn rows(out: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(out.join("sweep.csv"))
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

fn cell<'a>(rows: &'a [Vec<String>], row: usize, name: &str) -> &'a str {
    let c = rows[0].iter().position(|h| h == name).unwrap();
    &rows[row][c]
}

/// Each bad input exits with status 2, says why, and runs nothing.
#[test]
fn bad_input_exits_2_with_the_reason() {
    let cases: [(&[&str], &str); 6] = [
        (
            &["--param", "kinematics.frequency_hzz", "--values", "2,3"],
            "frequency_hzz",
        ),
        (
            &["--param", "kinematics.frequency_hz", "--values", "8:2:1"],
            "reversed",
        ),
        (
            &["--param", "kinematics.frequency_hz", "--values", "2:8:0"],
            "step is zero",
        ),
        (
            &["--param", "kinematics.frequency_hz", "--values", ""],
            "empty",
        ),
        (
            &[
                "--param",
                "kinematics.frequency_hz",
                "--values",
                "2:8:0.001",
            ],
            "--force",
        ),
        (
            &["--param", "kinematics.frequency_hz", "--values", "0,2"],
            "kinematics.frequency_hz",
        ),
    ];
    for (args, why) in cases {
        let out = scratch("bad");
        let o = sweep(&out, args);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(why), "{args:?}: stderr `{err}` lacks `{why}`");
        assert!(!out.join("sweep.csv").exists(), "{args:?} ran anyway");
    }
}

/// A point capped at 2 cycles cannot be steady (cycle 0 has no predecessor, cycle 1 still
/// carries the start from rest): it is a failed row with the reason, and the next point
/// (40 cycles) still runs and is ok. Exit status 0.
#[test]
fn a_failed_point_is_a_row_and_the_sweep_goes_on() {
    let out = scratch("failed");
    let o = sweep(
        &out,
        &[
            "--set",
            "kinematics.frequency_hz=2",
            "--param",
            "sim.max_cycles",
            "--values",
            "2,40",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let r = rows(&out);
    assert_eq!(r.len(), 3);
    assert_eq!(cell(&r, 1, "sim.max_cycles"), "2");
    assert_eq!(cell(&r, 1, "status"), "failed");
    assert!(
        cell(&r, 1, "reason").contains("no steady cycle within 2 cycles"),
        "{:?}",
        r[1]
    );
    assert_eq!(cell(&r, 2, "status"), "ok", "{:?}", r[2]);
    assert_eq!(cell(&r, 2, "reason"), "");
    assert!(text(&o.stdout).contains("1 failed"));
}

/// A rerun with the same --out skips finished points: a planted value in a finished row
/// survives, only the new point runs; another base config is refused; --fresh recomputes.
#[test]
fn rerun_resumes_finished_points() {
    let out = scratch("resume");
    let f = ["--param", "kinematics.frequency_hz", "--values"];
    let o = sweep(&out, &[&f[..], &["2,2.5"]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let path = out.join("sweep.csv");
    let original = std::fs::read_to_string(&path).unwrap();
    let first = rows(&out);
    let planted = original.replacen(cell(&first, 1, "efficiency"), "12345", 1);
    std::fs::write(&path, &planted).unwrap();

    let o = sweep(&out, &[&f[..], &["2,2.5,3"]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("3 points: 2 resumed, 1 run"),
        "{}",
        text(&o.stdout)
    );
    let r = rows(&out);
    assert_eq!(r.len(), 4);
    assert_eq!(cell(&r, 1, "efficiency"), "12345");
    assert_eq!(r[2], first[2]);
    assert_eq!(cell(&r, 3, "kinematics.frequency_hz"), "3");

    let o = sweep(
        &out,
        &[&f[..], &["2,2.5"], &["--set", "flight.speed_mps=7"]].concat(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("another base config"),
        "{}",
        text(&o.stderr)
    );

    let o = sweep(&out, &[&f[..], &["2,2.5"], &["--fresh"]].concat());
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(std::fs::read_to_string(&path).unwrap(), original);
}

/// A sweep point's steady cycle equals, bit for bit, the cycle of the same index of
/// `ornithopter run --set KEY=VALUE` run past that cycle's end (same config, same engine,
/// same aggregator; floats are written in shortest round-trip form).
#[test]
fn a_sweep_point_equals_the_same_run_bit_for_bit() {
    let out = scratch("bits");
    let o = sweep(
        &out,
        &["--param", "kinematics.frequency_hz", "--values", "2.2"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let r = rows(&out);
    assert_eq!(cell(&r, 1, "status"), "ok", "{:?}", r[1]);
    let t_end: f64 = cell(&r, 1, "t_end_s").parse().unwrap();
    let index: usize = cell(&r, 1, "cycle").parse().unwrap();
    let json = out.join("run.json");
    let o = bin()
        .args([
            "run",
            "-q",
            "--set",
            "sim.step_s=0.001",
            "--set",
            "kinematics.frequency_hz=2.2",
        ])
        .args(["--duration", &format!("{}", t_end + 0.01), "--json"])
        .arg(&json)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let cycle = &report["cycles"][index];
    assert_eq!(cycle["steady"], serde_json::Value::Bool(true));
    // Every metric column but the cycle index, which picked the cycle above.
    for &name in columns::METRICS.iter().filter(|&&m| m != "cycle") {
        let swept: f64 = cell(&r, 1, name).parse().unwrap();
        let ran = cycle[name].as_f64().unwrap();
        assert_eq!(
            swept.to_bits(),
            ran.to_bits(),
            "{name}: sweep {swept} vs run {ran}"
        );
    }
}

/// The points are independent: one thread or two give the same file, byte for byte.
#[test]
fn results_do_not_depend_on_the_thread_count() {
    let mut files = Vec::new();
    for threads in ["1", "2"] {
        let out = scratch(&format!("threads{threads}"));
        let o = bin()
            .env("RAYON_NUM_THREADS", threads)
            .args(["sweep", "-q", "--set", "sim.step_s=0.001", "--out"])
            .arg(&out)
            .args([
                "--param",
                "kinematics.frequency_hz",
                "--values",
                "2,2.4,2.8",
            ])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
        files.push(std::fs::read_to_string(out.join("sweep.csv")).unwrap());
    }
    assert_eq!(files[0], files[1]);
}

/// One key draws `<key>.png`; two keys draw each key's panels and the efficiency heat map
/// (all PNG files: they start with the PNG signature).
#[test]
fn figures_are_written() {
    let out = scratch("figures");
    let o = sweep(
        &out,
        &[
            "--param",
            "kinematics.frequency_hz",
            "--values",
            "2,2.5",
            "--param",
            "wing.torsion",
            "--values",
            "rigid,modal",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    for f in [
        "kinematics.frequency_hz.png",
        "wing.torsion.png",
        "efficiency_map.png",
    ] {
        let bytes = std::fs::read(out.join(f)).unwrap_or_default();
        assert!(bytes.starts_with(b"\x89PNG"), "{f} is not a PNG");
    }
    assert_eq!(rows(&out).len(), 5);
}
