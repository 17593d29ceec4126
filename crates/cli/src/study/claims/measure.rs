//! Running the catalogue's points: a `cycle` study's design to its steady cycle with the
//! time-history measures of Fig. 13, and a sweep point to its steady cycle's means.

use std::collections::BTreeMap;

use ornithopter_aggregator::record;
use ornithopter_config::Config;
use ornithopter_lockstep::{run_to_steady, Control};
use ornithopter_msgs::CycleMetrics;

use crate::study::harmonics::{harmonic, wrap_deg};
use crate::sweep::point::{run_point, Status};

/// Metrics of a point by name (the catalogue's metric names); empty if the point had no
/// steady cycle.
pub type Metrics = BTreeMap<&'static str, f64>;

/// The cycle means; η only where the wing takes power (P_flap > 0): with P_flap ≤ 0 the air
/// drives the wing (a torsion mode below the flapping frequency) and P_useful/P_flap is no
/// efficiency (`optimize` treats such points as infeasible too).
fn means(c: &CycleMetrics) -> Metrics {
    let mut m = Metrics::new();
    m.insert("mean_fx_n", c.mean_fx_n);
    m.insert("mean_fz_n", c.mean_fz_n);
    m.insert("p_flap_w", c.p_flap_w);
    if c.p_flap_w > 0.0 {
        m.insert("efficiency", c.efficiency);
    }
    m
}

/// A sweep point: the means of its steady cycle (none if it never became steady).
pub fn sweep_point(cfg: &Config) -> Metrics {
    let r = run_point(cfg);
    match (r.status, r.metrics) {
        (Status::Ok, Some(c)) => means(&c),
        _ => Metrics::new(),
    }
}

fn column(name: &str) -> Option<usize> {
    record::COLUMNS.iter().position(|c| *c == name)
}

/// A cycle study's design: the steady cycle's means plus the measures read off its time
/// history (left wing; the right one mirrors it): peak |α_tip| and |twist_tip|, the
/// dominance of Fx's 2f harmonic over 1f, 3f and 4f, the first-harmonic phase distances
/// |twist − γ1| and |twist − α_tip| in [0°, 180°], and the part of the cycle in which the
/// tip's flow is separated (its attached fraction below ½: |α_tip| above the stall angle for
/// the quasi-steady model, the lagged state with `aero.separation_lag_chords` > 0).
pub fn cycle_point(cfg: &Config) -> Metrics {
    let (Some(fx), Some(g1), Some(al), Some(tw), Some(at)) = (
        column("fx_n"),
        column("gamma1_l_rad"),
        column("alpha_tip_l_rad"),
        column("twist_tip_l_rad"),
        column("attached_tip_l"),
    ) else {
        return Metrics::new();
    };
    let mut rows: Vec<[f64; 6]> = Vec::new();
    let outcome = run_to_steady(cfg, &mut |frame| {
        let r = record::row_values(frame);
        rows.push([r[0], r[fx], r[g1], r[al], r[tw], r[at]]);
        Control::Continue
    });
    let Some(cycle) = outcome.ok().and_then(|o| o.steady) else {
        return Metrics::new();
    };
    let mut m = means(&cycle);
    let (t0, period) = (cycle.t_start_s, cycle.t_end_s - cycle.t_start_s);
    let inside: Vec<&[f64; 6]> = rows
        .iter()
        .filter(|r| r[0] >= t0 && r[0] < t0 + period)
        .collect();
    if inside.is_empty() {
        return Metrics::new();
    }
    let series = |k: usize| -> Vec<(f64, f64)> { inside.iter().map(|r| (r[0], r[k])).collect() };
    let peak = |k: usize| inside.iter().fold(0.0f64, |a, r| a.max(r[k].abs()));
    m.insert("peak_alpha_tip_deg", peak(3).to_degrees());
    m.insert("peak_twist_tip_deg", peak(4).to_degrees());
    let stalled = inside.iter().filter(|r| r[5] < 0.5).count();
    m.insert("stall_fraction_tip", stalled as f64 / inside.len() as f64);
    let fxs = series(1);
    let amps: Vec<f64> = (1..=4)
        .map(|k| harmonic(&fxs, t0, period, k).map_or(f64::NAN, |h| h.amplitude))
        .collect();
    let others = amps[0].max(amps[2]).max(amps[3]);
    if amps[1] > 0.0 {
        m.insert("fx_2f_dominance", (amps[1] - others) / amps[1]);
    }
    if let (Some(g), Some(a), Some(w)) = (
        harmonic(&series(2), t0, period, 1),
        harmonic(&series(3), t0, period, 1),
        harmonic(&series(4), t0, period, 1),
    ) {
        m.insert(
            "twist_gamma_lag_deg",
            wrap_deg(w.phase_rad, g.phase_rad).abs(),
        );
        m.insert(
            "twist_alpha_lag_deg",
            wrap_deg(w.phase_rad, a.phase_rad).abs(),
        );
    }
    m
}
