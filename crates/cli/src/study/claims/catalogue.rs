//! The claims catalogue (config/claims.yaml): studies, claims and their predicates, read
//! once and checked (every claim's study and refs exist, bands are ordered, scales > 0).

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::sweep::grammar;

/// The catalogue shipped with the repository (used when no `--catalogue` is given).
pub const BUILTIN: &str = include_str!("../../../../../config/claims.yaml");

/// A catalogue that does not read or does not check.
#[derive(Debug, Error)]
pub enum CatalogueError {
    /// Not YAML of the catalogue's shape.
    #[error("claims catalogue: {0}")]
    Parse(#[from] serde_norway::Error),
    /// A rule of the catalogue is broken.
    #[error("claims catalogue: {what}: {rule}")]
    Rule {
        /// The study or claim.
        what: String,
        /// The rule it breaks.
        rule: String,
    },
}

fn rule(what: impl Into<String>, rule: impl Into<String>) -> CatalogueError {
    CatalogueError::Rule {
        what: what.into(),
        rule: rule.into(),
    }
}

/// What a study runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StudyKind {
    /// One design to its steady cycle, with the time-history measures.
    Cycle,
    /// One key over a grid, each point to its steady cycle.
    Sweep,
}

/// One study of the catalogue.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Study {
    /// Name the claims refer to.
    pub name: String,
    /// Cycle or sweep.
    pub kind: StudyKind,
    /// Swept key (sweeps).
    #[serde(default)]
    pub key: Option<String>,
    /// Full grid (sweeps), in the sweep grammar.
    #[serde(default)]
    pub values: Option<String>,
    /// Reduced grid (sweeps, `--quick`).
    #[serde(default)]
    pub quick: Option<String>,
    /// Overrides applied before the user's `--set`.
    #[serde(default)]
    pub set: Vec<String>,
}

/// A number read from a study: a metric at a point, or a statistic over the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ref {
    /// The study (default: the claim's).
    #[serde(default)]
    pub study: Option<String>,
    /// The metric.
    pub metric: String,
    /// The sweep point whose value is read.
    #[serde(default)]
    pub at: Option<f64>,
    /// A statistic over the sweep's points in `over`.
    #[serde(default)]
    pub stat: Option<Stat>,
    /// Range of the swept key the statistic reads (default: all).
    #[serde(default)]
    pub over: Option<[f64; 2]>,
    /// For `stat: at_best`: the metric whose arg-max picks the point.
    #[serde(default)]
    pub best_of: Option<String>,
    /// Added to the value.
    #[serde(default)]
    pub plus: f64,
}

/// Statistics over a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stat {
    /// Largest value.
    Max,
    /// Smallest value.
    Min,
    /// Largest magnitude.
    Absmax,
    /// The metric at the arg-max of `best_of`.
    AtBest,
    /// Last minus first.
    Rise,
    /// First minus last.
    Fall,
    /// ln(y_last/y_first) / ln(x_last/x_first).
    LoglogSlope,
    /// Largest minus smallest value.
    Spread,
}

/// A claim's test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Predicate {
    /// The metric (at `at`, or the statistic) within [lo, hi].
    Value {
        metric: String,
        #[serde(default)]
        at: Option<f64>,
        #[serde(default)]
        stat: Option<Stat>,
        #[serde(default)]
        lo: Option<f64>,
        #[serde(default)]
        hi: Option<f64>,
        scale: f64,
    },
    /// The sweep's refined arg-max within [lo, hi] (and off the grid's ends if interior),
    /// on a curve spanning at least `min_spread` where one is given (a flat curve has no
    /// peak to place).
    Peak {
        metric: String,
        #[serde(default)]
        lo: Option<f64>,
        #[serde(default)]
        hi: Option<f64>,
        #[serde(default)]
        interior: bool,
        #[serde(default)]
        min_spread: Option<f64>,
        scale: f64,
    },
    /// Strictly monotonic over the points in `over`.
    Trend {
        metric: String,
        increasing: bool,
        #[serde(default)]
        over: Option<[f64; 2]>,
        scale: f64,
    },
    /// Negative first point, first change to positive within [lo, hi].
    Crossing {
        metric: String,
        lo: f64,
        hi: f64,
        scale: f64,
    },
    /// (a − b)/b within [lo, hi], b > 0.
    Relative {
        a: Ref,
        b: Ref,
        #[serde(default)]
        lo: Option<f64>,
        #[serde(default)]
        hi: Option<f64>,
        scale: f64,
    },
    /// a > b.
    Greater { a: Ref, b: Ref, scale: f64 },
    /// a and b anticorrelated over the sweep, a spanning at least `min_spread`.
    Contrast {
        a: String,
        b: String,
        min_spread: f64,
        scale: f64,
    },
    /// Sensitivity ranking of the metric over `order`'s studies.
    Ranking {
        metric: String,
        order: Vec<String>,
        min_rho: f64,
        scale: f64,
    },
}

