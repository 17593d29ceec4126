//! The error-controlled step of one case (docs/convergence.md, "The step per case"): the case
//! runs at a ladder of integration steps h, the same cycles (by index, after the start-up
//! transient) are compared across h, and the h → 0 limit of each cycle mean is the Richardson
//! extrapolation from the two finest steps with the order observed on the three finest
//! (clamped to 1..4). A step's deviation is the worst over the compared cycles, so a mean that
//! ripples from cycle to cycle counts at its worst; forces are taken relative to |mean Fx| of
//! the limit (mean Fz is near zero at α0 = 0), powers and efficiency relative to themselves.
//! The answer is the largest step whose every compared mean, and every finer step's, is
//! within the tolerance.
//!
//! The bonds are exchanged every step in these runs (`sim.exchange_step_s` = h): the ladder
//! measures the integration step alone; the exchange step's own error is docs/coupling.md's.

use ornithopter_aggregator::Aggregator;
use ornithopter_config::{Config, ConfigError};
use ornithopter_msgs::CycleMetrics;

use crate::engine::{run_embedded, Control, EngineError};

/// The cycle means compared, in the order of [`metrics`].
pub const METRICS: [&str; 5] = [
    "mean_fx_n",
    "mean_fz_n",
    "p_flap_w",
    "p_useful_w",
    "efficiency",
];

/// The compared values of one cycle, in the order of [`METRICS`].
pub fn metrics(c: &CycleMetrics) -> [f64; 5] {
    [
        c.mean_fx_n,
        c.mean_fz_n,
        c.p_flap_w,
        c.p_useful_w,
        c.efficiency,
    ]
}

/// The steps of the convergence study, s: 2 ms halved six times to 31.25 µs.
pub const STEPS_S: [f64; 7] = [2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5, 3.125e-5];

/// What a ladder runs and how it judges.
#[derive(Debug, Clone, PartialEq)]
pub struct LadderSpec {
    /// The steps, s, coarse to fine.
    pub steps_s: Vec<f64>,
    /// Simulated time of each run, s.
    pub duration_s: f64,
    /// Index of the first cycle compared (the cycles before it are the start-up of the
    /// torsion modes and the drive).
    pub first_cycle: usize,
    /// Cycles compared.
    pub cycles: usize,
    /// The largest deviation from the limit a step may have, relative (0.1 % = 1e-3).
    pub tolerance: f64,
}

impl LadderSpec {
    /// The convergence study's ladder (docs/convergence.md): [`STEPS_S`], 2.5 s, cycles 7 to
    /// 12, 0.1 %.
    pub fn study() -> Self {
        Self {
            steps_s: STEPS_S.to_vec(),
            duration_s: 2.5,
            first_cycle: 7,
            cycles: 6,
            tolerance: 1e-3,
        }
    }

    /// The study's ladder run long enough for its cycles at this case's flapping frequency:
    /// the compared cycles and the transient before them, and a quarter more for a drive
    /// that flaps slower than `kinematics.frequency_hz` (the voltage drive's frequency is
    /// the motor's).
    pub fn for_case(cfg: &Config) -> Self {
        let study = Self::study();
        let periods = (study.first_cycle + study.cycles + 1) as f64;
        Self {
            duration_s: 1.25 * periods / cfg.kinematics.frequency_hz,
            ..study
        }
    }
}

/// Why a ladder, or one of its steps, gave no answer.
#[derive(Debug, thiserror::Error)]
pub enum LadderError {
    /// The step makes an invalid config.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The run failed.
    #[error(transparent)]
    Engine(#[from] EngineError),
    /// The run closed fewer cycles than the ladder compares.
    #[error("only {closed} cycles closed in {duration_s} s; the ladder compares cycles {first} to {last}")]
    TooFewCycles {
        /// Cycles the run closed.
        closed: usize,
        /// Its simulated time, s.
        duration_s: f64,
        /// First compared cycle.
        first: usize,
        /// Last compared cycle.
        last: usize,
    },
    /// Fewer than three steps gave cycles: no order, no limit.
    #[error("only {0} steps of the ladder ran; the Richardson limit needs three")]
    TooFewSteps(usize),
}

/// The cycle means (in the order of [`METRICS`]) of the compared cycles of `base` run at
/// `step_s`, the bonds exchanged every step.
pub fn cycle_means(
    base: &Config,
    step_s: f64,
    spec: &LadderSpec,
) -> Result<Vec<[f64; 5]>, LadderError> {
    let mut cfg = base.clone();
    cfg.sim.step_s = step_s;
    cfg.sim.exchange_step_s = step_s;
    cfg.sim.duration_s = spec.duration_s;
    cfg.validate()?;
    let mut agg = Aggregator::new(&cfg);
    run_embedded(&cfg, &mut |f| {
        agg.ingest(f);
        Control::Continue
    })?;
    let got: Vec<[f64; 5]> = agg
        .cycles()
        .iter()
        .skip(spec.first_cycle)
        .take(spec.cycles)
        .map(metrics)
        .collect();
    if got.len() < spec.cycles {
        return Err(LadderError::TooFewCycles {
            closed: agg.cycles().len(),
            duration_s: spec.duration_s,
            first: spec.first_cycle,
            last: spec.first_cycle + spec.cycles - 1,
        });
    }
    Ok(got)
}

/// One step's row: its worst relative deviation from the limit per metric, and over all.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Row {
    /// The step, s.
    pub step_s: f64,
    /// Worst deviation over the compared cycles, per metric of [`METRICS`].
    pub worst: [f64; 5],
    /// The largest of `worst`.
    pub worst_all: f64,
}

