//! Evaluating the claims' predicates on the studies' results (pure: no runs, no I/O).

use std::collections::BTreeMap;

use serde::Serialize;

use super::catalogue::{Catalogue, Claim, Predicate, Ref, Stat};
use super::measure::Metrics;
use crate::study::harmonics::pearson;

/// What a study produced.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Observed {
    /// A cycle study's measures (empty: no steady cycle).
    Cycle { metrics: Metrics },
    /// A sweep: (value of the key, metrics) per grid point in grid order, and the key's
    /// value in the base design (for the sensitivity ranking).
    Sweep {
        points: Vec<(f64, Metrics)>,
        nominal: Option<f64>,
    },
}

/// Every study's result, by study name.
pub type Observations = BTreeMap<String, Observed>;

/// One claim's verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// The claim's id.
    pub id: String,
    /// The paper's figure or table.
    pub figure: String,
    /// The paper's words.
    pub paper: String,
    /// The predicate as read.
    pub reading: String,
    /// Our result in words.
    pub ours: String,
    /// The predicate's quantity (compared with `target`), if it has one.
    pub value: Option<f64>,
    /// The paper's number for it.
    pub target: Option<f64>,
    /// Signed margin in units of the predicate's scale (> 0 passes); none if our results
    /// cannot decide (missing points, undefined ratio).
    pub margin: Option<f64>,
    /// Margin > 0.
    pub pass: bool,
}

/// The scorecard.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scorecard {
    /// Claims passed.
    pub passed: usize,
    /// Claims in the catalogue.
    pub total: usize,
    /// RMS of (ours − target)/scale over the claims with a target, each capped at 3
    /// (and 3 when ours is missing).
    pub distance: f64,
    /// One verdict per claim, in catalogue order.
    pub verdicts: Vec<Verdict>,
}

/// Why a value can be missing.
const MISSING: &str = "no steady cycle, a design the linkage cannot reach, or η where P_flap ≤ 0";

/// Largest |(ours − target)/scale| a claim adds to the distance.
const DISTANCE_CAP: f64 = 3.0;

/// Evaluates every claim.
pub fn score(cat: &Catalogue, obs: &Observations) -> Scorecard {
    let verdicts: Vec<Verdict> = cat.claims.iter().map(|c| verdict(c, obs)).collect();
    let passed = verdicts.iter().filter(|v| v.pass).count();
    let scale_of = |id: &str| {
        cat.claims
            .iter()
            .find(|c| c.id == id)
            .map_or(1.0, |c| c.predicate.scale())
    };
    let terms: Vec<f64> = verdicts
        .iter()
        .filter_map(|v| {
            let t = v.target?;
            Some(match v.value {
                Some(x) if x.is_finite() => {
                    ((x - t) / scale_of(&v.id)).clamp(-DISTANCE_CAP, DISTANCE_CAP)
                }
                _ => DISTANCE_CAP,
            })
        })
        .collect();
    let distance = if terms.is_empty() {
        0.0
    } else {
        (terms.iter().map(|d| d * d).sum::<f64>() / terms.len() as f64).sqrt()
    };
    Scorecard {
        passed,
        total: verdicts.len(),
        distance,
        verdicts,
    }
}

/// The (x, y) points of a sweep's metric with x in `over` (inclusive, 1e-9 slack); none at
/// all when a point in that range has no value: a curve with a gap (a design without a
/// steady cycle, or one the linkage cannot reach) decides no peak, trend or statistic over
/// the range, which the points left would decide on a shorter range than the paper's.
fn series(
    obs: &Observations,
    study: &str,
    metric: &str,
    over: Option<[f64; 2]>,
) -> Vec<(f64, f64)> {
    in_range(obs, study, metric, over)
        .map(|(x, y)| Some((x, y?)))
        .collect::<Option<Vec<_>>>()
        .unwrap_or_default()
}

