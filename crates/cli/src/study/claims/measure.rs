//! Running the catalogue's points: a `cycle` study's design to its steady cycle with the
//! time-history measures of Fig. 13, and a sweep point to its steady cycle's means.

use std::collections::BTreeMap;

use ornithopter_aggregator::record;
use ornithopter_config::Config;
use ornithopter_lockstep::{run_to_steady, Control};
use ornithopter_motor::linkage::Linkage;
use ornithopter_motor::synthesis::Targets;
use ornithopter_msgs::CycleMetrics;

use crate::study::harmonics::{harmonic, pearson, wrap_deg};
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
/// |twist − γ1|, |twist − α_tip| and |α_tip − γ1| in [0°, 180°], the part of the cycle in
/// which the tip's flow is separated (its attached fraction below ½: |α_tip| above the stall
/// angle for the quasi-steady model, the lagged state with `aero.separation_lag_chords` > 0),
/// the part in which the net Fx is negative, and |Pearson r| of the pitch moment My and Fz
/// over the cycle (eq 52 makes M_θ a sum of the strips' Fz times arms of one sign, so the
/// likeness of the two is a likeness of shape; its sign is the arm's); and, with `mechanism`
/// (a claim reads it: its synthesis costs about 6 ms, a few per cent of a scorecard), the
/// departure of the design's mechanism from the harmonic law ([`MECHANISM_METRIC`]).
pub fn cycle_point(cfg: &Config, mechanism: bool) -> Metrics {
    let (Some(fx), Some(g1), Some(al), Some(tw), Some(at), Some(fz), Some(my)) = (
        column("fx_n"),
        column("gamma1_l_rad"),
        column("alpha_tip_l_rad"),
        column("twist_tip_l_rad"),
        column("attached_tip_l"),
        column("fz_n"),
        column("my_nm"),
    ) else {
        return Metrics::new();
    };
    let mut rows: Vec<Row> = Vec::new();
    let outcome = run_to_steady(cfg, &mut |frame| {
        let r = record::row_values(frame);
        rows.push([r[0], r[fx], r[g1], r[al], r[tw], r[at], r[fz], r[my]]);
        Control::Continue
    });
    let Some(cycle) = outcome.ok().and_then(|o| o.steady) else {
        return Metrics::new();
    };
    let mut m = means(&cycle);
    let (t0, period) = (cycle.t_start_s, cycle.t_end_s - cycle.t_start_s);
    let inside: Vec<Row> = rows
        .into_iter()
        .filter(|r| r[T] >= t0 && r[T] < t0 + period)
        .collect();
    if inside.is_empty() {
        return Metrics::new();
    }
    m.extend(history(&inside, t0, period));
    if let Some(e) = mechanism.then(|| linkage_harmonic_error(cfg)).flatten() {
        m.insert(MECHANISM_METRIC, e);
    }
    m
}

/// The cycle metric [`linkage_harmonic_error`] reports.
pub const MECHANISM_METRIC: &str = "linkage_harmonic_error";

/// max over a crank turn of |γ_link − γ_harm|/A, the larger of γ1 and γ2, for the linkage the
/// model synthesises for `cfg`'s targets and geometry (whichever `kinematics.mode` runs: the
/// mechanism the paper's Fig. 12 compares with the harmonic law); none if it has no closure.
fn linkage_harmonic_error(cfg: &Config) -> Option<f64> {
    let linkage = Linkage::from_config(cfg).ok()?;
    let [e1, e2] = linkage.harmonic_error(&Targets::from_config(cfg));
    Some(e1.max(e2))
}

/// One recorded sample: t, Fx, γ1, α_tip, twist_tip, attached_tip, Fz, My (indices below).
type Row = [f64; 8];
const T: usize = 0;
const FX: usize = 1;
const GAMMA1: usize = 2;
const ALPHA: usize = 3;
const TWIST: usize = 4;
const ATTACHED: usize = 5;
const FZ: usize = 6;
const MY: usize = 7;

