//! `ornithopter study table2`: every Table 2 range around the nominal case (Figs. 14-20),
//! the welded-outer fold-angle study (Fig. 22) and the outer-amplitude study (Fig. 23).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::error::CliError;
use crate::load::Base;
use crate::sweep::exec::{self, Job, Options};
use crate::sweep::grammar::{self, Axis};
use crate::sweep::table::{self, Table};

/// One named study: a key swept over a range with extra fixed overrides.
#[derive(Debug, Clone, Copy)]
pub struct Def {
    /// Directory and figure name.
    pub name: &'static str,
    /// The paper's figure.
    pub figure: &'static str,
    /// What is varied.
    pub title: &'static str,
    /// Swept key.
    pub key: &'static str,
    /// Sweep values (`A:B:STEP`: 11 values each).
    pub values: &'static str,
    /// Overrides applied before the swept key (after the user's `--set`).
    pub set: &'static [&'static str],
}

/// Table 2's ranges, 11 values each, and the two studies of section 4.3.
///
/// GJ: the paper's 5-100 "N·cm²" in the config's reading (×1e-2 → N·m², docs/parameters.md).
/// Fig. 22's fold range is not given in the paper's text: 0-50° is our choice.
pub const DEFS: [Def; 9] = [
    Def {
        name: "fig14_torsional_stiffness",
        figure: "Fig. 14",
        title: "torsional stiffness GJ, N·m² (paper 5-100 N·cm² read ×1e-2)",
        key: "wing.torsional_stiffness_nm2",
        values: "0.05:1:0.095",
        set: &[],
    },
    Def {
        name: "fig15_frequency",
        figure: "Fig. 15",
        title: "flapping frequency f, Hz",
        key: "kinematics.frequency_hz",
        values: "2:8:0.6",
        set: &[],
    },
    Def {
        name: "fig16_amplitude_inner",
        figure: "Fig. 16",
        title: "inner amplitude A1, deg",
        key: "kinematics.amplitude_inner_deg",
        values: "15:60:4.5",
        set: &[],
    },
    Def {
        name: "fig17_amplitude_outer",
        figure: "Fig. 17",
        title: "outer amplitude A2, deg",
        key: "kinematics.amplitude_outer_deg",
        values: "15:60:4.5",
        set: &[],
    },
    Def {
        name: "fig18_speed",
        figure: "Fig. 18",
        title: "forward speed V, m/s",
        key: "flight.speed_mps",
        values: "2:10:0.8",
        set: &[],
    },
    Def {
        name: "fig19_phase",
        figure: "Fig. 19",
        title: "outer phase lag Ω, deg",
        key: "kinematics.phase_deg",
        values: "120:240:12",
        set: &[],
    },
    Def {
        name: "fig20_incidence",
        figure: "Fig. 20",
        title: "wing incidence α0, deg",
        key: "flight.incidence_deg",
        values: "0:10:1",
        set: &[],
    },
    Def {
        name: "fig22_fold_welded",
        figure: "Fig. 22",
        title: "fold angle, deg, outer section welded (A2 = 0)",
        key: "kinematics.fold_deg",
        values: "0:50:5",
        set: &["kinematics.amplitude_outer_deg=0"],
    },
    Def {
        name: "fig23_amplitude_outer_active",
        figure: "Fig. 23",
        title: "outer amplitude A2 from 0 (single-section wing), deg",
        key: "kinematics.amplitude_outer_deg",
        values: "0:60:6",
        set: &[],
    },
];

/// The jobs of the selected studies (all if `only` is empty) under `out`.
pub fn jobs(out: &Path, base: &Base, only: &[String]) -> Result<Vec<Job>, CliError> {
    for name in only {
        if !DEFS
            .iter()
            .any(|d| d.name == name || d.name.starts_with(&format!("{name}_")))
        {
            let names: Vec<&str> = DEFS.iter().map(|d| d.name).collect();
            return Err(CliError::bad(anyhow::anyhow!(
                "no study `{name}`; the studies are {}",
                names.join(", ")
            )));
        }
    }
    let mut jobs = Vec::new();
    for d in DEFS {
        let selected = only.is_empty()
            || only
                .iter()
                .any(|n| d.name == n || d.name.starts_with(&format!("{n}_")));
        if !selected {
            continue;
        }
        let values = grammar::parse_values(d.values)
            .map_err(CliError::bad)?
            .values;
        let mut b = base.clone();
        // The study's own overrides go first so that the user's `--set` still wins.
        let mut set: Vec<String> = d.set.iter().map(|s| s.to_string()).collect();
        set.extend(b.set.iter().cloned());
        b.set = set;
        jobs.push(Job {
            dir: out.join(d.name),
            title: format!("{}: {}", d.figure, d.title),
            base: b,
            axes: vec![Axis {
                key: d.key.to_string(),
                values,
            }],
        });
    }
    Ok(jobs)
}

fn column(job: &Job, t: &Table, name: &str) -> Vec<(f64, Option<f64>)> {
    let axis = &job.axes[0];
    let xs = axis.numeric().unwrap_or_default();
    xs.iter()
        .zip(&axis.values)
        .map(|(&x, v)| {
            (
                x,
                t.find(&[v.as_str()])
                    .and_then(|r| table::ok_metric(t, r, name)),
            )
        })
        .collect()
}

/// Where the linear interpolant of (x, y) crosses zero.
fn zero_crossings(pts: &[(f64, f64)]) -> Vec<f64> {
    pts.windows(2)
        .filter(|w| (w[0].1 < 0.0) != (w[1].1 < 0.0))
        .map(|w| w[0].0 - w[0].1 * (w[1].0 - w[0].0) / (w[1].1 - w[0].1))
        .collect()
}

