//! The sweep grammar: `--param KEY --values A:B:STEP | v1,v2,...`, and the grid of points.
//!
//! Ranges are expanded in exact decimal arithmetic (integers scaled by a power of ten), so
//! `2:8:0.6` gives the strings `2`, `2.6`, ..., `8` and not `3.8000000000000003`: the value a
//! sweep row shows is the value its point ran with, character for character, and the same
//! string given to `ornithopter run --set KEY=VALUE` builds the same config.
//!
//! Pure: no I/O, std only (the integration tests include this file directly).

use std::fmt;

/// Points a sweep may have without `--force`: about 10 minutes on 2 cores at 0.3 s a point.
pub const SANE_POINTS: usize = 2000;

/// Values one axis may have even with `--force` (guards memory against a typo like `0:1:1e-9`).
pub const MAX_AXIS_VALUES: usize = 1_000_000;

/// Largest number of decimals a range may need (f64 holds about 15-17 significant digits).
const MAX_SCALE: u32 = 12;

/// Bad sweep input; the message says what and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GrammarError(pub String);

impl fmt::Display for GrammarError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for GrammarError {}

fn bad<T>(msg: impl Into<String>) -> Result<T, GrammarError> {
    Err(GrammarError(msg.into()))
}

/// One swept parameter: its dotted config key and its values, as strings for `--set`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Axis {
    /// Dotted config key, e.g. `kinematics.frequency_hz`.
    pub key: String,
    /// The values in sweep order, exactly as they are given to the config.
    pub values: Vec<String>,
}

impl Axis {
    /// The values as numbers, if every one is a number (`None` for e.g. `rigid,modal`).
    pub fn numeric(&self) -> Option<Vec<f64>> {
        self.values.iter().map(|v| v.parse::<f64>().ok()).collect()
    }
}

/// A decimal number `units / 10^scale`, exact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Decimal {
    units: i128,
    scale: u32,
}

impl Decimal {
    /// Parses `[-+]digits[.digits][e[-+]digits]`.
    fn parse(text: &str) -> Option<Decimal> {
        let t = text.trim();
        let (mantissa, exponent) = match t.find(['e', 'E']) {
            Some(i) => (&t[..i], t[i + 1..].parse::<i32>().ok()?),
            None => (t, 0),
        };
        let (negative, digits) = match mantissa.strip_prefix('-') {
            Some(rest) => (true, rest),
            None => (false, mantissa.strip_prefix('+').unwrap_or(mantissa)),
        };
        let (int_part, frac_part) = digits.split_once('.').unwrap_or((digits, ""));
        if int_part.is_empty() && frac_part.is_empty() {
            return None;
        }
        if !int_part
            .chars()
            .chain(frac_part.chars())
            .all(|c| c.is_ascii_digit())
        {
            return None;
        }
        let all: String = int_part.chars().chain(frac_part.chars()).collect();
        if all.len() > 30 {
            return None;
        }
        let mut units: i128 = all.parse().ok()?;
        let mut scale = frac_part.len() as i64 - exponent as i64;
        while scale < 0 {
            units = units.checked_mul(10)?;
            scale += 1;
        }
        if scale > MAX_SCALE as i64 || units.unsigned_abs() >= 10u128.pow(30) {
            return None;
        }
        if negative {
            units = -units;
        }
        Some(Decimal {
            units,
            scale: scale as u32,
        })
    }

    /// The same number with `scale` decimals (`scale` ≥ self.scale).
    fn units_at(self, scale: u32) -> Option<i128> {
        self.units
            .checked_mul(10i128.checked_pow(scale - self.scale)?)
    }
}

/// Writes `units / 10^scale` in plain decimal form without trailing zeros (`2.60` → `2.6`).
fn format_decimal(units: i128, scale: u32) -> String {
    let negative = units < 0;
    let digits = units.unsigned_abs().to_string();
    let scale = scale as usize;
    let (int_part, frac_part) = if digits.len() > scale {
        let (a, b) = digits.split_at(digits.len() - scale);
        (a.to_string(), b.to_string())
    } else {
        ("0".to_string(), format!("{digits:0>scale$}"))
    };
    let frac = frac_part.trim_end_matches('0');
    let body = if frac.is_empty() {
        int_part
    } else {
        format!("{int_part}.{frac}")
    };
    if negative && body.chars().any(|c| c != '0' && c != '.') {
        format!("-{body}")
    } else {
        body
    }
}

/// What `A:B:STEP` expands to: the values, and whether B itself is one of them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Expanded {
    /// The values.
    pub values: Vec<String>,
    /// False when (B − A) is not a multiple of STEP: the last value is below B.
    pub reaches_end: bool,
}

/// Parses one `--values` spec: a range `A:B:STEP` (A < B, 0 < STEP) or a list `v1,v2,...`.
pub fn parse_values(spec: &str) -> Result<Expanded, GrammarError> {
    let spec = spec.trim();
    if spec.is_empty() {
        return bad("empty value list: give A:B:STEP or v1,v2,...");
    }
    if spec.contains(':') {
        return parse_range(spec);
    }
    let mut values: Vec<String> = Vec::new();
    for item in spec.split(',') {
        let v = item.trim();
        if v.is_empty() {
            return bad(format!("empty value in the list `{spec}`"));
        }
        if values.iter().any(|seen| same_value(seen, v)) {
            return bad(format!("value `{v}` appears twice in `{spec}`"));
        }
        values.push(v.to_string());
    }
    Ok(Expanded {
        values,
        reaches_end: true,
    })
}