/// A sweep's grid points with x in `over` (inclusive, 1e-9 slack), each with its value of
/// `metric` if it has one.
fn in_range<'a>(
    obs: &'a Observations,
    study: &str,
    metric: &'a str,
    over: Option<[f64; 2]>,
) -> impl Iterator<Item = (f64, Option<f64>)> + 'a {
    let points = match obs.get(study) {
        Some(Observed::Sweep { points, .. }) => points.as_slice(),
        _ => &[],
    };
    points
        .iter()
        .filter(move |(x, _)| over.is_none_or(|o| *x >= o[0] - 1e-9 && *x <= o[1] + 1e-9))
        .map(move |(x, m)| (*x, m.get(metric).copied()))
}

/// The verdict on a [`series`] of `n` points, too short to decide: it names the first grid
/// point without a value, if that is why.
fn too_short(
    (obs, study): (&Observations, &str),
    metric: &str,
    over: Option<[f64; 2]>,
    n: usize,
) -> Outcome {
    match in_range(obs, study, metric, over).find(|(_, y)| y.is_none()) {
        Some((x, _)) => undecided(format!(
            "no {metric} at {} ({MISSING}): a curve with a gap decides nothing over its range",
            num(x)
        )),
        None => undecided(format!("{n} points, fewer than 3")),
    }
}

fn at(obs: &Observations, study: &str, metric: &str, x: f64) -> Option<f64> {
    series(obs, study, metric, Some([x, x]))
        .first()
        .map(|p| p.1)
}

fn cycle(obs: &Observations, study: &str, metric: &str) -> Option<f64> {
    match obs.get(study) {
        Some(Observed::Cycle { metrics }) => metrics.get(metric).copied(),
        _ => None,
    }
}

fn argmax(pts: &[(f64, f64)]) -> Option<usize> {
    (0..pts.len()).fold(None, |b: Option<usize>, i| match b {
        Some(j) if pts[j].1 >= pts[i].1 => Some(j),
        _ => Some(i),
    })
}

fn stat(pts: &[(f64, f64)], s: Stat, best_of: Option<&[(f64, f64)]>) -> Option<f64> {
    let (first, last) = (pts.first()?, pts.last()?);
    match s {
        Stat::Max => pts.iter().map(|p| p.1).reduce(f64::max),
        Stat::Min => pts.iter().map(|p| p.1).reduce(f64::min),
        Stat::Absmax => pts.iter().map(|p| p.1.abs()).reduce(f64::max),
        Stat::Rise => (pts.len() >= 2).then_some(last.1 - first.1),
        Stat::Fall => (pts.len() >= 2).then_some(first.1 - last.1),
        Stat::LoglogSlope => {
            let ok =
                pts.len() >= 2 && first.0 > 0.0 && last.0 > 0.0 && first.1 > 0.0 && last.1 > 0.0;
            ok.then(|| (last.1 / first.1).ln() / (last.0 / first.0).ln())
        }
        Stat::Spread => spread(pts.iter().map(|p| p.1)),
        Stat::AtBest => {
            let b = best_of?;
            let x = b[argmax(b)?].0;
            pts.iter().find(|p| (p.0 - x).abs() < 1e-9).map(|p| p.1)
        }
    }
}

/// Largest minus smallest of `ys` (none if empty).
fn spread(ys: impl Iterator<Item = f64> + Clone) -> Option<f64> {
    Some(ys.clone().reduce(f64::max)? - ys.reduce(f64::min)?)
}

fn read(obs: &Observations, claim_study: &str, r: &Ref) -> Option<f64> {
    Some(read_metric(obs, claim_study, r)? + r.plus)
}

/// The metric `r` reads, before its `plus`.
fn read_metric(obs: &Observations, claim_study: &str, r: &Ref) -> Option<f64> {
    let study = r.study.as_deref().unwrap_or(claim_study);
    match (r.at, r.stat) {
        (Some(x), _) => at(obs, study, &r.metric, x),
        (None, Some(s)) => {
            let pts = series(obs, study, &r.metric, r.over);
            let best = r.best_of.as_deref().map(|m| series(obs, study, m, r.over));
            stat(&pts, s, best.as_deref())
        }
        (None, None) => cycle(obs, study, &r.metric),
    }
}

