//! The recorder participant of [`crate::run_suite`]: reassembles every step's frame from
//! the topics and hands it to the caller's sink, in step order.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use ornithopter_lockstep::Control;
use ornithopter_msgs::StepFrame;

use crate::node::frames::FrameInputs;
use crate::runtime::{NodeError, Runtime, Stepper};

/// The recorder's state between calls.
pub struct Recorder<'a> {
    step: u64,
    inputs: FrameInputs,
    sink: &'a mut dyn FnMut(&StepFrame) -> Control,
    /// Frames handed to the sink.
    pub frames: u64,
    /// Stamp of the last frame handed over, ns.
    pub last_ns: i64,
    /// The sink asked to stop (later frames are consumed, not handed over).
    pub stopped: bool,
    stop_flag: Arc<AtomicBool>,
}

impl<'a> Recorder<'a> {
    /// Subscribes to every per-step topic on `rt`.
    pub fn new(
        rt: &mut Runtime,
        sink: &'a mut dyn FnMut(&StepFrame) -> Control,
        stop_flag: Arc<AtomicBool>,
    ) -> Result<Self, NodeError> {
        rt.batch_wakeups(crate::node::aggregator::OBSERVER_NAP);
        Ok(Self {
            step: 0,
            inputs: FrameInputs::new(rt)?,
            sink,
            frames: 0,
            last_ns: 0,
            stopped: false,
            stop_flag,
        })
    }
}

impl Stepper for Recorder<'_> {
    fn try_step(&mut self, rt: &mut Runtime) -> Result<bool, NodeError> {
        let k = self.step;
        let node = rt.name().to_string();
        let Some(frame) = self.inputs.frame(&node, k, rt.h_ns)? else {
            return Ok(false);
        };
        if !self.stopped {
            self.frames += 1;
            self.last_ns = frame.stamp_ns;
            if (self.sink)(&frame) == Control::Stop {
                self.stopped = true;
                // The sim clock ends the run at its current grant.
                self.stop_flag.store(true, Ordering::Relaxed);
            }
        }
        rt.complete(k)?;
        self.step += 1;
        Ok(true)
    }
}
