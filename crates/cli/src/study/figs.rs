//! `ornithopter study fig13` / `fig21`: time histories of the steady cycle of the nominal
//! (Table 2) and improved (Table 3) designs, with the numbers the paper reads off them.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::anyhow;
use ornithopter_aggregator::{record, Aggregator};
use ornithopter_lockstep::{run_to_steady, Control, EngineError};

use super::harmonics::{harmonic, wrap_deg};
use crate::error::CliError;
use crate::load::Base;

/// Table 3's improved design (GJ read ×1e-2 → N·m² like Table 2's).
pub const TABLE3: [&str; 6] = [
    "wing.torsional_stiffness_nm2=0.05",
    "kinematics.amplitude_inner_deg=30",
    "kinematics.amplitude_outer_deg=35",
    "flight.speed_mps=8",
    "kinematics.phase_deg=180",
    "flight.incidence_deg=0",
];

fn col(name: &str) -> Result<usize, CliError> {
    record::COLUMNS
        .iter()
        .position(|c| *c == name)
        .ok_or_else(|| CliError::failed(anyhow!("no column {name}")))
}

/// Runs `base` to a steady cycle, draws the eight panels into `out`, writes and returns
/// `summary.txt`: the steady means, harmonics of Fx, the tip angle of attack and the phase
/// of the tip twist and angle of attack against the inner flapping angle.
pub fn run(out: &Path, base: &Base, name: &str) -> Result<String, CliError> {
    let cfg = base.config(&[]).map_err(CliError::bad)?;
    let mut history: Vec<[f64; record::COLUMNS.len()]> = Vec::new();
    let mut agg = Aggregator::new(&cfg);
    let outcome = run_to_steady(&cfg, &mut |frame| {
        agg.ingest(frame);
        history.push(record::row_values(frame));
        Control::Continue
    });
    let outcome = match outcome {
        Ok(o) => o,
        Err(EngineError::Config(e)) => return Err(CliError::bad(e)),
        Err(e) => return Err(CliError::failed(e)),
    };
    let cycle = match (outcome.steady, outcome.cycles.last()) {
        (Some(c), _) => c,
        (None, Some(c)) => *c,
        (None, None) => return Err(CliError::failed(anyhow!("no complete flapping cycle"))),
    };
    crate::plot::fig13(out, &history, &agg).map_err(CliError::failed)?;
    let (t0, period) = (cycle.t_start_s, cycle.t_end_s - cycle.t_start_s);
    let series = |c: usize| -> Vec<(f64, f64)> { history.iter().map(|r| (r[0], r[c])).collect() };
    let fx = series(col("fx_n")?);
    let gamma = series(col("gamma1_l_rad")?);
    let alpha = series(col("alpha_tip_l_rad")?);
    let twist = series(col("twist_tip_l_rad")?);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# study {name}: steady cycle {} ({} s to {} s)",
        cycle.cycle, cycle.t_start_s, cycle.t_end_s
    );
    let _ = writeln!(s, "steady: {}", outcome.steady.is_some());
    let _ = writeln!(s, "mean_fx_n {:.6}", cycle.mean_fx_n);
    let _ = writeln!(s, "mean_fz_n {:.6}", cycle.mean_fz_n);
    let _ = writeln!(s, "mean_my_nm {:.6}", cycle.mean_my_nm);
    let _ = writeln!(s, "p_flap_w {:.5}", cycle.p_flap_w);
    let _ = writeln!(s, "p_useful_w {:.5}", cycle.p_useful_w);
    let _ = writeln!(s, "efficiency {:.5}", cycle.efficiency);
    let amps: Vec<f64> = (1..=4)
        .map(|k| {
            harmonic(&fx, t0, period, k)
                .map(|h| h.amplitude)
                .unwrap_or(f64::NAN)
        })
        .collect();
    let main =
        amps.iter().enumerate().fold(
            (0, f64::NEG_INFINITY),
            |b, (i, &a)| if a > b.1 { (i + 1, a) } else { b },
        );
    let _ = writeln!(
        s,
        "fx harmonics 1f..4f, N: {}  (largest: {}f)",
        amps.iter()
            .map(|a| format!("{a:.4}"))
            .collect::<Vec<_>>()
            .join(" "),
        main.0
    );
    let in_cycle = |v: &[(f64, f64)]| -> f64 {
        v.iter()
            .filter(|(t, _)| *t >= t0 && *t < t0 + period)
            .fold(0.0f64, |m, (_, x)| m.max(x.abs()))
    };
    let _ = writeln!(
        s,
        "peak |alpha_tip| {:.2} deg",
        in_cycle(&alpha).to_degrees()
    );
    let _ = writeln!(
        s,
        "peak |twist_tip| {:.2} deg",
        in_cycle(&twist).to_degrees()
    );
    if let (Some(g), Some(w), Some(a)) = (
        harmonic(&gamma, t0, period, 1),
        harmonic(&twist, t0, period, 1),
        harmonic(&alpha, t0, period, 1),
    ) {
        let _ = writeln!(
            s,
            "tip twist lags gamma1 by {:.1} deg (first harmonic)",
            wrap_deg(w.phase_rad, g.phase_rad)
        );
        let _ = writeln!(
            s,
            "tip alpha lags gamma1 by {:.1} deg (first harmonic)",
            wrap_deg(a.phase_rad, g.phase_rad)
        );
        let _ = writeln!(
            s,
            "tip twist lags tip alpha by {:.1} deg (first harmonic)",
            wrap_deg(w.phase_rad, a.phase_rad)
        );
    }
    std::fs::write(out.join("summary.txt"), &s).map_err(CliError::failed)?;
    Ok(s)
}
