//! Range checks of single values, shared by the sections' `validate`.

use crate::error::ConfigError;

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(key: &str, value: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::invalid(key, value, "must be finite and > 0"))
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(key: &str, value: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ConfigError::invalid(key, value, "must be finite and >= 0"))
    }
}

/// Checks that `value` is finite and within `[lo, hi]`.
pub(crate) fn within(key: &str, value: f64, lo: f64, hi: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            key,
            value,
            format!("must be finite and within [{lo}, {hi}]"),
        ))
    }
}
