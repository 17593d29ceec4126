//! `sim.*`: the lock-step clock.

use serde::{Deserialize, Serialize};

use crate::{non_negative, positive, within, ConfigError};

/// Lock-step and run control.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimParams {
    /// Coupling step h, s. Default 0.125e-3: the largest step of the convergence study
    /// (`docs/convergence.md`) that keeps every cycle mean within 0.1 % of its h → 0 limit.
    pub step_s: f64,
    /// Simulated time of `ornithopter run`, s. Default 2.0 (12 cycles at 6 Hz).
    pub duration_s: f64,
    /// Pace: 0 = as fast as possible, 1 = real time, 0.5 = half speed. Default 0.
    pub realtime_factor: f64,
    /// A cycle is steady when every mean moved less than this, relative to the
    /// larger of its magnitude and the scale of its kind, since the previous cycle. Default 1e-3.
    pub steady_tolerance: f64,
    /// Cap on flapping cycles when running to a steady cycle (sweeps). Default 40.
    pub max_cycles: u32,
}

impl Default for SimParams {
    fn default() -> Self {
        Self {
            step_s: 0.125e-3,
            duration_s: 2.0,
            realtime_factor: 0.0,
            steady_tolerance: 1e-3,
            max_cycles: 40,
        }
    }
}

impl SimParams {
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        within("sim.step_s", self.step_s, 1e-6, 0.1)?;
        positive("sim.duration_s", self.duration_s)?;
        non_negative("sim.realtime_factor", self.realtime_factor)?;
        within("sim.steady_tolerance", self.steady_tolerance, 1e-9, 0.5)?;
        if self.max_cycles < 2 {
            return Err(ConfigError::invalid(
                "sim.max_cycles",
                self.max_cycles,
                "must be at least 2 (steadiness compares two cycles)",
            ));
        }
        Ok(())
    }

    /// The step in integer nanoseconds (rounded to the nearest ns).
    pub fn step_ns(&self) -> i64 {
        (self.step_s * 1e9).round() as i64
    }

    /// Index N of the last step of a run: t_N = N·h is the last step boundary not after
    /// `duration_s` (both rounded to integer nanoseconds first, so no float division decides).
    pub fn last_step_index(&self) -> u64 {
        let duration_ns = (self.duration_s * 1e9).round() as i64;
        (duration_ns / self.step_ns().max(1)).max(0) as u64
    }
}
