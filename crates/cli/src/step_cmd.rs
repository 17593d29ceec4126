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

/// The case's ladder ([`LadderSpec::for_case`]) judged at `tolerance`.
fn spec(cfg: &Config, tolerance: f64) -> LadderSpec {
    LadderSpec {
        tolerance,
        ..LadderSpec::for_case(cfg)
    }
}

/// Runs `spec` on `cfg`; each step that fails is reported on stderr unless `quiet`.
fn measure(cfg: &Config, spec: &LadderSpec, quiet: bool) -> Result<Ladder, CliError> {
    ladder::measure(cfg, spec, &mut |h, e| {
        if !quiet {
            eprintln!("step {h} s left out of the ladder: {e}");
        }
    })
    .map_err(CliError::failed)
}

pub fn run(args: &StepArgs) -> Result<(), CliError> {
    let tolerance = checked_tolerance(args.tolerance)?;
    let cfg = load::config(&args.config, &[])?;
    let start = Instant::now();
    let spec = spec(&cfg, tolerance);
    let judged = measure(&cfg, &spec, false)?;
    println!(
        "worst deviation over cycles {}..{} of each cycle mean from its Richardson h -> 0 limit \
         ({:.3} s runs, bonds exchanged every step; forces relative to |mean Fx| of the limit, \
         powers and efficiency relative to themselves)",
        spec.first_cycle,
        spec.first_cycle + spec.cycles - 1,
        spec.duration_s
    );
    print!("{}", judged.table(tolerance));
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
    let judged = measure(cfg, &spec(cfg, 1e-3), quiet)?;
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
