//! Running until the cycle means are steady (the criterion of docs/model.md "Performance"), capped.

use ornithopter_aggregator::Aggregator;
use ornithopter_config::Config;
use ornithopter_msgs::{CycleMetrics, StepFrame};

use crate::engine::{Control, Engine, EngineError};

/// How a run to a steady cycle ended.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyOutcome {
    /// Every closed cycle.
    pub cycles: Vec<CycleMetrics>,
    /// The first steady cycle, or `None` if `sim.max_cycles` passed without one.
    pub steady: Option<CycleMetrics>,
}

/// Runs the embedded suite until a cycle is steady or `sim.max_cycles` cycles have closed.
///
/// `observer` sees every frame (return `Control::Stop` to abort).
pub fn run_to_steady(
    cfg: &Config,
    observer: &mut dyn FnMut(&StepFrame) -> Control,
) -> Result<SteadyOutcome, EngineError> {
    // Wall against a crank that never turns: max_cycles periods of the nominal frequency,
    // twice over.
    let limit_steps = (2.0 * cfg.sim.max_cycles as f64 / cfg.kinematics.frequency_hz * 1e9
        / cfg.step_ns() as f64)
        .ceil() as u64;
    let mut bounded = cfg.clone();
    bounded.sim.duration_s = (limit_steps as i64 * cfg.step_ns()) as f64 * 1e-9;
    let mut engine = Engine::new(&bounded)?;
    let mut agg = Aggregator::new(cfg);
    let mut frames = Vec::new();
    'run: loop {
        engine.exchange(&mut frames)?;
        if frames.is_empty() {
            break;
        }
        for frame in &frames {
            if observer(frame) == Control::Stop {
                break 'run;
            }
            if let Some(c) = agg.ingest(frame) {
                if c.steady {
                    return Ok(SteadyOutcome {
                        cycles: agg.cycles().to_vec(),
                        steady: Some(c),
                    });
                }
                if agg.cycles().len() >= cfg.sim.max_cycles as usize {
                    break 'run;
                }
            }
        }
    }
    Ok(SteadyOutcome {
        cycles: agg.cycles().to_vec(),
        steady: None,
    })
}
