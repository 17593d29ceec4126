//! Faults the lock-step survives on loopback (`ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`):
//! two suites on one domain at once, and node processes killed with SIGKILL and restarted
//! by `suite_launcher --restart on-failure` (rollback to the last coordinated checkpoint).
//! Each test on its own `ROS_DOMAIN_ID`.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::{children_of, in_own_process};

use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use ornithopter_config::{Config, Overrides};
use ornithopter_lockstep::{run_embedded, Control};
use ornithopter_msgs::StepFrame;
use ornithopter_ros::transport::Discovery;
use ornithopter_ros::{run_suite, SuiteOptions};

fn config(items: &[&str]) -> Config {
    Config::from_overrides(&Overrides::parse_all(items).unwrap()).unwrap()
}

/// Frames as their `Debug` text (shortest round-trip floats: equal text = equal bits).
fn embedded(cfg: &Config) -> Vec<String> {
    let mut out = Vec::new();
    run_embedded(cfg, &mut |f: &StepFrame| {
        out.push(format!("{f:?}"));
        Control::Continue
    })
    .unwrap();
    out
}

/// Another run on the same domain: while a suite runs, a participant of another run
/// publishes what a second suite's nodes would — bond windows of every step on the flow,
/// effort and record topics (valid windows with other values), acknowledgements in the
/// suite's node names far ahead, grants of its own and a `finished` status. Each of these,
/// taken as the suite's own, would end the run early or with a gap error (before run ids:
/// `gap on /left/motor/flow_window`). The suite ignores them (they carry another run id)
/// and finishes with the frames of the embedded run, bit for bit.
///
/// (Two whole suites on one host cannot discover each other completely on loopback:
/// RustDDS probes the same-host SPDP ports of 12 participants only, and two suites with
/// their recorders are 16. `suite_launcher` refuses the second suite; see `docs/ros.md`.)
#[test]
fn another_run_on_the_domain_is_ignored() {
    if !in_own_process("another_run_on_the_domain_is_ignored") {
        return;
    }
    use ornithopter_msgs::ros::msg::{BondWindow, StepDone, StepGrant};
    use ornithopter_msgs::ros::std_msgs::Header;
    use ornithopter_msgs::window::{self, Kind};
    use ornithopter_msgs::{JointFlow, Side};
    use ornithopter_ros::args::NodeIdentity;
    use ornithopter_ros::topics::{self, name};
    use ornithopter_ros::transport::DdsNode;
    use ros2_interfaces_jazzy::std_msgs::msg::String as RosString;

    let items = [
        "sim.duration_s=0.1",
        "sim.step_s=0.0005",
        "sim.realtime_factor=0.25",
        "drive.mode=voltage",
        "body.mode=free",
    ];
    let cfg = config(&items);
    let want = embedded(&cfg);
    const OTHER: u64 = 0x0f00_0000_0000_0bad;
    let done = Arc::new(std::sync::atomic::AtomicBool::new(false));
    let intruder = {
        let done = done.clone();
        let h = cfg.step_ns();
        std::thread::spawn(move || {
            let id = NodeIdentity {
                namespace: "/".into(),
                name: "other_suite".into(),
            };
            let mut dds =
                DdsNode::with_discovery(48, &Discovery::localhost(), id, Vec::new()).unwrap();
            let spec = topics::bond_window();
            let windows: Vec<_> = [
                name::flow_window(Side::Left),
                name::effort_window(Side::Right),
                name::motor_record(Side::Left),
                name::BODY_RECORD.to_string(),
            ]
            .iter()
            .map(|t| dds.writer::<BondWindow>(&spec, t).unwrap())
            .collect();
            let done_tx = dds.writer::<StepDone>(&topics::done(), name::DONE).unwrap();
            let grant_tx = dds
                .writer::<StepGrant>(&topics::grant(), name::GRANT)
                .unwrap();
            let status_tx = dds
                .writer::<RosString>(&topics::status(), name::STATUS)
                .unwrap();
            let flows = [JointFlow::default(); 4];
            let mut n = 0u64;
            while !done.load(std::sync::atomic::Ordering::Relaxed) {
                for w in &windows {
                    let mut m = window::encode(Kind::Flow, 4 * n, h, &flows);
                    m.run_id = OTHER;
                    let _ = w.publish_lossy("/other_suite", m);
                }
                for node in ["/left/wing", "/aggregator", "/suite_observer"] {
                    let msg = StepDone {
                        header: Header::stamped(0, ""),
                        node: node.into(),
                        step: 100_000,
                        run_id: OTHER,
                        epoch: 0,
                        incarnation: n,
                        checkpoint: 99_999,
                    };
                    let _ = done_tx.publish_lossy("/other_suite", msg);
                }
                let grant = StepGrant {
                    step: 100_000,
                    run_id: OTHER,
                    epoch: 7,
                    resume_step: 100_001,
                    admitted: (0..64).collect(),
                    ..StepGrant::default()
                };
                let _ = grant_tx.publish_lossy("/other_suite", grant);
                let status = RosString {
                    data: format!("finished at step 3 [run {OTHER:016x}]"),
                };
                let _ = status_tx.publish_lossy("/other_suite", status);
                n += 1;
                std::thread::sleep(Duration::from_millis(4));
            }
        })
    };
    let opts = SuiteOptions {
        domain_id: 48,
        discovery: Some(Discovery::localhost()),
        run_id: Some(0xa11ce),
        ..SuiteOptions::default()
    };
    let mut got = Vec::new();
    let result = run_suite(&cfg, &opts, &mut |f: &StepFrame| {
        got.push(format!("{f:?}"));
        Control::Continue
    });
    done.store(true, std::sync::atomic::Ordering::Relaxed);
    intruder.join().unwrap();
    result.unwrap();
    assert_eq!(got.len(), 201);
    assert!(got == want, "the frames differ from the embedded run");
}

