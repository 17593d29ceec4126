//! One sweep point: the config it runs with and its run to a steady cycle.

use ornithopter_config::Config;
use ornithopter_lockstep::{run_to_steady, Control, EngineError};
use ornithopter_msgs::CycleMetrics;

/// How a point ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// A steady cycle was reached; its metrics are the row's.
    Ok,
    /// Blow-up, unbuildable nodes, or no steady cycle within the cap.
    Failed,
}

impl Status {
    /// The word in the `status` column.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Failed => "failed",
        }
    }
}

/// The outcome of one point.
#[derive(Debug, Clone, PartialEq)]
pub struct PointResult {
    /// Ok or failed.
    pub status: Status,
    /// Why it failed (empty when ok).
    pub reason: String,
    /// The steady cycle (ok), or the last closed cycle of a failed run (for information).
    pub metrics: Option<CycleMetrics>,
}

/// Runs the point to its first steady cycle (capped at `sim.max_cycles`).
pub fn run_point(cfg: &Config) -> PointResult {
    match run_to_steady(cfg, &mut |_| Control::Continue) {
        Ok(outcome) => match outcome.steady {
            Some(c) => PointResult {
                status: Status::Ok,
                reason: String::new(),
                metrics: Some(c),
            },
            None => {
                let last = outcome.cycles.last().copied();
                let n = outcome.cycles.len();
                let moved = match (n >= 2).then(|| (&outcome.cycles[n - 2], &outcome.cycles[n - 1]))
                {
                    Some((a, b)) => format!(
                        "; last cycle moved mean Fx by {:.2e} N, P_flap by {:.2e} W",
                        b.mean_fx_n - a.mean_fx_n,
                        b.p_flap_w - a.p_flap_w
                    ),
                    None => String::new(),
                };
                let reason = match &last {
                    Some(_) => format!(
                        "no steady cycle within {} cycles ({n} closed; sim.steady_tolerance = {}{moved})",
                        cfg.sim.max_cycles, cfg.sim.steady_tolerance
                    ),
                    None => {
                        "no complete flapping cycle (the crank did not turn through 2π)".to_string()
                    }
                };
                PointResult {
                    status: Status::Failed,
                    reason,
                    metrics: last,
                }
            }
        },
        Err(EngineError::Numerical(e)) => PointResult {
            status: Status::Failed,
            reason: format!("numerical blow-up: {e}"),
            metrics: None,
        },
        Err(EngineError::Config(e)) => PointResult {
            status: Status::Failed,
            reason: format!("cannot build the nodes: {e}"),
            metrics: None,
        },
    }
}
