//! Real-time factor of the embedded model on one core: `cargo bench -p ornithopter_benches`.
//!
//! Prints, for the full model (two wings, modal torsion, voltage drive, linkage, free body),
//! the paper's nominal case and the wing alone, the simulated seconds per wall second at the
//! default coupling step. The target of the full model is ≥ 500×.

use std::hint::black_box;
use std::time::Instant;

use ornithopter_benches::{full_model, nominal};
use ornithopter_config::Config;
use ornithopter_lockstep::{run_embedded, Control};
use ornithopter_msgs::{JointFlow, Odometry, Side};
use ornithopter_wing::Wing;

const SIM_SECONDS: f64 = 20.0;
const REPEATS: usize = 3;

fn rtf_engine(cfg: &Config) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..REPEATS {
        let mut cfg = cfg.clone();
        cfg.sim.duration_s = SIM_SECONDS;
        let mut checksum = 0.0;
        let start = Instant::now();
        let result = run_embedded(&cfg, &mut |f| {
            checksum += f.wings[0].wrench.force_n[0];
            Control::Continue
        });
        let wall = start.elapsed().as_secs_f64();
        black_box(checksum);
        if let Err(e) = result {
            eprintln!("run failed: {e}");
            return 0.0;
        }
        best = best.min(wall);
    }
    SIM_SECONDS / best
}

fn rtf_wing(cfg: &Config) -> f64 {
    let h_ns = cfg.step_ns();
    let steps = (SIM_SECONDS * 1e9 / h_ns as f64) as i64;
    let omega = 2.0 * std::f64::consts::PI * cfg.kinematics.frequency_hz;
    let a1 = cfg.kinematics.amplitude_inner_deg.to_radians();
    let odom = Odometry {
        orientation_xyzw: [0.0, 0.0, 0.0, 1.0],
        velocity_mps: [cfg.flight.speed_mps, 0.0, 0.0],
        ..Odometry::default()
    };
    let mut best = f64::INFINITY;
    for _ in 0..REPEATS {
        let Ok(mut wing) = Wing::new(Side::Left, cfg) else {
            return 0.0;
        };
        let mut checksum = 0.0;
        let start = Instant::now();
        for k in 0..steps {
            let t = (k * h_ns) as f64 * 1e-9;
            let (s, c) = (omega * t).sin_cos();
            let flow = JointFlow {
                stamp_ns: k * h_ns,
                gamma_rad: [a1 * s, -a1 * s],
                dgamma_radps: [a1 * omega * c, -a1 * omega * c],
                lambda_rad: omega * t,
                dlambda_radps: omega,
            };
            let out = wing.respond(&flow, &odom);
            checksum += out.wrench.force_n[0];
            if wing.advance(h_ns).is_err() {
                return 0.0;
            }
        }
        black_box(checksum);
        best = best.min(start.elapsed().as_secs_f64());
    }
    SIM_SECONDS / best
}

fn main() {
    // `cargo bench` passes `--bench`; nothing else to parse.
    let (Ok(full), Ok(nom)) = (full_model(&[]), nominal(&[])) else {
        eprintln!("bench configs do not validate");
        std::process::exit(2);
    };
    let h_ms = full.sim.step_s * 1e3;
    let full_rtf = rtf_engine(&full);
    let nominal_rtf = rtf_engine(&nom);
    let wing_rtf = rtf_wing(&nom);
    let mut rigid = nom.clone();
    rigid.wing.torsion = ornithopter_config::TorsionMode::Rigid;
    let rigid_rtf = rtf_wing(&rigid);
    // One respond + advance per coupling step: cost per call = h / real-time factor.
    let ns_per_call = |rtf: f64| nom.sim.step_s * 1e9 / rtf;
    println!(
        "coupling step h = {h_ms} ms, {SIM_SECONDS} s simulated, best of {REPEATS}, one thread"
    );
    println!("full model (voltage, linkage, modal, free body): {full_rtf:>10.0} x real time (target 500)");
    println!("nominal wind-tunnel case (ideal, harmonic):      {nominal_rtf:>10.0} x real time");
    println!(
        "one wing alone (respond + advance, modal):       {wing_rtf:>10.0} x real time ({:.0} ns per respond+advance)",
        ns_per_call(wing_rtf)
    );
    println!(
        "one wing alone (respond + advance, rigid):       {rigid_rtf:>10.0} x real time ({:.0} ns per respond+advance)",
        ns_per_call(rigid_rtf)
    );
    println!(
        "ratio full / wing-alone:                         {:>10.3}",
        full_rtf / wing_rtf
    );
}
