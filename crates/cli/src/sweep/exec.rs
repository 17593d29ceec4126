//! Running sweeps: every pending point of every job in parallel, resumable.
//!
//! Each job owns a directory with `sweep.csv` and `sweep.json` (the base config and the swept
//! keys). A rerun with the same base and keys skips every point that already has a row (ok or
//! failed: both are deterministic); rows are appended as points finish, so an interrupted
//! sweep keeps its finished points. At the end the file is rewritten in grid order.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{anyhow, Context};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use ornithopter_config::Config;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::grammar::{point, Axis};
use super::point::run_point;
use super::table::{self, Table};
use crate::error::CliError;
use crate::load::Base;

/// One sweep: a directory, a base config and the grid of its axes.
#[derive(Debug, Clone)]
pub struct Job {
    /// Output directory (`sweep.csv`, `sweep.json`, figures).
    pub dir: PathBuf,
    /// Title of its figures.
    pub title: String,
    /// Config of every point before the point's own values.
    pub base: Base,
    /// The swept parameters.
    pub axes: Vec<Axis>,
}

impl Job {
    /// Points of the grid.
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// The key values of point `i`.
    pub fn values(&self, i: usize) -> Vec<&str> {
        point(&self.axes, i).into_iter().map(|(_, v)| v).collect()
    }
}

/// Run options shared by the jobs.
#[derive(Debug, Clone, Copy, Default)]
pub struct Options {
    /// Discard previous results in the directories instead of resuming.
    pub fresh: bool,
    /// No progress bar.
    pub quiet: bool,
}

/// What a run of jobs did.
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// Points of all grids.
    pub points: usize,
    /// Points found finished from an earlier run.
    pub resumed: usize,
    /// Points run now.
    pub ran: usize,
    /// Rows (of the grids) with status `failed`.
    pub failed: usize,
    /// Wall time of the runs, s.
    pub wall_s: f64,
    /// The final table of each job, in job order.
    pub tables: Vec<Table>,
}

/// `sweep.json`: what the rows of `sweep.csv` were computed from.
#[derive(Debug, Serialize, Deserialize, PartialEq)]
struct Manifest {
    keys: Vec<String>,
    base: serde_json::Value,
}

/// Builds every point's config (bad input fails here, before anything runs).
fn configs(job: &Job) -> Result<Vec<Config>, CliError> {
    (0..job.len())
        .map(|i| {
            let p = point(&job.axes, i);
            job.base.config(&p).map_err(|e| {
                let at: Vec<String> = p.iter().map(|(k, v)| format!("{k}={v}")).collect();
                CliError::bad(anyhow!("at the point {}: {e}", at.join(" ")))
            })
        })
        .collect()
}

/// The base config as JSON, or the text and overrides if the base alone does not validate.
fn base_json(base: &Base) -> serde_json::Value {
    match base.config(&[]) {
        Ok(cfg) => serde_json::to_value(&cfg).unwrap_or(serde_json::Value::Null),
        Err(_) => serde_json::json!({"file": base.file_text, "set": base.set}),
    }
}

/// Loads the rows to keep from an earlier run in `job.dir` (none if fresh or new).
fn prepare(job: &Job, fresh: bool) -> Result<Table, CliError> {
    let dir = &job.dir;
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create {}", dir.display()))
        .map_err(CliError::bad)?;
    let keys: Vec<String> = job.axes.iter().map(|a| a.key.clone()).collect();
    let manifest = Manifest {
        keys: keys.clone(),
        base: base_json(&job.base),
    };
    let csv = dir.join("sweep.csv");
    let json = dir.join("sweep.json");
    let mut kept = Table {
        keys: keys.clone(),
        rows: Vec::new(),
    };
    if !fresh && csv.exists() {
        let text = std::fs::read_to_string(&csv)
            .with_context(|| format!("cannot read {}", csv.display()))
            .map_err(CliError::bad)?;
        let old = Table::parse(&text).map_err(|e| {
            CliError::bad(anyhow!(
                "{}: {e}; pass --fresh to replace it",
                csv.display()
            ))
        })?;
        let previous: Option<Manifest> = std::fs::read_to_string(&json)
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok());
        if old.keys != keys {
            return Err(CliError::bad(anyhow!(
                "{} sweeps {} , not {}: choose another --out or pass --fresh",
                csv.display(),
                old.keys.join(" "),
                keys.join(" ")
            )));
        }
        if previous.as_ref() != Some(&manifest) {
            return Err(CliError::bad(anyhow!(
                "{} was computed with another base config (see {}): choose another --out or pass --fresh",
                csv.display(),
                json.display()
            )));
        }
        kept = old;
    }
    let text = serde_json::to_string_pretty(&manifest).map_err(CliError::failed)?;
    std::fs::write(&json, text)
        .with_context(|| format!("cannot write {}", json.display()))
        .map_err(CliError::failed)?;
    write_atomic(&csv, &kept.to_text())?;
    Ok(kept)
}

