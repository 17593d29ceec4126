//! Fixed-count runs of one component for instruction counting and timing:
//! `cargo run --release -p ornithopter_benches --bin profile -- CASE [STEPS] [STEP_S]
//! [KEY=VALUE ...]`.
//!
//! CASE is one of `motor-ideal`, `motor-voltage-harmonic`, `motor-voltage-linkage`,
//! `wing-modal`, `full` (two wings, modal torsion, voltage drive, linkage, free body, through
//! the lock-step engine), and `wing-modal-scalar`, `full-scalar`: the same on the scalar strip
//! loop (`StripKernel::Scalar`) instead of the vectorised one; `strips-avx2`, `strips-sse2`,
//! `strips-scalar`: the strip loop of one wing alone (`lanes::evaluate` on either
//! instruction set, `aero::evaluate_totals`) on the nominal flapping, twist zero. STEPS
//! defaults to 20000, STEP_S to the configured `sim.step_s`; further arguments are
//! `KEY=VALUE` overrides (e.g. `sim.exchange_step_s=0.000125`).
//! Prints the wall-clock and the thread's CPU ns per step of the timed loop, which is the only
//! function `run_loop` so that `valgrind --tool=callgrind --toggle-collect='*run_loop*'` counts the
//! instructions of the steps alone (construction, e.g. the linkage synthesis, excluded).

use std::hint::black_box;
use std::time::Instant;

use ornithopter_benches::{
    damper_load, full_model, nominal, thread_cpu_s, tunnel_odometry, HarmonicFlap,
};
use ornithopter_config::Config;
use ornithopter_lockstep::Engine;
use ornithopter_motor::Drivetrain;
use ornithopter_msgs::STRIPS;
use ornithopter_msgs::{JointFlow, Odometry, Side};
use ornithopter_wing::aero;
use ornithopter_wing::lanes::{self, StripKernel, StripLanes};
use ornithopter_wing::Wing;

enum Case {
    Motor(Box<Drivetrain>),
    /// The wing, its input flows (one per step, made before the timed loop), the odometry.
    Wing(Box<(Wing, Vec<JointFlow>, Odometry)>),
    Full(Box<Engine>),
    /// Strip lanes (`None`: the scalar loop), the wing they belong to, its config.
    Strips(Box<(Option<StripLanes>, Wing, Config)>),
}

#[inline(never)]
fn run_loop(case: &mut Case, steps: u64, h_ns: i64) -> f64 {
    let mut checksum = 0.0;
    match case {
        Case::Motor(d) => {
            for _ in 0..steps {
                let f = d.flow();
                if d.advance(&damper_load(&f), h_ns).is_err() {
                    return f64::NAN;
                }
                checksum += f.gamma_rad[0];
            }
        }
        Case::Wing(triple) => {
            let (w, flows, odom) = &mut **triple;
            for flow in flows.iter() {
                checksum += w.respond(flow, odom).wrench.force_n[0];
                if w.advance(h_ns).is_err() {
                    return f64::NAN;
                }
            }
        }
        Case::Strips(triple) => {
            let (lanes, w, cfg) = &**triple;
            let flap = HarmonicFlap::new(cfg);
            let odom = tunnel_odometry(cfg);
            let (table, model) = (w.strip_table(), w.aero_model());
            let twist = [0.0; STRIPS];
            let mut alpha = [0.0; STRIPS];
            for k in 0..steps as i64 {
                let flow = flap.flow(k * h_ns);
                let t = match lanes {
                    Some(l) => lanes::evaluate(l, table, model, &flow, &odom, &twist, &mut alpha),
                    None => aero::evaluate_totals(table, model, &flow, &odom, &twist, &mut alpha),
                };
                checksum += t.force_n.x;
            }
        }
        Case::Full(e) => {
            let mut frames = Vec::new();
            let mut done = 0;
            while done < steps {
                if e.exchange(&mut frames).is_err() {
                    return f64::NAN;
                }
                if frames.is_empty() {
                    break;
                }
                for frame in &frames {
                    checksum += frame.wings[0].wrench.force_n[0];
                }
                done += frames.len() as u64;
            }
        }
    }
    checksum
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = args.first().map(String::as_str).unwrap_or("full");
    let name = match arg
        .strip_suffix("-scalar")
        .filter(|_| !arg.starts_with("strips-"))
    {
        Some(base) => {
            StripKernel::set_default(StripKernel::Scalar);
            base
        }
        None => arg,
    };
    let steps: u64 = args
        .get(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(20_000);
    let step = args.get(2).map(|s| format!("sim.step_s={s}"));
    let mut extra: Vec<&str> = step.iter().map(String::as_str).collect();
    extra.extend(args.iter().skip(3).map(String::as_str));
    let motor_sets: &[&str] = match name {
        "motor-ideal" => &["drive.mode=ideal", "kinematics.mode=harmonic"],
        "motor-voltage-harmonic" => &["drive.mode=voltage", "kinematics.mode=harmonic"],
        "motor-voltage-linkage" => &["drive.mode=voltage", "kinematics.mode=linkage"],
        _ => &[],
    };
    extra.extend_from_slice(motor_sets);
    let mut case = match name {
        "wing-modal" => {
            let cfg = nominal(&[&["wing.torsion=modal"], &extra[..]].concat())?;
            let flows = HarmonicFlap::new(&cfg).flows(steps, cfg.step_ns());
            let odom = tunnel_odometry(&cfg);
            Case::Wing(Box::new((Wing::new(Side::Left, &cfg)?, flows, odom)))
        }
        "full" => {
            let mut cfg = full_model(&extra)?;
            cfg.sim.duration_s = (steps as i64 * cfg.step_ns()) as f64 * 1e-9;
            Case::Full(Box::new(Engine::new(&cfg)?))
        }
        "strips-avx2" | "strips-sse2" | "strips-scalar" => {
            let cfg = nominal(&extra)?;
            let w = Wing::new(Side::Left, &cfg)?;
            let lanes = match name {
                "strips-avx2" => Some(StripLanes::new(w.strip_table())),
                "strips-sse2" => Some(StripLanes::baseline(w.strip_table())),
                _ => None,
            };
            if let Some(l) = &lanes {
                if !name.ends_with(l.isa()) {
                    return Err(format!("{name}: this CPU runs the lanes on {}", l.isa()).into());
                }
            }
            Case::Strips(Box::new((lanes, w, cfg)))
        }
        _ if !motor_sets.is_empty() => {
            Case::Motor(Box::new(Drivetrain::new(Side::Left, &nominal(&extra)?)?))
        }
        other => return Err(format!("unknown case {other}").into()),
    };
    let h_ns = nominal(&extra)?.step_ns();
    let cpu0 = thread_cpu_s();
    let start = Instant::now();
    let checksum = run_loop(&mut case, steps, h_ns);
    let ns = start.elapsed().as_nanos() as f64 / steps as f64;
    let cpu_ns = match (cpu0, thread_cpu_s()) {
        (Some(a), Some(b)) => (b - a) * 1e9 / steps as f64,
        _ => f64::NAN,
    };
    black_box(checksum);
    println!(
        "{arg}: {steps} steps of {} ms: wall {ns:.0} ns/step (real-time factor {:.0}), \
         CPU {cpu_ns:.0} ns/step (real-time factor {:.0})",
        h_ns as f64 * 1e-6,
        h_ns as f64 / ns,
        h_ns as f64 / cpu_ns
    );
    Ok(())
}
