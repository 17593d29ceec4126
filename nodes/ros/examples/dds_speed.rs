//! Speed of the suite over DDS, measured in one run and printed as ratios:
//! 1. the loopback floor: round trip of a `std_msgs/Float64` between two processes
//!    (this program re-started as the `pong` peer), reliable, as the lock-step topics;
//! 2. the suite's lock-step steps per second (`run_suite`, every node its own participant)
//!    at a 1 ms coupling step, ideal drive, and the real-time factor.
//!
//! `cargo run --release -p ornithopter_ros --example dds_speed [-- SIM_SECONDS]`

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use ornithopter_config::{Config, Overrides};
use ornithopter_lockstep::Control;
use ornithopter_ros::args::NodeIdentity;
use ornithopter_ros::topics;
use ornithopter_ros::transport::{DdsNode, Discovery};
use ornithopter_ros::{run_suite, SuiteOptions};
use ros2_interfaces_jazzy::std_msgs::msg::Float64;

/// Errors end the measurement with a message naming the step that failed.
type Res<T> = Result<T, Box<dyn std::error::Error>>;

const DOMAIN: u16 = 77;
const ROUND_TRIPS: usize = 5000;

fn node(name: &str) -> Res<DdsNode> {
    let id = NodeIdentity {
        namespace: "/".into(),
        name: name.into(),
    };
    // Loopback only: the floor is the same-host round trip, and nothing leaves the machine.
    Ok(
        DdsNode::with_discovery(DOMAIN, &Discovery::localhost(), id, Vec::new())
            .map_err(|e| format!("participant: {e}"))?,
    )
}

fn far() -> Instant {
    Instant::now() + Duration::from_secs(10)
}

/// The peer: echoes every sample of /ping on /pong; a negative value ends it.
fn pong() -> Res<()> {
    let mut n = node("pong")?;
    let rx = n
        .reader::<Float64>(&topics::lockstep_qos_spec(), "/ping")
        .map_err(|e| format!("reader: {e}"))?;
    let tx = n
        .writer::<Float64>(&topics::lockstep_qos_spec(), "/pong")
        .map_err(|e| format!("writer: {e}"))?;
    loop {
        while let Some(m) = rx.take("pong").map_err(|e| format!("take: {e}"))? {
            if m.data < 0.0 {
                return Ok(());
            }
            tx.publish_or_wait("pong", m, far(), &mut || Ok(()))
                .map_err(|e| format!("publish: {e}"))?;
        }
        n.wait(Duration::from_millis(50));
    }
}

fn floor_rtt() -> Res<Duration> {
    let exe = std::env::current_exe().map_err(|e| format!("own path: {e}"))?;
    let mut child = Command::new(exe)
        .arg("pong")
        .stdin(Stdio::null())
        .spawn()
        .map_err(|e| format!("peer process: {e}"))?;
    let mut n = node("ping")?;
    let tx = n
        .writer::<Float64>(&topics::lockstep_qos_spec(), "/ping")
        .map_err(|e| format!("writer: {e}"))?;
    let rx = n
        .reader::<Float64>(&topics::lockstep_qos_spec(), "/pong")
        .map_err(|e| format!("reader: {e}"))?;
    // Discovery: ping until the first echo.
    let started = Instant::now();
    let mut seq = 0.0;
    'found: loop {
        seq += 1.0;
        tx.publish_or_wait("ping", Float64 { data: seq }, far(), &mut || Ok(()))
            .map_err(|e| format!("publish: {e}"))?;
        let t = Instant::now();
        while t.elapsed() < Duration::from_millis(200) {
            if rx.take("ping").map_err(|e| format!("take: {e}"))?.is_some() {
                break 'found;
            }
            n.wait(Duration::from_millis(10));
        }
    }
    eprintln!(
        "floor: peer discovered after {:.2} s",
        started.elapsed().as_secs_f64()
    );
    std::thread::sleep(Duration::from_millis(300));
    while rx.take("ping").map_err(|e| format!("take: {e}"))?.is_some() {}
    let t0 = Instant::now();
    for i in 0..ROUND_TRIPS {
        let v = 1e6 + i as f64;
        tx.publish_or_wait("ping", Float64 { data: v }, far(), &mut || Ok(()))
            .map_err(|e| format!("publish: {e}"))?;
        loop {
            match rx.take("ping").map_err(|e| format!("take: {e}"))? {
                Some(m) if m.data == v => break,
                Some(_) => {}
                None => {
                    n.wait(Duration::from_millis(50));
                }
            }
        }
    }
    let rtt = t0.elapsed() / ROUND_TRIPS as u32;
    let _ = tx.publish_or_wait("ping", Float64 { data: -1.0 }, far(), &mut || Ok(()));
    let _ = child.wait();
    Ok(rtt)
}

