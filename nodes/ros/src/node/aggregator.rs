//! `/aggregator`: cycle detection, eq 67-70 and the power-flow audit on DDS.
//!
//! Exchange step n: wait for every window of n, ingest its frames in step order (the same
//! [`Aggregator`] the CLI runs), publish `/performance` when a cycle closes and
//! `/power_flow` at the telemetry rate.

use ornithopter_aggregator::{Aggregator, AggregatorState};
use ornithopter_config::Config;
use ornithopter_msgs::ros::msg::{PerformanceMetrics, PowerFlow};
use ornithopter_msgs::StepFrame;

use crate::checkpoint;
use crate::node::frames::FrameInputs;
use crate::node::motor::TELEMETRY_PERIOD_NS;
use crate::runtime::{telemetry_due, NodeError, Runtime, Stepper};
use crate::topics::{self, name};
use crate::transport::Out;

/// Nap of the observers (aggregator, recorder) before each wait: they are off the
/// critical path, and taking several steps per wake-up saves CPU for the physics nodes.
pub const OBSERVER_NAP: std::time::Duration = std::time::Duration::from_micros(500);

/// The aggregator node's state between calls.
pub struct AggregatorNode {
    agg: Aggregator,
    exchange: u64,
    inputs: FrameInputs,
    frames: Vec<StepFrame>,
    performance_tx: Out<PerformanceMetrics>,
    power_tx: Out<PowerFlow>,
    /// Cycles published on `/performance` (not rolled back: a replayed cycle is not
    /// published again).
    published: u32,
    /// The aggregator's state at step 0.
    initial: AggregatorState,
}

impl AggregatorNode {
    /// Builds the aggregator and its endpoints on `rt`.
    pub fn new(cfg: &Config, rt: &mut Runtime) -> Result<Self, NodeError> {
        let inputs = FrameInputs::new(rt)?;
        rt.batch_wakeups(OBSERVER_NAP);
        // Keeps no list of cycles: a node's memory must not grow with the run.
        let agg = Aggregator::streaming(cfg);
        Ok(Self {
            initial: agg.save_state(),
            published: 0,
            agg,
            exchange: 0,
            inputs,
            frames: Vec::new(),
            performance_tx: rt.dds.writer(&topics::performance(), name::PERFORMANCE)?,
            power_tx: rt.dds.writer(&topics::power_flow(), name::POWER_FLOW)?,
        })
    }

    fn ingest(&mut self, rt: &mut Runtime, k: u64, frame: &StepFrame) -> Result<(), NodeError> {
        let node = rt.name().to_string();
        if let Some(cycle) = self.agg.ingest(frame).filter(|c| c.cycle >= self.published) {
            self.published = cycle.cycle + 1;
            tracing::info!(
                node,
                cycle = cycle.cycle,
                "cycle {}: f = {:.3} Hz, Fx = {:.4} N, Fz = {:.4} N, P_flap = {:.3} W",
                cycle.cycle,
                cycle.frequency_hz,
                cycle.mean_fx_n,
                cycle.mean_fz_n,
                cycle.p_flap_w
            );
            let msg = PerformanceMetrics::from_bond(frame.stamp_ns, &cycle);
            rt.publish(&self.performance_tx, msg)?;
        }
        if telemetry_due(k, rt.h_ns, TELEMETRY_PERIOD_NS) {
            let flow = PowerFlow::from(*self.agg.power_flow());
            self.power_tx.publish_lossy(&node, flow)?;
        }
        Ok(())
    }
}

impl Stepper for AggregatorNode {
    fn try_step(&mut self, rt: &mut Runtime) -> Result<bool, NodeError> {
        let n = self.exchange;
        let sch = rt.schedule;
        if sch.len(n) == 0 {
            return Ok(false);
        }
        let mut frames = std::mem::take(&mut self.frames);
        let ready = self.inputs.frames(rt, n, &mut frames);
        let result = match ready {
            Ok(true) => {
                let k0 = sch.first_step(n);
                let mut out = Ok(());
                for (j, frame) in frames.iter().enumerate() {
                    out = self.ingest(rt, k0 + j as u64, frame);
                    if out.is_err() {
                        break;
                    }
                }
                out.and_then(|()| rt.complete(k0 + frames.len() as u64 - 1))
                    .map(|()| true)
            }
            other => other,
        };
        self.frames = frames;
        if matches!(result, Ok(true)) {
            self.exchange += 1;
        }
        result
    }

    fn save(&self, rt: &Runtime) -> Result<Option<Vec<u8>>, NodeError> {
        Ok(Some(checkpoint::encode(rt.name(), &self.agg.save_state())?))
    }

    fn restore(
        &mut self,
        rt: &mut Runtime,
        saved: Option<&[u8]>,
        resume: u64,
    ) -> Result<(), NodeError> {
        let state = checkpoint::decode_or(rt.name(), saved, &self.initial)?;
        self.agg.restore_state(&state);
        self.exchange = rt.schedule.exchange_of(resume);
        self.inputs.restart_at(self.exchange);
        Ok(())
    }
}
