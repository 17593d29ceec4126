//! `ornithopter step`: the largest integration step at which this case's cycle means stay
//! within a tolerance of their h → 0 limit, measured on the case itself
//! (`ornithopter_lockstep::ladder`; docs/convergence.md, "The step per case"); and the same
//! measurement for `ornithopter run --auto-step`.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{anyhow, Context};
use ornithopter_config::Config;
use ornithopter_lockstep::ladder::{self, Ladder, LadderSpec, METRICS};
use ornithopter_wing::step_advice;

use crate::args::ConfigArgs;
use crate::error::CliError;
use crate::load;

// The arguments of `ornithopter step` (a doc comment here would become its help text).
#[derive(Debug, clap::Args)]
pub struct StepArgs {
    #[command(flatten)]
    pub config: ConfigArgs,
    /// Largest deviation of any compared cycle mean from its h → 0 limit, relative
    /// (forces to |mean Fx|): 0.001 is 0.1 %.
    #[arg(long, default_value_t = 1e-3)]
    pub tolerance: f64,
    /// Write the ladder and the answer as JSON.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
}

/// The tolerance's rule: a fraction, above 0 and below 1.
fn checked_tolerance(tolerance: f64) -> Result<f64, CliError> {
    match tolerance > 0.0 && tolerance < 1.0 {
        true => Ok(tolerance),
        false => Err(CliError::bad(anyhow!(
            "--tolerance {tolerance}: must be a relative deviation above 0 and below 1 (0.001 is 0.1 %)"
        ))),
    }
}

/// The case's ladder at `tolerance`; each step that fails is reported on stderr unless
/// `quiet`.
pub fn measure(cfg: &Config, tolerance: f64, quiet: bool) -> Result<Ladder, CliError> {
    let spec = LadderSpec {
        tolerance,
        ..LadderSpec::for_case(cfg)
    };
    ladder::measure(cfg, &spec, &mut |h, e| {
        if !quiet {
            eprintln!("step {} s left out of the ladder: {e}", h);
        }
    })
    .map_err(CliError::failed)
}

pub fn run(args: &StepArgs) -> Result<(), CliError> {
    let tolerance = checked_tolerance(args.tolerance)?;
    let cfg = load::config(&args.config, &[])?;
    let start = Instant::now();
    let judged = measure(&cfg, tolerance, false)?;
    let spec = LadderSpec::for_case(&cfg);
    println!(
        "worst deviation over cycles {}..{} of each cycle mean from its Richardson h -> 0 limit \
         ({:.3} s runs, bonds exchanged every step; forces relative to |mean Fx| of the limit, \
         powers and efficiency relative to themselves)",
        spec.first_cycle,
        spec.first_cycle + spec.cycles - 1,
        spec.duration_s
    );
    print!("{:>10}", "step_s");
    for name in METRICS {
        print!(" {name:>12}");
    }
    println!("   worst");
    for row in &judged.rows {
        print!("{:>10}", row.step_s);
        for w in row.worst {
            print!(" {w:>12.3e}");
        }
        let mark = if row.worst_all <= tolerance {
            "  within"
        } else {
            ""
        };
        println!("   {:.3e}{mark}", row.worst_all);
    }
    print!("{:>10}", "limit");
    for l in judged.limit_mean {
        print!(" {l:>12.6}");
    }
    println!();
    print!("{:>10}", "order");
    for p in judged.order {
        print!(" {p:>12.2}");
    }
    println!();
    let rule = step_advice(&cfg).step_s;
    match judged.largest_within_s {
        Some(h) => println!(
            "largest step within {tolerance}: sim.step_s={h} (the rule `ornithopter run` notes \
             against: {rule} s; measured in {:.2} s)",
            start.elapsed().as_secs_f64()
        ),
        None => println!(
            "no step of the ladder keeps every compared cycle mean within {tolerance} (the rule: \
             {rule} s)"
        ),
    }
    if let Some(path) = &args.json {
        let report = serde_json::json!({
            "tolerance": tolerance,
            "metrics": METRICS,
            "ladder": judged,
            "rule_step_s": rule,
        });
        let text = serde_json::to_string_pretty(&report).map_err(CliError::failed)?;
        crate::output::create_parent_dir(path)?;
        std::fs::write(path, text)
            .with_context(|| format!("cannot write {}", path.display()))
            .map_err(CliError::bad)?;
    }
    Ok(())
}

/// `run --auto-step`: the case's measured step at 0.1 %, or an error naming the worst
/// deviation of the finest step when no step of the ladder is within it.
pub fn auto_step(cfg: &Config, quiet: bool) -> Result<f64, CliError> {
    let start = Instant::now();
    let judged = measure(cfg, 1e-3, quiet)?;
    match judged.largest_within_s {
        Some(h) => {
            if !quiet {
                eprintln!(
                    "--auto-step: sim.step_s = {h} s (every compared cycle mean within 0.1 % of \
                     its h → 0 limit at this step and every finer one; measured in {:.2} s, \
                     `ornithopter step` prints the ladder)",
                    start.elapsed().as_secs_f64()
                );
            }
            Ok(h)
        }
        None => {
            let finest = judged.rows.last().map_or(f64::NAN, |r| r.worst_all);
            Err(CliError::failed(anyhow!(
                "--auto-step: no step of the ladder keeps every compared cycle mean within 0.1 % \
                 of its h → 0 limit (the finest, {} s, deviates by {finest:.3e}); \
                 `ornithopter step` prints the ladder",
                judged.rows.last().map_or(f64::NAN, |r| r.step_s)
            )))
        }
    }
}
