//! Real-time factor of the embedded model on one core: `cargo bench -p ornithopter_benches`.
//!
//! Prints, for the full model (two wings, modal torsion, voltage drive, linkage, free body) at
//! the default coupling step and at 0.25 ms and 0.5 ms, the paper's nominal case, one drivetrain alone
//! (voltage drive, linkage) and one wing alone (modal and rigid), the simulated seconds per
//! second. The target of the full model is ≥ 500×. Two clocks: the wall clock, and the
//! thread's CPU time (on a machine shared with other work the wall clock also counts the time
//! other processes held the core; the CPU figure is the one to compare between runs). Only
//! the stepping is timed: construction (the linkage synthesis and the kinematics tables) is
//! printed apart.

use std::hint::black_box;
use std::time::Instant;

use ornithopter_benches::{
    damper_load, full_model, nominal, thread_cpu_s, tunnel_odometry, HarmonicFlap,
};
use ornithopter_config::Config;
use ornithopter_lockstep::Engine;
use ornithopter_motor::Drivetrain;
use ornithopter_msgs::Side;
use ornithopter_wing::Wing;

const SIM_SECONDS: f64 = 20.0;
const REPEATS: usize = 3;

/// Best (wall, CPU) seconds of `REPEATS` runs of `run`, which returns false on failure.
fn best_of(mut run: impl FnMut() -> bool) -> Option<(f64, f64)> {
    let (mut wall, mut cpu) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..REPEATS {
        let c0 = thread_cpu_s();
        let start = Instant::now();
        if !run() {
            return None;
        }
        wall = wall.min(start.elapsed().as_secs_f64());
        if let (Some(a), Some(b)) = (c0, thread_cpu_s()) {
            cpu = cpu.min(b - a);
        }
    }
    Some((wall, cpu))
}

/// The lock-step engine over `SIM_SECONDS` (as `run_embedded`, frames to a checksum).
fn engine(cfg: &Config) -> Option<(f64, f64)> {
    let steps = (SIM_SECONDS * 1e9 / cfg.step_ns() as f64) as u64;
    let mut cfg = cfg.clone();
    cfg.sim.duration_s = SIM_SECONDS;
    let cfg = &cfg;
    let start = Instant::now();
    let built = Engine::new(cfg).ok()?;
    println!(
        "  (engine construction {:.1} ms, not timed below)",
        start.elapsed().as_secs_f64() * 1e3
    );
    best_of(|| {
        let mut e = built.clone();
        let mut checksum = 0.0;
        let mut frames = Vec::new();
        let mut done = 0;
        while done < steps {
            if e.exchange(&mut frames).is_err() {
                return false;
            }
            if frames.is_empty() {
                break;
            }
            for frame in &frames {
                checksum += frame.wings[0].wrench.force_n[0];
            }
            done += frames.len() as u64;
        }
        black_box(checksum);
        true
    })
}

/// One drivetrain against hinge dampers (the bench_motor load).
fn drivetrain(cfg: &Config) -> Option<(f64, f64)> {
    let h_ns = cfg.step_ns();
    let steps = (SIM_SECONDS * 1e9 / h_ns as f64) as u64;
    let built = Drivetrain::new(Side::Left, cfg).ok()?;
    best_of(|| {
        let mut d = built.clone();
        for _ in 0..steps {
            let f = d.flow();
            if d.advance(&damper_load(&f), h_ns).is_err() {
                return false;
            }
        }
        black_box(d.state());
        true
    })
}

/// One wing on harmonic flapping (γ2 = −A1·sin λ: the nominal A2 = A1, Ω = 180°).
fn wing(cfg: &Config) -> Option<(f64, f64)> {
    let h_ns = cfg.step_ns();
    let steps = (SIM_SECONDS * 1e9 / h_ns as f64) as i64;
    let flap = HarmonicFlap::new(cfg);
    let odom = tunnel_odometry(cfg);
    let built = Wing::new(Side::Left, cfg).ok()?;
    best_of(|| {
        let mut wing = built.clone();
        let mut checksum = 0.0;
        for k in 0..steps {
            let flow = flap.flow(k * h_ns);
            checksum += wing.respond(&flow, &odom).wrench.force_n[0];
            if wing.advance(h_ns).is_err() {
                return false;
            }
        }
        black_box(checksum);
        true
    })
}

fn report(label: &str, cfg: &Config, timing: Option<(f64, f64)>) {
    let Some((wall, cpu)) = timing else {
        println!("{label:<52} failed");
        return;
    };
    let steps = SIM_SECONDS * 1e9 / cfg.step_ns() as f64;
    println!(
        "{label:<52} h = {:.3} ms: CPU {:>6.0}x ({:>5.0} ns/step), wall {:>6.0}x",
        cfg.sim.step_s * 1e3,
        SIM_SECONDS / cpu,
        cpu * 1e9 / steps,
        SIM_SECONDS / wall,
    );
}

fn main() {
    // `cargo bench` passes `--bench`; nothing else to parse.
    // Fast-study setting: a 4° stall transition makes the loads smooth, so 1 ms keeps cycle
    // means within 0.1 % of the h → 0 limit (docs/convergence.md).
    let fast = full_model(&["aero.stall_blend_deg=4", "sim.step_s=0.001"]);
    let configs = (
        full_model(&[]),
        full_model(&["sim.step_s=0.00025"]),
        full_model(&["sim.step_s=0.0005"]),
        nominal(&[]),
        nominal(&["drive.mode=voltage", "kinematics.mode=linkage"]),
        nominal(&["wing.torsion=modal"]),
        nominal(&["wing.torsion=rigid"]),
    );
    let (Ok(full), Ok(full_250), Ok(full_500), Ok(nom), Ok(motor), Ok(modal), Ok(rigid)) = configs
    else {
        eprintln!("bench configs do not validate");
        std::process::exit(2);
    };
    let Ok(fast) = fast else {
        eprintln!("bench configs do not validate");
        std::process::exit(2);
    };
    println!("{SIM_SECONDS} s simulated, best of {REPEATS}, one thread; target: full model ≥ 500x");
    let full_t = engine(&full);
    report(
        "full model (voltage, linkage, modal, free body)",
        &full,
        full_t,
    );
    report(
        "full model, coupling step 0.25 ms",
        &full_250,
        engine(&full_250),
    );
    report(
        "full model, coupling step 0.5 ms",
        &full_500,
        engine(&full_500),
    );
    report(
        "full model, 4° stall transition, coupling step 1 ms",
        &fast,
        engine(&fast),
    );
    report("nominal wind-tunnel case (defaults)", &nom, engine(&nom));
    report(
        "one drivetrain alone (voltage, linkage)",
        &motor,
        drivetrain(&motor),
    );
    let wing_t = wing(&modal);
    report("one wing alone (respond + advance, modal)", &modal, wing_t);
    report(
        "one wing alone (respond + advance, rigid)",
        &rigid,
        wing(&rigid),
    );
    if let (Some((_, f)), Some((_, w))) = (full_t, wing_t) {
        println!(
            "CPU ratio full / wing-alone real-time factor:        {:.3}",
            w / f
        );
    }
}