/// A judged ladder.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Ladder {
    /// The rows of the steps that ran, coarse to fine.
    pub rows: Vec<Row>,
    /// The limit's mean over the compared cycles, per metric.
    pub limit_mean: [f64; 5],
    /// The observed order per metric.
    pub order: [f64; 5],
    /// The largest step, s, whose row and every finer row are within the tolerance.
    pub largest_within_s: Option<f64>,
}

impl Ladder {
    /// The ladder as a table: a row per step (h in ms, each metric's worst deviation and the
    /// worst of all, marked where within `tolerance`), then the limit's means and the orders.
    /// The layout of the tables of docs/convergence.md.
    pub fn table(&self, tolerance: f64) -> String {
        use std::fmt::Write;
        let mut out = format!("{:>9}", "h_ms");
        for name in METRICS {
            let _ = write!(out, " {name:>14}");
        }
        out.push_str("   worst\n");
        let within = format!("  within {} %", tolerance * 100.0);
        for row in &self.rows {
            let _ = write!(out, "{:>9}", row.step_s * 1e3);
            for w in row.worst {
                let _ = write!(out, " {w:>14.3e}");
            }
            let mark = if row.worst_all <= tolerance {
                within.as_str()
            } else {
                ""
            };
            let _ = writeln!(out, "   {:.3e}{mark}", row.worst_all);
        }
        let _ = write!(out, "{:>9}", "limit");
        for l in self.limit_mean {
            let _ = write!(out, " {l:>14.6}");
        }
        out.push_str("   (mean over the compared cycles)\n");
        let _ = write!(out, "{:>9}", "order");
        for p in self.order {
            let _ = write!(out, " {p:>14.2}");
        }
        out.push('\n');
        out
    }
}

/// Judges the cycle means of the steps that ran (coarse to fine, each with the same
/// compared cycles): the order p of each metric from the cycle-averaged differences of the
/// three finest, d1/d2 = 2^p when the steps halve (1 where the differences do not shrink),
/// and the limit L = m_fine + (m_fine − m_coarse)/(2^p − 1) of each cycle from the two finest.
pub fn judge(runs: &[(f64, Vec<[f64; 5]>)], tolerance: f64) -> Result<Ladder, LadderError> {
    let n = runs.len();
    if n < 3 {
        return Err(LadderError::TooFewSteps(n));
    }
    let cycles = runs[n - 1].1.len();
    let avg = |r: &[[f64; 5]], i: usize| r.iter().map(|c| c[i]).sum::<f64>() / r.len() as f64;
    let mut order = [1.0; 5];
    for (i, p) in order.iter_mut().enumerate() {
        let d1 = avg(&runs[n - 2].1, i) - avg(&runs[n - 3].1, i);
        let d2 = avg(&runs[n - 1].1, i) - avg(&runs[n - 2].1, i);
        if d1 != 0.0 && d2 != 0.0 && d1 / d2 > 1.0 {
            *p = (d1 / d2).log2().clamp(1.0, 4.0);
        }
    }
    let limit: Vec<[f64; 5]> = (0..cycles)
        .map(|c| {
            let mut l = [0.0; 5];
            for (i, li) in l.iter_mut().enumerate() {
                let fine = runs[n - 1].1[c][i];
                let coarse = runs[n - 2].1[c][i];
                *li = fine + (fine - coarse) / (2f64.powf(order[i]) - 1.0);
            }
            l
        })
        .collect();
    let mut rows = Vec::with_capacity(n);
    let mut largest_within_s = None;
    for (step_s, means) in runs {
        let mut worst = [0.0f64; 5];
        for (i, w) in worst.iter_mut().enumerate() {
            for (m, lim) in means.iter().zip(&limit) {
                let scale = if i < 2 { lim[0].abs() } else { lim[i].abs() }.max(1e-12);
                *w = w.max(((m[i] - lim[i]) / scale).abs());
            }
        }
        let worst_all = worst.iter().fold(0.0f64, |a, &b| a.max(b));
        // Coarse to fine: the answer is the coarsest row after which all pass.
        largest_within_s = match worst_all <= tolerance {
            true => largest_within_s.or(Some(*step_s)),
            false => None,
        };
        rows.push(Row {
            step_s: *step_s,
            worst,
            worst_all,
        });
    }
    let mut limit_mean = [0.0; 5];
    for (i, l) in limit_mean.iter_mut().enumerate() {
        *l = limit.iter().map(|c| c[i]).sum::<f64>() / cycles as f64;
    }
    Ok(Ladder {
        rows,
        limit_mean,
        order,
        largest_within_s,
    })
}

/// Runs `base` at every step of `spec` and judges the ladder; a step that fails is handed to
/// `skipped` with its error and left out (a coarse step may be unstable where a fine one is
/// not).
pub fn measure(
    base: &Config,
    spec: &LadderSpec,
    skipped: &mut dyn FnMut(f64, &LadderError),
) -> Result<Ladder, LadderError> {
    let mut runs = Vec::with_capacity(spec.steps_s.len());
    for &h in &spec.steps_s {
        match cycle_means(base, h, spec) {
            Ok(m) => runs.push((h, m)),
            Err(e) => skipped(h, &e),
        }
    }
    judge(&runs, spec.tolerance)
}
