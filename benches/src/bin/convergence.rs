//! Coupling-step convergence study: `cargo run --release -p ornithopter_benches --bin convergence`.
//!
//! Runs a case for a fixed time at a ladder of coupling steps h and compares the same cycles
//! across h, by the ladder of `ornithopter_lockstep::ladder` (what `ornithopter step` runs on
//! one case): Richardson limits from the two finest steps, each step's worst deviation over
//! the compared cycles, forces relative to |mean Fx| of the limit, powers and efficiency
//! relative to themselves. The default `sim.step_s` must stay within 0.1 %.

use ornithopter_benches::{full_model, nominal};
use ornithopter_config::{Config, Overrides};
use ornithopter_lockstep::ladder::{self, LadderSpec};
use ornithopter_wing::step_advice;

/// The stall jumps loaded at the step's instant (the first releases' setting, which the
/// default ladder and the blend ladder's jump rows measure).
const POINT: &str = "aero.stall_sampling=point";

/// Prints the table of one case (`ornithopter_lockstep::ladder`, the study's ladder); returns
/// the largest step, ms, whose every cycle mean is within 0.1 % of the limit (if any).
fn study(name: &str, base: &Config) -> Option<f64> {
    println!("\n## {name}");
    let spec = LadderSpec::study();
    let judged = ladder::measure(base, &spec, &mut |h, e| {
        println!("h = {} ms: {e}", h * 1e3);
    });
    let judged = match judged {
        Ok(l) => l,
        Err(e) => {
            println!("{e}");
            return None;
        }
    };
    print!("{}", judged.table(spec.tolerance));
    judged.largest_within_s.map(|h| h * 1e3)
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
    let spec = LadderSpec::study();
    println!(
        "worst deviation over cycles {}..{} of each cycle mean from its Richardson h -> 0 limit",
        spec.first_cycle,
        spec.first_cycle + spec.cycles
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
