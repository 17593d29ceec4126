//! Real-time factor of the node suite as separate processes (`suite_launcher`, no recorder),
//! measured in one run against the loopback floor (`docs/ros.md`, "Speed"):
//!
//! 1. the loopback floor (round trip of a reliable `std_msgs/Float64` between two processes,
//!    from the `dds_speed` example);
//! 2. flat out at the defaults (h = 0.5 ms, the default exchange step H = 2 ms), and at
//!    h = 0.125 ms with the same H (the default step of the first releases);
//! 3. flat out at h = 1 ms, H = 1 ms (the bonds exchanged every step);
//! 4. with `--pace`, `sim.realtime_factor` 1 and the parameter file's defaults for 60 s:
//!    how far `/clock` drifts from the wall clock.
//!
//! The real-time factor is the sim time `/clock` advanced over the wall time between its
//! first and last sample (start-up and discovery excluded); the CPU is that of every node
//! process (user + system, from `/proc/self/stat` of this process's waited-for children).
//!
//! `cargo build --release -p ornithopter_ros --bins --examples &&
//!  target/release/examples/suite_speed [SIM_SECONDS] [--pace]`

use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use ornithopter_ros::args::NodeIdentity;
use ornithopter_ros::topics::{self, name};
use ornithopter_ros::transport::{DdsNode, Discovery};
use ros2_interfaces_jazzy::rosgraph_msgs::msg::Clock;

type Res<T> = Result<T, Box<dyn std::error::Error>>;

const DOMAIN: u16 = 78;

/// CPU time of waited-for children (cutime + cstime of `/proc/self/stat`), s.
fn children_cpu_s() -> Res<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat")?;
    // Fields after the command name (which ends at the last ')'): state is field 3.
    let rest = stat
        .rsplit_once(')')
        .map(|(_, r)| r)
        .ok_or("malformed /proc/self/stat")?;
    let f: Vec<&str> = rest.split_whitespace().collect();
    // cutime, cstime are fields 16, 17 (1-based): index 13, 14 after the state field.
    let ticks: f64 =
        f.get(13).ok_or("cutime")?.parse::<f64>()? + f.get(14).ok_or("cstime")?.parse::<f64>()?;
    // USER_HZ is 100 on Linux.
    Ok(ticks / 100.0)
}

struct Run {
    rtf: f64,
    sim_s: f64,
    wall_s: f64,
    cpu_s: f64,
    exchanges: f64,
    /// Largest |sim − wall − offset| over the run, s (the pace test).
    drift_s: f64,
}

fn bin_dir() -> Res<PathBuf> {
    let exe = std::env::current_exe()?;
    let dir = exe
        .parent()
        .and_then(|p| p.parent())
        .ok_or("no target dir above the example")?;
    Ok(dir.to_path_buf())
}

