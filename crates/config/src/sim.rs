//! `sim.*`: the lock-step clock.

use serde::{Deserialize, Serialize};

use crate::check::{non_negative, positive, within};
use crate::error::ConfigError;

/// Lock-step and run control.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimParams {
    /// Coupling step h, s. Default 0.5e-3: with the stall crossings averaged over their step
    /// (`aero.stall_sampling: step_mean`, the default) the largest step of the convergence
    /// study (`docs/convergence.md`) that keeps every cycle mean of every measured case with
    /// the body held within 0.1 % of its h → 0 limit; with `point` the same needs 0.125e-3,
    /// with a free body 0.25e-3.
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
    /// Exchange step H, s: the nodes exchange their bonds every H = M·h and integrate at h in
    /// between (`docs/coupling.md`). 0 = automatic: the largest multiple of `step_s` not above
    /// [`AUTO_EXCHANGE_STEP_S`] (at least `step_s`). A value > 0 must be an integer multiple of
    /// `step_s` (in integer nanoseconds); `step_s` itself is the per-step exchange. Default 0.
    pub exchange_step_s: f64,
    /// How a node sees its partners between exchanges. Default `correct`.
    pub coupling: Coupling,
    /// Polynomial order (0, 1 or 2) of the extrapolation of the partners' efforts over an
    /// exchange step, from the samples at the ends of the previous exchange steps. Default 2.
    pub coupling_order: u8,
}

/// The automatic exchange step, s: with the default scheme (`correct`, order 2) the accuracy
/// study of `docs/coupling.md` keeps every cycle mean within 2e-4 of its cycle rms of the
/// per-step exchange at H = 2 ms (16 steps of 0.125 ms), five times inside the 1e-3 asked.
pub const AUTO_EXCHANGE_STEP_S: f64 = 2.0e-3;

/// Most steps in one exchange step (bounds the size of a bond sample).
pub const MAX_STEPS_PER_EXCHANGE: u64 = 256;

/// The co-simulation scheme across the bonds within an exchange step (`docs/coupling.md`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Coupling {
    /// The flow-side nodes (mechanisms, body) integrate the exchange step against the
    /// extrapolated efforts of the wings, and keep that result: explicit, first use of the
    /// efforts only for the next extrapolation. Not the per-step exchange even at M = 1 (the
    /// efforts of a step act from the next one on): a baseline for the study.
    Extrapolate,
    /// Predictor-corrector: the flow side predicts its flows with the extrapolated efforts,
    /// the wings answer with their efforts at those flows, and the flow side integrates the
    /// exchange step again with the efforts the wings computed. Exact (bit for bit the
    /// per-step exchange) wherever the flows do not depend on the efforts.
    Correct,
}

impl Default for SimParams {
    fn default() -> Self {
        Self {
            step_s: 0.5e-3,
            duration_s: 2.0,
            realtime_factor: 0.0,
            steady_tolerance: 1e-3,
            max_cycles: 40,
            exchange_step_s: 0.0,
            coupling: Coupling::Correct,
            coupling_order: 2,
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
        non_negative("sim.exchange_step_s", self.exchange_step_s)?;
        if self.exchange_step_s > 0.0 {
            let h = self.step_ns().max(1);
            let big_h = (self.exchange_step_s * 1e9).round() as i64;
            if big_h < h || big_h % h != 0 {
                return Err(ConfigError::invalid(
                    "sim.exchange_step_s",
                    self.exchange_step_s,
                    format!(
                        "must be an integer multiple of sim.step_s = {} s (or 0 = automatic)",
                        self.step_s
                    ),
                ));
            }
            if (big_h / h) as u64 > MAX_STEPS_PER_EXCHANGE {
                return Err(ConfigError::invalid(
                    "sim.exchange_step_s",
                    self.exchange_step_s,
                    format!(
                        "must be at most {MAX_STEPS_PER_EXCHANGE} steps of sim.step_s = {} s",
                        self.step_s
                    ),
                ));
            }
        }
        if self.coupling_order > 2 {
            return Err(ConfigError::invalid(
                "sim.coupling_order",
                self.coupling_order,
                "must be 0, 1 or 2",
            ));
        }
        Ok(())
    }

    /// Steps per exchange M ≥ 1: H = M·h (`exchange_step_s`, or automatic when 0).
    pub fn steps_per_exchange(&self) -> u64 {
        let h = self.step_ns().max(1);
        let big_h = if self.exchange_step_s > 0.0 {
            (self.exchange_step_s * 1e9).round() as i64
        } else {
            (AUTO_EXCHANGE_STEP_S * 1e9).round() as i64
        };
        ((big_h / h).max(1) as u64).min(MAX_STEPS_PER_EXCHANGE)
    }

    /// The exchange step H = M·h in integer nanoseconds.
    pub fn exchange_ns(&self) -> i64 {
        self.steps_per_exchange() as i64 * self.step_ns()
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
