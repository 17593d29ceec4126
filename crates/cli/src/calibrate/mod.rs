//! `ornithopter calibrate`: identifies the constants the paper does not print (stall,
//! drag, lift slope, torsional inertia and damping, body drag area; with `--dynamic-stall`
//! the separation lag, with `--mid-hinge` the split of the half-span, with `--linkage` the
//! mechanism's free geometry) within their
//! literature bounds, by differential evolution on the claims scorecard: most claims passed
//! first, then the least distance to the paper's numbers.
//!
//! Objective (minimised): J = (claims failed) + t/(1 + t), t = S + D with S the shortfall of
//! the failing claims (the RMS over all claims of max(0, −margin), each capped at 3 and 3
//! where a claim is undecided) and D the scorecard's distance to the paper's numbers; the
//! second term is below 1, so one more claim passed always wins, and among equal counts the
//! search moves towards the failing claims' thresholds and the paper's numbers. Candidates
//! run on the quick grids (or the full ones with `--full-grid`); the best few are re-scored
//! on the full grids and the best of those is written as a parameter profile (only the
//! calibrated keys: the rest stays the defaults).
//!
//! `--require CLAIM` makes claims hard constraints: J gains (claims + 1) per required claim
//! failed ([`Required::objective`]), more than any count of the others can make up, so a
//! candidate that passes every required claim ranks before every one that does not.

pub mod de;
pub mod unknowns;

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::anyhow;
use ornithopter_config::{Config, Overrides};

use crate::args::ConfigArgs;
use crate::error::CliError;
use crate::load::Base;
use crate::study::claims::catalogue::Catalogue;
use crate::study::claims::{self, evaluate::Scorecard, exec, Grid};
use unknowns::{
    numerics, round4, Extras, Numeric, Selection, Unknown, LINKAGE, MID_HINGE, QUASI_STEADY,
    UNKNOWNS,
};

/// Arguments of `ornithopter calibrate`.
#[derive(Debug, clap::Args)]
pub struct CalibrateArgs {
    #[command(flatten)]
    pub config: ConfigArgs,
    /// The calibrated profile (a ROS 2 parameter file holding the calibrated keys).
    #[arg(long, value_name = "FILE", default_value = "paper.yaml")]
    pub out: PathBuf,
    /// Every evaluation as CSV (generation, J, passed, total, S, D, the constants, the ids
    /// of the claims that failed).
    #[arg(long, value_name = "FILE", default_value = "calibrate_path.csv")]
    pub path_csv: PathBuf,
    /// Most scorecard evaluations on the quick grid.
    #[arg(long, value_name = "N", default_value_t = 320)]
    pub max_evals: usize,
    /// Stop after the generation that passes this wall time, s.
    #[arg(long, value_name = "S", default_value_t = 1800.0)]
    pub max_seconds: f64,
    /// Population of the differential evolution.
    #[arg(long, value_name = "N", default_value_t = 16)]
    pub population: usize,
    /// Seed of its draws.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,
    /// Candidates re-scored on the full grids at the end.
    #[arg(long, value_name = "N", default_value_t = 4)]
    pub finalists: usize,
    /// Score the search's candidates on the full grids instead of the quick ones (about
    /// twice the time per evaluation; no grid mismatch between the search and the finalists).
    #[arg(long)]
    pub full_grid: bool,
    /// Search box: the start (CONFIG's values, else the literature defaults) ± this
    /// fraction of each bound range, cut to the bounds. 1 searches the whole box; a smaller
    /// value refines a profile given as CONFIG.
    #[arg(long, value_name = "F", default_value_t = 1.0)]
    pub radius: f64,
    /// Narrows one unknown's search range inside its literature bounds, e.g.
    /// `--bound aero.stall_angle_deg=8:15` (repeatable; the start must lie inside).
    #[arg(long, value_name = "KEY=LO:HI")]
    pub bound: Vec<String>,
    /// Also vary the separation lag of the dynamic-stall option
    /// (`aero.separation_lag_chords`, a tenth unknown); without it the calibration keeps the
    /// start's value (the paper's quasi-steady model by default).
    #[arg(long)]
    pub dynamic_stall: bool,
    /// Also vary the mid-hinge location (`wing.inner_length_m`, the outer section taking the
    /// rest of the half-span: one more unknown, last); without it the split stays the start's.
    #[arg(long)]
    pub mid_hinge: bool,
    /// Also vary the mechanism's geometry that the synthesis does not choose (the ground
    /// offsets `linkage.ground_offset_e_m`, `linkage.ground_offset_h_m`, the arms
    /// `linkage.rocker_inner_m`, `linkage.rocker_outer_m` and the arm angle
    /// `linkage.rocker_outer_angle_deg`: five more unknowns, last). Needs a start with
    /// `kinematics.mode: linkage` and `linkage.synthesize: true`.
    #[arg(long)]
    pub linkage: bool,
    /// Worker threads (default: all cores, or RAYON_NUM_THREADS).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Claims catalogue (default: the built-in copy of config/claims.yaml).
    #[arg(long, value_name = "FILE")]
    pub catalogue: Option<PathBuf>,
    /// A claim (its id in the catalogue) the profile must pass: a candidate failing it ranks
    /// behind every candidate that passes all the required ones, whatever else it passes
    /// (repeatable).
    #[arg(long, value_name = "CLAIM")]
    pub require: Vec<String>,
}