/// The time-history measures of one period [t0, t0 + period) of equally spaced samples
/// (see [`cycle_point`]); pure, so the tests feed it signals with known answers.
fn history(inside: &[Row], t0: f64, period: f64) -> Metrics {
    let mut m = Metrics::new();
    let series = |k: usize| -> Vec<(f64, f64)> { inside.iter().map(|r| (r[T], r[k])).collect() };
    let column_of = |k: usize| -> Vec<f64> { inside.iter().map(|r| r[k]).collect() };
    let peak = |k: usize| inside.iter().fold(0.0f64, |a, r| a.max(r[k].abs()));
    let fraction = |below: &dyn Fn(&Row) -> bool| {
        inside.iter().filter(|r| below(r)).count() as f64 / inside.len() as f64
    };
    m.insert("peak_alpha_tip_deg", peak(ALPHA).to_degrees());
    m.insert("peak_twist_tip_deg", peak(TWIST).to_degrees());
    m.insert("stall_fraction_tip", fraction(&|r| r[ATTACHED] < 0.5));
    m.insert("fx_negative_fraction", fraction(&|r| r[FX] < 0.0));
    if let Some(r) = pearson(&column_of(MY), &column_of(FZ)) {
        m.insert("my_fz_abs_correlation", r.abs());
    }
    let fxs = series(FX);
    let amps: Vec<f64> = (1..=4)
        .map(|k| harmonic(&fxs, t0, period, k).map_or(f64::NAN, |h| h.amplitude))
        .collect();
    let others = amps[0].max(amps[2]).max(amps[3]);
    if amps[1] > 0.0 {
        m.insert("fx_2f_dominance", (amps[1] - others) / amps[1]);
    }
    if let (Some(g), Some(a), Some(w)) = (
        harmonic(&series(GAMMA1), t0, period, 1),
        harmonic(&series(ALPHA), t0, period, 1),
        harmonic(&series(TWIST), t0, period, 1),
    ) {
        m.insert(
            "twist_gamma_lag_deg",
            wrap_deg(w.phase_rad, g.phase_rad).abs(),
        );
        m.insert(
            "twist_alpha_lag_deg",
            wrap_deg(w.phase_rad, a.phase_rad).abs(),
        );
        m.insert(
            "alpha_gamma_lag_deg",
            wrap_deg(a.phase_rad, g.phase_rad).abs(),
        );
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Signals over one period P = 1 s (ω = 2π), N = 1000 samples, with known answers:
    /// - γ1 = sin ωt, α_tip = 0.5 cos ωt (leads γ1 by 90°), twist = −0.2 cos ωt (opposite α,
    ///   so 90° from γ1): the three phase distances 90°, 180° and 90°;
    /// - Fx = 0.2 + cos 2ωt: negative where cos θ < −0.2 (θ = 2ωt runs over two whole
    ///   turns), a fraction 1 − arccos(−0.2)/π = 0.4359; its 2f harmonic is all there is, so
    ///   the 2f dominance is 1;
    /// - Fz = sin ωt, My = −0.03 sin ωt + 0.001 sin 3ωt: cov = −0.03/2, var Fz = 1/2,
    ///   var My = (0.03² + 0.001²)/2, so |r| = 0.03/√(0.03² + 0.001²) = 0.999445;
    /// - attached fraction 1 − |sin ωt| is below ½ where |sin ωt| > ½: a third of the cycle
    ///   lies outside, so the stalled fraction is 2/3.
    ///
    /// The fractions are counts of samples, exact to 1/N; the rest to rounding.
    #[test]
    fn history_measures_of_known_signals() {
        let n = 1000;
        let w = 2.0 * std::f64::consts::PI;
        let rows: Vec<Row> = (0..n)
            .map(|i| {
                let t = i as f64 / n as f64;
                let (s, c) = (w * t).sin_cos();
                let mut r = [0.0; 8];
                r[T] = t;
                r[FX] = 0.2 + (2.0 * w * t).cos();
                r[GAMMA1] = s;
                r[ALPHA] = 0.5 * c;
                r[TWIST] = -0.2 * c;
                r[ATTACHED] = 1.0 - s.abs();
                r[FZ] = s;
                r[MY] = -0.03 * s + 0.001 * (3.0 * w * t).sin();
                r
            })
            .collect();
        let m = history(&rows, 0.0, 1.0);
        let near = |k: &str, v: f64, tol: f64| {
            assert!((m[k] - v).abs() <= tol, "{k}: {} vs {v}", m[k]);
        };
        near("alpha_gamma_lag_deg", 90.0, 1e-9);
        near("twist_alpha_lag_deg", 180.0, 1e-9);
        near("twist_gamma_lag_deg", 90.0, 1e-9);
        near(
            "fx_negative_fraction",
            1.0 - (-0.2f64).acos() / std::f64::consts::PI,
            2e-3,
        );
        near("fx_2f_dominance", 1.0, 1e-9);
        near("my_fz_abs_correlation", 0.03 / 0.03f64.hypot(0.001), 1e-9);
        near("stall_fraction_tip", 2.0 / 3.0, 2e-3);
        near("peak_alpha_tip_deg", 0.5f64.to_degrees(), 1e-9);
    }

    /// The mechanism's departure from the harmonic law: at the built-in geometry the larger
    /// of γ1's and γ2's errors, max |γ_link − γ_harm|/A sampled over a crank turn, is that of
    /// the pose itself (recomputed here from `Linkage::pose` at 3 600 crank angles, a finer
    /// grid than the library's, so the two agree to the sampling of a smooth maximum) and near
    /// the paper's 4 %; lengths that do not close give no value, not a number.
    #[test]
    fn linkage_departure_from_the_harmonic_law() {
        use ornithopter_config::Overrides;
        let cfg = Config::from_overrides(&Overrides::default()).unwrap();
        let e = linkage_harmonic_error(&cfg).unwrap();
        let l = Linkage::from_config(&cfg).unwrap();
        let t = Targets::from_config(&cfg);
        let mut fine = 0.0f64;
        for i in 0..3600 {
            let lam = std::f64::consts::TAU * i as f64 / 3600.0;
            let g = l.pose(lam).gamma;
            let h1 = t.amplitude_inner_rad * lam.sin();
            let h2 = t.fold_rad + t.amplitude_outer_rad * (lam - t.phase_rad).sin();
            fine = fine
                .max((g[0].v - h1).abs() / t.amplitude_inner_rad)
                .max((g[1].v - h2).abs() / t.amplitude_outer_rad);
        }
        assert!((e - fine).abs() < 1e-3 * fine, "{e} vs {fine}");
        assert!((0.03..0.05).contains(&e), "{e}");
        let open = Overrides::parse_all(&[
            "linkage.synthesize=false".to_string(),
            "linkage.coupler_inner_m=0.5".to_string(),
        ])
        .unwrap();
        let cfg = Config::from_overrides(&open).unwrap();
        assert_eq!(linkage_harmonic_error(&cfg), None);
    }
}
