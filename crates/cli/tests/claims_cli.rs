//! `ornithopter study claims --quick`: the reduced scorecard CI runs. Its structure, and two
//! of its verdicts recomputed independently from an `ornithopter sweep` of the same points.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{assert_exit, bin};

/// A coarser coupling step keeps the test short; the sweep below uses the same one, so both
/// commands build identical configs.
const STEP: &str = "sim.step_s=0.0005";

fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    // The reason column is empty for ok rows, so a plain split is enough here.
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (head, rows)
}

/// The scorecard lists every catalogue claim once with a verdict, and exits 0 although
/// claims fail (it reports, it does not judge). Two verdicts are then recomputed from an
/// independent `ornithopter sweep` over the quick frequency grid (2, 2.6, 3.2, 3.8, 4.4, 5.6,
/// 8 Hz):
/// - `fig15_power_rises`: margin = min over neighbours of (P_{i+1} − P_i) / 0.5 W, pass iff > 0;
/// - `fig15_eta_peak_4hz`: the arg-max i of η refined by the vertex of the parabola through
///   (x_{i−1}, y_{i−1}), (x_i, y_i), (x_{i+1}, y_{i+1}):
///   x* = x_i − ½ [(x_i−x_{i−1})²(y_i−y_{i+1}) − (x_i−x_{i+1})²(y_i−y_{i−1})] /
///   [(x_i−x_{i−1})(y_i−y_{i+1}) − (x_i−x_{i+1})(y_i−y_{i−1})], pass iff 3.2 < x* < 4.8.
///
/// The sweep's CSV holds the floats in round-trip form, so the values agree to rounding of
/// the arithmetic above.
#[test]
fn quick_scorecard_structure_and_independent_predicates() {
    let dir = std::env::temp_dir().join(format!("ornithopter-claims-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = bin()
        .args(["study", "claims", "--quick", "-q", "--set", STEP, "--out"])
        .arg(dir.join("card"))
        .arg("--compare")
        .arg(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../config/paper.yaml"
        ))
        .output()
        .unwrap();
    assert_exit(&o, 0, "study claims");
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("card").join("scorecard.json")).unwrap(),
    )
    .unwrap();
    let card = &json["scorecard"];
    let verdicts = card["verdicts"].as_array().unwrap();
    let catalogue = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../config/claims.yaml"
    ))
    .unwrap();
    let ids: Vec<&str> = catalogue
        .lines()
        .filter_map(|l| l.trim().strip_prefix("- id: "))
        .collect();
    assert_eq!(verdicts.len(), ids.len());
    for (v, id) in verdicts.iter().zip(&ids) {
        assert_eq!(v["id"].as_str(), Some(*id));
        for field in ["paper", "reading", "ours", "figure"] {
            assert!(!v[field].as_str().unwrap().is_empty(), "{id} {field}");
        }
        // pass ⇔ a decided, positive margin.
        let pass = v["pass"].as_bool().unwrap();
        assert_eq!(pass, v["margin"].as_f64().is_some_and(|m| m > 0.0), "{id}");
    }
    let passed = verdicts.iter().filter(|v| v["pass"] == true).count();
    assert_eq!(card["passed"].as_u64(), Some(passed as u64));
    assert_eq!(json["grid"], "quick");
    assert!(std::fs::read(dir.join("card/scorecard.png"))
        .unwrap()
        .starts_with(b"\x89PNG"));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("claims pass"), "{text}");
    // compare.md: a header, a rule, one row per claim in catalogue order whose first verdict
    // column is this run's verdict, and the totals row with this run's count first.
    let md = std::fs::read_to_string(dir.join("card").join("compare.md")).unwrap();
    let lines: Vec<&str> = md.lines().collect();
    assert_eq!(lines.len(), ids.len() + 3, "{md}");
    for (line, (v, id)) in lines[2..].iter().zip(verdicts.iter().zip(&ids)) {
        assert!(line.starts_with(&format!("| `{id}` |")), "{line}");
        // Cells split on unescaped pipes: | id | reading | ours | verdict | ours | verdict |
        let clean = line.replace("\\|", "¦");
        let cells: Vec<&str> = clean.split('|').collect();
        assert_eq!(cells.len(), 8, "{line}");
        let first = cells[4].trim();
        let pass = v["pass"].as_bool().unwrap();
        assert_eq!(first, if pass { "pass" } else { "**fail**" }, "{line}");
    }
    let total = lines[lines.len() - 1];
    assert!(
        total.starts_with(&format!("| **total** | | {passed} of {}, D = ", ids.len())),
        "{total}"
    );

    // The independent sweep.
    let o = bin()
        .args([
            "sweep",
            "-q",
            "--set",
            STEP,
            "--param",
            "kinematics.frequency_hz",
            "--values",
            "2,2.6,3.2,3.8,4.4,5.6,8",
            "--out",
        ])
        .arg(dir.join("f"))
        .output()
        .unwrap();
    assert_exit(&o, 0, "sweep");
    let (head, rows) = parse_csv(&std::fs::read_to_string(dir.join("f/sweep.csv")).unwrap());
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    let ok: Vec<&Vec<String>> = rows.iter().filter(|r| r[col("status")] == "ok").collect();
    let pts = |m: &str| -> Vec<(f64, f64)> {
        ok.iter()
            .map(|r| (r[0].parse().unwrap(), r[col(m)].parse().unwrap()))
            .collect()
    };
    let verdict = |id: &str| verdicts.iter().find(|v| v["id"] == id).unwrap();

    let p = pts("p_flap_w");
    assert!(p.len() >= 3);
    let worst = p
        .windows(2)
        .map(|w| w[1].1 - w[0].1)
        .fold(f64::INFINITY, f64::min);
    let v = verdict("fig15_power_rises");
    let m = v["margin"].as_f64().unwrap();
    assert!(
        (m - worst / 0.5).abs() <= 1e-12 * worst.abs().max(1.0),
        "{m} vs {}",
        worst / 0.5
    );
    assert_eq!(v["pass"].as_bool(), Some(worst > 0.0));

    let e = pts("efficiency");
    let i = (0..e.len()).fold(0, |b, i| if e[i].1 > e[b].1 { i } else { b });
    let x = if i == 0 || i + 1 == e.len() {
        e[i].0
    } else {
        let ((x0, y0), (x1, y1), (x2, y2)) = (e[i - 1], e[i], e[i + 1]);
        let num = (x1 - x0).powi(2) * (y1 - y2) - (x1 - x2).powi(2) * (y1 - y0);
        let den = (x1 - x0) * (y1 - y2) - (x1 - x2) * (y1 - y0);
        (x1 - 0.5 * num / den).clamp(x0, x2)
    };
    let v = verdict("fig15_eta_peak_4hz");
    let ours = v["value"].as_f64().unwrap();
    assert!((ours - x).abs() < 1e-9, "{ours} vs {x}");
    assert_eq!(v["pass"].as_bool(), Some(x > 3.2 && x < 4.8));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A catalogue that breaks a rule is bad input: exit status 2, naming the claim.
#[test]
fn broken_catalogue_exits_2() {
    let dir = std::env::temp_dir().join(format!("ornithopter-claims-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cat = dir.join("bad.yaml");
    std::fs::write(
        &cat,
        "studies:\n  - {name: nominal, kind: cycle}\nclaims:\n  - {id: lonely, figure: F, study: missing, paper: p, reading: r, predicate: {kind: value, metric: mean_fx_n, lo: 0, scale: 1}}\n",
    )
    .unwrap();
    let o = bin()
        .args(["study", "claims", "--catalogue"])
        .arg(&cat)
        .arg("--out")
        .arg(dir.join("out"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("lonely") && err.contains("no study"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