/// Largest shortfall (in units of a claim's scale) one failing claim adds to S.
const SHORTFALL_CAP: f64 = 3.0;

/// S of a scorecard: the RMS over all claims of max(0, −margin), each capped at
/// [`SHORTFALL_CAP`] (the cap where a claim is undecided); 0 when every claim passes.
pub fn shortfall(card: &Scorecard) -> f64 {
    if card.verdicts.is_empty() {
        return 0.0;
    }
    let sum: f64 = card
        .verdicts
        .iter()
        .map(|v| match v.margin {
            Some(m) => (-m).clamp(0.0, SHORTFALL_CAP),
            None => SHORTFALL_CAP,
        })
        .map(|s| s * s)
        .sum();
    (sum / card.verdicts.len() as f64).sqrt()
}

/// J of a scorecard: claims failed + t/(1 + t), t = S + D.
pub fn objective(card: &Scorecard) -> f64 {
    let t = shortfall(card) + card.distance;
    (card.total - card.passed) as f64 + t / (1.0 + t)
}

/// The claims `--require` names: hard constraints on the search and on the finalists.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Required {
    /// Their ids, each once, in the order given.
    pub ids: Vec<String>,
}

impl Required {
    /// The ids of `--require`, each a claim of `cat` (an unknown id is refused, naming it
    /// and the rule); repeats count once.
    pub fn of(cat: &Catalogue, ids: &[String]) -> Result<Self, CliError> {
        let mut out: Vec<String> = Vec::new();
        for id in ids {
            if !cat.claims.iter().any(|c| c.id == *id) {
                return Err(CliError::bad(anyhow!(
                    "--require {id}: not the id of a claim in the catalogue ({} claims, e.g. {})",
                    cat.claims.len(),
                    cat.claims.first().map_or("none", |c| c.id.as_str())
                )));
            }
            if !out.contains(id) {
                out.push(id.clone());
            }
        }
        Ok(Self { ids: out })
    }

    /// The required claims `card` fails (a required claim missing from it counts as failed).
    pub fn failed<'a>(&'a self, card: &Scorecard) -> Vec<&'a str> {
        self.ids
            .iter()
            .filter(|id| !card.verdicts.iter().any(|v| v.id == **id && v.pass))
            .map(String::as_str)
            .collect()
    }

    /// J with the constraints: (claims + 1)·(required failed) + [`objective`]. The plain J
    /// stays below claims + 1 (at most every claim failed, plus a term below 1), so one
    /// required claim more passed always wins.
    pub fn objective(&self, card: &Scorecard) -> f64 {
        let weight = (card.total + 1) as f64;
        weight * self.failed(card).len() as f64 + objective(card)
    }
}

/// The parts of a constrained J (of [`Required::objective`] over `total` claims): the
/// required claims failed, the claims failed and t = S + D.
pub fn decode(j: f64, total: usize) -> (usize, usize, f64) {
    let weight = (total + 1) as f64;
    let required = (j / weight).floor().max(0.0);
    let rest = j - weight * required;
    let failed = rest.floor().max(0.0);
    let r = rest - failed;
    (required as usize, failed as usize, r / (1.0 - r).max(1e-12))
}

fn with_unknowns(sel: &Selection, base: &Base, x: &[f64]) -> Base {
    let mut set = base.set.clone();
    set.extend(sel.overrides(x));
    Base {
        file_text: base.file_text.clone(),
        set,
    }
}

/// The profile: header comments, then the calibrated keys under `/**: ros__parameters:`,
/// grouped by section (each section once, in the order of its first unknown), with the
/// search's numerical settings `numerics` in their sections.
fn profile_text(sel: &Selection, x: &[f64], header: &str, numerics: &[Numeric]) -> String {
    let mut s = String::new();
    for l in header.lines() {
        let _ = writeln!(s, "# {l}");
    }
    s.push_str("/**:\n  ros__parameters:\n");
    let section_of = |key: &'static str| key.split_once('.').map_or("", |(sec, _)| sec);
    let mut sections: Vec<&str> = Vec::new();
    for sec in sel
        .unknowns
        .iter()
        .map(|u| section_of(u.key))
        .chain(numerics.iter().map(|n| n.0))
    {
        if !sections.contains(&sec) {
            sections.push(sec);
        }
    }
    let entries = sel.unknowns.iter().zip(x);
    for sec in sections {
        let _ = writeln!(s, "    {sec}:");
        for (u, v) in entries.clone().filter(|(u, _)| section_of(u.key) == sec) {
            // The unknown's own key first, then any key it moves with it (same section).
            for (i, (key, value)) in sel.values_of(u, *v).into_iter().enumerate() {
                let name = key.split_once('.').map_or(key, |(_, n)| n);
                let note = if i == 0 {
                    format!("literature {}, bounds [{}, {}]", u.literature, u.lo, u.hi)
                } else {
                    format!("the rest of the half-span {} m", sel.half_span_m)
                };
                let _ = writeln!(s, "      {name}: {value}   # {note}");
            }
        }
        for (_, name, value) in numerics.iter().filter(|n| n.0 == sec) {
            let _ = writeln!(
                s,
                "      {name}: {value}   # the search's setting (its scorecard was made at it)"
            );
        }
    }
    s
}

