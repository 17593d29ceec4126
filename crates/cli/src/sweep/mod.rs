//! `ornithopter sweep`: parametric studies over a grid of config values.
//!
//! Each point runs to its first steady cycle (the criterion of docs/model.md "Performance",
//! capped at `sim.max_cycles`), the points in parallel on all cores. Output in `--out DIR`:
//! `sweep.csv` (one row per point), `sweep.json` (what the rows were computed from),
//! `<key>.png` (mean propulsive force, mean vertical force, mean consumed power and
//! propulsive efficiency against the key) and, for two keys, `efficiency_map.png`.

pub mod columns;
pub(crate) mod exec;
pub(crate) mod figure;
pub mod grammar;
pub(crate) mod point;
pub(crate) mod table;

use std::path::PathBuf;

use crate::args::ConfigArgs;
use crate::error::CliError;
use exec::{Job, Options, Report};
use figure::Series;
use table::Table;

/// Arguments of `ornithopter sweep`.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub config: ConfigArgs,
    /// Swept config key, e.g. kinematics.frequency_hz (repeatable, each with its --values).
    #[arg(long = "param", value_name = "KEY", required = true)]
    pub params: Vec<String>,
    /// Values of the preceding --param: a range A:B:STEP (A < B, STEP > 0) or a list v1,v2,...
    #[arg(
        long = "values",
        value_name = "A:B:STEP|v1,v2,...",
        required = true,
        allow_hyphen_values = true
    )]
    pub values: Vec<String>,
    /// Output directory (rerun with the same one to resume).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Allow more than the sane number of points.
    #[arg(long)]
    pub force: bool,
    #[command(flatten)]
    pub batch: BatchArgs,
}

/// How a batch of points runs: the options `sweep` and `study table2` share.
#[derive(Debug, clap::Args)]
pub struct BatchArgs {
    /// Cap on flapping cycles per point while waiting for a steady one (sets sim.max_cycles).
    #[arg(long, value_name = "N")]
    pub max_cycles: Option<u32>,
    /// Discard earlier results in the output directory instead of resuming.
    #[arg(long)]
    pub fresh: bool,
    /// No progress bar and no tables.
    #[arg(long, short)]
    pub quiet: bool,
}

impl BatchArgs {
    /// The execution options of these arguments.
    pub fn options(&self) -> Options {
        Options {
            fresh: self.fresh,
            quiet: self.quiet,
        }
    }
}

/// `ornithopter sweep ...`.
pub fn run(args: &SweepArgs) -> Result<(), CliError> {
    let axes = grammar::axes(&args.params, &args.values).map_err(CliError::bad)?;
    grammar::check_size(&axes, args.force).map_err(CliError::bad)?;
    let keys: Vec<&str> = axes.iter().map(|a| a.key.as_str()).collect();
    let job = Job {
        dir: args.out.clone(),
        title: format!("Sweep of {}", keys.join(" × ")),
        base: crate::load::base(&args.config, args.batch.max_cycles)?,
        axes,
    };
    let jobs = [job];
    let report = exec::run_jobs(&jobs, args.batch.options())?;
    let table = report.tables.first().cloned().unwrap_or_default();
    if !args.batch.quiet {
        print_table(&jobs[0], &table);
    }
    print_report(&report);
    let figures = draw_figures(&jobs[0], &table).map_err(CliError::failed)?;
    for f in figures {
        println!("wrote {}", f.display());
    }
    Ok(())
}

/// One line: points, resumed, ran, failed, wall time, points per second.
pub fn print_report(r: &Report) {
    let rate = if r.wall_s > 0.0 {
        r.ran as f64 / r.wall_s
    } else {
        0.0
    };
    println!(
        "{} points: {} resumed, {} run in {:.2} s ({:.2} points/s on {} threads), {} failed",
        r.points,
        r.resumed,
        r.ran,
        r.wall_s,
        rate,
        rayon::current_num_threads(),
        r.failed
    );
}

/// The panel metrics of point `i` if it is ok.
fn metrics(job: &Job, table: &Table, i: usize) -> Option<[f64; 4]> {
    let row = table.find(&job.values(i))?;
    let mut out = [0.0; 4];
    for (slot, (name, _, _)) in out.iter_mut().zip(figure::PANELS) {
        *slot = table::ok_metric(table, row, name)?;
    }
    Some(out)
}

/// Prints the grid's rows: key values, status, the four panel metrics.
pub fn print_table(job: &Job, table: &Table) {
    let keys: Vec<&str> = job.axes.iter().map(|a| a.key.as_str()).collect();
    println!(
        "{} | {:>10} {:>10} {:>9} {:>8} | status",
        keys.join(" "),
        "Fx_N",
        "Fz_N",
        "Pflap_W",
        "eta"
    );
    let reason = table.column("reason").unwrap_or(0);
    for i in 0..job.len() {
        let values = job.values(i).join(" ");
        match metrics(job, table, i) {
            Some(m) => println!(
                "{values} | {:>10.5} {:>10.5} {:>9.4} {:>8.4} | ok",
                m[0], m[1], m[2], m[3]
            ),
            None => {
                let why = table
                    .find(&job.values(i))
                    .and_then(|r| r.get(reason).cloned())
                    .unwrap_or_default();
                println!("{values} | failed: {why}");
            }
        }
    }
}

/// File-name form of a key (kept as is: dotted keys are valid file names).
fn file_stem(key: &str) -> String {
    key.replace(['/', '\\'], "_")
}

/// Draws the job's figures into its directory; returns their paths.
pub fn draw_figures(job: &Job, table: &Table) -> anyhow::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    match job.axes.as_slice() {
        [a] => {
            let series: Series = (
                String::new(),
                (0..job.len()).map(|i| metrics(job, table, i)).collect(),
            );
            let path = job.dir.join(format!("{}.png", file_stem(&a.key)));
            figure::four_panels(&path, &job.title, a, &[series])?;
            out.push(path);
        }
        [a, b] => {
            let (na, nb) = (a.values.len(), b.values.len());
            let at = |i: usize, j: usize| metrics(job, table, i * nb + j);
            // Panels against each key, one line per value of the other (if few enough).
            if nb <= 8 {
                let series: Vec<Series> = (0..nb)
                    .map(|j| {
                        (
                            format!("{} = {}", short(&b.key), b.values[j]),
                            (0..na).map(|i| at(i, j)).collect(),
                        )
                    })
                    .collect();
                let path = job.dir.join(format!("{}.png", file_stem(&a.key)));
                figure::four_panels(&path, &job.title, a, &series)?;
                out.push(path);
            }
            if na <= 8 {
                let series: Vec<Series> = (0..na)
                    .map(|i| {
                        (
                            format!("{} = {}", short(&a.key), a.values[i]),
                            (0..nb).map(|j| at(i, j)).collect(),
                        )
                    })
                    .collect();
                let path = job.dir.join(format!("{}.png", file_stem(&b.key)));
                figure::four_panels(&path, &job.title, b, &series)?;
                out.push(path);
            }
            let grid: Vec<Vec<Option<f64>>> = (0..na)
                .map(|i| (0..nb).map(|j| at(i, j).map(|m| m[3])).collect())
                .collect();
            let path = job.dir.join("efficiency_map.png");
            figure::heat_map(&path, &job.title, [a, b], "Propulsive efficiency", &grid)?;
            out.push(path);
        }
        _ => {}
    }
    Ok(out)
}

/// The last segment of a dotted key (legend labels).
fn short(key: &str) -> &str {
    key.rsplit('.').next().unwrap_or(key)
}