impl Predicate {
    /// The margin's unit.
    pub fn scale(&self) -> f64 {
        match self {
            Predicate::Value { scale, .. }
            | Predicate::Peak { scale, .. }
            | Predicate::Trend { scale, .. }
            | Predicate::Crossing { scale, .. }
            | Predicate::Relative { scale, .. }
            | Predicate::Greater { scale, .. }
            | Predicate::Contrast { scale, .. }
            | Predicate::Ranking { scale, .. } => *scale,
        }
    }
}

/// One claim of the paper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    /// Stable identifier.
    pub id: String,
    /// The paper's figure or table.
    pub figure: String,
    /// The study the predicate reads.
    pub study: String,
    /// The paper's words.
    pub paper: String,
    /// How the words became the predicate.
    pub reading: String,
    /// The test.
    pub predicate: Predicate,
    /// The paper's number for the predicate's quantity (calibration distance).
    #[serde(default)]
    pub target: Option<f64>,
}

impl Claim {
    /// Whether the claim reads `metric` of the study named `study` (its predicate's own
    /// metric, a ref's metric or `best_of`, a ranking's studies).
    pub fn reads(&self, study: &str, metric: &str) -> bool {
        let own = self.study == study;
        let by_ref = |r: &Ref| {
            r.study.as_deref().unwrap_or(&self.study) == study
                && (r.metric == metric || r.best_of.as_deref() == Some(metric))
        };
        match &self.predicate {
            Predicate::Value { metric: m, .. }
            | Predicate::Peak { metric: m, .. }
            | Predicate::Trend { metric: m, .. }
            | Predicate::Crossing { metric: m, .. } => own && m == metric,
            Predicate::Relative { a, b, .. } | Predicate::Greater { a, b, .. } => {
                by_ref(a) || by_ref(b)
            }
            Predicate::Contrast { a, b, .. } => own && (a == metric || b == metric),
            Predicate::Ranking {
                metric: m, order, ..
            } => m == metric && order.iter().any(|s| s == study),
        }
    }
}

/// The whole catalogue.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Catalogue {
    /// The studies, run once each.
    pub studies: Vec<Study>,
    /// The claims.
    pub claims: Vec<Claim>,
}

const CYCLE_METRICS: [&str; 14] = [
    "mean_fx_n",
    "mean_fz_n",
    "p_flap_w",
    "efficiency",
    "peak_alpha_tip_deg",
    "peak_twist_tip_deg",
    "fx_2f_dominance",
    "twist_gamma_lag_deg",
    "twist_alpha_lag_deg",
    "stall_fraction_tip",
    "alpha_gamma_lag_deg",
    "fx_negative_fraction",
    "my_fz_abs_correlation",
    "linkage_harmonic_error",
];
const SWEEP_METRICS: [&str; 4] = ["mean_fx_n", "mean_fz_n", "p_flap_w", "efficiency"];

impl Catalogue {
    /// Reads and checks a catalogue.
    pub fn parse(text: &str) -> Result<Self, CatalogueError> {
        let c: Catalogue = serde_norway::from_str(text)?;
        c.check()?;
        Ok(c)
    }

    /// The study named `name`.
    pub fn study(&self, name: &str) -> Option<&Study> {
        self.studies.iter().find(|s| s.name == name)
    }

    fn check(&self) -> Result<(), CatalogueError> {
        let mut names = BTreeSet::new();
        for s in &self.studies {
            if !names.insert(s.name.as_str()) {
                return Err(rule(&s.name, "study names must be unique"));
            }
            if s.kind == StudyKind::Sweep {
                if s.key.is_none() {
                    return Err(rule(&s.name, "a sweep needs a key"));
                }
                for grid in [&s.values, &s.quick] {
                    let g = grid
                        .as_deref()
                        .ok_or_else(|| rule(&s.name, "a sweep needs `values` and `quick`"))?;
                    let v = grammar::parse_values(g).map_err(|e| rule(&s.name, e.to_string()))?;
                    if v.values.len() < 3 {
                        return Err(rule(&s.name, "a sweep grid needs at least 3 values"));
                    }
                }
            }
        }
        let mut ids = BTreeSet::new();
        for c in &self.claims {
            if !ids.insert(c.id.as_str()) {
                return Err(rule(&c.id, "claim ids must be unique"));
            }
            let study = self
                .study(&c.study)
                .ok_or_else(|| rule(&c.id, format!("no study `{}`", c.study)))?;
            if !(c.predicate.scale() > 0.0 && c.predicate.scale().is_finite()) {
                return Err(rule(&c.id, "scale must be finite and > 0"));
            }
            self.check_predicate(c, study)?;
        }
        Ok(())
    }

