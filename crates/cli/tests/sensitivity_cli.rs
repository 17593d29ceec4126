//! `ornithopter study claims --sensitivity`: the finite differences of the claims' margins,
//! recomputed from independent scorecards of the shifted designs.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{assert_exit, bin};
use serde_json::Value;

/// A coarser coupling step keeps the test short; every command below uses it.
const STEP: &str = "sim.step_s=0.0005";

/// The quick scorecard of the literature defaults with `sets`, as its JSON.
fn scorecard(dir: &std::path::Path, name: &str, sets: &[&str], extra: &[&str]) -> Value {
    let mut cmd = bin();
    cmd.args(["study", "claims", "--quick", "-q", "--set", STEP]);
    for s in sets {
        cmd.args(["--set", s]);
    }
    let o = cmd
        .args(extra)
        .arg("--out")
        .arg(dir.join(name))
        .output()
        .unwrap();
    assert_exit(&o, 0, name);
    let text = std::fs::read_to_string(dir.join(name).join("scorecard.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// One column of the table to recompute: its key, the `--set`s of its two shifted designs,
/// their values and the bound range.
struct Column {
    key: &'static str,
    sets: [&'static [&'static str]; 2],
    at: [f64; 2],
    range: f64,
}

/// Each claim's margin by id (`None` where undecided).
fn margins(card: &Value) -> Vec<(String, Option<f64>)> {
    card["scorecard"]["verdicts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| (v["id"].as_str().unwrap().to_string(), v["margin"].as_f64()))
        .collect()
}

/// The table's column of `key` must be, for every claim decided on both sides,
/// (margin(x+) − margin(x−)) / (x+ − x−) × (range / 10), with x± = round4(x0 ± range/20)
/// inside the bounds, from two scorecards run on their own. Two columns are checked:
/// - `aero.cd0` at the literature 0.02, range 0.008-0.05: x± = 0.0221 and 0.0179;
/// - `wing.inner_length_m` (the mid-hinge location) at 0.25, range 0.2-0.3: x± = 0.255 and
///   0.245 with the outer section 0.245 and 0.255 m, the half-span kept. Its column is not
///   blank: moving the split by 5 mm moves some claim's margin by more than 0.01 per tenth.
///
/// The table has the nine quasi-steady constants and the split (no lag at the defaults).
#[test]
fn sensitivity_columns_match_independent_scorecards() {
    let dir = std::env::temp_dir().join(format!("ornithopter-sens-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let card = scorecard(&dir, "table", &[], &["--sensitivity"]);
    let t = &card["sensitivity"];
    let keys: Vec<&str> = t["keys"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| k.as_str().unwrap())
        .collect();
    assert_eq!(keys.len(), 10, "{keys:?}");
    assert_eq!(keys[9], "wing.inner_length_m");
    let rows = t["rows"].as_array().unwrap();
    let cases = [
        Column {
            key: "aero.cd0",
            sets: [&["aero.cd0=0.0179"], &["aero.cd0=0.0221"]],
            at: [0.0179, 0.0221],
            range: 0.05 - 0.008,
        },
        Column {
            key: "wing.inner_length_m",
            sets: [
                &["wing.inner_length_m=0.245", "wing.outer_length_m=0.255"],
                &["wing.inner_length_m=0.255", "wing.outer_length_m=0.245"],
            ],
            at: [0.245, 0.255],
            range: 0.3 - 0.2,
        },
    ];
    for Column {
        key,
        sets,
        at: [xm, xp],
        range,
    } in cases
    {
        let col = keys.iter().position(|k| *k == key).unwrap();
        let m = margins(&scorecard(&dir, &format!("{key}-"), sets[0], &[]));
        let p = margins(&scorecard(&dir, &format!("{key}+"), sets[1], &[]));
        let (mut checked, mut largest) = (0, 0.0f64);
        for (row, ((id, mm), (_, mp))) in rows.iter().zip(m.iter().zip(&p)) {
            assert_eq!(row[0].as_str().unwrap(), id);
            let got = row[1][col].as_f64();
            let want = match (mm, mp) {
                (Some(a), Some(b)) => Some((b - a) / (xp - xm) * (0.1 * range)),
                _ => None,
            };
            match (got, want) {
                (Some(g), Some(w)) => {
                    assert!(
                        (g - w).abs() <= 1e-9 * w.abs().max(1.0),
                        "{key} {id}: {g} vs {w}"
                    );
                    largest = largest.max(w.abs());
                    checked += 1;
                }
                (None, None) => {}
                other => panic!("{key} {id}: {other:?}"),
            }
        }
        assert!(checked >= 30, "{key}: {checked} claims decided");
        if key == "wing.inner_length_m" {
            assert!(largest > 0.01, "the split moves no margin: {largest}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