fn argmax(pts: &[(f64, f64)]) -> Option<(f64, f64)> {
    pts.iter()
        .copied()
        .fold(None, |best: Option<(f64, f64)>, p| match best {
            Some(b) if b.1 >= p.1 => Some(b),
            _ => Some(p),
        })
}

/// Observations of one study: maxima of Fx and η, zero crossings of Fx, trend of power.
pub fn observe(job: &Job, t: &Table) -> String {
    let mut s = String::new();
    let ok = |name: &str| -> Vec<(f64, f64)> {
        column(job, t, name)
            .into_iter()
            .filter_map(|(x, y)| y.map(|y| (x, y)))
            .collect()
    };
    let (fx, fz, p, eta) = (
        ok("mean_fx_n"),
        ok("mean_fz_n"),
        ok("p_flap_w"),
        ok("efficiency"),
    );
    let failed = job.axes[0].values.len() - fx.len();
    let key = &job.axes[0].key;
    if let Some((x, y)) = argmax(&eta) {
        let _ = writeln!(s, "- max efficiency {y:.4} at {key} = {x}");
    }
    if let Some((x, y)) = argmax(&fx) {
        let _ = writeln!(s, "- max mean Fx {y:.5} N at {key} = {x}");
    }
    let zc: Vec<String> = zero_crossings(&fx)
        .iter()
        .map(|x| format!("{x:.3}"))
        .collect();
    if !zc.is_empty() {
        let _ = writeln!(s, "- mean Fx changes sign at {key} ≈ {}", zc.join(", "));
    }
    if let (Some(a), Some(b)) = (fz.first(), fz.last()) {
        let _ = writeln!(s, "- mean Fz from {:.5} N to {:.5} N", a.1, b.1);
    }
    if let (Some(a), Some(b)) = (p.first(), p.last()) {
        let rising = p.windows(2).all(|w| w[1].1 >= w[0].1);
        let _ = writeln!(
            s,
            "- P_flap from {:.4} W to {:.4} W ({})",
            a.1,
            b.1,
            if rising {
                "monotonic rise"
            } else {
                "not monotonic"
            }
        );
    }
    if failed > 0 {
        let _ = writeln!(s, "- {failed} failed point(s)");
    }
    s
}

/// Runs the studies, draws a figure per study, writes `summary.md`; returns the figure paths.
pub fn run(
    out: &Path,
    base: &Base,
    only: &[String],
    opts: Options,
) -> Result<Vec<PathBuf>, CliError> {
    let jobs = jobs(out, base, only)?;
    let report = exec::run_jobs(&jobs, opts)?;
    let mut summary = String::from("# study table2\n\n");
    let mut figures = Vec::new();
    // The figures are independent of one another: drawn in parallel, reported in order.
    let drawn: Vec<_> = jobs
        .par_iter()
        .zip(&report.tables)
        .map(|(job, t)| crate::sweep::draw_figures(job, t))
        .collect();
    for ((job, t), drawn) in jobs.iter().zip(&report.tables).zip(drawn) {
        for f in drawn.map_err(CliError::failed)? {
            let name = job.dir.file_name().map(|n| n.to_string_lossy().to_string());
            let flat = out.join(format!("{}.png", name.unwrap_or_default()));
            std::fs::copy(&f, &flat).map_err(CliError::failed)?;
            figures.push(flat);
        }
        let obs = observe(job, t);
        let _ = writeln!(summary, "## {}\n\n{obs}", job.title);
        if !opts.quiet {
            println!("\n## {}", job.title);
            crate::sweep::print_table(job, t);
            print!("{obs}");
        }
    }
    let rate = if report.wall_s > 0.0 {
        report.ran as f64 / report.wall_s
    } else {
        0.0
    };
    let _ = writeln!(
        summary,
        "{} points, {} run in {:.2} s ({:.2} points/s, {} threads), {} resumed, {} failed",
        report.points,
        report.ran,
        report.wall_s,
        rate,
        rayon::current_num_threads(),
        report.resumed,
        report.failed
    );
    std::fs::write(out.join("summary.md"), summary).map_err(CliError::failed)?;
    crate::sweep::print_report(&report);
    Ok(figures)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every Table 2 range has 11 values, ends on the paper's upper bound, and holds the
    /// paper's interval ends (GJ in N·m² = N·cm² × 1e-2).
    #[test]
    fn ranges_are_table2() {
        let ends = [
            (0.05, 1.0),
            (2.0, 8.0),
            (15.0, 60.0),
            (15.0, 60.0),
            (2.0, 10.0),
            (120.0, 240.0),
            (0.0, 10.0),
        ];
        for (d, (lo, hi)) in DEFS.iter().zip(ends) {
            let e = grammar::parse_values(d.values).unwrap();
            assert_eq!(e.values.len(), 11, "{}", d.name);
            assert!(e.reaches_end, "{}", d.name);
            let v: Vec<f64> = e.values.iter().map(|s| s.parse().unwrap()).collect();
            assert_eq!((v[0], v[10]), (lo, hi), "{}", d.name);
        }
    }

    /// y = x − 3 on 0..5 crosses zero at 3; y = −(x − 2)² peaks at 2.
    #[test]
    fn crossings_and_maxima() {
        let line: Vec<(f64, f64)> = (0..6).map(|i| (i as f64, i as f64 - 3.5)).collect();
        assert_eq!(zero_crossings(&line), vec![3.5]);
        let hill: Vec<(f64, f64)> = (0..6)
            .map(|i| (i as f64, -((i as f64 - 2.0).powi(2))))
            .collect();
        assert_eq!(argmax(&hill), Some((2.0, 0.0)));
    }
}