/// min(v − lo, hi − v) (missing bounds count as infinitely far).
fn band_margin(v: f64, lo: Option<f64>, hi: Option<f64>) -> f64 {
    let a = lo.map_or(f64::INFINITY, |l| v - l);
    let b = hi.map_or(f64::INFINITY, |h| h - v);
    a.min(b)
}

/// The arg-max refined by the parabola through the best grid point and its neighbours
/// (the grid point itself at an end).
pub fn refined_peak(pts: &[(f64, f64)]) -> Option<(usize, f64)> {
    let i = argmax(pts)?;
    if i == 0 || i + 1 == pts.len() {
        return Some((i, pts[i].0));
    }
    let ((x0, y0), (x1, y1), (x2, y2)) = (pts[i - 1], pts[i], pts[i + 1]);
    let num = (x1 - x0).powi(2) * (y1 - y2) - (x1 - x2).powi(2) * (y1 - y0);
    let den = (x1 - x0) * (y1 - y2) - (x1 - x2) * (y1 - y0);
    if den.abs() < 1e-300 {
        return Some((i, x1));
    }
    Some((i, (x1 - 0.5 * num / den).clamp(x0, x2)))
}

/// Ranks 1..n, 1 for the largest value.
fn ranks_desc(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[b].total_cmp(&v[a]));
    let mut r = vec![0.0; v.len()];
    for (rank, i) in idx.into_iter().enumerate() {
        r[i] = (rank + 1) as f64;
    }
    r
}

struct Outcome {
    ours: String,
    value: Option<f64>,
    margin: Option<f64>,
}

fn undecided(why: impl Into<String>) -> Outcome {
    Outcome {
        ours: why.into(),
        value: None,
        margin: None,
    }
}

fn verdict(c: &Claim, obs: &Observations) -> Verdict {
    let o = outcome(c, obs);
    let margin = o.margin.filter(|m| m.is_finite());
    Verdict {
        id: c.id.clone(),
        figure: c.figure.clone(),
        paper: c.paper.clone(),
        reading: c.reading.clone(),
        ours: o.ours,
        value: o.value.filter(|v| v.is_finite()),
        target: c.target,
        pass: margin.is_some_and(|m| m > 0.0),
        margin,
    }
}

/// What a predicate is evaluated on: the observations, the claim's study and its scale.
#[derive(Clone, Copy)]
struct Case<'a> {
    obs: &'a Observations,
    study: &'a str,
    scale: f64,
}

fn outcome(c: &Claim, obs: &Observations) -> Outcome {
    let k = Case {
        obs,
        study: c.study.as_str(),
        scale: c.predicate.scale(),
    };
    match &c.predicate {
        Predicate::Value {
            metric,
            at: x,
            stat: s,
            lo,
            hi,
            ..
        } => value(k, metric, x, s, lo, hi),
        Predicate::Peak {
            metric,
            lo,
            hi,
            interior,
            min_spread,
            ..
        } => peak(k, metric, (lo, hi), interior, min_spread),
        Predicate::Trend {
            metric,
            increasing,
            over,
            ..
        } => trend(k, metric, increasing, over),
        Predicate::Crossing { metric, lo, hi, .. } => crossing(k, metric, lo, hi),
        Predicate::Relative { a, b, lo, hi, .. } => relative(k, a, b, lo, hi),
        Predicate::Greater { a, b, .. } => greater(k, a, b),
        Predicate::Contrast {
            a, b, min_spread, ..
        } => contrast(k, a, b, min_spread),
        Predicate::Ranking {
            metric,
            order,
            min_rho,
            ..
        } => ranking(k, metric, order, min_rho),
    }
}

