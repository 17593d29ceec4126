//! `ornithopter study claims`: every checkable claim of the paper's section 4 and abstract
//! (config/claims.yaml), evaluated on our model, as a scorecard (text, JSON, PNG).
//!
//! It reports and does not judge: the exit status is 0 whatever the score (2 for bad input).

pub mod catalogue;
pub mod evaluate;
pub mod exec;
pub mod measure;
pub mod report;
pub mod sensitivity;

use std::path::PathBuf;
use std::time::Instant;

use anyhow::anyhow;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::Serialize;

use crate::args::ConfigArgs;
use crate::error::CliError;
use crate::load::Base;
use catalogue::Catalogue;
use evaluate::{Observations, Scorecard};
pub use exec::Grid;

/// Arguments of `study claims`.
#[derive(Debug, clap::Args)]
pub struct ClaimsArgs {
    #[command(flatten)]
    pub config: ConfigArgs,
    /// Reduced sweep grids (5-7 points per study instead of 11): the CI scorecard.
    #[arg(long)]
    pub quick: bool,
    /// Output directory: scorecard.json, scorecard.png, scorecard.txt.
    #[arg(long, value_name = "DIR", default_value = "claims")]
    pub out: PathBuf,
    /// Claims catalogue (default: the built-in copy of config/claims.yaml).
    #[arg(long, value_name = "FILE")]
    pub catalogue: Option<PathBuf>,
    /// Worker threads (default: all cores, or RAYON_NUM_THREADS).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Cap on flapping cycles per point (sets sim.max_cycles).
    #[arg(long, value_name = "N")]
    pub max_cycles: Option<u32>,
    /// Also difference every claim's margin with respect to each calibrated constant and the
    /// mid-hinge location (2 × 10 more scorecards, 2 × 11 for a profile with the
    /// dynamic-stall lag, 2 × 5 more for the geometry of a profile that runs the linkage):
    /// sensitivity.md and the JSON's `sensitivity`.
    #[arg(long)]
    pub sensitivity: bool,
    /// A second parameter file, scored on the same grids (with the same `--set`): writes
    /// compare.md, the two scorecards side by side (this run's CONFIG first).
    #[arg(long, value_name = "FILE")]
    pub compare: Option<PathBuf>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// The catalogue from a file or the built-in copy.
pub fn load_catalogue(path: Option<&PathBuf>) -> Result<Catalogue, CliError> {
    let text = match path {
        Some(p) => std::fs::read_to_string(p)
            .map_err(|e| CliError::bad(anyhow!("cannot read {}: {e}", p.display())))?,
        None => catalogue::BUILTIN.to_string(),
    };
    Catalogue::parse(&text).map_err(CliError::bad)
}

/// A progress bar over points on stderr (hidden when quiet).
pub fn bar(quiet: bool, what: &str) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr()).with_style(
        ProgressStyle::with_template(&format!(
            "{{bar:40}} {{pos}}/{{len}} {what}  {{elapsed_precise}} eta {{eta}}"
        ))
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    )
}

/// Runs `f` on a pool of `threads` workers (the global pool if none).
pub fn with_threads<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> T + Send,
) -> Result<T, CliError> {
    match threads {
        None => Ok(f()),
        Some(0) => Err(CliError::bad(anyhow!("--threads must be at least 1"))),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map(|pool| pool.install(f))
            .map_err(CliError::failed),
    }
}

/// Runs the studies for `base` and scores the claims.
pub fn scorecard(
    cat: &Catalogue,
    base: &Base,
    grid: Grid,
    bar: &ProgressBar,
) -> Result<(Scorecard, Observations), CliError> {
    let obs = exec::observe_many(cat, std::slice::from_ref(base), grid, bar)?
        .pop()
        .ok_or_else(|| CliError::failed(anyhow!("no observations")))?;
    Ok((evaluate::score(cat, &obs), obs))
}

