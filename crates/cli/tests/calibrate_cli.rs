//! `ornithopter calibrate --mid-hinge` and `--linkage`: short searches end to end. The written
//! profile moves the mid hinge inside its bounds and keeps the half-span (or moves the
//! mechanism's geometry and keeps the linkage kinematics), its path CSV names the extra
//! unknowns last, and an independent `ornithopter study claims` of the profile reproduces the
//! full-grid scorecard its header reports.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::path::{Path, PathBuf};

use common::{assert_exit, bin};

/// The value of `key:` in the profile's YAML text (the first line that names it).
fn yaml_value(text: &str, key: &str) -> f64 {
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with(&format!("{key}:")))
        .unwrap_or_else(|| panic!("no {key} in\n{text}"));
    let v = line.split_once(':').unwrap().1;
    v.split('#').next().unwrap().trim().parse().unwrap()
}

/// A short search: `calibrate` with `args` (the flag, `--set` and `--bound` items), four
/// members, six evaluations, one finalist, at a 0.5 ms step, in a directory of its own named
/// by `tag`. Returns the directory, the profile's path, its text and the path CSV's text.
fn short_search(tag: &str, args: &[&str]) -> (PathBuf, PathBuf, String, String) {
    let dir = std::env::temp_dir().join(format!("ornithopter-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (profile, path) = (dir.join("p.yaml"), dir.join("p.csv"));
    let o = bin()
        .args(["calibrate", "--population", "4", "--max-evals", "6"])
        .args(["--finalists", "1", "--threads", "2", "--seed", "5"])
        .args(["--set", "sim.step_s=0.0005"])
        .args(args)
        .arg("--out")
        .arg(&profile)
        .arg("--path-csv")
        .arg(&path)
        .output()
        .unwrap();
    assert_exit(&o, 0, &format!("calibrate {}", args.join(" ")));
    let text = std::fs::read_to_string(&profile).unwrap();
    let csv = std::fs::read_to_string(&path).unwrap();
    (dir, profile, text, csv)
}

/// The path CSV's header ends with `keys` and then `failed`, and every row's value in the
/// column `bounded` (named by its header) lies in `bound`; at least four rows.
fn assert_path(csv: &str, keys: &[&str], bounded: &str, bound: std::ops::RangeInclusive<f64>) {
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let n = head.len();
    assert_eq!(head[n - 1 - keys.len()..n - 1], keys[..], "{csv}");
    assert_eq!(head[n - 1], "failed");
    let col = head.iter().position(|h| *h == bounded).unwrap();
    let mut rows = 0;
    for l in lines {
        let v: f64 = l.split(',').nth(col).unwrap().parse().unwrap();
        assert!(bound.contains(&v), "{l}");
        rows += 1;
    }
    assert!(rows >= 4, "{csv}");
}

/// Six candidates on the quick grids (a Latin-hypercube start of four and one generation),
/// re-scored on the full grids; the best is written. The start moves the split (L1 = 0.27 m,
/// L2 = 0.23 m) and `--bound` keeps L1 in [0.26, 0.3] m, so no candidate has the default
/// 0.25 m. Checks:
/// - L1 ∈ [0.26, 0.3] m and L1 + L2 = 0.5 m (the start's half-span) to rounding: the profile
///   holds the outer length the search evaluated, not the default 0.25 m;
/// - the CSV header ends with `wing.inner_length_m,failed` and every row's L1 is in the bound;
/// - `study claims PROFILE` prints the header's "N of M claims pass" and distance (3 digits):
///   the profile is the config the search scored.
#[test]
fn mid_hinge_profile_keeps_the_half_span_and_its_scorecard() {
    let (dir, profile, text, csv) = short_search(
        "calibrate",
        &[
            "--mid-hinge",
            "--set",
            "wing.inner_length_m=0.27",
            "--set",
            "wing.outer_length_m=0.23",
            "--bound",
            "wing.inner_length_m=0.26:0.3",
        ],
    );
    let (l1, l2) = (
        yaml_value(&text, "inner_length_m"),
        yaml_value(&text, "outer_length_m"),
    );
    assert!((0.26..=0.3).contains(&l1), "{text}");
    assert!((l1 + l2 - 0.5).abs() < 1e-12, "{l1} + {l2}\n{text}");
    let l1_key = "wing.inner_length_m";
    assert_path(&csv, &[l1_key], l1_key, 0.26..=0.3);
    assert_scorecard_is_the_headers(&dir, &profile, &text);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `study claims PROFILE` prints the profile header's "N of M claims pass" and distance (3
/// digits): the profile is the config the search scored.
fn assert_scorecard_is_the_headers(dir: &Path, profile: &Path, text: &str) {
    let header = text
        .lines()
        .find(|l| l.starts_with("# Full-grid scorecard:"))
        .unwrap();
    let o = bin()
        .args(["study", "claims", "-q", "--out"])
        .arg(dir.join("card"))
        .arg(profile)
        .output()
        .unwrap();
    assert_exit(&o, 0, "study claims PROFILE");
    let stdout = String::from_utf8_lossy(&o.stdout);
    let line = stdout
        .lines()
        .find(|l| l.contains("claims pass"))
        .unwrap_or_else(|| panic!("no summary in\n{stdout}"));
    let count = line.split(" claims pass").next().unwrap().trim();
    let distance = line.rsplit(' ').next().unwrap();
    assert!(
        header.contains(&format!("{count} claims pass"))
            && header.contains(&format!("distance to the paper's numbers {distance}")),
        "profile: {header}\nstudy: {line}"
    );
}

/// The same with the mechanism's geometry: six candidates from a start that runs the
/// linkage with a shorter outer arm (l2 = 0.05 m against the built-in 0.074 m), `--bound`
/// keeping l2 in [0.04, 0.06] m. Checks:
/// - the profile keeps `kinematics.mode: linkage` (its scorecard was made with it) and holds
///   the five geometry keys, l2 inside the bound;
/// - the CSV header ends with the five keys in the order of docs/parameters.md, then
///   `failed`, and every row's l2 is in the bound;
/// - `study claims PROFILE` reproduces the header's scorecard, so the profile alone (without
///   the `--set kinematics.mode=linkage` of the search) is the config the search scored.
#[test]
fn linkage_profile_keeps_the_mechanism_and_its_scorecard() {
    let (dir, profile, text, csv) = short_search(
        "calibrate-lk",
        &[
            "--linkage",
            "--set",
            "kinematics.mode=linkage",
            "--set",
            "linkage.rocker_outer_m=0.05",
            "--bound",
            "linkage.rocker_outer_m=0.04:0.06",
        ],
    );
    assert!(
        text.lines()
            .any(|l| l.trim_start().starts_with("mode: linkage")),
        "{text}"
    );
    let l2 = yaml_value(&text, "rocker_outer_m");
    assert!((0.04..=0.06).contains(&l2), "{text}");
    let keys = [
        "linkage.ground_offset_e_m",
        "linkage.ground_offset_h_m",
        "linkage.rocker_inner_m",
        "linkage.rocker_outer_m",
        "linkage.rocker_outer_angle_deg",
    ];
    for k in keys {
        yaml_value(&text, k.rsplit('.').next().unwrap());
    }
    assert_path(&csv, &keys, keys[3], 0.04..=0.06);
    assert_scorecard_is_the_headers(&dir, &profile, &text);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--require` as hard constraints, on six candidates from the literature defaults (whose
/// nominal mean Fx is negative, so fig13_fx_positive can fail). Checks:
/// - every row of the path CSV carries J ≥ (claims + 1)·k exactly when it fails k required
///   claims (its `failed` column): J = (claims + 1)·k + (plain J, below claims + 1);
/// - the profile's header names the required claims and says which of them its full-grid
///   scorecard fails, as an independent `study claims PROFILE` finds;
/// - an id not in the catalogue is refused before any evaluation, naming it and the rule.
#[test]
fn required_claims_weigh_on_the_path_and_reach_the_header() {
    let required = ["fig13_fx_positive", "fig13_fz_zero"];
    let (dir, profile, text, csv) = short_search(
        "calibrate-req",
        &["--require", required[0], "--require", required[1]],
    );
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (j_col, total_col) = (1, 3);
    assert_eq!((head[j_col], head[total_col]), ("j", "total"));
    for l in lines {
        let cols: Vec<&str> = l.split(',').collect();
        let j: f64 = cols[j_col].parse().unwrap();
        let total: f64 = cols[total_col].parse().unwrap();
        let failed: Vec<&str> = cols[cols.len() - 1].split(' ').collect();
        let k = required.iter().filter(|id| failed.contains(id)).count() as f64;
        assert!(
            (j / (total + 1.0)).floor() == k,
            "J {j} with {k} required failed: {l}"
        );
    }
    let line = text
        .lines()
        .find(|l| l.starts_with("# Required: "))
        .unwrap_or_else(|| panic!("no Required line in\n{text}"));
    assert!(
        line.contains("fig13_fx_positive, fig13_fz_zero ("),
        "{line}"
    );
    let o = bin()
        .args(["study", "claims", "-q", "--out"])
        .arg(dir.join("card"))
        .arg(&profile)
        .output()
        .unwrap();
    assert_exit(&o, 0, "study claims PROFILE");
    let card = std::fs::read_to_string(dir.join("card").join("scorecard.txt")).unwrap();
    let fails = |id: &str| card.lines().any(|l| l.starts_with(&format!("fail {id} ")));
    let missed: Vec<&str> = required.iter().copied().filter(|id| fails(id)).collect();
    if missed.is_empty() {
        assert!(line.ends_with("(all pass)."), "{line}");
    } else {
        assert!(
            line.ends_with(&format!("(fails {}).", missed.join(", "))),
            "{line}"
        );
    }
    let o = bin()
        .args(["calibrate", "--require", "fig99_nope", "--max-evals", "1"])
        .arg("--out")
        .arg(dir.join("never.yaml"))
        .arg("--path-csv")
        .arg(dir.join("never.csv"))
        .output()
        .unwrap();
    assert_exit(&o, 2, "calibrate --require fig99_nope");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--require fig99_nope: not the id of a claim"),
        "{err}"
    );
    assert!(!dir.join("never.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