/// A value (at a point, a statistic of a sweep, or of the cycle) within a band.
fn value(
    k: Case,
    metric: &str,
    x: &Option<f64>,
    s: &Option<Stat>,
    lo: &Option<f64>,
    hi: &Option<f64>,
) -> Outcome {
    let Case { obs, study, scale } = k;
    let v = match (x, s) {
        (Some(x), _) => at(obs, study, metric, *x),
        (None, Some(s)) => stat(&series(obs, study, metric, None), *s, None),
        (None, None) => cycle(obs, study, metric),
    };
    match v {
        Some(v) => Outcome {
            ours: format!("{metric} {}", num(v)),
            value: Some(v),
            margin: Some(band_margin(v, *lo, *hi) / scale),
        },
        None => undecided(format!("no {metric} ({MISSING})")),
    }
}

/// The refined peak of a sweep within a band (and inside the range, if `interior`), on a
/// curve spanning at least `min_spread` (if given: margin spread/min_spread − 1, as in
/// [`contrast`]; a flatter curve has no peak, so no value for the distance to the paper's).
fn peak(
    k: Case,
    metric: &str,
    (lo, hi): (&Option<f64>, &Option<f64>),
    interior: &bool,
    min_spread: &Option<f64>,
) -> Outcome {
    let Case { obs, study, scale } = k;
    let pts = series(obs, study, metric, None);
    if pts.len() < 3 {
        return too_short((obs, study), metric, None, pts.len());
    }
    let Some((i, x)) = refined_peak(&pts) else {
        return undecided("no points");
    };
    let mut m = band_margin(x, *lo, *hi);
    if *interior {
        let ends = (x - pts[0].0).min(pts[pts.len() - 1].0 - x);
        m = m.min(if i == 0 || i + 1 == pts.len() {
            0.0
        } else {
            ends
        });
    }
    m /= scale;
    let mut ours = format!(
        "best {metric} {} at {} (refined {})",
        num(pts[i].1),
        num(pts[i].0),
        num(x)
    );
    let mut value = Some(x);
    if let Some(min) = min_spread {
        let spread = spread(pts.iter().map(|p| p.1)).unwrap_or(0.0);
        m = m.min(spread / min - 1.0);
        ours.push_str(&format!("; {metric} spans {}", num(spread)));
        if spread < *min {
            value = None;
        }
    }
    Outcome {
        ours,
        value,
        margin: Some(m),
    }
}

/// A sweep rising (or falling) at every step; the margin is the least step.
fn trend(k: Case, metric: &str, increasing: &bool, over: &Option<[f64; 2]>) -> Outcome {
    let Case { obs, study, scale } = k;
    let pts = series(obs, study, metric, *over);
    if pts.len() < 3 {
        return too_short((obs, study), metric, *over, pts.len());
    }
    let s = if *increasing { 1.0 } else { -1.0 };
    let (worst, at_x) = pts
        .windows(2)
        .map(|w| (s * (w[1].1 - w[0].1), w[0].0))
        .fold((f64::INFINITY, 0.0), |b, p| if p.0 < b.0 { p } else { b });
    Outcome {
        ours: format!(
            "{metric} {} → {}; least {} step {} (from {})",
            num(pts[0].1),
            num(pts[pts.len() - 1].1),
            if *increasing { "rising" } else { "falling" },
            num(worst),
            num(at_x)
        ),
        value: None,
        margin: Some(worst / scale),
    }
}

/// Where a sweep turns positive, within a band.
fn crossing(k: Case, metric: &str, lo: &f64, hi: &f64) -> Outcome {
    let Case { obs, study, scale } = k;
    let pts = series(obs, study, metric, None);
    if pts.len() < 3 {
        return too_short((obs, study), metric, None, pts.len());
    }
    let xc = if pts[0].1 >= 0.0 {
        pts[0].0
    } else {
        pts.windows(2)
            .find(|w| w[1].1 > 0.0)
            .map_or(pts[pts.len() - 1].0, |w| {
                w[0].0 - w[0].1 * (w[1].0 - w[0].0) / (w[1].1 - w[0].1)
            })
    };
    let how = if pts[0].1 >= 0.0 {
        format!("{metric} ≥ 0 already at {}", num(pts[0].0))
    } else if pts.iter().all(|p| p.1 <= 0.0) {
        format!("{metric} never positive")
    } else {
        format!("{metric} turns positive at {}", num(xc))
    };
    Outcome {
        ours: how,
        value: Some(xc),
        margin: Some(band_margin(xc, Some(*lo), Some(*hi)) / scale),
    }
}

