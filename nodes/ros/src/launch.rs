//! Starts the node processes of the suite from one command (`suite_launcher`), as
//! `ros2 launch` would: every node gets the same ROS arguments (parameter files, `-p`
//! overrides), the sides their namespace. The launch ends when `/sim_clock` exits; the
//! other nodes then get a bounded time to exit on their own before they are killed.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// What to start.
#[derive(Debug, Clone, Default)]
pub struct LaunchSpec {
    /// Directory of the node binaries.
    pub bin_dir: PathBuf,
    /// ROS arguments for every node (after `--ros-args`), e.g. `--params-file F -p k:=v`.
    pub ros_args: Vec<String>,
    /// Options of `sim_clock_node` (before `--ros-args`), e.g. `--window 64`.
    pub clock_args: Vec<String>,
}

/// `(binary, namespace)` of every node, the sim clock last.
pub const PROCESSES: [(&str, Option<&str>); 7] = [
    ("motor_node", Some("/left")),
    ("motor_node", Some("/right")),
    ("wing_node", Some("/left")),
    ("wing_node", Some("/right")),
    ("body_node", None),
    ("aggregator_node", None),
    ("sim_clock_node", None),
];

fn spawn(spec: &LaunchSpec, bin: &str, ns: Option<&str>) -> std::io::Result<Child> {
    let mut cmd = Command::new(spec.bin_dir.join(bin));
    if bin == "sim_clock_node" {
        cmd.args(&spec.clock_args);
    }
    cmd.arg("--ros-args");
    if let Some(ns) = ns {
        cmd.args(["-r", &format!("__ns:={ns}")]);
    }
    cmd.args(&spec.ros_args).stdin(Stdio::null());
    cmd.spawn()
}

fn code(status: ExitStatus) -> i32 {
    status.code().unwrap_or(1)
}

/// Starts every node, waits for the sim clock, then for the rest (5 s at most, then kills
/// them). Returns the launch's exit status: the clock's, or 1 if it was 0 but a node failed.
pub fn launch(spec: &LaunchSpec) -> std::io::Result<i32> {
    let mut children: Vec<(String, Child)> = Vec::new();
    for (bin, ns) in PROCESSES {
        let label = match ns {
            Some(ns) => format!("{bin} {ns}"),
            None => bin.to_string(),
        };
        match spawn(spec, bin, ns) {
            Ok(c) => children.push((label, c)),
            Err(e) => {
                for (_, c) in &mut children {
                    let _ = c.kill();
                    let _ = c.wait();
                }
                return Err(std::io::Error::new(e.kind(), format!("{label}: {e}")));
            }
        }
    }
    let clock_index = children.len() - 1;
    let clock_status = children[clock_index].1.wait()?;
    let mut status = code(clock_status);
    let deadline = Instant::now() + Duration::from_secs(5);
    for (label, child) in children.iter_mut().take(clock_index) {
        let exit = loop {
            if let Some(s) = child.try_wait()? {
                break Some(s);
            }
            if Instant::now() >= deadline {
                break None;
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        match exit {
            Some(s) if s.success() => {}
            Some(s) => {
                eprintln!("suite_launcher: {label} exited with {s}");
                if status == 0 {
                    status = 1;
                }
            }
            None => {
                eprintln!("suite_launcher: {label} still running 5 s after the sim clock; killed");
                let _ = child.kill();
                let _ = child.wait();
                if status == 0 {
                    status = 1;
                }
            }
        }
    }
    Ok(status)
}

/// The directory of the running executable (where cargo puts the node binaries too).
pub fn own_bin_dir() -> PathBuf {
    std::env::current_exe()
        .ok()
        .and_then(|p| p.parent().map(Path::to_path_buf))
        .unwrap_or_else(|| PathBuf::from("."))
}