/// Two list items name the same value (numerically equal, or the same text).
fn same_value(a: &str, b: &str) -> bool {
    match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

fn parse_range(spec: &str) -> Result<Expanded, GrammarError> {
    let parts: Vec<&str> = spec.split(':').collect();
    let [a, b, step] = parts.as_slice() else {
        return bad(format!(
            "range `{spec}`: expected A:B:STEP (three numbers), got {} part(s)",
            parts.len()
        ));
    };
    let number = |name: &str, text: &str| {
        Decimal::parse(text).ok_or_else(|| {
            GrammarError(format!(
                "range `{spec}`: {name} `{text}` is not a decimal number (at most {MAX_SCALE} decimals)"
            ))
        })
    };
    let (a, b, step) = (number("A", a)?, number("B", b)?, number("STEP", step)?);
    let scale = a.scale.max(b.scale).max(step.scale);
    let overflow = || GrammarError(format!("range `{spec}`: numbers too large"));
    let (ua, ub, us) = (
        a.units_at(scale).ok_or_else(overflow)?,
        b.units_at(scale).ok_or_else(overflow)?,
        step.units_at(scale).ok_or_else(overflow)?,
    );
    if us == 0 {
        return bad(format!("range `{spec}`: the step is zero"));
    }
    if us < 0 {
        return bad(format!(
            "range `{spec}`: the step must be positive (write the range low:high:step)"
        ));
    }
    if ub < ua {
        return bad(format!(
            "range `{spec}` is reversed: A must be below B (write it low:high:step)"
        ));
    }
    if ub == ua {
        return bad(format!(
            "range `{spec}` is empty (A = B); give a single value as a list: `{}`",
            format_decimal(ua, scale)
        ));
    }
    if us > ub - ua {
        return bad(format!(
            "range `{spec}`: the step is larger than B − A, so the range is the single value A"
        ));
    }
    let intervals = (ub - ua) / us;
    let count = intervals + 1;
    if count > MAX_AXIS_VALUES as i128 {
        return bad(format!(
            "range `{spec}` has {count} values, more than the limit of {MAX_AXIS_VALUES} per parameter"
        ));
    }
    let values = (0..count)
        .map(|i| format_decimal(ua + i * us, scale))
        .collect();
    Ok(Expanded {
        values,
        reaches_end: ua + intervals * us == ub,
    })
}

/// Pairs `--param` keys with `--values` specs into axes, checking counts and repeats.
pub fn axes(params: &[String], specs: &[String]) -> Result<Vec<Axis>, GrammarError> {
    if params.is_empty() {
        return bad("no --param given");
    }
    if params.len() != specs.len() {
        return bad(format!(
            "{} --param but {} --values: give one --values after each --param",
            params.len(),
            specs.len()
        ));
    }
    let mut out: Vec<Axis> = Vec::with_capacity(params.len());
    for (key, spec) in params.iter().zip(specs) {
        let key = key.trim();
        if key.is_empty() || key.contains('=') {
            return bad(format!(
                "--param `{key}`: expected a dotted config key such as kinematics.frequency_hz"
            ));
        }
        if out.iter().any(|a| a.key == key) {
            return bad(format!("--param `{key}` given twice"));
        }
        let expanded = parse_values(spec).map_err(|e| GrammarError(format!("{key}: {e}")))?;
        out.push(Axis {
            key: key.to_string(),
            values: expanded.values,
        });
    }
    Ok(out)
}

/// Number of grid points of the axes, or an error above the sane limit unless `force`.
pub fn check_size(axes: &[Axis], force: bool) -> Result<usize, GrammarError> {
    let mut total: usize = 1;
    for a in axes {
        total = total
            .checked_mul(a.values.len())
            .ok_or_else(|| GrammarError("the grid has too many points to count".into()))?;
    }
    if total > SANE_POINTS && !force {
        return bad(format!(
            "the sweep has {total} points, more than {SANE_POINTS}; pass --force to run it anyway"
        ));
    }
    if total > MAX_AXIS_VALUES {
        return bad(format!(
            "the sweep has {total} points, more than the hard limit of {MAX_AXIS_VALUES}"
        ));
    }
    Ok(total)
}

/// The values of point `index` of the grid, one per axis (row-major: the last axis varies
/// fastest), as `(key, value)`.
pub fn point(axes: &[Axis], index: usize) -> Vec<(&str, &str)> {
    let mut out = vec![("", ""); axes.len()];
    let mut rest = index;
    for (slot, axis) in out.iter_mut().zip(axes).rev() {
        let n = axis.values.len();
        *slot = (axis.key.as_str(), axis.values[rest % n].as_str());
        rest /= n;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 10 values of 0.1 steps must come out as the decimals typed, never as binary sums.
    #[test]
    fn decimal_steps_stay_decimal() {
        let e = parse_values("0:1:0.1").unwrap();
        assert_eq!(e.values.len(), 11);
        assert_eq!(e.values[3], "0.3");
        assert_eq!(e.values[10], "1");
        assert!(e.reaches_end);
    }

    #[test]
    fn formats() {
        assert_eq!(format_decimal(-5, 1), "-0.5");
        assert_eq!(format_decimal(0, 3), "0");
        assert_eq!(format_decimal(1234, 2), "12.34");
        assert_eq!(format_decimal(7, 3), "0.007");
    }
}