/// `scorecard.json`.
#[derive(Debug, Serialize)]
struct Output<'a> {
    config: Option<String>,
    set: &'a [String],
    grid: &'static str,
    points: usize,
    wall_s: f64,
    threads: usize,
    scorecard: &'a Scorecard,
    observations: &'a Observations,
    sensitivity: Option<&'a sensitivity::Table>,
}

/// `ornithopter study claims ...`.
pub fn run(args: &ClaimsArgs) -> Result<(), CliError> {
    let cat = load_catalogue(args.catalogue.as_ref())?;
    let base = crate::load::base(&args.config, args.max_cycles)?;
    let grid = if args.quick { Grid::Quick } else { Grid::Full };
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::bad(anyhow!("cannot create {}: {e}", args.out.display())))?;
    let started = Instant::now();
    let pb = bar(args.quiet, "points");
    let (card, obs, threads) = with_threads(args.threads, || {
        scorecard(&cat, &base, grid, &pb).map(|(c, o)| (c, o, rayon::current_num_threads()))
    })??;
    pb.finish_and_clear();
    let sens = if args.sensitivity {
        let pb = bar(args.quiet, "points (sensitivity)");
        let t = with_threads(args.threads, || sensitivity::table(&cat, &base, grid, &pb))??;
        pb.finish_and_clear();
        Some(t)
    } else {
        None
    };
    let compared = match &args.compare {
        Some(path) => {
            let other = crate::load::base(
                &ConfigArgs {
                    config: Some(path.clone()),
                    set: args.config.set.clone(),
                },
                args.max_cycles,
            )?;
            let pb = bar(args.quiet, "points (compared profile)");
            let (c, _) = with_threads(args.threads, || scorecard(&cat, &other, grid, &pb))??;
            pb.finish_and_clear();
            Some((path.display().to_string(), c))
        }
        None => None,
    };
    let wall_s = started.elapsed().as_secs_f64();
    let profile = args
        .config
        .config
        .as_ref()
        .map_or("built-in defaults".to_string(), |p| p.display().to_string());
    let title = format!(
        "Claims scorecard: {profile}{}{}",
        if args.config.set.is_empty() {
            String::new()
        } else {
            format!(" --set {}", args.config.set.join(" --set "))
        },
        if args.quick { " (quick grid)" } else { "" }
    );
    let text = report::text(&card, &title);
    print!("{text}");
    let points = obs
        .values()
        .map(|o| match o {
            evaluate::Observed::Cycle { .. } => 1,
            evaluate::Observed::Sweep { points, .. } => points.len(),
        })
        .sum();
    let out = Output {
        config: args.config.config.as_ref().map(|p| p.display().to_string()),
        set: &args.config.set,
        grid: if args.quick { "quick" } else { "full" },
        points,
        wall_s,
        threads,
        scorecard: &card,
        observations: &obs,
        sensitivity: sens.as_ref(),
    };
    let json = serde_json::to_string_pretty(&out).map_err(CliError::failed)?;
    let write = |name: &str, body: &[u8]| -> Result<(), CliError> {
        let p = args.out.join(name);
        std::fs::write(&p, body)
            .map_err(|e| CliError::failed(anyhow!("cannot write {}: {e}", p.display())))
    };
    write("scorecard.json", json.as_bytes())?;
    write("scorecard.txt", text.as_bytes())?;
    report::png(&args.out.join("scorecard.png"), &card, &title).map_err(CliError::failed)?;
    if let Some((other, c)) = &compared {
        let md = report::markdown_side_by_side(&card, c, [profile.as_str(), other.as_str()]);
        write("compare.md", md.as_bytes())?;
        println!(
            "compared with {other}: {} of {} pass, distance {:.3}; wrote {}/compare.md",
            c.passed,
            c.total,
            c.distance,
            args.out.display()
        );
    }
    if let Some(t) = &sens {
        let md = sensitivity::markdown(t);
        write("sensitivity.md", md.as_bytes())?;
        println!("\nΔmargin per tenth of each bound range:\n{md}");
    }
    println!(
        "{points} points in {wall_s:.1} s on {threads} threads; wrote {}/scorecard.{{json,txt,png}}",
        args.out.display()
    );
    Ok(())
}