fn start(params: &[String], domain: u16) -> Res<Child> {
    let config = concat!(env!("CARGO_MANIFEST_DIR"), "/../../config/ornithopter.yaml");
    let mut cmd = Command::new(bin_dir()?.join("suite_launcher"));
    cmd.arg("--ros-args").arg("--params-file").arg(config);
    for p in params {
        cmd.args(["-p", p]);
    }
    use std::os::unix::process::CommandExt;
    Ok(cmd
        .env("ROS_DOMAIN_ID", domain.to_string())
        // Loopback only: nothing of the benchmark leaves the machine.
        .env("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        .env("RUST_LOG", "warn,rustdds=off")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .process_group(0)
        .spawn()?)
}

fn run(params: &[&str], domain: u16, exchange_s: f64) -> Res<Run> {
    let id = NodeIdentity {
        namespace: "/".into(),
        name: "speed_probe".into(),
    };
    let mut probe = DdsNode::with_discovery(domain, &Discovery::localhost(), id, Vec::new())
        .map_err(|e| format!("probe: {e}"))?;
    let rx = probe
        .reader::<Clock>(&topics::clock(), name::CLOCK)
        .map_err(|e| format!("clock reader: {e}"))?;
    let cpu0 = children_cpu_s()?;
    let params: Vec<String> = params.iter().map(|s| s.to_string()).collect();
    let mut child = start(&params, domain)?;
    let mut first: Option<(Instant, f64)> = None;
    let mut last = (Instant::now(), 0.0);
    let mut drift: (f64, f64) = (f64::INFINITY, f64::NEG_INFINITY);
    let deadline = Instant::now() + Duration::from_secs(600);
    let status = loop {
        while let Some(c) = rx.take("speed_probe").map_err(|e| format!("take: {e}"))? {
            let t = c.clock.sec as f64 + c.clock.nanosec as f64 * 1e-9;
            let now = Instant::now();
            let (w0, s0) = *first.get_or_insert((now, t));
            let lag = (t - s0) - now.duration_since(w0).as_secs_f64();
            drift = (drift.0.min(lag), drift.1.max(lag));
            last = (now, t);
        }
        if let Some(s) = child.try_wait()? {
            break s;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            return Err("suite did not finish within 600 s".into());
        }
        probe.wait(Duration::from_millis(20));
    };
    if !status.success() {
        return Err(format!("suite_launcher exited with {status}").into());
    }
    let (w0, s0) = first.ok_or("no /clock sample")?;
    let wall_s = last.0.duration_since(w0).as_secs_f64();
    let sim_s = last.1 - s0;
    Ok(Run {
        rtf: sim_s / wall_s.max(1e-9),
        sim_s,
        wall_s,
        cpu_s: children_cpu_s()? - cpu0,
        exchanges: sim_s / exchange_s,
        drift_s: drift.1 - drift.0,
    })
}

fn report(label: &str, r: &Run) {
    println!(
        "{label}: real-time factor {:.2} ({:.2} s of sim time in {:.2} s); CPU {:.0} us per exchange step ({:.0} exchange steps/s)",
        r.rtf,
        r.sim_s,
        r.wall_s,
        1e6 * r.cpu_s / r.exchanges.max(1.0),
        r.exchanges / r.wall_s.max(1e-9)
    );
}

fn main() -> Res<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let sim_s: f64 = args.iter().find_map(|a| a.parse().ok()).unwrap_or(4.0);
    let pace = args.iter().any(|a| a == "--pace");
    let floor = Command::new(bin_dir()?.join("examples").join("dds_speed"))
        .arg("floor")
        .env("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        .output()?;
    print!("{}", String::from_utf8_lossy(&floor.stdout));
    let duration = format!("sim.duration_s:={sim_s}");
    let defaults = run(&[&duration, "drive.mode:=voltage"], DOMAIN, 2e-3)?;
    report("h = 0.5 ms, H = 2 ms (defaults, voltage drive)", &defaults);
    let fine = run(
        &[&duration, "drive.mode:=voltage", "sim.step_s:=0.000125"],
        DOMAIN + 3,
        2e-3,
    )?;
    report("h = 0.125 ms, H = 2 ms (voltage drive)", &fine);
    let coarse = run(
        &[
            &duration,
            "drive.mode:=voltage",
            "sim.step_s:=0.001",
            "sim.exchange_step_s:=0.001",
        ],
        DOMAIN + 1,
        1e-3,
    )?;
    report("h = 1 ms, H = 1 ms (per-step exchange)", &coarse);
    println!("targets: real-time factor >= 2 in both");
    if pace {
        let paced = run(
            &["sim.duration_s:=60.0", "sim.realtime_factor:=1.0"],
            DOMAIN + 2,
            2e-3,
        )?;
        report("paced at real time, defaults, 60 s", &paced);
        println!(
            "pace: /clock advanced {:.3} s in {:.3} s of wall time ({:+.3} %), spread of sim − wall {:.1} ms (target within 1 %)",
            paced.sim_s,
            paced.wall_s,
            100.0 * (paced.sim_s / paced.wall_s - 1.0),
            paced.drift_s * 1e3
        );
    }
    Ok(())
}