    fn check_metric(&self, c: &Claim, study: &Study, metric: &str) -> Result<(), CatalogueError> {
        let known: &[&str] = match study.kind {
            StudyKind::Cycle => &CYCLE_METRICS,
            StudyKind::Sweep => &SWEEP_METRICS,
        };
        if known.contains(&metric) {
            Ok(())
        } else {
            Err(rule(
                &c.id,
                format!(
                    "metric `{metric}` is not one of {} (study {})",
                    known.join(", "),
                    study.name
                ),
            ))
        }
    }

    fn check_ref(&self, c: &Claim, r: &Ref) -> Result<(), CatalogueError> {
        let name = r.study.as_deref().unwrap_or(&c.study);
        let study = self
            .study(name)
            .ok_or_else(|| rule(&c.id, format!("no study `{name}`")))?;
        self.check_metric(c, study, &r.metric)?;
        let point_read = r.at.is_some() || r.stat.is_some();
        match study.kind {
            StudyKind::Cycle if point_read => {
                Err(rule(&c.id, "a cycle study has no `at` or `stat`"))
            }
            StudyKind::Sweep if r.at.is_some() == r.stat.is_some() => Err(rule(
                &c.id,
                "a sweep ref needs exactly one of `at` and `stat`",
            )),
            _ if r.stat == Some(Stat::AtBest) && r.best_of.is_none() => {
                Err(rule(&c.id, "`stat: at_best` needs `best_of`"))
            }
            _ => Ok(()),
        }
    }