/// The relative change from `b` to `a`, within a band.
fn relative(k: Case, a: &Ref, b: &Ref, lo: &Option<f64>, hi: &Option<f64>) -> Outcome {
    let Case { obs, study, scale } = k;
    let (Some(va), Some(vb)) = (read(obs, study, a), read(obs, study, b)) else {
        return undecided(format!("a value is missing ({MISSING})"));
    };
    if vb <= 0.0 {
        return undecided(format!(
            "{} = {} ≤ 0: no relative change",
            b.metric,
            num(vb)
        ));
    }
    let r = (va - vb) / vb;
    Outcome {
        ours: format!("{} → {}: {:+.1} %", num(vb), num(va), 100.0 * r),
        value: Some(r),
        margin: Some(band_margin(r, *lo, *hi) / scale),
    }
}

/// `a` above `b`.
fn greater(k: Case, a: &Ref, b: &Ref) -> Outcome {
    let Case { obs, study, scale } = k;
    let (Some(ma), Some(mb)) = (read_metric(obs, study, a), read_metric(obs, study, b)) else {
        return undecided(format!("a value is missing ({MISSING})"));
    };
    // Each side as the metric's own value and the offset the reading adds, so that a
    // threshold is not read as the value.
    let shown = |m: f64, r: &Ref| match r.plus {
        0.0 => num(m),
        p => format!("{} + {}", num(m), num(p)),
    };
    Outcome {
        ours: format!("{} vs {}", shown(ma, a), shown(mb, b)),
        value: None,
        margin: Some((ma + a.plus - mb - b.plus) / scale),
    }
}

/// Two sweeps anti-correlated (r < −0.5) while `a` spreads at least `min_spread`.
fn contrast(k: Case, a: &str, b: &str, min_spread: &f64) -> Outcome {
    let Case { obs, study, scale } = k;
    let pa = series(obs, study, a, None);
    let pb = series(obs, study, b, None);
    let common: Vec<(f64, f64)> = pa
        .iter()
        .filter_map(|(x, ya)| pb.iter().find(|(xb, _)| xb == x).map(|(_, yb)| (*ya, *yb)))
        .collect();
    let (va, vb): (Vec<f64>, Vec<f64>) = common.into_iter().unzip();
    let spread = spread(va.iter().copied()).unwrap_or(f64::NEG_INFINITY);
    match pearson(&va, &vb) {
        Some(r) => Outcome {
            ours: format!("r = {r:.2}, {a} spans {}", num(spread)),
            value: None,
            margin: Some(((-0.5 - r) / scale).min(spread / min_spread - 1.0)),
        },
        None => undecided(format!("{a} constant or too few points")),
    }
}

/// The sensitivities of studies ranked as `order` (Spearman's ρ at least `min_rho`).
fn ranking(k: Case, metric: &str, order: &[String], min_rho: &f64) -> Outcome {
    let Case { obs, scale, .. } = k;
    let mut sens = Vec::new();
    for name in order {
        let pts = series(obs, name, metric, None);
        let nominal = match obs.get(name) {
            Some(Observed::Sweep { nominal, .. }) => *nominal,
            _ => None,
        };
        let (Some(first), Some(last), Some(nom)) = (pts.first(), pts.last(), nominal) else {
            return undecided(format!("{name}: no points"));
        };
        let width = (last.0 - first.0) / nom.abs().max(1e-12);
        let spread = spread(pts.iter().map(|p| p.1)).unwrap_or(0.0);
        sens.push(spread / width);
    }
    let ours = ranks_desc(&sens);
    let n = ours.len() as f64;
    let d2: f64 = ours
        .iter()
        .enumerate()
        .map(|(i, r)| (r - (i + 1) as f64).powi(2))
        .sum();
    let rho = 1.0 - 6.0 * d2 / (n * (n * n - 1.0));
    let list: Vec<String> = order
        .iter()
        .zip(&sens)
        .zip(&ours)
        .map(|((name, s), r)| format!("{}:{} (#{r})", short(name), num(*s)))
        .collect();
    Outcome {
        ours: format!("ρ = {rho:.2}; {}", list.join(" ")),
        value: Some(rho),
        margin: Some((rho - min_rho) / scale),
    }
}

