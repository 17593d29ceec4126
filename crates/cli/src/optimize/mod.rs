//! `ornithopter optimize`: the best design in a box, by bounded Nelder-Mead on steady cycles.

pub mod nelder_mead;
pub mod spec;

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::anyhow;
use clap::ValueEnum;
use ornithopter_config::{Config, Overrides};
use rayon::prelude::*;

use crate::args::ConfigArgs;
use crate::error::CliError;
use crate::load::Base;
use crate::sweep::point::{run_point, PointResult, Status};
use nelder_mead::{maximize, Bounds, Move, Settings};
use spec::{format_value, parse_require, parse_vary, Require, Vary, TABLE3_VARY};

/// What to maximise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Objective {
    /// Propulsive efficiency η = P_useful / P_flap (points with P_flap ≤ 0 are infeasible).
    Efficiency,
    /// Mean net propulsive force mean_fx_n, N.
    Thrust,
}

/// Arguments of `ornithopter optimize`.
#[derive(Debug, clap::Args)]
pub struct OptimizeArgs {
    #[command(flatten)]
    pub config: ConfigArgs,
    /// The objective.
    #[arg(long, value_enum)]
    pub maximize: Objective,
    /// A design variable and its box, KEY=LO:HI (repeatable; default Table 3's variables
    /// with Table 2's ranges).
    #[arg(long = "vary", value_name = "KEY=LO:HI")]
    pub vary: Vec<String>,
    /// A constraint on a steady metric, METRIC>=X or METRIC<=X (repeatable).
    #[arg(long = "require", value_name = "METRIC>=X")]
    pub require: Vec<String>,
    /// The optimum as a ROS 2 parameter file.
    #[arg(long, value_name = "FILE", default_value = "optimum.yaml")]
    pub out: PathBuf,
    /// Most steady-cycle runs.
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub max_evals: usize,
    /// Cap on flapping cycles per run (sets sim.max_cycles).
    #[arg(long, value_name = "N")]
    pub max_cycles: Option<u32>,
}

/// Value of an infeasible point: below any feasible one, better the smaller the violation.
const INFEASIBLE: f64 = -1e6;

struct Problem<'a> {
    base: &'a Base,
    vary: &'a [Vary],
    require: &'a [Require],
    objective: Objective,
    cache: HashMap<Vec<String>, (f64, PointResult)>,
}

fn metric(r: &PointResult, name: &str) -> Option<f64> {
    let c = r.metrics.as_ref()?;
    let v = match name {
        "cycle" => c.cycle as f64,
        "t_start_s" => c.t_start_s,
        "t_end_s" => c.t_end_s,
        "frequency_hz" => c.frequency_hz,
        "mean_fx_n" => c.mean_fx_n,
        "mean_fz_n" => c.mean_fz_n,
        "mean_my_nm" => c.mean_my_nm,
        "p_flap_w" => c.p_flap_w,
        "p_useful_w" => c.p_useful_w,
        "efficiency" => c.efficiency,
        "p_elec_w" => c.p_elec_w,
        "drivetrain_efficiency" => c.drivetrain_efficiency,
        "energy_audit_residual" => c.energy_audit_residual,
        _ => return None,
    };
    Some(v)
}

impl Problem<'_> {
    fn pairs(&self, values: &[String]) -> Vec<(String, String)> {
        self.vary
            .iter()
            .zip(values)
            .map(|(v, s)| (v.key.clone(), s.clone()))
            .collect()
    }

    fn config(&self, values: &[String]) -> Result<Config, CliError> {
        let pairs = self.pairs(values);
        let refs: Vec<(&str, &str)> = pairs
            .iter()
            .map(|(k, v)| (k.as_str(), v.as_str()))
            .collect();
        self.base.config(&refs).map_err(CliError::bad)
    }

    fn score(&self, r: &PointResult) -> f64 {
        if r.status != Status::Ok {
            return f64::NAN;
        }
        let value = match self.objective {
            Objective::Efficiency => match metric(r, "p_flap_w") {
                Some(p) if p > 0.0 => metric(r, "efficiency").unwrap_or(f64::NAN),
                _ => f64::NAN,
            },
            Objective::Thrust => metric(r, "mean_fx_n").unwrap_or(f64::NAN),
        };
        let violation: f64 = self
            .require
            .iter()
            .map(|q| metric(r, &q.metric).map_or(f64::INFINITY, |m| q.violation(m)))
            .sum();
        if violation > 0.0 {
            INFEASIBLE - violation
        } else {
            value
        }
    }

    /// Evaluates a batch in parallel (cached by the rounded values).
    fn eval(&mut self, xs: &[Vec<f64>]) -> Result<Vec<(Vec<String>, f64)>, CliError> {
        let keys: Vec<Vec<String>> = xs
            .iter()
            .map(|x| x.iter().map(|v| format_value(*v)).collect())
            .collect();
        let todo: Vec<Vec<String>> = {
            let mut t: Vec<Vec<String>> = Vec::new();
            for k in &keys {
                if !self.cache.contains_key(k) && !t.contains(k) {
                    t.push(k.clone());
                }
            }
            t
        };
        let cfgs: Vec<Config> = todo
            .iter()
            .map(|k| self.config(k))
            .collect::<Result<_, _>>()?;
        let results: Vec<PointResult> = cfgs.par_iter().with_max_len(1).map(run_point).collect();
        for (k, r) in todo.into_iter().zip(results) {
            let s = self.score(&r);
            self.cache.insert(k, (s, r));
        }
        Ok(keys
            .into_iter()
            .map(|k| {
                let s = self.cache.get(&k).map_or(f64::NAN, |e| e.0);
                (k, s)
            })
            .collect())
    }
}

