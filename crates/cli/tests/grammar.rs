//! The sweep grammar (`--param KEY --values A:B:STEP | v1,v2,...`), tested through the library.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ornithopter::sweep::grammar::{
    axes, check_size, parse_values, point, GrammarError, SANE_POINTS,
};

fn s(items: &[&str]) -> Vec<String> {
    items.iter().map(|x| x.to_string()).collect()
}

/// 2:8:0.6 has (8 − 2)/0.6 + 1 = 11 values, the exact decimals 2, 2.6, ..., 8.
#[test]
fn range_expands_to_exact_decimals() {
    let e = parse_values("2:8:0.6").unwrap();
    assert_eq!(
        e.values,
        s(&["2", "2.6", "3.2", "3.8", "4.4", "5", "5.6", "6.2", "6.8", "7.4", "8"])
    );
    assert!(e.reaches_end);
    // Negative and scientific forms; the step does not divide the range: last value 0.9 < 1.
    assert_eq!(parse_values("-1:1:1").unwrap().values, s(&["-1", "0", "1"]));
    assert_eq!(parse_values("0:5e-2:1e-2").unwrap().values.len(), 6);
    let e = parse_values("0:1:0.3").unwrap();
    assert_eq!(e.values, s(&["0", "0.3", "0.6", "0.9"]));
    assert!(!e.reaches_end);
}

#[test]
fn list_keeps_order_and_words() {
    assert_eq!(parse_values("6, 2,4").unwrap().values, s(&["6", "2", "4"]));
    assert_eq!(
        parse_values("rigid,modal").unwrap().values,
        s(&["rigid", "modal"])
    );
}

/// Each bad spec is refused with a reason naming the fault.
#[test]
fn bad_specs_are_refused_with_the_reason() {
    let cases = [
        ("", "empty"),
        ("8:2:1", "reversed"),
        ("2:8:0", "zero"),
        ("2:8:-1", "positive"),
        ("2:2:1", "empty"),
        ("2:8", "A:B:STEP"),
        ("2:x:1", "not a decimal"),
        ("1,,2", "empty value"),
        ("1,1.0", "twice"),
        ("0:1:2", "larger"),
    ];
    for (spec, why) in cases {
        match parse_values(spec) {
            Err(GrammarError(msg)) => assert!(msg.contains(why), "`{spec}`: {msg}"),
            Ok(e) => panic!("`{spec}` accepted as {:?}", e.values),
        }
    }
}

#[test]
fn params_pair_with_values() {
    let a = axes(&s(&["a.x", "b.y"]), &s(&["1,2", "0:1:0.5"])).unwrap();
    assert_eq!(a[1].values, s(&["0", "0.5", "1"]));
    assert!(axes(&s(&["a.x"]), &s(&["1", "2"])).is_err());
    assert!(axes(&s(&["a.x", "a.x"]), &s(&["1", "2"])).is_err());
    assert!(axes(&s(&[]), &s(&[])).is_err());
    assert!(axes(&s(&["a.x=1"]), &s(&["1"])).is_err());
}

/// Row-major grid: the last axis varies fastest; 2 × 3 points.
#[test]
fn grid_points_are_row_major() {
    let a = axes(&s(&["a", "b"]), &s(&["1,2", "x,y,z"])).unwrap();
    assert_eq!(check_size(&a, false), Ok(6));
    let all: Vec<Vec<(&str, &str)>> = (0..6).map(|i| point(&a, i)).collect();
    assert_eq!(all[0], vec![("a", "1"), ("b", "x")]);
    assert_eq!(all[2], vec![("a", "1"), ("b", "z")]);
    assert_eq!(all[3], vec![("a", "2"), ("b", "x")]);
    assert_eq!(all[5], vec![("a", "2"), ("b", "z")]);
}

/// More than SANE_POINTS needs --force: 0:3000:1 has 3001 values.
#[test]
fn too_many_points_need_force() {
    let a = axes(&s(&["a"]), &s(&["0:3000:1"])).unwrap();
    assert!(a[0].values.len() > SANE_POINTS);
    let e = check_size(&a, false).unwrap_err();
    assert!(e.0.contains("--force"), "{}", e.0);
    assert_eq!(check_size(&a, true), Ok(3001));
}