/// `ornithopter calibrate ...`.
pub fn run(args: &CalibrateArgs) -> Result<(), CliError> {
    let cat = claims::load_catalogue(args.catalogue.as_ref())?;
    let required = Required::of(&cat, &args.require)?;
    let base = crate::load::base(&args.config, None)?;
    let cfg0 = base.config(&[]).map_err(CliError::bad)?;
    let extras = Extras {
        dynamic_stall: args.dynamic_stall,
        mid_hinge: args.mid_hinge,
        linkage: args.linkage,
    };
    let sel = Selection::new(extras, &cfg0);
    let space = Space::of(&base, &cfg0, sel, args.radius)?.narrowed(&args.bound)?;
    let start_label = args.config.config.as_ref().map_or_else(
        || "literature defaults".to_string(),
        |p| format!("start {}", p.display()),
    );
    let mut path = path_csv(args, &space.sel.unknowns)?;
    println!(
        "calibrating {} constants within their literature bounds: differential evolution, {} members, at most {} evaluations or {:.0} s, {} grids",
        space.sel.unknowns.len(),
        args.population,
        args.max_evals,
        args.max_seconds,
        if args.full_grid { "full" } else { "quick" }
    );
    let started = Instant::now();
    let (outcome, archive) = search(args, (&cat, &required), &base, &space, started, &mut path)?;
    let mut candidates = vec![space.start.clone()];
    candidates.extend(finalists(archive, args.finalists));
    println!(
        "re-scoring the {start_label} and {} finalists on the full grids",
        candidates.len() - 1
    );
    let cards = rescore(args, (&cat, &required), &base, &space.sel, &candidates)?;
    let best = (1..cards.len())
        .min_by(|&a, &b| {
            required
                .objective(&cards[a])
                .total_cmp(&required.objective(&cards[b]))
        })
        .unwrap_or(0);
    let header = profile_header(
        (&cards[best], &required),
        (&start_label, &cards[0]),
        &outcome,
        started,
    );
    let numerics = numerics(&cfg0);
    write_profile(args, &space.sel, &candidates[best], &header, &numerics)
}

/// The search box: the starting point (the config's values, else the literature's) and,
/// per unknown, its bounds cut to the start ± `radius` of the bound range.
struct Space {
    /// The unknowns varied.
    sel: Selection,
    start: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl Space {
    /// The box of `base`, whose config is `cfg0`; the start must lie inside the bounds and
    /// both corners must build a config (bad bounds fail here, not mid-run).
    fn of(base: &Base, cfg0: &Config, sel: Selection, radius: f64) -> Result<Self, CliError> {
        let varies = |key: &str| sel.unknowns.iter().any(|u| u.key == key);
        let lag = cfg0.aero.separation_lag_chords;
        if !varies(UNKNOWNS[QUASI_STEADY].key) && lag != 0.0 {
            return Err(CliError::bad(anyhow!(
                "the start has aero.separation_lag_chords = {lag}: calibrate it with --dynamic-stall (a profile of the nine quasi-steady constants would drop it)"
            )));
        }
        let (inner, outer) = (cfg0.wing.inner_length_m, cfg0.wing.outer_length_m);
        let d = ornithopter_config::WingParams::default();
        if !varies(MID_HINGE.key) && (inner, outer) != (d.inner_length_m, d.outer_length_m) {
            return Err(CliError::bad(anyhow!(
                "the start's wing sections are wing.inner_length_m = {inner} and wing.outer_length_m = {outer} (built-in {} and {}): calibrate with --mid-hinge, which writes both (a profile without it would drop them)",
                d.inner_length_m,
                d.outer_length_m
            )));
        }
        refuse_linkage(cfg0, varies(LINKAGE[0].key))?;
        let unknowns = &sel.unknowns;
        let start: Vec<f64> = unknowns
            .iter()
            .map(|u| exec::key_value(cfg0, u.key).unwrap_or(u.literature))
            .collect();
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(CliError::bad(anyhow!(
                "--radius must be a positive fraction of the bound ranges, got {radius}"
            )));
        }
        if let Some((u, v)) = unknowns
            .iter()
            .zip(&start)
            .find(|(u, v)| **v < u.lo || **v > u.hi)
        {
            return Err(CliError::bad(anyhow!(
                "the start's {} = {v} lies outside its bounds [{}, {}]",
                u.key,
                u.lo,
                u.hi
            )));
        }
        let lo: Vec<f64> = unknowns
            .iter()
            .zip(&start)
            .map(|(u, x)| (x - radius * (u.hi - u.lo)).max(u.lo))
            .collect();
        let hi: Vec<f64> = unknowns
            .iter()
            .zip(&start)
            .map(|(u, x)| (x + radius * (u.hi - u.lo)).min(u.hi))
            .collect();
        for corner in [&lo, &hi] {
            with_unknowns(&sel, base, corner)
                .config(&[])
                .map_err(|e| CliError::bad(anyhow!("calibration bounds: {e}")))?;
        }
        Ok(Self { sel, start, lo, hi })
    }

