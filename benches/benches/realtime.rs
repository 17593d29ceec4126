//! Real-time factor of the embedded model on one core: `cargo bench -p ornithopter_benches`.
//!
//! Prints, in one run:
//! - the full model (two wings, modal torsion, voltage drive, linkage, free body) at the
//!   default coupling step, on the vectorised strip loop and on the scalar one (the same code
//!   with `StripKernel::Scalar`, the same bits), and their ratio; then at the first releases'
//!   defaults (the stall at the step's instant, 0.125 ms), at 0.25 ms, and with the smooth
//!   stall transition at the step `ornithopter run` recommends for it and at 1 ms;
//! - the nominal case, one drivetrain alone, one wing alone (both strip loops, and rigid);
//! - how busy the machine was meanwhile (`/proc/stat`: everything but this bench, and the
//!   hypervisor's steal), and each target met or not;
//! - instructions per strip and per step, counted by callgrind (valgrind) on the `profile`
//!   binary next to this one: load-independent, unlike the clocks.
//!
//! Two clocks: the wall clock, and the thread's CPU time (on a machine shared with other work
//! the wall clock also counts the time other processes held the core; the CPU figure is the
//! one to compare between runs). Only the stepping is timed: construction (the linkage
//! synthesis and the kinematics tables) is printed apart. Targets (one idle core): full
//! model ≥ 500x at the default step, one wing ≥ 1500x.

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use ornithopter_benches::machine::{cpu_model, Load, MachineTicks};
use ornithopter_benches::{
    damper_load, full_model, nominal, thread_cpu_s, tunnel_odometry, HarmonicFlap,
};
use ornithopter_config::Config;
use ornithopter_lockstep::Engine;
use ornithopter_motor::Drivetrain;
use ornithopter_msgs::{Side, STRIPS};
use ornithopter_wing::geometry::StripTable;
use ornithopter_wing::lanes::{StripKernel, StripLanes};
use ornithopter_wing::{step_advice, Wing};

const SIM_SECONDS: f64 = 20.0;
/// The targets, real-time factors on one idle core.
const FULL_TARGET: f64 = 500.0;
const WING_TARGET: f64 = 1500.0;
const REPEATS: usize = 3;
/// Steps of each callgrind run.
const COUNTED_STEPS: u64 = 2000;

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

