//! The suite over real DDS (RustDDS participants on loopback only, one per node) against the
//! embedded engine, and the sim clock's fault reports.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::in_own_process;

use ornithopter_config::{Config, Overrides};
use ornithopter_lockstep::{run_embedded, Control};
use ornithopter_msgs::StepFrame;
use ornithopter_ros::protocol::{ClockFault, LockstepParams};
use ornithopter_ros::transport::Discovery;
use ornithopter_ros::{run_suite, SuiteError, SuiteOptions};

fn config(items: &[&str]) -> Config {
    Config::from_overrides(&Overrides::parse_all(items).unwrap()).unwrap()
}

/// `{:?}` of f64 prints the shortest text that reads back to the same bits (and keeps the
/// sign of zero), so equal strings mean bit-identical frames.
fn record(frames: &mut Vec<String>) -> impl FnMut(&StepFrame) -> Control + '_ {
    move |f| {
        frames.push(format!("{f:?}"));
        Control::Continue
    }
}

/// Determinism: the DDS run delivers the same frames as the embedded run, bit for bit,
/// k = 0..=N with N = 0.1 s / 0.5 ms = 200: the node code is the engine's code in the
/// engine's order, and every bond crosses DDS unchanged (CDR copies the f64 bits). Run in
/// the voltage drive with the free body, where the predictor-corrector really predicts, at
/// the default exchange step (H = 2 ms = 4h, which does not divide the 201 frames).
#[test]
fn dds_run_equals_embedded_run_bit_for_bit() {
    if !in_own_process("dds_run_equals_embedded_run_bit_for_bit") {
        return;
    }
    check_dds_equals_embedded(&[], 41);
}

/// The same at H = h (the per-step exchange) and at H = 7h with `extrapolate`.
#[test]
fn dds_run_equals_embedded_run_for_other_exchange_steps() {
    if !in_own_process("dds_run_equals_embedded_run_for_other_exchange_steps") {
        return;
    }
    check_dds_equals_embedded(&["sim.exchange_step_s=0.0005"], 46);
    check_dds_equals_embedded(
        &["sim.exchange_step_s=0.0035", "sim.coupling=extrapolate"],
        47,
    );
}

fn check_dds_equals_embedded(extra: &[&str], domain_id: u16) {
    let mut items = vec![
        "sim.duration_s=0.1",
        "sim.step_s=0.0005",
        "drive.mode=voltage",
        "body.mode=free",
    ];
    items.extend_from_slice(extra);
    let cfg = config(&items);
    let mut embedded = Vec::new();
    let e = run_embedded(&cfg, &mut record(&mut embedded)).unwrap();
    let mut dds = Vec::new();
    let opts = SuiteOptions {
        domain_id,
        discovery: Some(Discovery::localhost()),
        ..SuiteOptions::default()
    };
    let d = run_suite(&cfg, &opts, &mut record(&mut dds)).unwrap();
    assert_eq!(e, d, "same summary");
    assert_eq!(embedded.len(), 201);
    assert_eq!(dds.len(), embedded.len());
    for (k, (a, b)) in embedded.iter().zip(&dds).enumerate() {
        assert_eq!(a, b, "frame {k} differs");
    }
}

/// A sink that stops at frame 10 ends the DDS run there, as the embedded run does.
#[test]
fn sink_stop_ends_the_run() {
    if !in_own_process("sink_stop_ends_the_run") {
        return;
    }
    let cfg = config(&["sim.duration_s=1.0", "sim.step_s=0.0005"]);
    let mut n = 0;
    let opts = SuiteOptions {
        domain_id: 42,
        discovery: Some(Discovery::localhost()),
        ..SuiteOptions::default()
    };
    let s = run_suite(&cfg, &opts, &mut |_| {
        n += 1;
        if n == 10 {
            Control::Stop
        } else {
            Control::Continue
        }
    })
    .unwrap();
    assert!(s.stopped);
    assert_eq!(s.frames, 10);
    assert_eq!(s.end_ns, 9 * cfg.step_ns());
}