    /// The box cut further by `--bound KEY=LO:HI` items: each KEY one of the unknowns, LO <
    /// HI inside the literature bounds, the start inside [LO, HI].
    fn narrowed(mut self, bounds: &[String]) -> Result<Self, CliError> {
        for item in bounds {
            let bad = |rule: String| CliError::bad(anyhow!("--bound {item}: {rule}"));
            let (key, range) = item
                .split_once('=')
                .ok_or_else(|| bad("expected KEY=LO:HI".to_string()))?;
            let (lo, hi) = range
                .split_once(':')
                .and_then(|(a, b)| {
                    Some((a.trim().parse::<f64>().ok()?, b.trim().parse::<f64>().ok()?))
                })
                .ok_or_else(|| bad("expected KEY=LO:HI with two numbers".to_string()))?;
            let k = self
                .sel
                .unknowns
                .iter()
                .position(|u| u.key == key.trim())
                .ok_or_else(|| {
                    let keys: Vec<&str> = self.sel.unknowns.iter().map(|u| u.key).collect();
                    bad(format!("not a calibrated key (one of {})", keys.join(", ")))
                })?;
            let u = &self.sel.unknowns[k];
            if !(lo < hi && lo >= u.lo && hi <= u.hi) {
                return Err(bad(format!(
                    "LO < HI must lie inside the literature bounds [{}, {}]",
                    u.lo, u.hi
                )));
            }
            let x = self.start[k];
            if x < lo || x > hi {
                return Err(bad(format!("the start's {} = {x} lies outside it", u.key)));
            }
            self.lo[k] = self.lo[k].max(lo);
            self.hi[k] = self.hi[k].min(hi);
        }
        Ok(self)
    }
}

/// The mechanism's geometry is calibrated (`varies`) only on a start that runs the
/// synthesised linkage, and a start whose geometry differs from the built-in one only with
/// it (a profile without the [`LINKAGE`] keys would drop the start's).
fn refuse_linkage(cfg0: &Config, varies: bool) -> Result<(), CliError> {
    use ornithopter_config::KinematicsMode;
    if varies && cfg0.kinematics.mode != KinematicsMode::Linkage {
        return Err(CliError::bad(anyhow!(
            "--linkage calibrates the mechanism's geometry: the start needs kinematics.mode = linkage (e.g. --set kinematics.mode=linkage), not harmonic"
        )));
    }
    if varies && !cfg0.linkage.synthesize {
        return Err(CliError::bad(anyhow!(
            "--linkage needs linkage.synthesize = true: with listed link lengths the studies' amplitudes and phases would not follow their targets"
        )));
    }
    if !varies {
        // `literature` is the built-in value (unknowns::tests::bounds_hold_the_defaults).
        for u in LINKAGE {
            let now = exec::key_value(cfg0, u.key).unwrap_or(f64::NAN);
            if now != u.literature {
                return Err(CliError::bad(anyhow!(
                    "the start's {} = {now} differs from the built-in {}: calibrate with --linkage, which writes the mechanism's geometry (a profile without it would drop it)",
                    u.key,
                    u.literature
                )));
            }
        }
    }
    Ok(())
}

/// Every candidate evaluated, with its J.
type Archive = Vec<(Vec<f64>, f64)>;

/// `--path-csv` with its header row.
fn path_csv(args: &CalibrateArgs, unknowns: &[Unknown]) -> Result<std::fs::File, CliError> {
    let mut path = std::fs::File::create(&args.path_csv)
        .map_err(|e| CliError::bad(anyhow!("cannot create {}: {e}", args.path_csv.display())))?;
    let keys: Vec<&str> = unknowns.iter().map(|u| u.key).collect();
    writeln!(
        path,
        "generation,j,passed,total,shortfall,distance,{},failed",
        keys.join(",")
    )?;
    Ok(path)
}

