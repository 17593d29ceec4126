//! The optimiser's command-line specs: `--vary KEY=LO:HI` and `--require METRIC>=X`.

use std::fmt;

use crate::sweep::table::METRICS;

/// One design variable and its box.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// Dotted config key.
    pub key: String,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound (> lo).
    pub hi: f64,
}

/// Table 3's variables with Table 2's ranges (GJ in N·m²: the paper's N·cm² × 1e-2).
pub const TABLE3_VARY: [&str; 6] = [
    "wing.torsional_stiffness_nm2=0.05:1",
    "kinematics.amplitude_inner_deg=15:60",
    "kinematics.amplitude_outer_deg=15:60",
    "flight.speed_mps=2:10",
    "kinematics.phase_deg=120:240",
    "flight.incidence_deg=0:10",
];

/// `>=` or `<=`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sense {
    /// metric ≥ bound.
    AtLeast,
    /// metric ≤ bound.
    AtMost,
}

/// A constraint on a steady metric.
#[derive(Debug, Clone, PartialEq)]
pub struct Require {
    /// A `sweep.csv` metric column, e.g. `mean_fz_n`.
    pub metric: String,
    /// Direction.
    pub sense: Sense,
    /// Bound.
    pub bound: f64,
}

impl Require {
    /// How far `value` is on the wrong side of the bound (0 if satisfied).
    pub fn violation(&self, value: f64) -> f64 {
        match self.sense {
            Sense::AtLeast => (self.bound - value).max(0.0),
            Sense::AtMost => (value - self.bound).max(0.0),
        }
    }
}

impl fmt::Display for Require {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let op = match self.sense {
            Sense::AtLeast => ">=",
            Sense::AtMost => "<=",
        };
        write!(f, "{}{op}{}", self.metric, self.bound)
    }
}

/// A malformed `--vary` or `--require` item, named as the user wrote it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpecError {
    /// A bound that does not parse as a finite number.
    #[error("`{spec}`: {what} `{text}` is not a finite number")]
    NotANumber {
        /// The whole item.
        spec: String,
        /// Which part: `LO`, `HI` or `bound`.
        what: &'static str,
        /// The offending text.
        text: String,
    },
    /// A `--vary` item not of the form `KEY=LO:HI`.
    #[error("--vary `{0}`: expected KEY=LO:HI")]
    VaryShape(String),
    /// A `--vary` range with LO ≥ HI.
    #[error("--vary `{0}`: LO must be below HI")]
    VaryOrder(String),
    /// A `--vary` item with an empty key.
    #[error("--vary `{0}`: empty key")]
    VaryEmptyKey(String),
    /// The same key in two `--vary` items.
    #[error("--vary `{0}` given twice")]
    VaryTwice(String),
    /// A `--require` item not of the form `METRIC>=X` or `METRIC<=X`.
    #[error("--require `{0}`: expected METRIC>=X or METRIC<=X")]
    RequireShape(String),
    /// A `--require` metric that is not one of [`METRICS`].
    #[error("--require `{spec}`: unknown metric `{metric}` (one of {known})")]
    UnknownMetric {
        /// The whole item.
        spec: String,
        /// The metric as written.
        metric: String,
        /// The known metrics, comma separated.
        known: String,
    },
}

fn number(text: &str, what: &'static str, spec: &str) -> Result<f64, SpecError> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(SpecError::NotANumber {
            spec: spec.to_string(),
            what,
            text: text.to_string(),
        }),
    }
}

/// Parses `KEY=LO:HI` items (LO < HI, each key once).
pub fn parse_vary(items: &[String]) -> Result<Vec<Vary>, SpecError> {
    let mut out: Vec<Vary> = Vec::new();
    for spec in items {
        let Some((key, range)) = spec.split_once('=') else {
            return Err(SpecError::VaryShape(spec.clone()));
        };
        let key = key.trim();
        let Some((lo, hi)) = range.split_once(':') else {
            return Err(SpecError::VaryShape(spec.clone()));
        };
        let (lo, hi) = (number(lo, "LO", spec)?, number(hi, "HI", spec)?);
        if lo >= hi {
            return Err(SpecError::VaryOrder(spec.clone()));
        }
        if key.is_empty() {
            return Err(SpecError::VaryEmptyKey(spec.clone()));
        }
        if out.iter().any(|v| v.key == key) {
            return Err(SpecError::VaryTwice(key.to_string()));
        }
        out.push(Vary {
            key: key.to_string(),
            lo,
            hi,
        });
    }
    Ok(out)
}

/// Parses `METRIC>=X` or `METRIC<=X`.
pub fn parse_require(spec: &str) -> Result<Require, SpecError> {
    let (metric, sense, bound) = if let Some((m, b)) = spec.split_once(">=") {
        (m, Sense::AtLeast, b)
    } else if let Some((m, b)) = spec.split_once("<=") {
        (m, Sense::AtMost, b)
    } else {
        return Err(SpecError::RequireShape(spec.to_string()));
    };
    let metric = metric.trim();
    if !METRICS.contains(&metric) {
        return Err(SpecError::UnknownMetric {
            spec: spec.to_string(),
            metric: metric.to_string(),
            known: METRICS.join(", "),
        });
    }
    Ok(Require {
        metric: metric.to_string(),
        sense,
        bound: number(bound, "bound", spec)?,
    })
}

/// `x` rounded to 6 significant digits, in the shortest form that reads back to it.
pub fn format_value(x: f64) -> String {
    let rounded: f64 = format!("{x:.5e}").parse().unwrap_or(x);
    let s = rounded.to_string();
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_vary_and_rejects_bad_boxes() {
        let v = parse_vary(&["a.b=0.5:2".into(), "c.d=-10:10".into()]).unwrap();
        assert_eq!(
            v[1],
            Vary {
                key: "c.d".into(),
                lo: -10.0,
                hi: 10.0
            }
        );
        assert!(parse_vary(&["a.b=2:1".into()]).is_err());
        assert!(parse_vary(&["a.b=1:1".into()]).is_err());
        assert!(parse_vary(&["a.b=1".into()]).is_err());
        assert!(parse_vary(&["a.b=x:1".into()]).is_err());
        assert!(parse_vary(&["a.b=0:1".into(), "a.b=0:2".into()]).is_err());
        assert_eq!(parse_vary(&TABLE3_VARY.map(String::from)).unwrap().len(), 6);
    }

    #[test]
    fn parses_require() {
        let r = parse_require("mean_fz_n>=0.5").unwrap();
        assert_eq!((r.sense, r.bound), (Sense::AtLeast, 0.5));
        assert_eq!(r.violation(0.2), 0.5 - 0.2);
        assert_eq!(r.violation(0.7), 0.0);
        let r = parse_require("p_flap_w<=3").unwrap();
        assert_eq!(r.violation(4.0), 1.0);
        assert!(parse_require("lift>=1").is_err());
        assert!(parse_require("mean_fz_n=1").is_err());
    }

    #[test]
    fn formats_to_six_digits() {
        assert_eq!(format_value(0.123456789), "0.123457");
        assert_eq!(format_value(35.0), "35");
        assert_eq!(format_value(-0.0), "0");
        assert_eq!(format_value(1.0e-7), "0.0000001");
    }
}