fn write_atomic(path: &Path, text: &str) -> Result<(), CliError> {
    let tmp = path.with_extension("csv.tmp");
    std::fs::write(&tmp, text)
        .and_then(|_| std::fs::rename(&tmp, path))
        .with_context(|| format!("cannot write {}", path.display()))
        .map_err(CliError::failed)
}

/// Runs every job's pending points in parallel on all cores; returns the final tables.
pub fn run_jobs(jobs: &[Job], opts: Options) -> Result<Report, CliError> {
    let mut all_configs = Vec::with_capacity(jobs.len());
    for job in jobs {
        all_configs.push(configs(job)?);
    }
    let mut kept = Vec::with_capacity(jobs.len());
    for job in jobs {
        kept.push(prepare(job, opts.fresh)?);
    }
    let mut pending: Vec<(usize, usize)> = Vec::new();
    let mut report = Report::default();
    for (j, job) in jobs.iter().enumerate() {
        report.points += job.len();
        for i in 0..job.len() {
            if kept[j].find(&job.values(i)).is_some() {
                report.resumed += 1;
            } else {
                pending.push((j, i));
            }
        }
    }
    let writers: Vec<Mutex<File>> = jobs
        .iter()
        .map(|job| {
            let path = job.dir.join("sweep.csv");
            OpenOptions::new()
                .append(true)
                .open(&path)
                .with_context(|| format!("cannot open {}", path.display()))
                .map(Mutex::new)
                .map_err(CliError::failed)
        })
        .collect::<Result<_, _>>()?;
    let bar = if opts.quiet || pending.is_empty() {
        ProgressBar::hidden()
    } else {
        ProgressBar::with_draw_target(Some(pending.len() as u64), ProgressDrawTarget::stderr())
            .with_style(
                ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} points  {elapsed_precise} eta {eta}  {msg}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            )
    };
    let started = Instant::now();
    let new_rows: Vec<Result<(usize, Vec<String>), CliError>> = pending
        .par_iter()
        .with_max_len(1)
        .map(|&(j, i)| {
            let result = run_point(&all_configs[j][i]);
            let fields = table::row(&jobs[j].values(i), &result);
            {
                let mut w = writers[j]
                    .lock()
                    .map_err(|_| CliError::failed(anyhow!("a sweep worker panicked")))?;
                w.write_all(table::line(&fields).as_bytes())
                    .and_then(|_| w.flush())
                    .with_context(|| format!("cannot append to {}", jobs[j].dir.display()))
                    .map_err(CliError::failed)?;
            }
            bar.inc(1);
            Ok((j, fields))
        })
        .collect();
    report.wall_s = started.elapsed().as_secs_f64();
    bar.finish_and_clear();
    report.ran = pending.len();
    for r in new_rows {
        let (j, fields) = r?;
        kept[j].rows.push(fields);
    }
    for (job, table) in jobs.iter().zip(kept.iter_mut()) {
        sort_rows(job, table);
        write_atomic(&job.dir.join("sweep.csv"), &table.to_text())?;
        let status = table.column("status").unwrap_or(job.axes.len());
        report.failed += (0..job.len())
            .filter_map(|i| table.find(&job.values(i)))
            .filter(|r| r[status] != "ok")
            .count();
    }
    report.tables = kept;
    Ok(report)
}

/// Grid order first, then rows of points outside this grid in their old order.
fn sort_rows(job: &Job, table: &mut Table) {
    let mut rows = std::mem::take(&mut table.rows);
    let mut ordered = Vec::with_capacity(rows.len());
    for i in 0..job.len() {
        let values = job.values(i);
        if let Some(pos) = rows
            .iter()
            .position(|r| r.iter().zip(&values).all(|(a, b)| a.as_str() == *b))
        {
            ordered.push(rows.remove(pos));
        }
    }
    ordered.append(&mut rows);
    table.rows = ordered;
}