/// The differential evolution on the quick grids (the full ones with `--full-grid`), every
/// evaluation a row of `path`.
fn search(
    args: &CalibrateArgs,
    (cat, required): (&Catalogue, &Required),
    base: &Base,
    space: &Space,
    started: Instant,
    path: &mut std::fs::File,
) -> Result<(de::Outcome, Archive), CliError> {
    let generation = AtomicUsize::new(0);
    let mut io_error: Option<std::io::Error> = None;
    let mut run_error: Option<CliError> = None;
    let mut archive: Archive = Vec::new();
    let grid = if args.full_grid {
        Grid::Full
    } else {
        Grid::Quick
    };
    let outcome = claims::with_threads(args.threads, || {
        let mut eval = |xs: &[Vec<f64>]| -> Vec<f64> {
            let rounded: Vec<Vec<f64>> = xs
                .iter()
                .map(|x| x.iter().map(|v| round4(*v)).collect())
                .collect();
            let bases: Vec<Base> = rounded
                .iter()
                .map(|x| with_unknowns(&space.sel, base, x))
                .collect();
            let bar = indicatif::ProgressBar::hidden();
            match exec::observe_many(cat, &bases, grid, &bar) {
                Ok(all) => all
                    .iter()
                    .zip(&rounded)
                    .map(|(obs, x)| {
                        let card = claims::evaluate::score(cat, obs);
                        let j = required.objective(&card);
                        let vals: Vec<String> = x.iter().map(|v| v.to_string()).collect();
                        let failed: Vec<&str> = card
                            .verdicts
                            .iter()
                            .filter(|v| !v.pass)
                            .map(|v| v.id.as_str())
                            .collect();
                        if let Err(e) = writeln!(
                            path,
                            "{},{j:.6},{},{},{:.6},{:.6},{},{}",
                            generation.load(Ordering::Relaxed),
                            card.passed,
                            card.total,
                            shortfall(&card),
                            card.distance,
                            vals.join(","),
                            failed.join(" ")
                        ) {
                            io_error.get_or_insert(e);
                        }
                        archive.push((x.clone(), j));
                        j
                    })
                    .collect(),
                Err(e) => {
                    run_error.get_or_insert(e);
                    vec![f64::NAN; xs.len()]
                }
            }
        };
        let mut report = |g: usize, evals: usize, x: &[f64], f: f64| -> bool {
            generation.store(g + 1, Ordering::Relaxed);
            let n = cat.claims.len();
            let (req_failed, failed, t) = decode(f, n);
            let req = if required.ids.is_empty() {
                String::new()
            } else {
                format!(
                    ", {} of {} required",
                    required.ids.len().saturating_sub(req_failed),
                    required.ids.len()
                )
            };
            println!(
                "gen {g:>3} evals {evals:>4} {:>6.0} s  best J {f:.4} ({} of {n} pass{req}, S + D {t:.3})  {}",
                started.elapsed().as_secs_f64(),
                n.saturating_sub(failed),
                space.sel.describe(x)
            );
            started.elapsed().as_secs_f64() < args.max_seconds
        };
        de::minimize(
            &mut eval,
            &space.start,
            &space.lo,
            &space.hi,
            de::Settings {
                population: args.population,
                crossover: 0.9,
                max_evals: args.max_evals,
                seed: args.seed,
            },
            &mut report,
        )
    })?;
    if let Some(e) = run_error {
        return Err(e);
    }
    if let Some(e) = io_error {
        return Err(CliError::failed(e));
    }
    Ok((outcome, archive))
}

/// The best `n` (at least one) distinct candidates of the whole search.
fn finalists(mut archive: Archive, n: usize) -> Vec<Vec<f64>> {
    archive.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut out: Vec<Vec<f64>> = Vec::new();
    for (x, _) in &archive {
        if out.len() >= n.max(1) {
            break;
        }
        if !out.contains(x) {
            out.push(x.clone());
        }
    }
    out
}

/// The candidates' scorecards on the full grids, each printed (the first is the start).
fn rescore(
    args: &CalibrateArgs,
    (cat, required): (&Catalogue, &Required),
    base: &Base,
    sel: &Selection,
    candidates: &[Vec<f64>],
) -> Result<Vec<Scorecard>, CliError> {
    let bases: Vec<Base> = candidates
        .iter()
        .map(|x| with_unknowns(sel, base, x))
        .collect();
    let bar = claims::bar(false, "points");
    let full = claims::with_threads(args.threads, || {
        exec::observe_many(cat, &bases, Grid::Full, &bar)
    })??;
    bar.finish_and_clear();
    let cards: Vec<Scorecard> = full
        .iter()
        .map(|o| claims::evaluate::score(cat, o))
        .collect();
    for (i, (x, c)) in candidates.iter().zip(&cards).enumerate() {
        let missed = required.failed(c);
        let req = if missed.is_empty() {
            String::new()
        } else {
            format!(", fails required {}", missed.join(" "))
        };
        println!(
            "{} J {:.4}: {} of {} pass{req}, S {:.3}, D {:.3}  {}",
            if i == 0 { "start     " } else { "finalist  " },
            required.objective(c),
            c.passed,
            c.total,
            shortfall(c),
            c.distance,
            sel.describe(x)
        );
    }
    Ok(cards)
}

/// The profile's header: where it comes from, the scorecard of `card` against the start's
/// (named), the search and the command that produced it.
fn profile_header(
    (card, required): (&Scorecard, &Required),
    (start_label, start): (&str, &Scorecard),
    outcome: &de::Outcome,
    started: Instant,
) -> String {
    let failed: Vec<&str> = card
        .verdicts
        .iter()
        .filter(|v| !v.pass)
        .map(|v| v.id.as_str())
        .collect();
    let mut header = String::new();
    let _ = writeln!(
        header,
        "Calibrated profile: the built-in literature defaults (config/ornithopter.yaml) with the"
    );
    let _ = writeln!(
        header,
        "constants the paper does not print identified against its claims (config/claims.yaml);"
    );
    let _ = writeln!(
        header,
        "bounds and their sources: docs/parameters.md; results: docs/validation.md."
    );
    let _ = writeln!(
        header,
        "Full-grid scorecard: {} of {} claims pass, distance to the paper's numbers {:.3}",
        card.passed, card.total, card.distance
    );
    let _ = writeln!(
        header,
        "({start_label}: {} of {}).",
        start.passed, start.total
    );
    let _ = writeln!(header, "Fails: {}", failed.join(", "));
    if !required.ids.is_empty() {
        let missed = required.failed(card);
        let _ = writeln!(
            header,
            "Required: {} ({}).",
            required.ids.join(", "),
            if missed.is_empty() {
                "all pass".to_string()
            } else {
                format!("fails {}", missed.join(", "))
            }
        );
    }
    let _ = writeln!(
        header,
        "Search: {} evaluations, {} generations, {:.0} s.",
        outcome.evals,
        outcome.generations,
        started.elapsed().as_secs_f64()
    );
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let _ = writeln!(header, "Produced by: ornithopter {}", argv.join(" "));
    header
}

