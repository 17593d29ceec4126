//! Command-line grammar (docs/architecture.md "Command-line contract") and dispatch.

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};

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
    Run(RunArgs),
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

/// Where the nodes run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Transport {
    /// Every node in this process, no DDS (default).
    Memory,
    /// Every node its own DDS participant on this machine.
    Dds,
    /// Only the recorder here, on DDS: records a suite whose nodes and sim clock run
    /// elsewhere on ROS_DOMAIN_ID (the clock started with `--expect /suite_observer`).
    DdsRecord,
}

/// Arguments shared by every command that builds a config.
#[derive(Debug, Clone, clap::Args)]
pub struct ConfigArgs {
    /// ROS 2 parameter file (default: the built-in defaults, equal to config/ornithopter.yaml).
    pub config: Option<PathBuf>,
    /// Override a parameter, e.g. `--set kinematics.frequency_hz=4` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

#[derive(Debug, clap::Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub config: ConfigArgs,
    /// Simulated time, s (overrides sim.duration_s).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Write the time history as CSV.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write per-cycle and steady metrics as JSON.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Draw the paper's Fig. 13 panels as PNG into DIR.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Transport of the bonds between nodes.
    #[arg(long, value_enum, default_value_t = Transport::Memory)]
    pub transport: Transport,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

pub fn dispatch(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Run(args) => crate::run_cmd::run(&args),
        Command::Sweep(args) => crate::sweep::run(&args),
        Command::Study(args) => crate::study::run(&args),
        Command::Optimize(args) => crate::optimize::run(&args),
        Command::Calibrate(args) => crate::calibrate::run(&args),
    }
}