/// The pid of the launcher's child running `comm` with `arg` on its command line.
fn child_pid(launcher: u32, comm: &str, arg: &str) -> Option<u32> {
    children_of(launcher).into_iter().find_map(|(pid, c)| {
        let cmdline = std::fs::read(format!("/proc/{pid}/cmdline")).ok()?;
        let text = String::from_utf8_lossy(&cmdline).replace('\0', " ");
        (c == comm && text.contains(arg)).then_some(pid)
    })
}

/// A node killed with SIGKILL mid-run and started again by the launcher's restart policy:
/// the restarted process announces a new incarnation, the sim clock rolls every
/// participant (the recorder too) back to the last checkpoint they all have, and the run
/// completes with the frames of the uninterrupted (embedded) run, bit for bit — no frame
/// lost, duplicated or changed. Killed: `/left/wing` at about a quarter of the run, then
/// `/right/motor` at about half (two rollbacks, two restarts of at most three). Paced at
/// half real time so the kills land mid-run; checkpoints every 16 exchange steps (64 steps).
#[test]
fn killed_nodes_restarted_by_the_launcher_roll_back_and_the_run_is_identical() {
    let items = [
        "sim.duration_s=1.5",
        "sim.step_s=0.0005",
        "sim.realtime_factor=0.5",
        "drive.mode=voltage",
        "body.mode=free",
    ];
    let cfg = config(&items);
    let want = embedded(&cfg);
    let run_id: u64 = 0x5eed_0000_0000_0001 ^ u64::from(std::process::id());
    let params = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../config/ornithopter.yaml");
    let ckpt_dir = std::env::temp_dir().join(format!("orn-faults-test-{run_id:016x}"));
    let mut launcher = Command::new(env!("CARGO_BIN_EXE_suite_launcher"))
        .args(["--restart", "on-failure:3", "--checkpoint-every", "16"])
        .args(["--stall-timeout", "10", "--expect", "/suite_observer"])
        .arg("--ros-args")
        .arg("--params-file")
        .arg(&params)
        .args(
            items
                .iter()
                .flat_map(|i| ["-p".to_string(), i.replacen('=', ":=", 1)]),
        )
        .env("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        .env("ROS_DOMAIN_ID", "65")
        .env("ORNITHOPTER_RUN_ID", format!("{run_id:016x}"))
        .env("ORNITHOPTER_CHECKPOINT_DIR", &ckpt_dir)
        .env("RUST_LOG", "info,rustdds=off")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let pid = launcher.id();
    let (log, reader) = common::follow(launcher.stderr.take().unwrap());
    let frames = Arc::new(Mutex::new(Vec::new()));
    let recorder = {
        let frames = frames.clone();
        let cfg = cfg.clone();
        std::thread::spawn(move || {
            let opts = SuiteOptions {
                domain_id: 65,
                discovery: Some(Discovery::localhost()),
                run_id: Some(run_id),
                record_only: true,
                ..SuiteOptions::default()
            };
            run_suite(&cfg, &opts, &mut |f: &StepFrame| {
                frames.lock().unwrap().push(format!("{f:?}"));
                Control::Continue
            })
        })
    };
    let kill_at = |share: f64, comm: &str, arg: &str| {
        let t0 = Instant::now();
        while (frames.lock().unwrap().len() as f64) < share * want.len() as f64 {
            assert!(
                t0.elapsed() < Duration::from_secs(120),
                "run stuck: {}",
                log.lock().unwrap()
            );
            std::thread::sleep(Duration::from_millis(10));
        }
        let victim = child_pid(pid, comm, arg).unwrap();
        // SAFETY: kill(2) on a pid that is a child of our launcher (checked via /proc).
        assert_eq!(
            unsafe { libc::kill(victim as libc::pid_t, libc::SIGKILL) },
            0
        );
    };
    kill_at(0.25, "wing_node", "__ns:=/left");
    kill_at(0.5, "motor_node", "__ns:=/right");
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = launcher.try_wait().unwrap() {
            break s;
        }
        if t0.elapsed() > Duration::from_secs(120) {
            let _ = launcher.kill();
            panic!("launcher still running: {}", log.lock().unwrap());
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    reader.join().unwrap();
    let recorded = recorder.join().unwrap();
    let log = log.lock().unwrap().clone();
    let _ = std::fs::remove_dir_all(&ckpt_dir);
    assert!(status.success(), "launcher: {status}\n{log}");
    recorded.unwrap();
    assert!(log.contains("restart 2 of 3"), "{log}");
    assert!(log.contains("/left/wing restarted"), "{log}");
    assert!(log.contains("/right/motor restarted"), "{log}");
    assert!(log.contains("rolled back: epoch 2"), "{log}");
    let got = frames.lock().unwrap().clone();
    assert_eq!(got.len(), want.len(), "frames recorded");
    for (k, (a, b)) in want.iter().zip(&got).enumerate() {
        assert_eq!(a, b, "frame {k} differs");
    }
}