fn main() -> Res<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("pong") {
        return pong();
    }
    let sim_s: f64 = args.first().and_then(|a| a.parse().ok()).unwrap_or(2.0);
    let rtt = floor_rtt()?;
    if args.first().map(String::as_str) == Some("floor") {
        println!(
            "loopback floor: round trip {:.1} us",
            rtt.as_secs_f64() * 1e6
        );
        return Ok(());
    }
    let floor_rate = 1.0 / rtt.as_secs_f64();
    println!("loopback floor: round trip {:.1} us = {:.0} round trips/s ({ROUND_TRIPS} round trips, 2 processes)", rtt.as_secs_f64() * 1e6, floor_rate);

    let items = [
        format!("sim.duration_s={sim_s}"),
        "sim.step_s=0.001".to_string(),
        "drive.mode=ideal".to_string(),
    ];
    let cfg = Config::from_overrides(
        &Overrides::parse_all(&items).map_err(|e| format!("overrides: {e}"))?,
    )
    .map_err(|e| format!("config: {e}"))?;
    // Physics alone: the embedded engine, same config.
    let t = Instant::now();
    let mut n_embedded = 0u64;
    ornithopter_lockstep::run_embedded(&cfg, &mut |_| {
        n_embedded += 1;
        Control::Continue
    })
    .map_err(|e| format!("embedded run: {e}"))?;
    let embedded_us = t.elapsed().as_secs_f64() * 1e6 / n_embedded as f64;
    println!("embedded engine (physics only, no transport): {embedded_us:.1} us/step");
    let without_agg = suite_rate(&cfg, DOMAIN + 2, true)?.0;
    let opts = SuiteOptions {
        domain_id: DOMAIN + 1,
        discovery: Some(Discovery::localhost()),
        ..SuiteOptions::default()
    };
    let mut first: Option<Instant> = None;
    let mut frames = 0u64;
    let mut arrivals: Vec<Instant> = Vec::new();
    let t0 = Instant::now();
    let summary = run_suite(&cfg, &opts, &mut |_| {
        first.get_or_insert_with(Instant::now);
        arrivals.push(Instant::now());
        frames += 1;
        Control::Continue
    })
    .map_err(|e| format!("suite run: {e}"))?;
    // Where the time goes: the distribution of intervals between consecutive frames.
    let mut gaps: Vec<f64> = arrivals
        .windows(2)
        .map(|w| (w[1] - w[0]).as_secs_f64() * 1e6)
        .collect();
    gaps.sort_by(f64::total_cmp);
    if !gaps.is_empty() {
        let q = |p: f64| gaps[((gaps.len() - 1) as f64 * p) as usize];
        let total: f64 = gaps.iter().sum();
        let slow: f64 = gaps.iter().filter(|g| **g > 1000.0).sum();
        println!(
            "frame intervals (us): median {:.0}, p90 {:.0}, p99 {:.0}, max {:.0}; intervals > 1 ms hold {:.0}% of the stepping time",
            q(0.5),
            q(0.9),
            q(0.99),
            q(1.0),
            100.0 * slow / total
        );
    }
    let total = t0.elapsed();
    let stepping = first.map_or(total, |f| f.elapsed());
    let steps_per_s = (frames.saturating_sub(1)) as f64 / stepping.as_secs_f64();
    let rtf = steps_per_s * cfg.sim.step_s;
    println!(
        "suite: {} frames, {:.3} s wall ({:.3} s of it stepping, the rest discovery and teardown)",
        summary.frames,
        total.as_secs_f64(),
        stepping.as_secs_f64()
    );
    println!("suite: {steps_per_s:.0} steps/s at h = 1 ms: real-time factor {rtf:.2}");
    println!(
        "ratio: suite steps/s / floor round trips/s = {:.3} (target >= 0.5, i.e. RTF >= 8 when the floor is ~60 us)",
        steps_per_s / floor_rate
    );
    println!(
        "without /aggregator: {without_agg:.0} steps/s (ratio {:.3}): its 12 readers per step cost {:.0}% of the step",
        without_agg / floor_rate,
        100.0 * (1.0 - steps_per_s / without_agg)
    );
    Ok(())
}

/// Steps per second of one suite run (timed from the first frame to the last).
fn suite_rate(cfg: &Config, domain_id: u16, skip_aggregator: bool) -> Res<(f64, u64)> {
    let opts = SuiteOptions {
        domain_id,
        skip_aggregator,
        discovery: Some(Discovery::localhost()),
        ..SuiteOptions::default()
    };
    let mut first: Option<Instant> = None;
    let mut frames = 0u64;
    run_suite(cfg, &opts, &mut |_| {
        first.get_or_insert_with(Instant::now);
        frames += 1;
        Control::Continue
    })
    .map_err(|e| format!("suite run: {e}"))?;
    let secs = first.map_or(1.0, |f| f.elapsed().as_secs_f64());
    Ok((frames.saturating_sub(1) as f64 / secs, frames))
}
