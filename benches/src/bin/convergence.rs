//! Coupling-step convergence study: `cargo run --release -p ornithopter_benches --bin convergence`.
//!
//! Runs a case for a fixed time at a ladder of coupling steps h and compares the same cycles
//! (by index, after the start-up transient) across h. The h → 0 limit of each cycle mean is
//! estimated by Richardson extrapolation from the two finest steps, with the order observed on
//! the three finest (clamped to 1..4). Each step's row is the worst deviation over those cycles,
//! so a mean that ripples from cycle to cycle (the stall jumps of eq 45-46 fall at a different
//! place of the step grid in each cycle when h does not divide the period) counts at its worst.
//! Force means are relative to |mean Fx| of the limit (mean Fz is near zero at α0 = 0), powers
//! and efficiency relative to themselves. The default `sim.step_s` must stay within 0.1 %.

use ornithopter_aggregator::Aggregator;
use ornithopter_benches::{full_model, nominal};
use ornithopter_config::{Config, ConfigError, Overrides};
use ornithopter_lockstep::{run_embedded, Control, EngineError};
use ornithopter_msgs::CycleMetrics;
use ornithopter_wing::step_advice;

/// The stall jumps loaded at the step's instant (the first releases' setting, which the
/// default ladder and the blend ladder's jump rows measure).
const POINT: &str = "aero.stall_sampling=point";

const STEPS_MS: [f64; 7] = [2.0, 1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125];
/// Run length, s, and the first cycle compared (start-up transient of torsion and drive).
const DURATION_S: f64 = 2.5;
const FIRST_CYCLE: usize = 7;
/// Cycles compared.
const CYCLES: usize = 6;

fn metrics(c: &CycleMetrics) -> [f64; 5] {
    [
        c.mean_fx_n,
        c.mean_fz_n,
        c.p_flap_w,
        c.p_useful_w,
        c.efficiency,
    ]
}
const NAMES: [&str; 5] = [
    "mean_fx_n",
    "mean_fz_n",
    "p_flap_w",
    "p_useful_w",
    "efficiency",
];