/// The lock-step engine over `SIM_SECONDS` (as `run_embedded`, frames to a checksum), its
/// wings on `kernel`.
fn engine(cfg: &Config, kernel: StripKernel) -> Option<(f64, f64)> {
    let steps = (SIM_SECONDS * 1e9 / cfg.step_ns() as f64) as u64;
    let mut cfg = cfg.clone();
    cfg.sim.duration_s = SIM_SECONDS;
    let cfg = &cfg;
    StripKernel::set_default(kernel);
    let start = Instant::now();
    let built = Engine::new(cfg).ok();
    StripKernel::set_default(StripKernel::Lanes);
    let built = built?;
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
fn wing(cfg: &Config, kernel: StripKernel) -> Option<(f64, f64)> {
    let h_ns = cfg.step_ns();
    let steps = (SIM_SECONDS * 1e9 / h_ns as f64) as u64;
    // The input made before the timed runs: they time the wing, not the flapping's sin_cos.
    let flows = HarmonicFlap::new(cfg).flows(steps, h_ns);
    let odom = tunnel_odometry(cfg);
    let mut built = Wing::new(Side::Left, cfg).ok()?;
    built.set_strip_kernel(kernel);
    best_of(|| {
        let mut wing = built.clone();
        let mut checksum = 0.0;
        for flow in &flows {
            checksum += wing.respond(flow, &odom).wrench.force_n[0];
            if wing.advance(h_ns).is_err() {
                return false;
            }
        }
        black_box(checksum);
        true
    })
}

/// Prints one row; returns the CPU real-time factor.
fn report(label: &str, cfg: &Config, timing: Option<(f64, f64)>) -> Option<f64> {
    let Some((wall, cpu)) = timing else {
        println!("{label:<58} failed");
        return None;
    };
    let steps = SIM_SECONDS * 1e9 / cfg.step_ns() as f64;
    println!(
        "{label:<58} h = {:.3} ms: CPU {:>6.0}x ({:>5.0} ns/step), wall {:>6.0}x",
        cfg.sim.step_s * 1e3,
        SIM_SECONDS / cpu,
        cpu * 1e9 / steps,
        SIM_SECONDS / wall,
    );
    Some(SIM_SECONDS / cpu)
}

/// Instructions callgrind counts inside the functions matching `toggle` over
/// `COUNTED_STEPS` steps of `profile CASE`, or why not.
fn callgrind(profile: &Path, case: &str, toggle: &str) -> Result<f64, String> {
    let out_file = std::env::temp_dir().join(format!(
        "ornithopter-callgrind-{}-{case}",
        std::process::id()
    ));
    let output = Command::new("valgrind")
        .arg("--tool=callgrind")
        .arg(format!("--toggle-collect={toggle}"))
        .arg(format!("--callgrind-out-file={}", out_file.display()))
        .arg(profile)
        .arg(case)
        .arg(COUNTED_STEPS.to_string())
        .output()
        .map_err(|e| format!("valgrind: {e}"))?;
    let _ = std::fs::remove_file(&out_file);
    let stderr = String::from_utf8_lossy(&output.stderr);
    // "==PID== Collected : N"
    stderr
        .lines()
        .find_map(|l| l.split("Collected :").nth(1))
        .and_then(|n| n.trim().replace(',', "").parse::<f64>().ok())
        .ok_or_else(|| format!("no count from valgrind ({})", output.status))
}

fn profile_binary() -> Option<PathBuf> {
    // target/release/deps/realtime-HASH → target/release/profile
    let exe = std::env::current_exe().ok()?;
    let release = exe.parent()?.parent()?;
    Some(release.join("profile")).filter(|p| p.exists())
}

fn instructions() {
    let Some(profile) = profile_binary() else {
        println!("instructions: no `profile` binary (cargo build --release -p ornithopter_benches --bins)");
        return;
    };
    let n = COUNTED_STEPS as f64;
    let strip_loop = |case: &str, function: &str| {
        callgrind(&profile, case, function).map(|ir| ir / (n * STRIPS as f64))
    };
    let per_step = |case: &str| callgrind(&profile, case, "*run_loop*").map(|ir| ir / n);
    let (lanes_fn, scalar_fn) = (
        "ornithopter_wing::lanes::evaluate",
        "ornithopter_wing::aero::evaluate_totals",
    );
    let avx2 = strip_loop("strips-avx2", lanes_fn);
    let sse2 = strip_loop("strips-sse2", lanes_fn);
    let scalar = strip_loop("strips-scalar", scalar_fn);
    let rows = [
        (
            "strip loop alone (lanes | evaluate_totals), per strip",
            avx2.clone().or_else(|_| sse2.clone()),
            scalar.clone(),
        ),
        ("strip loop alone on SSE2 lanes, per strip", sse2, scalar),
        (
            "one wing step (respond + advance), per step",
            per_step("wing-modal"),
            per_step("wing-modal-scalar"),
        ),
        (
            "full model step, per step",
            per_step("full"),
            per_step("full-scalar"),
        ),
    ];
    println!("\ninstructions (callgrind, {COUNTED_STEPS} steps at the default step)        vectorised     scalar  scalar/vectorised");
    for (label, lanes, scalar) in rows {
        match (lanes, scalar) {
            (Ok(l), Ok(s)) => println!("{label:<58} {l:>10.0} {s:>10.0} {:>10.2}", s / l),
            (Err(e), _) | (_, Err(e)) => println!("{label:<58} {e}"),
        }
    }
}

/// The cases timed: the full model at the default step and at the first releases' (the
/// stall at the step's instant, 0.125 ms), at 0.25 ms and with the smooth transition; the
/// nominal case the same two ways; a drivetrain and a wing alone.
struct Cases {
    full: Config,
    /// `aero.stall_sampling: point` at 0.125 ms: the defaults of the first releases.
    full_point: Config,
    full_250: Config,
    fast: Config,
    fast_1ms: Config,
    nom: Config,
    nom_point: Config,
    /// The nominal case with the dynamic-stall lag of config/paper_dynamic_stall.yaml at
    /// that profile's step and sampling (the cost does not depend on the lag's value).
    nom_lag: Config,
    motor: Config,
    modal: Config,
    rigid: Config,
}

/// The first releases' defaults.
const POINT: [&str; 2] = ["aero.stall_sampling=point", "sim.step_s=0.000125"];

impl Cases {
    fn new() -> Result<Self, ornithopter_config::ConfigError> {
        // The step recommended for the 4° stall transition.
        let h = step_advice(&full_model(&["aero.stall_blend_deg=4"])?).step_s;
        let lag = "aero.separation_lag_chords=2.737";
        Ok(Self {
            full: full_model(&[])?,
            full_point: full_model(&POINT)?,
            full_250: full_model(&["sim.step_s=0.00025"])?,
            fast: full_model(&["aero.stall_blend_deg=4", &format!("sim.step_s={h}")])?,
            fast_1ms: full_model(&["aero.stall_blend_deg=4", "sim.step_s=0.001"])?,
            nom: nominal(&[])?,
            nom_point: nominal(&POINT)?,
            nom_lag: nominal(&[lag, POINT[0], POINT[1]])?,
            motor: nominal(&["drive.mode=voltage", "kinematics.mode=linkage"])?,
            modal: nominal(&["wing.torsion=modal"])?,
            rigid: nominal(&["wing.torsion=rigid"])?,
        })
    }
}

/// One case on both strip loops: (lanes, scalar) real-time factors, the scalar run labelled
/// `"{label}, scalar strip loop"`.
fn on_both_kernels(
    label: &str,
    cfg: &Config,
    run: fn(&Config, StripKernel) -> Option<(f64, f64)>,
) -> (Option<f64>, Option<f64>) {
    (
        report(label, cfg, run(cfg, StripKernel::Lanes)),
        report(
            &format!("{label}, scalar strip loop"),
            cfg,
            run(cfg, StripKernel::Scalar),
        ),
    )
}

/// Prints the CPU speed-up of the vectorised loop for one (lanes, scalar) pair.
fn speed_up(what: &str, (lanes, scalar): (Option<f64>, Option<f64>)) {
    if let (Some(l), Some(s)) = (lanes, scalar) {
        println!(
            "{:<58}{:.2}",
            format!("CPU speed-up of the vectorised strip loop, {what}:"),
            l / s
        );
    }
}

/// Times every case and prints the real-time factors, then the ratios measured in this run;
/// returns the CPU real-time factors of the full model at the default step and of one modal
/// wing.
fn timings(c: &Cases) -> (Option<f64>, Option<f64>) {
    let full = on_both_kernels(
        "full model (voltage, linkage, modal, free body)",
        &c.full,
        engine,
    );
    let full_point = report(
        "full model, stall at the step's instant (first releases)",
        &c.full_point,
        engine(&c.full_point, StripKernel::Lanes),
    );
    report(
        "full model, coupling step 0.25 ms",
        &c.full_250,
        engine(&c.full_250, StripKernel::Lanes),
    );
    report(
        "full model, 4° stall transition, recommended step",
        &c.fast,
        engine(&c.fast, StripKernel::Lanes),
    );
    report(
        "full model, 4° stall transition, coupling step 1 ms",
        &c.fast_1ms,
        engine(&c.fast_1ms, StripKernel::Lanes),
    );
    let nom = report(
        "nominal wind-tunnel case (defaults)",
        &c.nom,
        engine(&c.nom, StripKernel::Lanes),
    );
    let nom_point = report(
        "nominal case, stall at the step's instant (first releases)",
        &c.nom_point,
        engine(&c.nom_point, StripKernel::Lanes),
    );
    let lagged = on_both_kernels(
        "nominal case, dynamic-stall lag 2.7 chords",
        &c.nom_lag,
        engine,
    );
    report(
        "one drivetrain alone (voltage, linkage)",
        &c.motor,
        drivetrain(&c.motor),
    );
    let one_wing = on_both_kernels("one wing alone (respond + advance, modal)", &c.modal, wing);
    report(
        "one wing alone (respond + advance, rigid)",
        &c.rigid,
        wing(&c.rigid, StripKernel::Lanes),
    );
    speed_up("full model", full);
    speed_up("one wing", one_wing);
    speed_up("dynamic stall", lagged);
    for (what, now, before) in [
        ("full model", full.0, full_point),
        ("nominal case", nom, nom_point),
    ] {
        if let (Some(n), Some(b)) = (now, before) {
            println!(
                "{:<58}{:.2}",
                format!("CPU speed-up of the default over the first releases', {what}:"),
                n / b
            );
        }
    }
    let (full_lanes, wing_lanes) = (full.0, one_wing.0);
    if let (Some(f), Some(w)) = (full_lanes, wing_lanes) {
        println!(
            "CPU ratio one-wing / full-model real-time factor:        {:.3}",
            w / f
        );
    }
    (full_lanes, wing_lanes)
}

fn main() {
    // `cargo bench` passes `--bench`; nothing else to parse.
    let Ok(cases) = Cases::new() else {
        eprintln!("bench configs do not validate");
        std::process::exit(2);
    };
    let isa = StripLanes::new(&StripTable::new(Side::Left, &cases.full.wing)).isa();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!(
        "{SIM_SECONDS} s simulated, best of {REPEATS}, one thread; strip loop on {isa}; {} ({cores} cores); \
         targets (idle core): full model ≥ {FULL_TARGET}x, one wing ≥ {WING_TARGET}x",
        cpu_model()
    );
    let (ticks, cpu0, wall0) = (MachineTicks::read(), thread_cpu_s(), Instant::now());
    let (full, one_wing) = timings(&cases);
    machine_load(ticks, cpu0, wall0.elapsed().as_secs_f64(), cores);
    for (what, rtf, target) in [
        ("full model at the default step", full, FULL_TARGET),
        ("one wing (modal)", one_wing, WING_TARGET),
    ] {
        match rtf {
            Some(r) => println!(
                "{:<58}{r:.0}x of {target}x: {}",
                format!("target, {what}:"),
                if r >= target { "met" } else { "not met" }
            ),
            None => println!("target, {what}: not measured (the run failed)"),
        }
    }
    instructions();
}

/// Prints how busy the machine was while the cases were timed (from `/proc/stat`), the
/// bench's own thread apart: the targets are for an idle machine, and a share of more than
/// a few percent for everything else, or any steal, says the numbers above are low.
fn machine_load(ticks: Option<MachineTicks>, cpu0: Option<f64>, wall_s: f64, cores: usize) {
    let (Some(before), Some(after), Some(c0), Some(c1)) =
        (ticks, MachineTicks::read(), cpu0, thread_cpu_s())
    else {
        println!("machine load over the timed runs: not readable (/proc/stat)");
        return;
    };
    let Some(load) = Load::between(&before, &after) else {
        return;
    };
    let own = (c1 - c0) / (wall_s * cores as f64);
    let others = (load.busy - own).max(0.0);
    let idle = others < 0.05 && load.steal < 0.01;
    println!(
        "machine over the timed runs (/proc/stat): {:.1} % of all cores busy, this bench {:.1} %, \
         everything else {:.1} %, steal {:.1} %: {}",
        load.busy * 100.0,
        own * 100.0,
        others * 100.0,
        load.steal * 100.0,
        if idle {
            "idle apart from the bench"
        } else {
            "NOT idle: the real-time factors above are low"
        }
    );
}
