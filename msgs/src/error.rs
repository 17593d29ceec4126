//! The error of a node whose state stopped being finite.

/// A numerical blow-up: a node's state became non-finite. Names the time, node and state.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("numerical blow-up at t = {time_s:.6} s in node {node}: state {state} = {value}")]
pub struct NumericalError {
    /// Sim time of the failed step, s.
    pub time_s: f64,
    /// Node name, e.g. `/left/motor`.
    pub node: String,
    /// State variable, e.g. `current_a`.
    pub state: String,
    /// Its value (non-finite or out of bounds).
    pub value: f64,
}

impl NumericalError {
    /// Checks every `(name, value)`; the first non-finite one becomes the error.
    pub fn check<'a>(
        time_ns: i64,
        node: &str,
        states: impl IntoIterator<Item = (&'a str, f64)>,
    ) -> Result<(), NumericalError> {
        for (name, value) in states {
            if !value.is_finite() {
                return Err(NumericalError {
                    time_s: time_ns as f64 * 1e-9,
                    node: node.to_string(),
                    state: name.to_string(),
                    value,
                });
            }
        }
        Ok(())
    }
}
