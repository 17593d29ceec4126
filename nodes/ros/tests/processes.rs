//! The node binaries as separate processes, each its own DDS participant: argument errors,
//! a complete run, and a node killed mid-run. Every process discovers over loopback only
//! (`ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`).
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::path::PathBuf;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn params_file() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../config/ornithopter.yaml")
}

fn bin(name: &str) -> &'static str {
    match name {
        "motor_node" => env!("CARGO_BIN_EXE_motor_node"),
        "wing_node" => env!("CARGO_BIN_EXE_wing_node"),
        "body_node" => env!("CARGO_BIN_EXE_body_node"),
        "aggregator_node" => env!("CARGO_BIN_EXE_aggregator_node"),
        _ => env!("CARGO_BIN_EXE_sim_clock_node"),
    }
}

fn run(name: &str, args: &[&str]) -> Output {
    Command::new(bin(name))
        .args(args)
        .env("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        .env("ROS_DOMAIN_ID", "60")
        .output()
        .unwrap()
}

/// Unknown flags, malformed forms, unknown keys and out-of-range values: exit status 2 and
/// the offending argument or key named on stderr — before any DDS traffic.
#[test]
fn bad_arguments_exit_2_naming_the_argument() {
    let cases: [(&str, &[&str], &str); 6] = [
        (
            "motor_node",
            &["--ros-args", "-r", "__ns:=/left", "--frobnicate"],
            "--frobnicate",
        ),
        (
            "wing_node",
            &[
                "--ros-args",
                "-r",
                "__ns:=/left",
                "-p",
                "wing.no_such_key:=1",
            ],
            "wing.no_such_key",
        ),
        (
            "body_node",
            &["--ros-args", "-p", "sim.step_s:=-1.0"],
            "sim.step_s",
        ),
        (
            "aggregator_node",
            &["--ros-args", "-r", "__ns=left"],
            "__ns=left",
        ),
        (
            "motor_node",
            &["--ros-args", "-r", "__ns:=/middle"],
            "/left or /right",
        ),
        ("sim_clock_node", &["--window", "two", "--ros-args"], "two"),
    ];
    for (b, args, named) in cases {
        let out = run(b, args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{b} {args:?}: {err}");
        assert!(
            err.contains(named),
            "{b} {args:?}: stderr `{err}` lacks `{named}`"
        );
    }
}

/// The suite's processes: (binary, namespace, fully qualified node name).
const NODES: [(&str, Option<&str>, &str); 7] = [
    ("motor_node", Some("/left"), "/left/motor"),
    ("motor_node", Some("/right"), "/right/motor"),
    ("wing_node", Some("/left"), "/left/wing"),
    ("wing_node", Some("/right"), "/right/wing"),
    ("body_node", None, "/body"),
    ("aggregator_node", None, "/aggregator"),
    ("sim_clock_node", None, "/sim_clock"),
];

/// The node names of the suite but `except`, in the order of [`NODES`].
fn nodes_but<'a>(except: &'a [&'a str]) -> impl Iterator<Item = &'static str> + 'a {
    NODES
        .iter()
        .map(|&(_, _, fqn)| fqn)
        .filter(move |fqn| !except.contains(fqn))
}

struct Suite {
    children: Vec<(String, Child)>,
    /// Its checkpoints (a killed node leaves its own; removed on drop).
    checkpoints: std::path::PathBuf,
}

impl Suite {
    fn start(domain: &str, params: &[&str], clock_args: &[&str]) -> Self {
        Self::start_with(domain, params, clock_args, &[])
    }

    /// As [`Suite::start`], with extra environment `(node, variable, value)` for some nodes.
    fn start_with(
        domain: &str,
        params: &[&str],
        clock_args: &[&str],
        node_env: &[(&str, &str, &str)],
    ) -> Self {
        let file = params_file();
        let checkpoints =
            std::env::temp_dir().join(format!("orn-processes-{domain}-{}", std::process::id()));
        let children = NODES
            .iter()
            .enumerate()
            .map(|(i, (b, ns, fqn))| {
                // Apart, as suite_launcher starts them (its START_GAP: participants started
                // at the same instant were seen to miss each other's discovery data).
                if i > 0 {
                    std::thread::sleep(ornithopter_ros::launch::START_GAP);
                }
                let mut cmd = Command::new(bin(b));
                if *b == "sim_clock_node" {
                    cmd.args(clock_args);
                }
                cmd.arg("--ros-args");
                if let Some(ns) = ns {
                    cmd.args(["-r", &format!("__ns:={ns}")]);
                }
                cmd.arg("--params-file").arg(&file);
                for p in params {
                    cmd.args(["-p", p]);
                }
                for (_, k, v) in node_env.iter().filter(|(n, _, _)| n == fqn) {
                    cmd.env(k, v);
                }
                let child = cmd
                    .env("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
                    .env("ROS_DOMAIN_ID", domain)
                    .env("ORNITHOPTER_CHECKPOINT_DIR", &checkpoints)
                    .env("RUST_LOG", "info,rustdds=off")
                    .stdin(Stdio::null())
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped())
                    .spawn()
                    .unwrap();
                (fqn.to_string(), child)
            })
            .collect();
        Self {
            children,
            checkpoints,
        }
    }

    fn child(&mut self, fqn: &str) -> &mut Child {
        &mut self.children.iter_mut().find(|(n, _)| n == fqn).unwrap().1
    }

    /// Waits for `fqn` to exit within `limit`; returns (status code, stderr).
    fn wait(&mut self, fqn: &str, limit: Duration) -> (Option<i32>, String) {
        let t0 = Instant::now();
        let child = self.child(fqn);
        loop {
            if let Some(status) = child.try_wait().unwrap() {
                let mut err = String::new();
                if let Some(mut e) = child.stderr.take() {
                    use std::io::Read;
                    let _ = e.read_to_string(&mut err);
                }
                return (status.code(), err);
            }
            assert!(t0.elapsed() < limit, "{fqn} still running after {limit:?}");
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

impl Drop for Suite {
    fn drop(&mut self) {
        for (_, c) in &mut self.children {
            let _ = c.kill();
            let _ = c.wait();
        }
        let _ = std::fs::remove_dir_all(&self.checkpoints);
    }
}

/// Seven processes run 0.2 s of sim time (401 steps) to the end: the sim clock reports
/// `finished` and every node exits 0 on its status.
#[test]
fn process_suite_runs_to_the_end() {
    let mut s = Suite::start("61", &["sim.duration_s:=0.2", "sim.step_s:=0.0005"], &[]);
    let (code, err) = s.wait("/sim_clock", Duration::from_secs(60));
    assert_eq!(code, Some(0), "sim clock: {err}");
    assert!(err.contains("finished at step 400"), "{err}");
    for n in nodes_but(&["/sim_clock"]) {
        let (code, err) = s.wait(n, Duration::from_secs(10));
        assert_eq!(code, Some(0), "{n}: {err}");
    }
}

/// A node whose DDS setup hangs (RustDDS's discovery deadlock, injected: the body's first
/// endpoint creation never returns) starts afresh after `STALL_LIMIT` (5 s) as attempt 2,
/// with the same PID, and the run completes: the clock waits up to its startup timeout (30 s)
/// for it. Without the watchdog the body hangs and the clock fails naming it.
#[test]
fn a_node_stuck_in_its_dds_setup_starts_afresh() {
    use ornithopter_ros::setup_watchdog::{ATTEMPT_VAR, FAULT_VAR};
    let mut s = Suite::start_with(
        "66",
        &["sim.duration_s:=0.2", "sim.step_s:=0.0005"],
        &[],
        &[("/body", FAULT_VAR, "1")],
    );
    let pid = s.child("/body").id();
    let (code, err) = s.wait("/sim_clock", Duration::from_secs(90));
    assert_eq!(code, Some(0), "sim clock: {err}");
    assert!(err.contains("finished at step 400"), "{err}");
    let (code, err) = s.wait("/body", Duration::from_secs(10));
    assert_eq!(code, Some(0), "/body: {err}");
    assert!(
        err.contains("DDS setup stalled") && err.contains("starting afresh as attempt 2"),
        "{err}"
    );
    assert!(err.contains("ready"), "{err}");
    // One process all along: the harness's child is the one that finished.
    assert_eq!(s.child("/body").id(), pid);
    assert!(std::env::var(ATTEMPT_VAR).is_err());
    for n in nodes_but(&["/sim_clock", "/body"]) {
        let (code, err) = s.wait(n, Duration::from_secs(10));
        assert_eq!(code, Some(0), "{n}: {err}");
    }
}

/// Killing /left/motor (SIGKILL) mid-run: the sim clock names it within its stall timeout
/// (1 s) plus a heartbeat, exits 1, and every other node exits too (no hang).
#[test]
fn killed_node_is_named_and_nothing_hangs() {
    let mut s = Suite::start(
        "62",
        &["sim.duration_s:=60.0", "sim.realtime_factor:=1.0"],
        &["--stall-timeout", "1.0"],
    );
    // Kill only once the run is going (on a loaded machine discovery can take longer than
    // any fixed sleep, and a node killed during start-up is reported only after the start-up
    // timeout): follow the clock's log until it says `running`.
    let (log, reader) = common::follow(s.child("/sim_clock").stderr.take().unwrap());
    let t0 = Instant::now();
    while !log.lock().unwrap().contains("running from step") {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "never running: {}",
            log.lock().unwrap()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(500));
    assert!(
        s.child("/sim_clock").try_wait().unwrap().is_none(),
        "clock ended early"
    );
    s.child("/left/motor").kill().unwrap();
    let killed = Instant::now();
    let (code, _) = s.wait("/sim_clock", Duration::from_secs(15));
    let took = killed.elapsed();
    reader.join().unwrap();
    let err = log.lock().unwrap().clone();
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("/left/motor"),
        "sim clock stderr does not name the node: {err}"
    );
    assert!(took < Duration::from_secs(5), "reported after {took:?}");
    for n in nodes_but(&["/sim_clock", "/left/motor"]) {
        let (code, err) = s.wait(n, Duration::from_secs(10));
        assert_ne!(code, Some(0), "{n} should report the failed run: {err}");
    }
}

/// `suite_launcher` starts all seven node processes from one command and ends with the sim
/// clock's status: 0 for a completed run; 2 when the arguments are bad (every node refuses
/// them and the clock too).
#[test]
fn suite_launcher_runs_the_whole_suite() {
    let file = params_file();
    let out = Command::new(env!("CARGO_BIN_EXE_suite_launcher"))
        .arg("--ros-args")
        .arg("--params-file")
        .arg(&file)
        .args(["-p", "sim.duration_s:=0.1", "-p", "sim.step_s:=0.0005"])
        .env("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        .env("ROS_DOMAIN_ID", "64")
        .env("RUST_LOG", "info,rustdds=off")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(err.contains("finished at step 200"), "{err}");
    let out = Command::new(env!("CARGO_BIN_EXE_suite_launcher"))
        .args(["--ros-args", "-p", "sim.no_such_key:=1"])
        .env("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        .env("ROS_DOMAIN_ID", "64")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("sim.no_such_key"));
}
