//! User commands that enter the lock-step at a step boundary.

/// A voltage command that was refused (the simulation goes on with the previous voltage).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("voltage command {value} V rejected: {rule}")]
pub struct VoltageRejected {
    /// The commanded value.
    pub value: f64,
    /// The rule it broke.
    pub rule: String,
}

/// Accepts a finite voltage with |V| ≤ `supply_limit_v`.
pub fn check_voltage(value: f64, supply_limit_v: f64) -> Result<f64, VoltageRejected> {
    if !value.is_finite() {
        return Err(VoltageRejected {
            value,
            rule: "must be finite".into(),
        });
    }
    if value.abs() > supply_limit_v {
        return Err(VoltageRejected {
            value,
            rule: format!("|V| must not exceed drive.supply_limit_v = {supply_limit_v} V"),
        });
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_non_finite_and_beyond_supply() {
        assert_eq!(check_voltage(6.0, 11.1), Ok(6.0));
        assert_eq!(check_voltage(-11.1, 11.1), Ok(-11.1));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 11.2, -20.0] {
            assert!(check_voltage(bad, 11.1).is_err(), "{bad}");
        }
    }
}