/// Why one step of the ladder gave no row.
#[derive(Debug, thiserror::Error)]
enum PointError {
    /// The step makes an invalid config.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The run failed.
    #[error(transparent)]
    Engine(#[from] EngineError),
    /// The run closed fewer cycles than the study compares.
    #[error("only {0} cycles closed")]
    TooFewCycles(usize),
}

/// Cycle means of cycles FIRST_CYCLE.. FIRST_CYCLE + CYCLES of one run.
fn cycles_at(base: &Config, h_ms: f64) -> Result<Vec<[f64; 5]>, PointError> {
    let mut cfg = base.clone();
    cfg.sim.step_s = h_ms * 1e-3;
    // The integration step alone: the bonds exchanged every step (docs/coupling.md).
    cfg.sim.exchange_step_s = cfg.sim.step_s;
    cfg.sim.duration_s = DURATION_S;
    cfg.validate()?;
    let mut agg = Aggregator::new(&cfg);
    run_embedded(&cfg, &mut |f| {
        agg.ingest(f);
        Control::Continue
    })?;
    let got: Vec<[f64; 5]> = agg
        .cycles()
        .iter()
        .skip(FIRST_CYCLE)
        .take(CYCLES)
        .map(metrics)
        .collect();
    if got.len() < CYCLES {
        return Err(PointError::TooFewCycles(agg.cycles().len()));
    }
    Ok(got)
}

/// Prints the table of one case; returns the largest step whose every cycle mean is within
/// 0.1 % of the limit (if any).
fn study(name: &str, base: &Config) -> Option<f64> {
    println!("\n## {name}");
    let mut rows: Vec<(f64, Vec<[f64; 5]>)> = Vec::new();
    for h_ms in STEPS_MS {
        match cycles_at(base, h_ms) {
            Ok(c) => rows.push((h_ms, c)),
            Err(e) => println!("h = {h_ms} ms: {e}"),
        }
    }
    if rows.len() < 3 {
        println!("too few runs");
        return None;
    }
    let n = rows.len();
    // Richardson limit per cycle and metric; order from the cycle-averaged differences.
    let avg = |r: &Vec<[f64; 5]>, i: usize| r.iter().map(|c| c[i]).sum::<f64>() / r.len() as f64;
    let mut order = [1.0; 5];
    for (i, p) in order.iter_mut().enumerate() {
        let d1 = avg(&rows[n - 2].1, i) - avg(&rows[n - 3].1, i);
        let d2 = avg(&rows[n - 1].1, i) - avg(&rows[n - 2].1, i);
        if d1 != 0.0 && d2 != 0.0 && d1 / d2 > 1.0 {
            *p = (d1 / d2).log2().clamp(1.0, 4.0);
        }
    }
    let limit: Vec<[f64; 5]> = (0..CYCLES)
        .map(|c| {
            let mut l = [0.0; 5];
            for i in 0..5 {
                let fine = rows[n - 1].1[c][i];
                let coarse = rows[n - 2].1[c][i];
                l[i] = fine + (fine - coarse) / (2f64.powf(order[i]) - 1.0);
            }
            l
        })
        .collect();
    print!("{:>9}", "h_ms");
    for nm in NAMES {
        print!(" {nm:>14}");
    }
    println!("   worst");
    let mut largest: Option<f64> = None;
    for (h, cycles) in &rows {
        print!("{h:>9}");
        let mut worst_all: f64 = 0.0;
        for i in 0..5 {
            let mut worst: f64 = 0.0;
            for (c, lim) in cycles.iter().zip(&limit) {
                let scale = if i < 2 { lim[0].abs() } else { lim[i].abs() }.max(1e-12);
                worst = worst.max(((c[i] - lim[i]) / scale).abs());
            }
            worst_all = worst_all.max(worst);
            print!(" {worst:>14.3e}");
        }
        // Rows run coarse to fine: the answer is the coarsest row after which all pass.
        if worst_all <= 1e-3 {
            largest = largest.or(Some(*h));
        } else {
            largest = None;
        }
        println!(
            "   {worst_all:.3e}{}",
            if worst_all <= 1e-3 {
                "  within 0.1 %"
            } else {
                ""
            }
        );
    }
    print!("{:>9}", "limit");
    for i in 0..5 {
        let l = limit.iter().map(|c| c[i]).sum::<f64>() / CYCLES as f64;
        print!(" {l:>14.6}");
    }
    println!("   (mean over the compared cycles)");
    print!("{:>9}", "order");
    for p in order {
        print!(" {p:>14.2}");
    }
    println!();
    largest
}

/// `convergence blend`: the step rule of `ornithopter run` (its note on `sim.step_s`,
/// `ornithopter_wing::step_advice`), measured over the stall transition widths and the
/// cases it covers.
fn blend_ladder() {
    header();
    for extra in [
        "kinematics.frequency_hz=8",
        "kinematics.amplitude_inner_deg=60",
    ] {
        for width in ["0", "4"] {
            let set = format!("aero.stall_blend_deg={width}");
            if let Ok(c) = nominal(&[set.as_str(), extra, POINT]) {
                study(&format!("nominal, {width}° stall transition, {extra}"), &c);
            }
        }
    }
    for width in [1.0, 2.0, 4.0, 8.0] {
        let set = format!("aero.stall_blend_deg={width}");
        if let Ok(c) = nominal(&[set.as_str()]) {
            study(&format!("nominal, {width}° stall transition"), &c);
        }
        if let Ok(c) = full_model(&["body.mode=fixed", set.as_str()]) {
            study(
                &format!(
                    "voltage drive, linkage, modal torsion, fixed body, {width}° stall transition"
                ),
                &c,
            );
        }
    }
}

/// `convergence mean`: the step mean of the stall jump (`aero.stall_sampling: step_mean`,
/// docs/convergence.md "Stall crossings inside a step") over the cases of the step rule,
/// each beside the same case sampled at the instant.
fn mean_ladder() {
    header();
    for extra in [
        "wing.torsion=modal",
        "wing.torsion=rigid",
        "kinematics.frequency_hz=8",
        "kinematics.amplitude_inner_deg=60",
        "flight.incidence_deg=5",
    ] {
        for sampling in ["step_mean", "point"] {
            let set = format!("aero.stall_sampling={sampling}");
            if let Ok(c) = nominal(&[set.as_str(), extra]) {
                study(&format!("nominal, {sampling}, {extra}"), &c);
            }
        }
    }
    for sampling in ["step_mean", "point"] {
        let set = format!("aero.stall_sampling={sampling}");
        if let Ok(c) = full_model(&["body.mode=fixed", set.as_str()]) {
            study(
                &format!("voltage drive, linkage, modal torsion, fixed body, {sampling}"),
                &c,
            );
        }
    }
}

/// `convergence case [--config FILE] [KEY=VALUE ...]`: the error-controlled step of one
/// case: its table, then the largest step of the ladder whose every compared cycle mean is
/// within 0.1 % of the Richardson limit (and so is every finer step).
fn one_case(args: &[String]) -> Result<(), String> {
    let (file, sets): (Option<&String>, Vec<&String>) = match args.first().map(String::as_str) {
        Some("--config") => (args.get(1), args.iter().skip(2).collect()),
        _ => (None, args.iter().collect()),
    };
    let overrides = Overrides::parse_all(&sets).map_err(|e| e.to_string())?;
    let cfg = match file {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
            Config::from_yaml_str(&text, None, &overrides).map_err(|e| format!("{path}: {e}"))?
        }
        None => Config::from_overrides(&overrides).map_err(|e| e.to_string())?,
    };
    header();
    let advice = step_advice(&cfg);
    match study("the given case", &cfg) {
        Some(h) => println!(
            "largest step within 0.1 %: sim.step_s={} (rule of `ornithopter run`: {} s)",
            h * 1e-3,
            advice.step_s
        ),
        None => println!("no step of the ladder is within 0.1 %"),
    }
    Ok(())
}

