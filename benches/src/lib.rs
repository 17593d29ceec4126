//! Shared helpers of the benchmarks and studies.
#![warn(missing_docs)]

use ornithopter_config::{Config, Overrides};

/// The full model of the speed target: two wings with modal torsion, voltage drive, linkage
/// kinematics, free body.
pub fn full_model(extra: &[&str]) -> Result<Config, ornithopter_config::ConfigError> {
    let mut items = vec![
        "drive.mode=voltage",
        "kinematics.mode=linkage",
        "wing.torsion=modal",
        "body.mode=free",
    ];
    items.extend_from_slice(extra);
    Config::from_overrides(&Overrides::parse_all(&items)?)
}

/// The paper's nominal wind-tunnel case (the defaults) with extra overrides.
pub fn nominal(extra: &[&str]) -> Result<Config, ornithopter_config::ConfigError> {
    Config::from_overrides(&Overrides::parse_all(extra)?)
}

/// CPU time this thread has run, s, from `/proc/thread-self/schedstat` (Linux; ns
/// resolution). On a loaded machine the wall clock also counts the time other processes held
/// the core, so the benches report both. `None` where the file is missing.
pub fn thread_cpu_s() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}
