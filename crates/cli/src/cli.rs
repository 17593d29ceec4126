//! Command-line grammar (docs/architecture.md "Command-line contract") and dispatch.

use clap::{Parser, Subcommand};

use crate::error::CliError;

/// Flapping-wing micro air vehicle with elastic, articulated wings.
#[derive(Debug, Parser)]
#[command(name = "ornithopter", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate; print the per-cycle metrics.
    Run(crate::run_cmd::RunArgs),
    /// Measure the largest integration step that keeps this case's cycle means within 0.1 %
    /// (or --tolerance) of their h → 0 limit.
    Step(crate::step_cmd::StepArgs),
    /// Parametric study: run a grid of config values to steady cycles, tabulate and plot.
    Sweep(crate::sweep::SweepArgs),
    /// The paper's studies and figures (table2, fig13, fig21).
    Study(crate::study::StudyArgs),
    /// Bounded derivative-free design optimisation.
    Optimize(crate::optimize::OptimizeArgs),
    /// Identify the constants the paper does not print (stall, drag, lift slope, torsion
    /// inertia and damping, body drag) within literature bounds against its claims.
    Calibrate(crate::calibrate::CalibrateArgs),
}

/// Runs the parsed command.
pub fn dispatch(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Run(args) => crate::run_cmd::run(&args),
        Command::Step(args) => crate::step_cmd::run(&args),
        Command::Sweep(args) => crate::sweep::run(&args),
        Command::Study(args) => crate::study::run(&args),
        Command::Optimize(args) => crate::optimize::run(&args),
        Command::Calibrate(args) => crate::calibrate::run(&args),
    }
}
