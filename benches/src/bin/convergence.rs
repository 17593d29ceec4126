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
use ornithopter_config::{Config, ConfigError};
use ornithopter_lockstep::{run_embedded, Control, EngineError};
use ornithopter_msgs::CycleMetrics;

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

fn study(name: &str, base: &Config) {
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
        return;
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
}

fn main() {
    match (nominal(&[]), full_model(&["body.mode=fixed"])) {
        (Ok(nom), Ok(full)) => {
            println!("worst deviation over cycles {}..{} of each cycle mean from its Richardson h -> 0 limit", FIRST_CYCLE, FIRST_CYCLE + CYCLES);
            println!("(forces relative to |mean Fx| of the limit, powers and efficiency relative to themselves)");
            study(
                "nominal: ideal drive, harmonic, modal torsion, fixed body",
                &nom,
            );
            study("voltage drive, linkage, modal torsion, fixed body", &full);
            if let Ok(rigid) = nominal(&["wing.torsion=rigid"]) {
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
            if let Ok(nostall) = nominal(&["aero.stall_angle_deg=60"]) {
                study("nominal without stall (smooth loads)", &nostall);
            }
        }
        _ => {
            eprintln!("study configs do not validate");
            std::process::exit(2);
        }
    }
}