/// Writes the profile of `x` to `--out` after checking that it reads back to the
/// calibrated config.
fn write_profile(
    args: &CalibrateArgs,
    sel: &Selection,
    x: &[f64],
    header: &str,
    numerics: &[Numeric],
) -> Result<(), CliError> {
    let text = profile_text(sel, x, header, numerics);
    let back = Config::from_yaml_str(&text, None, &Overrides::new())
        .map_err(|e| CliError::failed(anyhow!("the profile does not read back: {e}")))?;
    let want = with_unknowns(
        sel,
        &Base {
            file_text: None,
            set: numerics
                .iter()
                .map(|(sec, name, value)| format!("{sec}.{name}={value}"))
                .collect(),
        },
        x,
    )
    .config(&[])
    .map_err(CliError::failed)?;
    if back != want {
        return Err(CliError::failed(anyhow!(
            "the profile reads back to another config"
        )));
    }
    std::fs::write(&args.out, &text)
        .map_err(|e| CliError::failed(anyhow!("cannot write {}: {e}", args.out.display())))?;
    print!("{text}");
    println!(
        "wrote {} and {}",
        args.out.display(),
        args.path_csv.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::claims::evaluate::Verdict;

    fn card(margins: &[Option<f64>], distance: f64) -> Scorecard {
        let verdicts: Vec<Verdict> = margins
            .iter()
            .enumerate()
            .map(|(i, m)| Verdict {
                id: format!("c{i}"),
                figure: String::new(),
                paper: String::new(),
                reading: String::new(),
                ours: String::new(),
                value: None,
                target: None,
                margin: *m,
                pass: m.is_some_and(|m| m > 0.0),
            })
            .collect();
        Scorecard {
            passed: verdicts.iter().filter(|v| v.pass).count(),
            total: verdicts.len(),
            distance,
            verdicts,
        }
    }

    /// Margins (+1, −0.5, undecided, −5): the shortfalls are 0, 0.5, 3 (undecided) and 3
    /// (−5 capped), so S = √((0 + 0.25 + 9 + 9)/4) = √4.5625; with D = 0.5, t = S + D and
    /// J = 3 failed + t/(1 + t).
    #[test]
    fn shortfall_and_objective() {
        let c = card(&[Some(1.0), Some(-0.5), None, Some(-5.0)], 0.5);
        let s = (18.25f64 / 4.0).sqrt();
        assert!((shortfall(&c) - s).abs() < 1e-12);
        let t = s + 0.5;
        assert!((objective(&c) - (3.0 + t / (1.0 + t))).abs() < 1e-12);
        // Every claim passing: S = 0 and J = D/(1 + D).
        let all = card(&[Some(0.1), Some(2.0)], 1.0);
        assert_eq!(shortfall(&all), 0.0);
        assert!((objective(&all) - 0.5).abs() < 1e-12);
    }

    /// One more claim passed always wins: the worst card with k failures (every shortfall
    /// and the distance at their caps, t = 6) scores below the best card with k + 1
    /// failures (shortfall and distance 0 apart from the one more failure's, J ≥ k + 1).
    #[test]
    fn one_more_pass_beats_any_tie_break() {
        let worst_k = card(&[None, Some(1.0), Some(1.0)], 3.0);
        let best_k1 = card(&[None, Some(-1e-9), Some(1.0)], 0.0);
        assert!(objective(&worst_k) < 2.0);
        assert!(objective(&best_k1) >= 2.0);
        assert!(objective(&worst_k) < objective(&best_k1));
    }

    /// Requirements as hard constraints, on 3 claims (weight 4 per required failure): the
    /// card failing c1 alone (required) has J = 4 + 1 + t/(1 + t) with t = S + D, above the
    /// worst card that passes c1 (all else failed, J < 3 + 1 = 4); `decode` gives back
    /// (1 required failed, 1 failed, t). Without requirements J is the plain one. A repeated
    /// id counts once; an unknown id is refused, naming it and the rule.
    #[test]
    fn required_claims_rank_first() {
        let cat = claims::load_catalogue(None).unwrap();
        let e = Required::of(&cat, &["nope".to_string()]).err().unwrap();
        assert!(format!("{e}").contains("--require nope: not the id of a claim"));
        let twice = ["fig13_fz_zero".to_string(), "fig13_fz_zero".to_string()];
        assert_eq!(Required::of(&cat, &twice).unwrap().ids, ["fig13_fz_zero"]);
        let req = Required {
            ids: vec!["c1".to_string()],
        };
        let fails_c1 = card(&[Some(1.0), Some(-0.5), Some(1.0)], 0.2);
        let passes_c1_only = card(&[None, Some(1.0), None], 3.0);
        let t = shortfall(&fails_c1) + 0.2;
        let j = req.objective(&fails_c1);
        assert!((j - (4.0 + 1.0 + t / (1.0 + t))).abs() < 1e-12, "{j}");
        assert!(req.objective(&passes_c1_only) < 4.0);
        let (r, f, tt) = decode(j, 3);
        assert_eq!((r, f), (1, 1));
        assert!((tt - t).abs() < 1e-9, "{tt} {t}");
        assert_eq!(decode(objective(&passes_c1_only), 3).0, 0);
        assert_eq!(
            Required::default().objective(&fails_c1),
            objective(&fails_c1)
        );
        assert_eq!(req.failed(&fails_c1), ["c1"]);
    }

    /// The config of `base` and the error text of its box with the nine quasi-steady
    /// unknowns alone (which must be refused).
    fn refusal(base: &Base) -> (Config, String) {
        let cfg0 = base.config(&[]).unwrap();
        let sel = Selection::new(Extras::default(), &cfg0);
        let e = Space::of(base, &cfg0, sel, 1.0).err().unwrap();
        (cfg0, format!("{e}"))
    }

    /// A start with a separation lag keeps it only when the lag is calibrated too: without
    /// `--dynamic-stall` the written profile (the nine quasi-steady keys) would drop it, so
    /// the box is refused, naming the key and the flag; with it the lag is the tenth unknown.
    #[test]
    fn a_lagged_start_needs_the_dynamic_stall_unknown() {
        let base = Base {
            file_text: None,
            set: vec!["aero.separation_lag_chords=1.5".to_string()],
        };
        let (cfg0, text) = refusal(&base);
        assert!(
            text.contains("aero.separation_lag_chords = 1.5") && text.contains("--dynamic-stall"),
            "{text}"
        );
        let s = Space::of(
            &base,
            &cfg0,
            Selection::new(
                Extras {
                    dynamic_stall: true,
                    ..Extras::default()
                },
                &cfg0,
            ),
            1.0,
        )
        .unwrap();
        assert_eq!((s.sel.unknowns.len(), s.start[9]), (10, 1.5));
    }

    /// The same for the sections' lengths: a start whose sections are not the built-in
    /// 0.25 + 0.25 m keeps them only with `--mid-hinge` (the error names both keys and the
    /// flag), which then starts from its split (the last unknown) and keeps its half-span.
    #[test]
    fn a_moved_mid_hinge_needs_the_mid_hinge_unknown() {
        let base = Base {
            file_text: None,
            set: vec![
                "wing.inner_length_m=0.22".to_string(),
                "wing.outer_length_m=0.28".to_string(),
            ],
        };
        let (cfg0, text) = refusal(&base);
        assert!(
            text.contains("wing.inner_length_m = 0.22")
                && text.contains("wing.outer_length_m = 0.28")
                && text.contains("--mid-hinge"),
            "{text}"
        );
        let s = Space::of(
            &base,
            &cfg0,
            Selection::new(
                Extras {
                    mid_hinge: true,
                    ..Extras::default()
                },
                &cfg0,
            ),
            1.0,
        )
        .unwrap();
        assert_eq!((s.sel.unknowns.len(), s.start[9]), (10, 0.22));
        assert_eq!(s.sel.half_span_m, 0.5);
    }

    /// The mechanism's geometry: a start whose geometry is not the built-in one keeps it only
    /// with `--linkage` (the error names the key, its value and the flag); `--linkage` needs
    /// a start that runs the linkage (the error names `kinematics.mode` and its value) and
    /// synthesises it (`linkage.synthesize`); with both, the five lengths and the angle are
    /// the unknowns after the nine, starting from the start's (l2 = 0.05 m the 13th).
    #[test]
    fn a_moved_linkage_needs_the_linkage_unknown() {
        let set = |items: &[&str]| Base {
            file_text: None,
            set: items.iter().map(|s| s.to_string()).collect(),
        };
        let (_, text) = refusal(&set(&["linkage.rocker_outer_m=0.05"]));
        assert!(
            text.contains("linkage.rocker_outer_m = 0.05")
                && text.contains("built-in 0.074")
                && text.contains("--linkage"),
            "{text}"
        );
        let linkage = Extras {
            linkage: true,
            ..Extras::default()
        };
        let refused = |base: &Base| {
            let cfg0 = base.config(&[]).unwrap();
            let e = Space::of(base, &cfg0, Selection::new(linkage, &cfg0), 1.0).err();
            format!("{}", e.unwrap())
        };
        let text = refused(&set(&["linkage.rocker_outer_m=0.05"]));
        assert!(
            text.contains("kinematics.mode = linkage") && text.contains("not harmonic"),
            "{text}"
        );
        let text = refused(&set(&[
            "kinematics.mode=linkage",
            "linkage.synthesize=false",
        ]));
        assert!(text.contains("linkage.synthesize = true"), "{text}");
        let base = set(&["kinematics.mode=linkage", "linkage.rocker_outer_m=0.05"]);
        let cfg0 = base.config(&[]).unwrap();
        let s = Space::of(&base, &cfg0, Selection::new(linkage, &cfg0), 1.0).unwrap();
        assert_eq!(s.sel.unknowns.len(), QUASI_STEADY + LINKAGE.len());
        assert_eq!(
            (s.sel.unknowns[12].key, s.start[12]),
            (LINKAGE[3].key, 0.05)
        );
        assert_eq!(
            numerics(&cfg0),
            [("kinematics", "mode", "linkage".to_string())]
        );
    }

    /// `--bound` narrows one unknown inside its literature bounds and leaves the others:
    /// stall angle 8:15 on the full box [8, 25] gives [8, 15]; a key that is not calibrated,
    /// a range reaching outside the literature bounds (7:15), an empty range (15:8) and a
    /// range without the start (13:15 against the start 12) are refused, each naming the
    /// item and the rule.
    #[test]
    fn bound_narrows_inside_the_literature_bounds() {
        let space = || Space {
            sel: Selection {
                unknowns: UNKNOWNS.to_vec(),
                half_span_m: 0.5,
            },
            start: UNKNOWNS.iter().map(|u| u.literature).collect(),
            lo: UNKNOWNS.iter().map(|u| u.lo).collect(),
            hi: UNKNOWNS.iter().map(|u| u.hi).collect(),
        };
        let s = space()
            .narrowed(&["aero.stall_angle_deg=8:15".to_string()])
            .unwrap();
        assert_eq!((s.lo[0], s.hi[0]), (8.0, 15.0));
        assert_eq!((s.lo[1], s.hi[1]), (UNKNOWNS[1].lo, UNKNOWNS[1].hi));
        for (item, rule) in [
            ("wing.gj=1:2", "not a calibrated key"),
            (
                "aero.stall_angle_deg=7:15",
                "inside the literature bounds [8, 25]",
            ),
            ("aero.stall_angle_deg=15:8", "LO < HI"),
            (
                "aero.stall_angle_deg=13:15",
                "the start's aero.stall_angle_deg = 12",
            ),
            ("aero.stall_angle_deg", "expected KEY=LO:HI"),
        ] {
            let e = space().narrowed(&[item.to_string()]).err().unwrap();
            let text = format!("{e}");
            assert!(text.contains(item) && text.contains(rule), "{text}");
        }
    }

    /// The written profile names each section once although the unknowns list `aero.*` keys
    /// on both sides of `wing.*` and `body.*` (YAML refuses a repeated key), and reads back
    /// to the config of the calibration vector; a search run at other numerical settings
    /// than the defaults keeps them (in `aero` with the unknowns, in a `sim` of its own),
    /// and one at the defaults writes none. With the mid-hinge unknown the profile holds
    /// both section lengths (the outer one the rest of the half-span) and reads back to the
    /// calibrated config; with the mechanism's unknowns it holds them in a `linkage` section
    /// and, from a start that runs the linkage, `kinematics.mode: linkage` in its own and the
    /// start's `linkage.crank_direction: reverse` beside the mechanism's unknowns.
    #[test]
    fn profile_groups_keys_by_section_and_reads_back() {
        let mut at = Config::default();
        assert!(numerics(&at).is_empty());
        at.sim.step_s = 0.000125;
        at.aero.stall_sampling = ornithopter_config::StallSampling::Point;
        let mut lk = at.clone();
        lk.kinematics.mode = ornithopter_config::KinematicsMode::Linkage;
        lk.linkage.crank_direction = ornithopter_config::CrankDirection::Reverse;
        for (mid_hinge, linkage) in [(false, false), (true, false), (true, true)] {
            let extras = Extras {
                dynamic_stall: true,
                mid_hinge,
                linkage,
            };
            let sel = Selection::new(extras, &Config::default());
            let x: Vec<f64> = sel
                .unknowns
                .iter()
                .map(|u| 0.5 * (u.lo + u.hi) + 1e-3 * u.lo)
                .collect();
            let kept = numerics(if linkage { &lk } else { &at });
            for nums in [Vec::new(), kept] {
                let text = profile_text(&sel, &x, "header", &nums);
                assert_eq!(text.matches("    aero:").count(), 1, "{text}");
                assert_eq!(text.matches("    wing:").count(), 1, "{text}");
                assert_eq!(
                    text.matches("    sim:").count(),
                    nums.len().min(1),
                    "{text}"
                );
                let sections = ["    linkage:", "    kinematics:"];
                assert_eq!(
                    text.matches(sections[0]).count(),
                    linkage as usize,
                    "{text}"
                );
                let mode = linkage && !nums.is_empty();
                assert_eq!(text.matches(sections[1]).count(), mode as usize, "{text}");
                let back = Config::from_yaml_str(&text, None, &Overrides::new()).unwrap();
                for (u, v) in sel.unknowns.iter().zip(&x) {
                    assert_eq!(exec::key_value(&back, u.key), Some(round4(*v)), "{}", u.key);
                }
                assert_eq!(numerics(&back), nums, "{text}");
                let base = Base {
                    file_text: None,
                    set: nums
                        .iter()
                        .map(|(a, b, c)| format!("{a}.{b}={c}"))
                        .collect(),
                };
                let want = with_unknowns(&sel, &base, &x).config(&[]).unwrap();
                assert_eq!(back, want, "{text}");
                let span = back.wing.inner_length_m + back.wing.outer_length_m;
                assert!((span - 0.5).abs() < 1e-15, "{text}");
                assert_eq!(back.wing.inner_length_m != 0.25, mid_hinge, "{text}");
            }
        }
    }
}
