//! The recorder participant of [`crate::run_suite`]: reassembles every step's frame from
//! the window topics and hands it to the caller's sink, in step order.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use ornithopter_lockstep::Control;
use ornithopter_msgs::StepFrame;

use crate::node::frames::FrameInputs;
use crate::runtime::{NodeError, Runtime, Stepper};

/// The recorder's state between calls.
pub struct Recorder<'a> {
    exchange: u64,
    inputs: FrameInputs,
    buffer: Vec<StepFrame>,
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
            exchange: 0,
            inputs: FrameInputs::new(rt)?,
            buffer: Vec::new(),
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
        let n = self.exchange;
        let sch = rt.schedule;
        if sch.len(n) == 0 || !self.inputs.frames(rt, n, &mut self.buffer)? {
            return Ok(false);
        }
        let h = sch.h_ns.max(1);
        for frame in &self.buffer {
            if self.stopped {
                break;
            }
            // Replayed after a rollback: handed over already (the same bits).
            if ((frame.stamp_ns / h) as u64) < self.frames {
                continue;
            }
            self.frames += 1;
            self.last_ns = frame.stamp_ns;
            if (self.sink)(frame) == Control::Stop {
                self.stopped = true;
                // The sim clock ends the run at its current grant.
                self.stop_flag.store(true, Ordering::Relaxed);
            }
        }
        rt.complete(sch.first_step(n) + self.buffer.len() as u64 - 1)?;
        self.exchange += 1;
        Ok(true)
    }

    fn keeps_state(&self) -> bool {
        false
    }

    fn save(&self, _rt: &Runtime) -> Result<Option<Vec<u8>>, NodeError> {
        Ok(None)
    }

    fn restore(
        &mut self,
        rt: &mut Runtime,
        _saved: Option<&[u8]>,
        resume: u64,
    ) -> Result<(), NodeError> {
        self.exchange = rt.schedule.exchange_of(resume);
        self.inputs.restart_at(self.exchange);
        Ok(())
    }
}
