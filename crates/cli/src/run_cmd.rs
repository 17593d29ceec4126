//! `ornithopter run`: one simulation, with metrics, CSV, JSON and plots.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;

use anyhow::Context;
use clap::ValueEnum;
use indicatif::{ProgressBar, ProgressStyle};
use ornithopter_aggregator::{record, Aggregator};
use ornithopter_lockstep::{run_embedded, Control, EngineError, RunSummary};
use ornithopter_msgs::StepFrame;
use ornithopter_wing::step_advice;

use crate::args::ConfigArgs;
use crate::error::CliError;
use crate::{load, output, plot};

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

// The arguments of `ornithopter run` (a doc comment here would become its help text).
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
    /// Measure this case's step first (as `ornithopter step`: the largest that keeps every
    /// cycle mean within 0.1 % of its h → 0 limit) and run at it, in place of sim.step_s.
    #[arg(long)]
    pub auto_step: bool,
}

/// Frames between progress bar updates.
const PROGRESS_EVERY: u64 = 500;

pub fn run(args: &RunArgs) -> Result<(), CliError> {
    let extra: Vec<(&str, f64)> = args
        .duration
        .map(|d| vec![("sim.duration_s", d)])
        .unwrap_or_default();
    let mut cfg = load::config(&args.config, &extra)?;
    if args.auto_step {
        let h = crate::step_cmd::auto_step(&cfg, args.quiet)?;
        let mut extra = extra.clone();
        extra.push(("sim.step_s", h));
        cfg = load::config(&args.config, &extra)?;
    } else if let (false, Some(note)) = (args.quiet, step_advice(&cfg).note(cfg.sim.step_s)) {
        eprintln!("{note}");
    }

    let mut csv = open_csv(args.csv.as_ref())?;
    let mut history: Vec<[f64; record::COLUMNS.len()]> = Vec::new();
    let keep_history = args.plot.is_some();
    let bar = progress_bar(args.quiet, cfg.sim.last_step_index() + 1);
    let mut agg = Aggregator::new(&cfg);
    let mut row = String::with_capacity(1024);
    let mut io_error: Option<std::io::Error> = None;
    let mut count = 0u64;
    let mut sink = |frame: &StepFrame| -> Control {
        agg.ingest(frame);
        if let Some(w) = csv.as_mut() {
            row.clear();
            record::write_row(&mut row, frame);
            if let Err(e) = w.write_all(row.as_bytes()) {
                io_error = Some(e);
                return Control::Stop;
            }
        }
        if keep_history {
            history.push(record::row_values(frame));
        }
        count += 1;
        if count.is_multiple_of(PROGRESS_EVERY) {
            bar.set_position(count);
        }
        Control::Continue
    };
    let result = match args.transport {
        Transport::Memory => run_embedded(&cfg, &mut sink),
        Transport::Dds | Transport::DdsRecord => run_dds(&cfg, args.transport, &mut sink)?,
    };
    bar.finish_and_clear();
    if let Some(e) = io_error {
        return Err(CliError::failed(e));
    }
    match result {
        Ok(_) => {}
        Err(EngineError::Config(e)) => return Err(CliError::bad(e)),
        Err(e @ EngineError::Numerical(_)) => return Err(CliError::failed(e)),
    }
    if let Some(mut w) = csv {
        w.flush()?;
    }
    if !args.quiet {
        output::print_table(&agg);
    }
    if let Some(path) = &args.json {
        output::write_json(path, &agg)?;
    }
    if let Some(dir) = &args.plot {
        plot::fig13(dir, &history, &agg).map_err(CliError::failed)?;
    }
    Ok(())
}

/// `--csv`: the file with its header row (its directory created).
fn open_csv(path: Option<&PathBuf>) -> Result<Option<BufWriter<File>>, CliError> {
    let Some(path) = path else {
        return Ok(None);
    };
    crate::output::create_parent_dir(path)?;
    let file = File::create(path)
        .with_context(|| format!("cannot create {}", path.display()))
        .map_err(CliError::bad)?;
    let mut w = BufWriter::new(file);
    writeln!(w, "{}", record::header())?;
    Ok(Some(w))
}

/// A progress bar over `total` steps, hidden when quiet or for short runs.
fn progress_bar(quiet: bool, total: u64) -> ProgressBar {
    if quiet || total < 20_000 {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(total).with_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} steps  {elapsed_precise} eta {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        )
    }
}

/// The run over DDS: every node in its own thread with its own DDS participant
/// (`dds-record`: only the recorder, the nodes run elsewhere), on ROS_DOMAIN_ID, with
/// discovery as ROS 2 Jazzy reads it (ROS_AUTOMATIC_DISCOVERY_RANGE, ...). The outer error
/// is the transport's; the inner result is the run's, as the embedded engine reports it.
fn run_dds(
    cfg: &ornithopter_config::Config,
    transport: Transport,
    sink: &mut dyn FnMut(&StepFrame) -> Control,
) -> Result<Result<RunSummary, EngineError>, CliError> {
    use ornithopter_ros::transport::{domain_id, Discovery};
    let domain_id =
        domain_id(std::env::var("ROS_DOMAIN_ID").ok().as_deref()).map_err(CliError::bad)?;
    let discovery = Discovery::from_env().map_err(CliError::bad)?;
    // The run id (ORNITHOPTER_RUN_ID), as the node binaries read it.
    let run_id = ornithopter_ros::checkpoint::run_id_from_env()
        .map_err(|e| CliError::bad(anyhow::anyhow!(e)))?;
    // A DDS setup stuck in RustDDS's discovery deadlock starts the command afresh
    // (nothing is written before every participant has its endpoints).
    ornithopter_ros::setup_watchdog::restart_on_stall("ornithopter run");
    let opts = ornithopter_ros::SuiteOptions {
        domain_id,
        discovery: Some(discovery),
        run_id,
        record_only: transport == Transport::DdsRecord,
        ..Default::default()
    };
    match ornithopter_ros::run_suite(cfg, &opts, sink) {
        Ok(summary) => Ok(Ok(summary)),
        Err(ornithopter_ros::SuiteError::Config(e)) => Ok(Err(EngineError::Config(e))),
        Err(ornithopter_ros::SuiteError::Numerical(e)) => Ok(Err(EngineError::Numerical(e))),
        Err(e) => Err(CliError::failed(e)),
    }
}