    fn check_predicate(&self, c: &Claim, study: &Study) -> Result<(), CatalogueError> {
        let sweep_only = |what: &str| -> Result<(), CatalogueError> {
            if study.kind == StudyKind::Sweep {
                Ok(())
            } else {
                Err(rule(&c.id, format!("`{what}` reads a sweep study")))
            }
        };
        let band = |lo: Option<f64>, hi: Option<f64>| -> Result<(), CatalogueError> {
            match (lo, hi) {
                (Some(l), Some(h)) if l >= h => Err(rule(&c.id, "lo must be below hi")),
                _ => Ok(()),
            }
        };
        match &c.predicate {
            Predicate::Value {
                metric,
                at,
                stat,
                lo,
                hi,
                ..
            } => {
                self.check_metric(c, study, metric)?;
                if lo.is_none() && hi.is_none() {
                    return Err(rule(&c.id, "a value predicate needs lo or hi"));
                }
                if study.kind == StudyKind::Sweep && at.is_some() == stat.is_some() {
                    return Err(rule(
                        &c.id,
                        "on a sweep, give exactly one of `at` and `stat`",
                    ));
                }
                if *stat == Some(Stat::AtBest) {
                    return Err(rule(&c.id, "`at_best` needs a ref (use greater/relative)"));
                }
                band(*lo, *hi)
            }
            Predicate::Peak {
                metric,
                lo,
                hi,
                min_spread,
                ..
            } => {
                sweep_only("peak")?;
                self.check_metric(c, study, metric)?;
                if min_spread.is_some_and(|m| !(m > 0.0 && m.is_finite())) {
                    return Err(rule(&c.id, "min_spread must be finite and > 0"));
                }
                band(*lo, *hi)
            }
            Predicate::Trend { metric, over, .. } => {
                sweep_only("trend")?;
                self.check_metric(c, study, metric)?;
                band(over.map(|o| o[0]), over.map(|o| o[1]))
            }
            Predicate::Crossing { metric, lo, hi, .. } => {
                sweep_only("crossing")?;
                self.check_metric(c, study, metric)?;
                band(Some(*lo), Some(*hi))
            }
            Predicate::Relative { a, b, lo, hi, .. } => {
                self.check_ref(c, a)?;
                self.check_ref(c, b)?;
                if lo.is_none() && hi.is_none() {
                    return Err(rule(&c.id, "a relative predicate needs lo or hi"));
                }
                band(*lo, *hi)
            }
            Predicate::Greater { a, b, .. } => {
                self.check_ref(c, a)?;
                self.check_ref(c, b)
            }
            Predicate::Contrast { a, b, .. } => {
                sweep_only("contrast")?;
                self.check_metric(c, study, a)?;
                self.check_metric(c, study, b)
            }
            Predicate::Ranking { metric, order, .. } => {
                if order.len() < 3 {
                    return Err(rule(&c.id, "a ranking needs at least 3 studies"));
                }
                for name in order {
                    let s = self
                        .study(name)
                        .ok_or_else(|| rule(&c.id, format!("no study `{name}`")))?;
                    if s.kind != StudyKind::Sweep {
                        return Err(rule(&c.id, format!("`{name}` is not a sweep")));
                    }
                    self.check_metric(c, s, metric)?;
                }
                Ok(())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::table2::DEFS;

    /// The shipped catalogue reads and checks, and its sweeps that share a name with a
    /// `study table2` study run the same key, grid and overrides (one definition of Table 2).
    #[test]
    fn builtin_reads_and_matches_table2() {
        let c = Catalogue::parse(BUILTIN).unwrap();
        assert!(c.claims.len() >= 40, "{}", c.claims.len());
        for s in c.studies.iter().filter(|s| s.kind == StudyKind::Sweep) {
            let d = DEFS.iter().find(|d| d.name == s.name).unwrap();
            assert_eq!(s.key.as_deref(), Some(d.key), "{}", s.name);
            assert_eq!(s.values.as_deref(), Some(d.values), "{}", s.name);
            assert_eq!(s.set, d.set, "{}", s.name);
            // The quick grid is a subset of the full one, with both ends.
            let full = grammar::parse_values(d.values).unwrap().values;
            let quick = grammar::parse_values(s.quick.as_deref().unwrap())
                .unwrap()
                .values;
            let num = |v: &str| v.parse::<f64>().unwrap();
            for q in &quick {
                assert!(
                    full.iter().any(|f| (num(f) - num(q)).abs() < 1e-9),
                    "{} quick value {q} not on the full grid",
                    s.name
                );
            }
            assert_eq!(num(&quick[0]), num(&full[0]), "{}", s.name);
            assert_eq!(
                num(quick.last().unwrap()),
                num(full.last().unwrap()),
                "{}",
                s.name
            );
        }
    }

    /// Which studies' measures the shipped claims read: the mechanism's error only the
    /// nominal's (one claim), η of every ranked sweep (the ranking claim and the peaks),
    /// the stall fraction of both the nominal and the single-section study (through the
    /// section 4.3 claim's two refs), and nothing of a study no claim names.
    #[test]
    fn claims_say_what_they_read() {
        let c = Catalogue::parse(BUILTIN).unwrap();
        let readers = |study: &str, metric: &str| {
            c.claims.iter().filter(|cl| cl.reads(study, metric)).count()
        };
        assert_eq!(readers("nominal", "linkage_harmonic_error"), 1);
        assert_eq!(readers("table3", "linkage_harmonic_error"), 0);
        assert_eq!(readers("single_section", "linkage_harmonic_error"), 0);
        assert!(readers("fig19_phase", "efficiency") >= 2);
        assert!(readers("single_section", "stall_fraction_tip") == 1);
        assert!(readers("nominal", "stall_fraction_tip") == 2);
        assert_eq!(readers("no_such_study", "efficiency"), 0);
    }

    /// A claim naming a missing study, a reversed band and an unknown metric are refused
    /// with the claim's id in the message.
    #[test]
    fn broken_catalogues_are_refused() {
        let base = "studies:\n  - {name: nominal, kind: cycle}\nclaims:\n";
        let cases = [
            (
                "  - {id: a, figure: F, study: nope, paper: p, reading: r, predicate: {kind: value, metric: mean_fx_n, lo: 0, scale: 1}}\n",
                "no study",
            ),
            (
                "  - {id: b, figure: F, study: nominal, paper: p, reading: r, predicate: {kind: value, metric: mean_fx_n, lo: 1, hi: 0, scale: 1}}\n",
                "lo must be below hi",
            ),
            (
                "  - {id: c, figure: F, study: nominal, paper: p, reading: r, predicate: {kind: value, metric: nope, lo: 0, scale: 1}}\n",
                "not one of",
            ),
            (
                "  - {id: d, figure: F, study: nominal, paper: p, reading: r, predicate: {kind: peak, metric: efficiency, scale: 1}}\n",
                "reads a sweep",
            ),
        ];
        for (claim, msg) in cases {
            let e = Catalogue::parse(&format!("{base}{claim}")).unwrap_err();
            assert!(e.to_string().contains(msg), "{e}");
        }
        let flat = "studies:\n  - {name: s, kind: sweep, key: k, values: \"1,2,3\", quick: \"1,2,3\"}\nclaims:\n  - {id: f, figure: F, study: s, paper: p, reading: r, predicate: {kind: peak, metric: mean_fz_n, min_spread: 0, scale: 1}}\n";
        let e = Catalogue::parse(flat).unwrap_err();
        assert!(e.to_string().contains("f: min_spread must be"), "{e}");
    }
}