/// A node that goes silent at step 50 (stops heartbeating, like a hung process) is named by
/// the sim clock within the stall timeout (1 s here) and nothing hangs.
#[test]
fn silent_node_is_named_within_the_timeout() {
    if !in_own_process("silent_node_is_named_within_the_timeout") {
        return;
    }
    let cfg = config(&["sim.duration_s=10.0", "sim.step_s=0.0005"]);
    let opts = SuiteOptions {
        domain_id: 43,
        discovery: Some(Discovery::localhost()),
        params: LockstepParams {
            stall_timeout: std::time::Duration::from_secs(1),
            ..LockstepParams::default()
        },
        silence: Some(("/left/wing".into(), 50)),
        ..SuiteOptions::default()
    };
    let t0 = std::time::Instant::now();
    let err = run_suite(&cfg, &opts, &mut |_| Control::Continue).unwrap_err();
    match &err {
        SuiteError::Clock(ClockFault::Lost { node, .. }) => assert_eq!(node, "/left/wing"),
        e => panic!("expected /left/wing lost, got {e}"),
    }
    assert!(err.to_string().contains("/left/wing"));
    // Timeout 1 s plus start-up and teardown; far below a hang.
    assert!(t0.elapsed() < std::time::Duration::from_secs(20));
}

/// A voltage command from another participant on `/left/motor/voltage_cmd` reaches the
/// left motor at a step boundary: from that step on every frame reports 6 V on the left
/// (the motor state carries the voltage in use), never a value in between; the right motor
/// keeps the configured 7.4 V; a NaN sent first is rejected and changes nothing.
#[test]
fn voltage_command_applies_at_a_step_boundary() {
    if !in_own_process("voltage_command_applies_at_a_step_boundary") {
        return;
    }
    use ornithopter_ros::args::NodeIdentity;
    use ornithopter_ros::topics;
    use ornithopter_ros::transport::DdsNode;
    use ros2_interfaces_jazzy::std_msgs::msg::Float64;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Arc;
    use std::time::{Duration, Instant};

    let cfg = config(&[
        "sim.duration_s=1.0",
        "sim.step_s=0.0005",
        "sim.realtime_factor=0.25",
        "drive.mode=voltage",
        "drive.voltage_v=7.4",
    ]);
    let done = Arc::new(AtomicBool::new(false));
    let flag = done.clone();
    let commander = std::thread::spawn(move || {
        let id = NodeIdentity {
            namespace: "/".into(),
            name: "commander".into(),
        };
        let mut n = DdsNode::with_discovery(44, &Discovery::localhost(), id, Vec::new()).unwrap();
        let tx = n
            .writer::<Float64>(&topics::voltage_cmd(), "/left/motor/voltage_cmd")
            .unwrap();
        std::thread::sleep(Duration::from_millis(1500));
        // Repeated: the reader may match late (volatile command QoS, as `ros2 topic pub`).
        while !flag.load(Ordering::Relaxed) {
            tx.publish_lossy("commander", Float64 { data: f64::NAN })
                .unwrap();
            tx.publish_lossy("commander", Float64 { data: 6.0 })
                .unwrap();
            n.wait(Duration::from_millis(100));
        }
    });
    let mut left = Vec::new();
    let mut right = Vec::new();
    let opts = SuiteOptions {
        domain_id: 44,
        discovery: Some(Discovery::localhost()),
        ..SuiteOptions::default()
    };
    let t0 = Instant::now();
    run_suite(&cfg, &opts, &mut |f| {
        left.push(f.voltage_v[0]);
        right.push(f.voltage_v[1]);
        Control::Continue
    })
    .unwrap();
    done.store(true, Ordering::Relaxed);
    commander.join().unwrap();
    assert!(
        t0.elapsed() > Duration::from_secs(3),
        "paced at 0.25: 1 s of sim ≥ 4 s"
    );
    let k = left
        .iter()
        .position(|&v| v != 7.4)
        .expect("command never applied");
    assert!(k > 0, "applied at step {k}");
    assert!(
        left[k..].iter().all(|&v| v == 6.0),
        "left after step {k}: not all 6 V"
    );
    assert!(left[..k].iter().all(|&v| v == 7.4));
    assert!(right.iter().all(|&v| v == 7.4));
}

