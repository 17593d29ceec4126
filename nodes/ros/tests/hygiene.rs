//! `suite_launcher`'s process hygiene: a stop signal stops every node within 5 s, nodes die
//! with a launcher killed by SIGKILL, and a second suite on a domain that already has the
//! suite's nodes is refused naming them. Every process discovers over loopback only
//! (`ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`), each test on its own `ROS_DOMAIN_ID`.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::children_of;

use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn params_file() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../config/ornithopter.yaml")
}

/// The checkpoint directory of the suite on `domain` (the launcher removes its run's
/// directory, unless it is killed: each test removes this one).
fn checkpoint_dir(domain: &str) -> PathBuf {
    std::env::temp_dir().join(format!("orn-hygiene-{domain}-{}", std::process::id()))
}

/// A launcher running a long, paced run (60 s of sim time at real time) on `domain`.
fn start_launcher(domain: &str) -> Child {
    Command::new(env!("CARGO_BIN_EXE_suite_launcher"))
        .arg("--ros-args")
        .arg("--params-file")
        .arg(params_file())
        .args([
            "-p",
            "sim.duration_s:=60.0",
            "-p",
            "sim.realtime_factor:=1.0",
        ])
        .args(["-p", "sim.step_s:=0.001"])
        .env("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        .env("ROS_DOMAIN_ID", domain)
        .env("ORNITHOPTER_CHECKPOINT_DIR", checkpoint_dir(domain))
        .env("RUST_LOG", "warn,rustdds=off")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Whether `pid` still runs the program `comm` (a zombie or a reused pid does not count).
fn alive(pid: u32, comm: &str) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Ok(stat) => {
            let Some((head, tail)) = stat.rsplit_once(')') else {
                return false;
            };
            let same = head.split_once('(').is_some_and(|(_, c)| c == comm);
            let state = tail.split_whitespace().next().unwrap_or("Z");
            same && state != "Z" && state != "X"
        }
        Err(_) => false,
    }
}

