//! Running every point of the catalogue's studies, for one or several base designs at once,
//! in parallel on the current rayon pool.

use anyhow::anyhow;
use indicatif::ProgressBar;
use ornithopter_config::Config;
use rayon::prelude::*;

use super::catalogue::{Catalogue, Study, StudyKind};
use super::evaluate::{Observations, Observed};
use super::measure::{cycle_point, sweep_point, Metrics, MECHANISM_METRIC};
use crate::error::CliError;
use crate::load::Base;
use crate::sweep::grammar;

/// Which sweep grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Grid {
    /// The `values` grids (Table 2's 11 points).
    Full,
    /// The `quick` grids (CI, calibration).
    Quick,
}

/// The sweep's grid values as strings.
fn grid(study: &Study, g: Grid) -> Result<Vec<String>, CliError> {
    let spec = match g {
        Grid::Full => study.values.as_deref(),
        Grid::Quick => study.quick.as_deref(),
    }
    .ok_or_else(|| CliError::bad(anyhow!("study {} has no grid", study.name)))?;
    Ok(grammar::parse_values(spec).map_err(CliError::bad)?.values)
}

/// The study's base: its overrides first, then the base's own `--set`.
fn study_base(base: &Base, study: &Study) -> Base {
    let mut set = study.set.clone();
    set.extend(base.set.iter().cloned());
    Base {
        file_text: base.file_text.clone(),
        set,
    }
}

/// Current value of a dotted key in a config, if it is a number.
pub fn key_value(cfg: &Config, key: &str) -> Option<f64> {
    let mut v = serde_json::to_value(cfg).ok()?;
    for part in key.split('.') {
        v = v.get(part)?.clone();
    }
    v.as_f64()
}

struct Task {
    design: usize,
    study: usize,
    x: Option<f64>,
    cfg: Config,
    /// A cycle study some claim reads the mechanism's harmonic error of.
    mechanism: bool,
}

/// Runs every study of `cat` for each base; returns one `Observations` per base. Bad input
/// (a key or value no config accepts) fails before anything runs.
pub fn observe_many(
    cat: &Catalogue,
    bases: &[Base],
    g: Grid,
    bar: &ProgressBar,
) -> Result<Vec<Observations>, CliError> {
    let mut tasks = Vec::new();
    let mut nominals = Vec::with_capacity(bases.len());
    for (d, base) in bases.iter().enumerate() {
        let cfg0 = base.config(&[]).map_err(CliError::bad)?;
        let mut nom = Vec::with_capacity(cat.studies.len());
        for (s, study) in cat.studies.iter().enumerate() {
            let b = study_base(base, study);
            match study.kind {
                StudyKind::Cycle => {
                    let cfg = b
                        .config(&[])
                        .map_err(|e| CliError::bad(anyhow!("study {}: {e}", study.name)))?;
                    let mechanism = cat
                        .claims
                        .iter()
                        .any(|c| c.reads(&study.name, MECHANISM_METRIC));
                    tasks.push(Task {
                        design: d,
                        study: s,
                        x: None,
                        cfg,
                        mechanism,
                    });
                    nom.push(None);
                }
                StudyKind::Sweep => {
                    let key = study.key.as_deref().unwrap_or_default();
                    nom.push(key_value(&cfg0, key));
                    for v in grid(study, g)? {
                        let x: f64 = v.parse().map_err(|_| {
                            CliError::bad(anyhow!("study {}: `{v}` is not a number", study.name))
                        })?;
                        let cfg = b.config(&[(key, v.as_str())]).map_err(|e| {
                            CliError::bad(anyhow!("study {} at {key}={v}: {e}", study.name))
                        })?;
                        tasks.push(Task {
                            design: d,
                            study: s,
                            x: Some(x),
                            cfg,
                            mechanism: false,
                        });
                    }
                }
            }
        }
        nominals.push(nom);
    }
    bar.set_length(tasks.len() as u64);
    let results: Vec<Metrics> = tasks
        .par_iter()
        .with_max_len(1)
        .map(|t| {
            let m = match t.x {
                None => cycle_point(&t.cfg, t.mechanism),
                Some(_) => sweep_point(&t.cfg),
            };
            bar.inc(1);
            m
        })
        .collect();
    let mut out: Vec<Observations> = nominals
        .iter()
        .map(|nom| {
            cat.studies
                .iter()
                .zip(nom)
                .map(|(s, n)| {
                    let o = match s.kind {
                        StudyKind::Cycle => Observed::Cycle {
                            metrics: Metrics::new(),
                        },
                        StudyKind::Sweep => Observed::Sweep {
                            points: Vec::new(),
                            nominal: *n,
                        },
                    };
                    (s.name.clone(), o)
                })
                .collect()
        })
        .collect();
    for (t, m) in tasks.iter().zip(results) {
        let name = &cat.studies[t.study].name;
        match out[t.design].get_mut(name) {
            Some(Observed::Cycle { metrics }) => *metrics = m,
            Some(Observed::Sweep { points, .. }) => points.push((t.x.unwrap_or(f64::NAN), m)),
            None => {}
        }
    }
    Ok(out)
}