/// `/sim/command` from another participant: `pause` freezes the run (no frame for 0.5 s
/// of wall time while `/sim/status` says `paused at step k`), `step 5` delivers exactly
/// the whole exchange steps that cover 5 steps (8 frames at H = 4h), `resume` runs it to
/// the end.
#[test]
fn pause_step_resume_over_dds() {
    if !in_own_process("pause_step_resume_over_dds") {
        return;
    }
    use ornithopter_ros::args::NodeIdentity;
    use ornithopter_ros::topics::{self, name};
    use ornithopter_ros::transport::DdsNode;
    use ros2_interfaces_jazzy::std_msgs::msg::String as RosString;
    use std::sync::atomic::{AtomicU64, Ordering};
    use std::sync::Arc;
    use std::time::{Duration, Instant};

    let cfg = config(&[
        "sim.duration_s=0.5",
        "sim.step_s=0.0005",
        "sim.realtime_factor=0.2",
    ]);
    let frames = Arc::new(AtomicU64::new(0));
    let seen = frames.clone();
    let commander = std::thread::spawn(move || {
        let id = NodeIdentity {
            namespace: "/".into(),
            name: "operator".into(),
        };
        let mut n = DdsNode::with_discovery(45, &Discovery::localhost(), id, Vec::new()).unwrap();
        let tx = n
            .writer::<RosString>(&topics::command(), name::COMMAND)
            .unwrap();
        let rx = n
            .reader::<RosString>(&topics::status(), name::STATUS)
            .unwrap();
        let mut status = String::new();
        let mut wait_status = |n: &mut DdsNode, prefix: &str| {
            let t0 = Instant::now();
            while !status.starts_with(prefix) {
                assert!(
                    t0.elapsed() < Duration::from_secs(30),
                    "no `{prefix}`: `{status}`"
                );
                while let Some(s) = rx.take("operator").unwrap() {
                    status = s.data;
                }
                n.wait(Duration::from_millis(20));
            }
            status.clone()
        };
        wait_status(&mut n, "running");
        let send = |text: &str| {
            tx.publish_lossy("operator", RosString { data: text.into() })
                .unwrap();
        };
        send("pause");
        wait_status(&mut n, "paused");
        std::thread::sleep(Duration::from_millis(300));
        let at_pause = seen.load(Ordering::SeqCst);
        std::thread::sleep(Duration::from_millis(500));
        assert_eq!(seen.load(Ordering::SeqCst), at_pause, "frames while paused");
        // Steps are granted in whole exchange steps (H = 2 ms = 4 steps of 0.5 ms): the
        // pause fell on an exchange boundary and `step 5` runs on to the next one, 8 steps.
        assert_eq!(at_pause % 4, 0, "paused at an exchange boundary");
        send("step 5");
        std::thread::sleep(Duration::from_millis(1000));
        assert_eq!(seen.load(Ordering::SeqCst), at_pause + 8, "step 5");
        send("resume");
        wait_status(&mut n, "finished");
        at_pause
    });
    let opts = SuiteOptions {
        domain_id: 45,
        discovery: Some(Discovery::localhost()),
        ..SuiteOptions::default()
    };
    let s = run_suite(&cfg, &opts, &mut |_| {
        frames.fetch_add(1, Ordering::SeqCst);
        Control::Continue
    })
    .unwrap();
    let at_pause = commander.join().unwrap();
    assert!(
        at_pause > 0 && at_pause < 1001,
        "paused after {at_pause} frames"
    );
    assert_eq!(s.frames, 1001, "every step still delivered once");
}
