//! Loading, overrides and the key-naming errors of the parameter file.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ornithopter_config::{Config, ConfigError, KinematicsMode, Overrides};

const SHIPPED: &str = include_str!("../../../config/ornithopter.yaml");

/// The shipped file states every default: it loads to exactly `Config::default()`.
#[test]
fn shipped_file_equals_documented_defaults() {
    let cfg = Config::from_yaml_str(SHIPPED, None, &Overrides::new()).expect("shipped config");
    assert_eq!(cfg, Config::default());
}

#[test]
fn overrides_apply_in_order_and_accept_ros_syntax() {
    let o = Overrides::parse_all(&[
        "kinematics.frequency_hz=4",
        "kinematics.mode:=linkage",
        "kinematics.frequency_hz=5.5",
    ])
    .expect("overrides");
    let cfg = Config::from_yaml_str(SHIPPED, None, &o).expect("config");
    assert_eq!(cfg.kinematics.frequency_hz, 5.5);
    assert_eq!(cfg.kinematics.mode, KinematicsMode::Linkage);
}

#[test]
fn unknown_key_is_named_with_its_path() {
    let o = Overrides::parse_all(&["wing.torsional_stifness_nm2=1"]).expect("parse");
    let err = Config::from_yaml_str(SHIPPED, None, &o).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("wing.torsional_stifness_nm2"), "{msg}");
}

#[test]
fn wrong_type_is_named() {
    let o = Overrides::parse_all(&["flight.speed_mps=fast"]).expect("parse");
    let err = Config::from_yaml_str(SHIPPED, None, &o).unwrap_err();
    assert_eq!(err.key(), Some("flight.speed_mps"), "{err}");
}

#[test]
fn out_of_range_values_name_key_value_and_rule() {
    for (set, key) in [
        (
            "wing.torsional_stiffness_nm2=-1",
            "wing.torsional_stiffness_nm2",
        ),
        ("wing.inner_chord_m=0", "wing.inner_chord_m"),
        ("sim.step_s=0.02", "sim.step_s"),
        ("aero.cd0=.nan", "aero.cd0"),
        ("flight.speed_mps=.inf", "flight.speed_mps"),
        (
            "aero.separation_lag_chords=-0.5",
            "aero.separation_lag_chords",
        ),
        (
            "aero.separation_lag_chords=25",
            "aero.separation_lag_chords",
        ),
    ] {
        let o = Overrides::parse_all(&[set]).expect("parse");
        let err = Config::from_yaml_str(SHIPPED, None, &o).unwrap_err();
        assert!(matches!(err, ConfigError::Invalid { .. }), "{set}: {err}");
        assert_eq!(err.key(), Some(key), "{set}: {err}");
    }
}

#[test]
fn node_specific_entry_overrides_wildcard() {
    let text = "/**:\n  ros__parameters:\n    drive:\n      voltage_v: 7.0\n/left/motor:\n  ros__parameters:\n    drive.voltage_v: 6.0\n";
    let left = Config::from_yaml_str(text, Some("/left/motor"), &Overrides::new()).expect("left");
    let right =
        Config::from_yaml_str(text, Some("/right/motor"), &Overrides::new()).expect("right");
    assert_eq!(left.drive.voltage_v, 6.0);
    assert_eq!(right.drive.voltage_v, 7.0);
}

#[test]
fn malformed_override_is_rejected() {
    for bad in ["novalue", "=3", "a..b=1", "a b=1"] {
        assert!(Overrides::parse_all(&[bad]).is_err(), "{bad}");
    }
}

/// `aero.stall_sampling` takes `point` and `step_mean`, alone or with a transition or a
/// lagged separation (the wing decides what the step mean acts on); anything else is a
/// schema error naming the key.
#[test]
fn stall_sampling_values() {
    use ornithopter_config::StallSampling;
    for (value, want) in [
        ("point", StallSampling::Point),
        ("step_mean", StallSampling::StepMean),
    ] {
        for extra in ["aero.stall_blend_deg=4", "aero.separation_lag_chords=1.5"] {
            let set = format!("aero.stall_sampling={value}");
            let o = Overrides::parse_all(&[set.as_str(), extra]).expect("parse");
            let cfg = Config::from_yaml_str(SHIPPED, None, &o).expect("loads");
            assert_eq!(cfg.aero.stall_sampling, want);
        }
    }
    let o = Overrides::parse_all(&["aero.stall_sampling=midpoint"]).expect("parse");
    let err = Config::from_yaml_str(SHIPPED, None, &o).unwrap_err();
    assert_eq!(err.key(), Some("aero.stall_sampling"), "{err}");
}

/// `linkage.crank_direction` takes `forward` (the default) and `reverse`; anything else is a
/// schema error naming the key.
#[test]
fn crank_direction_values() {
    use ornithopter_config::CrankDirection;
    let cfg = Config::from_yaml_str(SHIPPED, None, &Overrides::default()).expect("loads");
    assert_eq!(cfg.linkage.crank_direction, CrankDirection::Forward);
    for (value, want) in [
        ("forward", CrankDirection::Forward),
        ("reverse", CrankDirection::Reverse),
    ] {
        let set = format!("linkage.crank_direction={value}");
        let o = Overrides::parse_all(&[set.as_str()]).expect("parse");
        let cfg = Config::from_yaml_str(SHIPPED, None, &o).expect("loads");
        assert_eq!(cfg.linkage.crank_direction, want);
    }
    let o = Overrides::parse_all(&["linkage.crank_direction=backwards"]).expect("parse");
    let err = Config::from_yaml_str(SHIPPED, None, &o).unwrap_err();
    assert_eq!(err.key(), Some("linkage.crank_direction"), "{err}");
}
