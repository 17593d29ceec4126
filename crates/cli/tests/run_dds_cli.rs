//! `ornithopter run --transport dds`: every node its own DDS participant (threads of this
//! process, loopback), and the CSV and JSON equal the embedded run's byte for byte.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::Command;

fn run(dir: &Path, transport: &str) -> (Vec<u8>, Vec<u8>) {
    let csv = dir.join(format!("{transport}.csv"));
    let json = dir.join(format!("{transport}.json"));
    let out = Command::new(env!("CARGO_BIN_EXE_ornithopter"))
        .args(["run", "--quiet", "--duration", "0.05"])
        .args(["--set", "sim.step_s=0.0005", "--transport", transport])
        .arg("--csv")
        .arg(&csv)
        .arg("--json")
        .arg(&json)
        .env("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        .env("ROS_DOMAIN_ID", "63")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{transport}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    (std::fs::read(csv).unwrap(), std::fs::read(json).unwrap())
}

/// Determinism across transports: the node code is the engine's code in the engine's order
/// and every bond crosses DDS with its f64 bits unchanged, so 0.05 s / 0.5 ms = 100 steps
/// (101 rows after the header) give identical files.
#[test]
fn dds_transport_writes_the_embedded_csv_byte_for_byte() {
    let dir = std::env::temp_dir().join(format!("ornithopter-run-dds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv_mem, json_mem) = run(&dir, "memory");
    let (csv_dds, json_dds) = run(&dir, "dds");
    assert_eq!(csv_mem.iter().filter(|&&b| b == b'\n').count(), 102);
    assert!(csv_mem == csv_dds, "CSV differs between transports");
    assert!(json_mem == json_dds, "JSON differs between transports");
    let _ = std::fs::remove_dir_all(&dir);
}
