//! Speed of the full `ornithopter study table2` (Table 2's 7 ranges and the Fig. 22/23
//! studies, 11 points each, every point run to a steady cycle, figures drawn):
//!
//! ```text
//! cargo build --release -p ornithopter
//! cargo run --release -p ornithopter_benches --bin table2
//! ```
//!
//! Runs the release `ornithopter` binary next to this one from scratch (`--fresh`) in a
//! temporary directory and prints the points, the wall time of the whole command, the points
//! per second and the CPU time the command used (user + system, all its threads: independent
//! of other load on the machine, unlike the wall time). Target: under 0.4 s wall on 2 idle
//! cores, so at most 0.8 s of CPU.

use std::path::PathBuf;
use std::process::{Command, ExitCode};
use std::time::Instant;

/// Wall-time target of the full study on 2 cores, s.
const TARGET_S: f64 = 0.4;
/// Cores of the target.
const CORES: f64 = 2.0;

/// CPU seconds (user + system) of this process's waited-for children, from
/// `/proc/self/stat` (fields 16 and 17, in clock ticks of 100 Hz on Linux); `None` elsewhere.
fn children_cpu_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name, which may hold spaces.
    let rest = stat.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    // rest starts at field 3 (state): field n is f[n - 3].
    let cutime: f64 = f.get(13)?.parse().ok()?;
    let cstime: f64 = f.get(14)?.parse().ok()?;
    Some((cutime + cstime) / 100.0)
}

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
    let cpu0 = children_cpu_s();
    let started = Instant::now();
    let status = Command::new(&exe)
        .args(["study", "table2", "--fresh", "--quiet", "--out"])
        .arg(&out)
        .output();
    let wall = started.elapsed().as_secs_f64();
    let cpu = match (cpu0, children_cpu_s()) {
        (Some(a), Some(b)) => b - a,
        _ => f64::NAN,
    };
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
        "whole command (runs, CSV, figures): {points} points in {wall:.2} s wall = {:.2} points/s; target < {TARGET_S} s: {}",
        points / wall,
        if wall < TARGET_S { "met" } else { "missed" }
    );
    println!(
        "CPU time of the command: {cpu:.2} s (user + system); at most {:.2} s of CPU fits the target on {CORES} cores: {}",
        TARGET_S * CORES,
        if cpu <= TARGET_S * CORES { "met" } else { "missed" }
    );
    let _ = std::fs::remove_dir_all(&out);
    ExitCode::SUCCESS
}
