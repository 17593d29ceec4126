//! Helpers shared by the process tests of this crate (dds_suite.rs, faults.rs, hygiene.rs,
//! processes.rs): the children of a process from /proc, a child's stderr collected while it
//! runs, and in-process DDS suites run in a watched process of their own ([`in_own_process`]).
// Each test crate uses a part of this module.
#![allow(dead_code)]

use std::io::BufRead;
use std::process::ChildStderr;
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

/// `(pid, command name)` of the processes whose parent is `parent` (from /proc).
pub fn children_of(parent: u32) -> Vec<(u32, String)> {
    let mut out = Vec::new();
    let Ok(entries) = std::fs::read_dir("/proc") else {
        return out;
    };
    for entry in entries.flatten() {
        let Ok(pid) = entry.file_name().to_string_lossy().parse::<u32>() else {
            continue;
        };
        let Ok(stat) = std::fs::read_to_string(format!("/proc/{pid}/stat")) else {
            continue;
        };
        // pid (comm) state ppid ...: comm may hold blanks, so split at the last ')'.
        let Some((head, tail)) = stat.rsplit_once(')') else {
            continue;
        };
        let comm = head.split_once('(').map_or("", |(_, c)| c).to_string();
        let ppid = tail.split_whitespace().nth(1).and_then(|p| p.parse().ok());
        if ppid == Some(parent) {
            out.push((pid, comm));
        }
    }
    out
}

/// Collects `stderr` line by line into the returned text while the child runs; the thread
/// ends when the child closes it.
pub fn follow(stderr: ChildStderr) -> (Arc<Mutex<String>>, JoinHandle<()>) {
    let log = Arc::new(Mutex::new(String::new()));
    let reader = {
        let log = log.clone();
        std::thread::spawn(move || {
            for line in std::io::BufReader::new(stderr)
                .lines()
                .map_while(Result::ok)
            {
                if let Ok(mut l) = log.lock() {
                    l.push_str(&line);
                    l.push('\n');
                }
            }
        })
    };
    (log, reader)
}

/// The environment variable that makes a test binary the watched child of one of its tests.
const WATCHED_CHILD: &str = "ORNITHOPTER_TEST_WATCHED_CHILD";

/// Runs test `name` (its path in this test binary) in a process of its own: the test binary
/// again, only that test, with the DDS setup watchdog on. RustDDS's setup deadlock
/// (`nodes/ros/src/setup_watchdog.rs`) cannot be undone inside a process, and an in-process
/// suite creates eight participants at once; the child starts afresh as the node binaries
/// do. Returns true in the child (the caller runs the test body); in the parent it waits
/// for the child, fails with its output if it failed, and returns false.
pub fn in_own_process(name: &str) -> bool {
    if std::env::var(WATCHED_CHILD).is_ok_and(|v| v == name) {
        ornithopter_ros::setup_watchdog::restart_on_stall(name);
        return true;
    }
    let exe = std::env::current_exe().expect("the test binary's path");
    let out = std::process::Command::new(exe)
        .args([name, "--exact", "--nocapture", "--test-threads", "1"])
        .env(WATCHED_CHILD, name)
        .output()
        .expect("the test binary runs");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{name} in its own process:\n{text}");
    // The filter must have matched this test (a misspelt name would run nothing).
    assert!(text.contains("1 passed"), "{name} did not run:\n{text}");
    false
}