/// Current value of a dotted key in a config, if it is a number.
fn current(cfg: &Config, key: &str) -> Option<f64> {
    let mut v = serde_json::to_value(cfg).ok()?;
    for part in key.split('.') {
        v = v.get(part)?.clone();
    }
    v.as_f64()
}

fn describe(p: &Problem<'_>, values: &[String]) -> String {
    p.pairs(values)
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn line_of(p: &Problem<'_>, values: &[String]) -> String {
    match p.cache.get(values) {
        Some((_, r)) if r.status == Status::Ok => {
            let m = |n: &str| metric(r, n).unwrap_or(f64::NAN);
            format!(
                "eta {:.4}  Fx {:.4} N  Fz {:.4} N  P_flap {:.3} W",
                m("efficiency"),
                m("mean_fx_n"),
                m("mean_fz_n"),
                m("p_flap_w")
            )
        }
        Some((_, r)) => format!("failed: {}", r.reason),
        None => "not evaluated".into(),
    }
}

/// `ornithopter optimize ...`.
pub fn run(args: &OptimizeArgs) -> Result<(), CliError> {
    let default_vary = args.vary.is_empty();
    let (vary, require) = parse_specs(args)?;
    let base = crate::load::base(&args.config, args.max_cycles)?;
    let base_cfg = base.config(&[]).map_err(CliError::bad)?;
    let x0 = start_point(&base_cfg, &vary)?;
    let bounds = Bounds {
        lo: vary.iter().map(|v| v.lo).collect(),
        hi: vary.iter().map(|v| v.hi).collect(),
    };
    let mut p = Problem {
        base: &base,
        vary: &vary,
        require: &require,
        objective: args.maximize,
        cache: HashMap::new(),
    };
    // Every bound and the start must build a config (bad keys and values fail here).
    for v in [&bounds.lo, &bounds.hi, &x0] {
        let k: Vec<String> = v.iter().map(|x| format_value(*x)).collect();
        p.config(&k)?;
    }
    let start_key: Vec<String> = x0.iter().map(|x| format_value(*x)).collect();
    print_header(args, &vary, &require);
    let settings = Settings {
        max_evals: args.max_evals,
        ..Settings::default()
    };
    let outcome = search(&mut p, &x0, &bounds, settings)?;
    let best_key: Vec<String> = outcome.x.iter().map(|v| format_value(*v)).collect();
    let summary = summarize(
        &mut p,
        args.maximize,
        &outcome,
        &start_key,
        &best_key,
        default_vary,
    )?;
    print!("{summary}");
    let cfg = p.config(&best_key)?;
    write_yaml(&args.out, &cfg, &summary)?;
    println!("wrote {}", args.out.display());
    Ok(())
}

/// The `--vary` items (Table 3's variables when none is given) and the `--require` items.
fn parse_specs(args: &OptimizeArgs) -> Result<(Vec<Vary>, Vec<Require>), CliError> {
    let vary_items: Vec<String> = if args.vary.is_empty() {
        TABLE3_VARY.iter().map(|s| s.to_string()).collect()
    } else {
        args.vary.clone()
    };
    let vary = parse_vary(&vary_items).map_err(CliError::bad)?;
    let require: Vec<Require> = args
        .require
        .iter()
        .map(|s| parse_require(s))
        .collect::<Result<_, _>>()
        .map_err(CliError::bad)?;
    Ok((vary, require))
}

/// The base config's value of every varied key, clamped into its box.
fn start_point(base_cfg: &Config, vary: &[Vary]) -> Result<Vec<f64>, CliError> {
    let mut x0 = Vec::new();
    for v in vary {
        let now = current(base_cfg, &v.key)
            .ok_or_else(|| CliError::bad(anyhow!("--vary {}: not a numeric config key", v.key)))?;
        x0.push(now.clamp(v.lo, v.hi));
    }
    Ok(x0)
}

/// The line that opens the printed search path.
fn print_header(args: &OptimizeArgs, vary: &[Vary], require: &[Require]) {
    println!(
        "maximising {:?} over {} variable(s){}, at most {} runs",
        args.maximize,
        vary.len(),
        if require.is_empty() {
            String::new()
        } else {
            format!(
                " subject to {}",
                require
                    .iter()
                    .map(|r| r.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        },
        args.max_evals
    );
}

/// Runs the Nelder-Mead search from `x0`, printing each move; the first evaluation error
/// (a point whose config does not build) ends it with that error.
fn search(
    p: &mut Problem<'_>,
    x0: &[f64],
    bounds: &Bounds,
    settings: Settings,
) -> Result<nelder_mead::Outcome, CliError> {
    let mut error: Option<CliError> = None;
    let mut iteration = 0usize;
    let outcome = {
        let p = std::cell::RefCell::new(p);
        let mut eval = |xs: &[Vec<f64>]| -> Vec<f64> {
            match p.borrow_mut().eval(xs) {
                Ok(v) => v.into_iter().map(|(_, s)| s).collect(),
                Err(e) => {
                    error.get_or_insert(e);
                    vec![f64::NAN; xs.len()]
                }
            }
        };
        let mut progress = |mv: Move, x: &[f64], f: f64| {
            iteration += 1;
            let k: Vec<String> = x.iter().map(|v| format_value(*v)).collect();
            let p = p.borrow();
            println!(
                "{iteration:>4} {:<9} best {f:.5}  {}  | {}",
                format!("{mv:?}"),
                describe(&p, &k),
                line_of(&p, &k)
            );
        };
        maximize(&mut eval, x0, bounds, settings, &mut progress)
    };
    match error {
        Some(e) => Err(e),
        None => Ok(outcome),
    }
}

/// The summary printed and written into the optimum's file: start, optimum, the gain, and
/// (with the default variables) the paper's Table 3 design evaluated the same way.
fn summarize(
    p: &mut Problem<'_>,
    objective: Objective,
    outcome: &nelder_mead::Outcome,
    start_key: &[String],
    best_key: &[String],
    default_vary: bool,
) -> Result<String, CliError> {
    let start_score = p.cache.get(start_key).map_or(f64::NAN, |e| e.0);
    let mut summary = String::new();
    let _ = writeln!(
        summary,
        "start:   {}  | {}",
        describe(p, start_key),
        line_of(p, start_key)
    );
    let _ = writeln!(
        summary,
        "optimum: {}  | {}",
        describe(p, best_key),
        line_of(p, best_key)
    );
    let budget = if outcome.converged {
        "converged"
    } else {
        "run budget spent"
    };
    if start_score.is_finite() && start_score > INFEASIBLE {
        let _ = writeln!(
            summary,
            "{:?}: {start_score:.5} -> {:.5} ({:+.5} absolute{}) after {} runs, {budget}",
            objective,
            outcome.f,
            outcome.f - start_score,
            if start_score > 0.0 {
                format!(
                    ", {:+.1} %",
                    100.0 * (outcome.f - start_score) / start_score
                )
            } else {
                String::new()
            },
            p.cache.len(),
        );
    } else {
        let _ = writeln!(
            summary,
            "{:?}: start infeasible or failed -> {:.5} after {} runs, {budget}",
            objective,
            outcome.f,
            p.cache.len(),
        );
    }
    if default_vary {
        let table3 = ["0.05", "30", "35", "8", "180", "0"]
            .map(String::from)
            .to_vec();
        p.eval(&[table3.iter().map(|s| s.parse().unwrap_or(0.0)).collect()])?;
        let _ = writeln!(
            summary,
            "Table 3: {}  | {}",
            describe(p, &table3),
            line_of(p, &table3)
        );
    }
    Ok(summary)
}

/// Writes `cfg` as a ROS 2 parameter file and checks that it reads back to `cfg`.
fn write_yaml(path: &std::path::Path, cfg: &Config, note: &str) -> Result<(), CliError> {
    let mut params = std::collections::BTreeMap::new();
    params.insert("ros__parameters", cfg);
    let mut doc = std::collections::BTreeMap::new();
    doc.insert("/**", params);
    let body = serde_norway::to_string(&doc).map_err(CliError::failed)?;
    let mut text = String::from("# Optimum found by `ornithopter optimize`.\n");
    for l in note.lines() {
        let _ = writeln!(text, "# {l}");
    }
    text.push_str(&body);
    let back = Config::from_yaml_str(&text, None, &Overrides::new()).map_err(|e| {
        CliError::failed(anyhow!(
            "the optimum's parameter file does not read back: {e}"
        ))
    })?;
    if &back != cfg {
        return Err(CliError::failed(anyhow!(
            "the optimum's parameter file reads back to another config"
        )));
    }
    std::fs::write(path, text)
        .map_err(|e| CliError::failed(anyhow!("cannot write {}: {e}", path.display())))
}
