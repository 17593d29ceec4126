//! Coupling-step convergence study: `cargo run --release -p ornithopter_benches --bin convergence`.
//!
//! Runs a case to a steady cycle at a ladder of coupling steps h, estimates the h → 0 limit of
//! each cycle mean by Richardson extrapolation from the two finest steps (with the observed
//! order from the three finest), and prints each step's deviation from that limit. The default
//! `sim.step_s` must keep every mean within 0.1 % of the limit (force means relative to the
//! cycle's mean |Fx|, since Fz's mean is near zero at α0 = 0).

use ornithopter_benches::{full_model, nominal};
use ornithopter_config::Config;
use ornithopter_lockstep::{run_to_steady, Control};
use ornithopter_msgs::CycleMetrics;

const STEPS_MS: [f64; 6] = [2.0, 1.0, 0.5, 0.25, 0.125, 0.0625];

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

fn study(name: &str, base: &Config) {
    println!("\n## {name}");
    let mut rows: Vec<(f64, [f64; 5], f64)> = Vec::new();
    for h_ms in STEPS_MS {
        let mut cfg = base.clone();
        cfg.sim.step_s = h_ms * 1e-3;
        cfg.sim.steady_tolerance = 1e-6;
        cfg.sim.max_cycles = 60;
        if cfg.validate().is_err() {
            continue;
        }
        match run_to_steady(&cfg, &mut |_| Control::Continue) {
            Ok(out) => {
                let Some(last) = out.cycles.last() else {
                    println!("h = {h_ms} ms: no cycle");
                    continue;
                };
                rows.push((h_ms, metrics(last), last.mean_fx_n.abs()));
                if out.steady.is_none() {
                    println!(
                        "h = {h_ms} ms: not steady to 1e-6 within 60 cycles (last cycle used)"
                    );
                }
            }
            Err(e) => println!("h = {h_ms} ms: failed: {e}"),
        }
    }
    if rows.len() < 3 {
        println!("too few converged runs");
        return;
    }
    let n = rows.len();
    let (f0, f1, f2) = (rows[n - 3].1, rows[n - 2].1, rows[n - 1].1);
    let mut limit = [0.0; 5];
    let mut order = [0.0; 5];
    for i in 0..5 {
        let d1 = f1[i] - f0[i];
        let d2 = f2[i] - f1[i];
        let p = if d1 != 0.0 && d2 != 0.0 && (d1 / d2) > 1.0 {
            (d1 / d2).log2()
        } else {
            1.0
        };
        order[i] = p;
        limit[i] = f2[i] + d2 / (2f64.powf(p) - 1.0);
    }
    let scale_force = limit[0].abs().max(1e-12);
    print!("{:>9}", "h_ms");
    for nm in NAMES {
        print!(" {nm:>14}");
    }
    println!("   max_dev");
    for (h, v, _) in &rows {
        print!("{h:>9}");
        let mut worst: f64 = 0.0;
        for i in 0..5 {
            let scale = if i < 2 {
                scale_force
            } else {
                limit[i].abs().max(1e-12)
            };
            let dev = (v[i] - limit[i]) / scale;
            worst = worst.max(dev.abs());
            print!(" {dev:>14.3e}");
        }
        println!(
            "   {worst:.3e}{}",
            if worst <= 1e-3 { "  within 0.1 %" } else { "" }
        );
    }
    print!("{:>9}", "limit");
    for l in limit {
        print!(" {l:>14.6}");
    }
    println!();
    print!("{:>9}", "order");
    for p in order {
        print!(" {p:>14.2}");
    }
    println!();
}

fn main() {
    match (nominal(&[]), full_model(&["body.mode=fixed"])) {
        (Ok(nom), Ok(full)) => {
            println!("deviation of each cycle mean from its Richardson h -> 0 limit");
            println!("(forces relative to |mean Fx| of the limit, powers and efficiency relative to themselves)");
            study(
                "nominal: ideal drive, harmonic, modal torsion, fixed body",
                &nom,
            );
            study("voltage drive, linkage, modal torsion, fixed body", &full);
        }
        _ => {
            eprintln!("study configs do not validate");
            std::process::exit(2);
        }
    }
}