/// Waits (bounded) until the launcher has started its seven node processes.
fn wait_for_nodes(launcher: &Child) -> Vec<(u32, String)> {
    let t0 = Instant::now();
    loop {
        let kids = children_of(launcher.id());
        if kids.len() == 7 {
            return kids;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(10),
            "launcher started {} of 7 nodes: {kids:?}",
            kids.len()
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Waits up to `limit` for every `(pid, comm)` to be gone; returns the survivors.
fn survivors(kids: &[(u32, String)], limit: Duration) -> Vec<(u32, String)> {
    let t0 = Instant::now();
    loop {
        let left: Vec<_> = kids.iter().filter(|(p, c)| alive(*p, c)).cloned().collect();
        if left.is_empty() || t0.elapsed() >= limit {
            return left;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Kills whatever is left (so a failing test leaves nothing behind).
fn kill_all(kids: &[(u32, String)]) {
    for (pid, comm) in kids {
        if alive(*pid, comm) {
            let _ = Command::new("kill")
                .args(["-KILL", &pid.to_string()])
                .status();
        }
    }
}

fn signal(child: &Child, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok, "kill {sig} {}", child.id());
}

/// SIGTERM and SIGINT to the launcher: it stops every node (SIGTERM, then SIGKILL after
/// 2 s) and exits within 5 s with 128 + the signal (143, 130); no node process survives.
#[test]
fn stop_signal_stops_every_node_within_5_s() {
    for (domain, sig, status) in [("70", "-TERM", 143), ("71", "-INT", 130)] {
        let mut launcher = start_launcher(domain);
        let kids = wait_for_nodes(&launcher);
        // Let the run get going (discovery, first grants).
        std::thread::sleep(Duration::from_secs(2));
        assert!(
            launcher.try_wait().unwrap().is_none(),
            "launcher ended early"
        );
        signal(&launcher, sig);
        let t0 = Instant::now();
        let exit = loop {
            if let Some(s) = launcher.try_wait().unwrap() {
                break s;
            }
            if t0.elapsed() > Duration::from_secs(5) {
                let _ = launcher.kill();
                kill_all(&kids);
                panic!("launcher still running 5 s after {sig}");
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        let took = t0.elapsed();
        let left = survivors(&kids, Duration::ZERO);
        kill_all(&left);
        assert!(
            left.is_empty(),
            "{sig}: nodes survived the launcher: {left:?}"
        );
        let _ = std::fs::remove_dir_all(checkpoint_dir(domain));
        assert_eq!(exit.code(), Some(status), "{sig}");
        assert!(took < Duration::from_secs(5), "{sig}: took {took:?}");
    }
}

/// SIGKILL of the launcher (it cannot react): every node gets SIGKILL from the kernel
/// (PR_SET_PDEATHSIG) and is gone within 1 s; none is left re-parented and running.
#[test]
fn nodes_die_with_a_killed_launcher() {
    let mut launcher = start_launcher("72");
    let kids = wait_for_nodes(&launcher);
    std::thread::sleep(Duration::from_secs(1));
    launcher.kill().unwrap();
    launcher.wait().unwrap();
    let left = survivors(&kids, Duration::from_secs(1));
    kill_all(&left);
    let _ = std::fs::remove_dir_all(checkpoint_dir("72"));
    assert!(left.is_empty(), "orphaned nodes: {left:?}");
}

/// A second launcher on a domain where the suite runs finds the suite's node names in the
/// ROS graph, names them, exits 2 and starts nothing; the first suite runs on unharmed to
/// the end of its 6 s run (status 0).
#[test]
fn duplicate_node_names_on_the_domain_are_named() {
    let first = Command::new(env!("CARGO_BIN_EXE_suite_launcher"))
        .arg("--ros-args")
        .arg("--params-file")
        .arg(params_file())
        .args([
            "-p",
            "sim.duration_s:=6.0",
            "-p",
            "sim.realtime_factor:=1.0",
        ])
        .args(["-p", "sim.step_s:=0.001"])
        .env("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        .env("ROS_DOMAIN_ID", "73")
        .env("ORNITHOPTER_CHECKPOINT_DIR", checkpoint_dir("73"))
        .env("RUST_LOG", "warn,rustdds=off")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let kids = wait_for_nodes(&first);
    let mut first = Guard(Some(first), kids.clone());
    std::thread::sleep(Duration::from_secs(2));
    let second = Command::new(env!("CARGO_BIN_EXE_suite_launcher"))
        .args(["--ros-args", "--params-file"])
        .arg(params_file())
        .env("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        .env("ROS_DOMAIN_ID", "73")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&second.stderr);
    assert_eq!(second.status.code(), Some(2), "{err}");
    // RustDDS discovers a late joiner's peers one by one (docs/ros.md, "Faults"): the check
    // names those it heard of within its window, at least one.
    let suite = [
        "/left/motor",
        "/right/motor",
        "/left/wing",
        "/right/wing",
        "/body",
        "/aggregator",
        "/sim_clock",
    ];
    assert!(
        suite.iter().any(|n| err.contains(&format!("\"{n}\""))),
        "no node named: {err}"
    );
    assert!(err.contains("ROS_DOMAIN_ID 73"), "{err}");
    // The first suite was not disturbed: it finishes its 6 s run with status 0.
    let out = first.0.take().unwrap().wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "first suite: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(survivors(&first.1, Duration::from_secs(1)).is_empty());
}

/// Stops a launcher and its nodes if a test fails half-way.
struct Guard(Option<Child>, Vec<(u32, String)>);

impl Drop for Guard {
    fn drop(&mut self) {
        if let Some(c) = &mut self.0 {
            let _ = c.kill();
            let _ = c.wait();
        }
        kill_all(&self.1);
        let _ = std::fs::remove_dir_all(checkpoint_dir("73"));
    }
}
