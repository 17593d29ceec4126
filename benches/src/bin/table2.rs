//! Speed of the full `ornithopter study table2` (Table 2's 7 ranges and the Fig. 22/23
//! studies, 11 points each, every point run to a steady cycle, figures drawn):
//!
//! ```text
//! cargo build --release -p ornithopter
//! cargo run --release -p ornithopter_benches --bin table2
//! ```
//!
//! Runs the release `ornithopter` binary next to this one from scratch (`--fresh`) in a
//! temporary directory and prints the points, the wall time of the whole command and the
//! points per second. Target: under 10 s on the 2-core reference machine.

use std::path::PathBuf;
use std::process::{Command, ExitCode};
use std::time::Instant;

/// Wall-time target of the full study, s.
const TARGET_S: f64 = 10.0;

fn main() -> ExitCode {
    let exe = std::env::current_exe()
        .ok()
        .and_then(|p| p.parent().map(|d| d.join("ornithopter")));
    let Some(exe) = exe.filter(|p| p.exists()) else {
        eprintln!("no ornithopter binary next to this one: cargo build --release -p ornithopter");
        return ExitCode::from(2);
    };
    let out: PathBuf =
        std::env::temp_dir().join(format!("ornithopter-table2-bench-{}", std::process::id()));
    let started = Instant::now();
    let status = Command::new(&exe)
        .args(["study", "table2", "--fresh", "--quiet", "--out"])
        .arg(&out)
        .output();
    let wall = started.elapsed().as_secs_f64();
    let output = match status {
        Ok(o) if o.status.success() => o,
        Ok(o) => {
            eprintln!(
                "study table2 failed: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            return ExitCode::from(1);
        }
        Err(e) => {
            eprintln!("cannot start {}: {e}", exe.display());
            return ExitCode::from(1);
        }
    };
    let stdout = String::from_utf8_lossy(&output.stdout);
    // The study's own line: "<N> points: ... run in <T> s (<R> points/s on <K> threads), <F> failed".
    let line = stdout
        .lines()
        .find(|l| l.contains("points/s"))
        .unwrap_or("");
    let points: f64 = line
        .split_whitespace()
        .next()
        .and_then(|n| n.parse().ok())
        .unwrap_or(f64::NAN);
    println!("study table2: {line}");
    println!(
        "whole command (runs, CSV, figures): {points} points in {wall:.2} s = {:.2} points/s; target < {TARGET_S} s: {}",
        points / wall,
        if wall < TARGET_S { "met" } else { "missed" }
    );
    let _ = std::fs::remove_dir_all(&out);
    ExitCode::SUCCESS
}
