//! The RIHS01 hashes of `ornithopter_msgs::type_hash` equal the ones ROS 2 Jazzy's own
//! generator (rosidl_generator_type_description 4.6.6, from the ros-jazzy-* wheels)
//! computed from the same `.msg` files: `type_hashes.txt`, written by
//! tests/docker/type_hashes.py and checked against a fresh generation in every CI run
//! (tests/integration/test_type_hashes.py).
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ornithopter_msgs::type_hash::TypeRegistry;

fn jazzy_hashes() -> Vec<(&'static str, &'static str)> {
    include_str!("type_hashes.txt")
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split_once(' ').unwrap_or((l, "")))
        .collect()
}

/// Every type of the suite (standard and ours) hashes to Jazzy's value: the JSON text,
/// the field type ids, the order of referenced types and the exclusion of constants and
/// default values all agree with rosidl, since one differing byte changes the SHA-256.
#[test]
fn every_hash_equals_jazzys() {
    let registry = TypeRegistry::suite().unwrap_or_else(|e| panic!("{e}"));
    let expected = jazzy_hashes();
    assert!(expected.len() >= 20, "fixture too short");
    for (type_name, hash) in &expected {
        let ours = registry.rihs01(type_name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(&ours, hash, "{type_name}");
    }
    let names: Vec<&str> = registry.names().collect();
    let fixture: Vec<&str> = expected.iter().map(|(t, _)| *t).collect();
    assert_eq!(names, fixture, "registry and fixture list different types");
}

/// Every `.msg` file of `msg/` is in the registry (a new message gets a hash).
#[test]
fn every_msg_file_is_registered() {
    let registry = TypeRegistry::suite().unwrap_or_else(|e| panic!("{e}"));
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("msg");
    let names: Vec<&str> = registry.names().collect();
    for entry in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{e}")) {
        let path = entry.unwrap_or_else(|e| panic!("{e}")).path();
        if path.extension().is_some_and(|e| e == "msg") {
            let stem = path
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or_default();
            let type_name = format!("ornithopter_msgs/msg/{stem}");
            assert!(
                names.contains(&type_name.as_str()),
                "{type_name} not registered"
            );
        }
    }
}
