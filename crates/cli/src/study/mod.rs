//! `ornithopter study`: the paper's named studies and figures.

pub mod claims;
pub mod figs;
pub mod harmonics;
pub mod table2;

use std::path::PathBuf;

use clap::Subcommand;

use crate::args::ConfigArgs;
use crate::error::CliError;
use crate::sweep::BatchArgs;

/// Arguments of `ornithopter study`.
#[derive(Debug, clap::Args)]
pub struct StudyArgs {
    #[command(subcommand)]
    pub which: Which,
}

/// The studies.
#[derive(Debug, Subcommand)]
pub enum Which {
    /// Table 2's seven ranges (Figs. 14-20), the welded fold study (Fig. 22) and the
    /// outer-amplitude study (Fig. 23), 11 points each, around the nominal case.
    Table2(Table2Args),
    /// Fig. 13: time histories of the nominal design's steady cycle.
    Fig13(FigArgs),
    /// Fig. 21: time histories of Table 3's improved design.
    Fig21(FigArgs),
    /// Every checkable claim of the paper (config/claims.yaml) as a scorecard: claim, paper,
    /// ours, pass/fail (text, JSON, PNG). Exit status 0 whatever the score.
    Claims(claims::ClaimsArgs),
}

/// Arguments of `study table2`.
#[derive(Debug, clap::Args)]
pub struct Table2Args {
    #[command(flatten)]
    pub config: ConfigArgs,
    /// Output directory: one sweep directory per study, and a PNG per study.
    #[arg(long, value_name = "DIR", default_value = "study_table2")]
    pub out: PathBuf,
    /// Run only these studies (name or prefix, e.g. fig15; repeatable).
    #[arg(long, value_name = "NAME")]
    pub only: Vec<String>,
    #[command(flatten)]
    pub batch: BatchArgs,
}

/// Arguments of `study fig13` / `fig21`.
#[derive(Debug, clap::Args)]
pub struct FigArgs {
    #[command(flatten)]
    pub config: ConfigArgs,
    /// Output directory of the panels (default: fig13 or fig21).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Cap on flapping cycles (sets sim.max_cycles).
    #[arg(long, value_name = "N")]
    pub max_cycles: Option<u32>,
}

/// Dispatches `ornithopter study ...`.
pub fn run(args: &StudyArgs) -> Result<(), CliError> {
    match &args.which {
        Which::Table2(a) => {
            let base = crate::load::base(&a.config, a.batch.max_cycles)?;
            let figures = table2::run(&a.out, &base, &a.only, a.batch.options())?;
            for f in figures {
                println!("wrote {}", f.display());
            }
            println!("wrote {}", a.out.join("summary.md").display());
            Ok(())
        }
        Which::Fig13(a) => fig(a, "fig13", &[]),
        Which::Fig21(a) => fig(a, "fig21", &figs::TABLE3),
        Which::Claims(a) => claims::run(a),
    }
}

fn fig(a: &FigArgs, name: &str, design: &[&str]) -> Result<(), CliError> {
    let mut base = crate::load::base(&a.config, a.max_cycles)?;
    let mut set: Vec<String> = design.iter().map(|s| s.to_string()).collect();
    set.append(&mut base.set);
    base.set = set;
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from(name));
    std::fs::create_dir_all(&out).map_err(CliError::bad)?;
    let summary = figs::run(&out, &base, name)?;
    print!("{summary}");
    println!(
        "wrote {} (fig13.png and one PNG per panel, summary.txt)",
        out.display()
    );
    Ok(())
}