fn short(study: &str) -> &str {
    study.split('_').next().unwrap_or(study)
}

/// Four significant digits, plain.
pub fn num(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 8) as usize;
    format!("{v:.digits$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The parabola through (1, 0), (2, 1), (3, 0) peaks at 2; through y = −(x − 2.3)²
    /// sampled at 1, 2, 3 it peaks at exactly 2.3 (a parabola is its own fit).
    #[test]
    fn peak_refinement_is_exact_for_a_parabola() {
        let pts: Vec<(f64, f64)> = [1.0, 2.0, 3.0, 4.0]
            .iter()
            .map(|&x| (x, -(x - 2.3f64).powi(2)))
            .collect();
        let (i, x) = refined_peak(&pts).unwrap();
        assert_eq!(i, 1);
        assert!((x - 2.3).abs() < 1e-12, "{x}");
        // At an end the grid point itself.
        let rising: Vec<(f64, f64)> = (0..4).map(|i| (i as f64, i as f64)).collect();
        assert_eq!(refined_peak(&rising), Some((3, 3.0)));
    }

    /// Spearman ρ of the identity order is 1 and of the reversed order −1; ranks count from
    /// the largest value.
    #[test]
    fn ranks_and_rho() {
        assert_eq!(ranks_desc(&[0.1, 3.0, 2.0]), vec![3.0, 1.0, 2.0]);
        let a = [1.0, 2.0, 3.0, 4.0];
        assert!((pearson(&a, &a).unwrap() - 1.0).abs() < 1e-12);
        let b = [4.0, 3.0, 2.0, 1.0];
        assert!((pearson(&a, &b).unwrap() + 1.0).abs() < 1e-12);
    }

    fn sweep(points: &[(f64, f64)], metric: &'static str) -> Observed {
        Observed::Sweep {
            points: points
                .iter()
                .map(|&(x, y)| (x, Metrics::from([(metric, y)])))
                .collect(),
            nominal: Some(1.0),
        }
    }

    /// A line y = x − 3 over 2..5 turns positive at 3 (the crossing interpolated from the
    /// last non-positive point): 0.5 inside [2.5, 3.5], margin 0.5/0.5 = 1. The relative gain
    /// r = (0.42 − 0.39)/0.39 = 7.7 % is nearer the lower end of [3 %, 13 %]: margin
    /// (r − 0.03)/0.05.
    #[test]
    fn crossing_and_relative_margins() {
        let text = r#"
studies:
  - {name: s, kind: sweep, key: k, values: "2,3,4,5", quick: "2,3,5"}
  - {name: a, kind: cycle}
  - {name: b, kind: cycle}
claims:
  - {id: x, figure: F, study: s, paper: p, reading: r, predicate: {kind: crossing, metric: mean_fx_n, lo: 2.5, hi: 3.5, scale: 0.5}}
  - {id: g, figure: F, study: a, paper: p, reading: r, predicate: {kind: relative, a: {study: a, metric: efficiency}, b: {study: b, metric: efficiency}, lo: 0.03, hi: 0.13, scale: 0.05}}
"#;
        let cat = Catalogue::parse(text).unwrap();
        let mut obs = Observations::new();
        obs.insert(
            "s".into(),
            sweep(
                &[(2.0, -1.0), (3.0, 0.0), (4.0, 1.0), (5.0, 2.0)],
                "mean_fx_n",
            ),
        );
        obs.insert(
            "a".into(),
            Observed::Cycle {
                metrics: Metrics::from([("efficiency", 0.42)]),
            },
        );
        obs.insert(
            "b".into(),
            Observed::Cycle {
                metrics: Metrics::from([("efficiency", 0.39)]),
            },
        );
        let s = score(&cat, &obs);
        let x = &s.verdicts[0];
        assert!((x.value.unwrap() - 3.0).abs() < 1e-12, "{x:?}");
        assert!((x.margin.unwrap() - 1.0).abs() < 1e-12 && x.pass, "{x:?}");
        let g = &s.verdicts[1];
        let r = (0.42 - 0.39) / 0.39;
        assert!((g.value.unwrap() - r).abs() < 1e-12);
        assert!((g.margin.unwrap() - (r - 0.03) / 0.05).abs() < 1e-12 && g.pass);
        assert_eq!(s.passed, 2);
    }

    /// y = 0.1 − (x − 2.3)² sampled at 1..4 peaks at 2.3 (the parabola refines exactly); its
    /// samples are largest at x = 2 (0.01) and least at x = 4 (−2.79): spread 2.80.
    /// - `peak` in [2, 3] with min_spread 1: band margin min(0.3, 0.7)/0.5 = 0.6 and spread
    ///   margin 2.8/1 − 1 = 1.8: passes at 0.6;
    /// - the same with min_spread 10: 2.8/10 − 1 = −0.72, fails, and has no value (a curve
    ///   flatter than asked has no peak to place, nor to compare with the paper's);
    /// - `greater` of the spreads of two sweeps, 2.8 against 2.8·0.5 = 1.4: margin 1.4/0.1.
    #[test]
    fn spread_and_peak_min_spread() {
        let text = r#"
studies:
  - {name: s, kind: sweep, key: k, values: "1,2,3,4", quick: "1,2,4"}
  - {name: h, kind: sweep, key: k, values: "1,2,3,4", quick: "1,2,4"}
claims:
  - {id: p1, figure: F, study: s, paper: p, reading: r, predicate: {kind: peak, metric: mean_fz_n, lo: 2.0, hi: 3.0, min_spread: 1.0, scale: 0.5}}
  - {id: p2, figure: F, study: s, paper: p, reading: r, predicate: {kind: peak, metric: mean_fz_n, lo: 2.0, hi: 3.0, min_spread: 10.0, scale: 0.5}}
  - {id: g, figure: F, study: s, paper: p, reading: r, predicate: {kind: greater, a: {metric: mean_fz_n, stat: spread}, b: {study: h, metric: mean_fz_n, stat: spread}, scale: 0.1}}
"#;
        let cat = Catalogue::parse(text).unwrap();
        let f = |x: f64| 0.1 - (x - 2.3f64).powi(2);
        let pts: Vec<(f64, f64)> = [1.0, 2.0, 3.0, 4.0].iter().map(|&x| (x, f(x))).collect();
        let half: Vec<(f64, f64)> = pts.iter().map(|&(x, y)| (x, 0.5 * y)).collect();
        let mut obs = Observations::new();
        obs.insert("s".into(), sweep(&pts, "mean_fz_n"));
        obs.insert("h".into(), sweep(&half, "mean_fz_n"));
        let sc = score(&cat, &obs);
        let spread = f(2.0) - f(4.0);
        assert!((spread - 2.8).abs() < 1e-12);
        let [p1, p2, g] = [&sc.verdicts[0], &sc.verdicts[1], &sc.verdicts[2]];
        assert!((p1.value.unwrap() - 2.3).abs() < 1e-12, "{p1:?}");
        assert!(
            (p1.margin.unwrap() - 0.6).abs() < 1e-12 && p1.pass,
            "{p1:?}"
        );
        assert!((p2.margin.unwrap() - (spread / 10.0 - 1.0)).abs() < 1e-12 && !p2.pass);
        assert_eq!(p2.value, None, "{p2:?}");
        assert!(
            (g.margin.unwrap() - 0.5 * spread / 0.1).abs() < 1e-12 && g.pass,
            "{g:?}"
        );
    }

    /// A sweep y = −x over 1..5 with no value at x = 5 (a design the linkage cannot reach):
    /// the falling trend over the whole range (its verdict names x = 5) and the peak are
    /// undecided (on 1..4 alone the points left would pass the trend and put the peak at the
    /// end), the trend over [1, 4], which holds no gap, passes with its least fall
    /// 1/0.5 = 2, and a read at x = 3 keeps its value: `greater` of y(3) = −3 over
    /// y(4) = −4 has margin 1/0.5.
    #[test]
    fn a_gap_in_the_range_decides_nothing_over_it() {
        let text = r#"
studies:
  - {name: s, kind: sweep, key: k, values: "1,2,3,4,5", quick: "1,3,5"}
claims:
  - {id: t, figure: F, study: s, paper: p, reading: r, predicate: {kind: trend, metric: p_flap_w, increasing: false, scale: 0.5}}
  - {id: t4, figure: F, study: s, paper: p, reading: r, predicate: {kind: trend, metric: p_flap_w, increasing: false, over: [1.0, 4.0], scale: 0.5}}
  - {id: k, figure: F, study: s, paper: p, reading: r, predicate: {kind: peak, metric: p_flap_w, lo: 0.0, hi: 9.0, scale: 0.5}}
  - {id: g, figure: F, study: s, paper: p, reading: r, predicate: {kind: greater, a: {metric: p_flap_w, at: 3.0}, b: {metric: p_flap_w, at: 4.0}, scale: 0.5}}
"#;
        let cat = Catalogue::parse(text).unwrap();
        let mut obs = Observations::new();
        let mut points: Vec<(f64, Metrics)> = (1..=4)
            .map(|i| (i as f64, Metrics::from([("p_flap_w", -(i as f64))])))
            .collect();
        points.push((5.0, Metrics::new()));
        let nominal = Some(1.0);
        obs.insert("s".into(), Observed::Sweep { points, nominal });
        let sc = score(&cat, &obs);
        let [t, t4, k, g] = [0, 1, 2, 3].map(|i| &sc.verdicts[i]);
        assert!(t.margin.is_none() && !t.pass, "{t:?}");
        assert!(t.ours.starts_with("no p_flap_w at 5.000 ("), "{t:?}");
        assert!(
            (t4.margin.unwrap() - 2.0).abs() < 1e-12 && t4.pass,
            "{t4:?}"
        );
        assert!(k.margin.is_none() && !k.pass, "{k:?}");
        assert!((g.margin.unwrap() - 2.0).abs() < 1e-12 && g.pass, "{g:?}");
    }

    /// `greater` with an offset on one side: y(3) = −3 against y(4) + 0.5 = −3.5 has margin
    /// 0.5/0.5 = 1, and the scorecard shows y(4) itself with the offset beside it
    /// ("−4.000 + 0.5000"), not the sum, which would read as the metric's value.
    #[test]
    fn greater_shows_the_offset_apart_from_the_value() {
        let text = r#"
studies:
  - {name: s, kind: sweep, key: k, values: "2,3,4", quick: "2,3,4"}
claims:
  - {id: g, figure: F, study: s, paper: p, reading: r, predicate: {kind: greater, a: {metric: mean_fz_n, at: 3.0}, b: {metric: mean_fz_n, at: 4.0, plus: 0.5}, scale: 0.5}}
"#;
        let cat = Catalogue::parse(text).unwrap();
        let mut obs = Observations::new();
        let line = [(2.0, -2.0), (3.0, -3.0), (4.0, -4.0)];
        obs.insert("s".into(), sweep(&line, "mean_fz_n"));
        let g = &score(&cat, &obs).verdicts[0];
        assert!((g.margin.unwrap() - 1.0).abs() < 1e-12 && g.pass, "{g:?}");
        assert_eq!(g.ours, "-3.000 vs -4.000 + 0.5000");
    }
}