fn header() {
    println!(
        "worst deviation over cycles {}..{} of each cycle mean from its Richardson h -> 0 limit",
        FIRST_CYCLE,
        FIRST_CYCLE + CYCLES
    );
    println!(
        "(forces relative to |mean Fx| of the limit, powers and efficiency relative to themselves)"
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("blend") => {
            blend_ladder();
            return;
        }
        Some("mean") => {
            mean_ladder();
            return;
        }
        Some("case") => {
            if let Err(e) = one_case(&args[1..]) {
                eprintln!("{e}");
                std::process::exit(2);
            }
            return;
        }
        _ => {}
    }
    // The tables of docs/convergence.md "Result": the stall sampled at the step's instant.
    match (nominal(&[POINT]), full_model(&["body.mode=fixed", POINT])) {
        (Ok(nom), Ok(full)) => {
            header();
            study(
                "nominal: ideal drive, harmonic, modal torsion, fixed body",
                &nom,
            );
            study("voltage drive, linkage, modal torsion, fixed body", &full);
            if let Ok(rigid) = nominal(&["wing.torsion=rigid", POINT]) {
                study(
                    "nominal with rigid wings (no dynamics: quadrature only)",
                    &rigid,
                );
            }
            if let Ok(blend) = nominal(&["aero.stall_blend_deg=4"]) {
                study(
                    "nominal with a 4° stall transition (aero.stall_blend_deg = 4)",
                    &blend,
                );
            }
            if let Ok(blend_full) = full_model(&["body.mode=fixed", "aero.stall_blend_deg=4"]) {
                study(
                    "voltage drive, linkage, modal torsion, fixed body, 4° stall transition",
                    &blend_full,
                );
            }
            if let Ok(nostall) = nominal(&["aero.stall_angle_deg=60", POINT]) {
                study("nominal without stall (smooth loads)", &nostall);
            }
        }
        _ => {
            eprintln!("study configs do not validate");
            std::process::exit(2);
        }
    }
}
