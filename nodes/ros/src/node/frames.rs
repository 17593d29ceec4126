//! Reassembles the [`StepFrame`]s of each exchange step from the window topics (the
//! aggregator's and the recorder's view of the suite): per side the mechanism's record and
//! the wing's effort window, and the body's record — five samples per exchange step.

use ornithopter_lockstep::assemble;
use ornithopter_msgs::ros::msg::BondWindow;
use ornithopter_msgs::window::{self, BodySample, EffortSample, Kind, MotorSample};
use ornithopter_msgs::{Side, StepFrame};

use crate::runtime::{malformed_window, Input, NodeError, Runtime};
use crate::topics::{self, name};

/// The readers of every window topic an observer needs.
pub struct FrameInputs {
    motors: [Input<BondWindow>; 2],
    efforts: [Input<BondWindow>; 2],
    body: Input<BondWindow>,
    motor_samples: [Vec<MotorSample>; 2],
    effort_samples: [Vec<EffortSample>; 2],
    body_samples: Vec<BodySample>,
}

impl FrameInputs {
    /// Subscribes to the window topics on `rt`.
    pub fn new(rt: &mut Runtime) -> Result<Self, NodeError> {
        let big_h = rt.schedule.exchange_ns();
        let dds = &mut rt.dds;
        let spec = topics::bond_window_reader();
        let mut input = |topic: &str| Input::new(dds, &spec, topic, big_h);
        Ok(Self {
            motors: [
                input(&name::motor_record(Side::Left))?,
                input(&name::motor_record(Side::Right))?,
            ],
            efforts: [
                input(&name::effort_window(Side::Left))?,
                input(&name::effort_window(Side::Right))?,
            ],
            body: input(name::BODY_RECORD)?,
            motor_samples: [Vec::new(), Vec::new()],
            effort_samples: [Vec::new(), Vec::new()],
            body_samples: Vec::new(),
        })
    }

    /// After a rollback: every input expects the windows of exchange step `n` next.
    pub fn restart_at(&mut self, n: u64) {
        for input in self.motors.iter_mut().chain(&mut self.efforts) {
            input.restart_at(n);
        }
        self.body.restart_at(n);
    }

    /// The frames of exchange step `n` once every window of it has arrived (replacing
    /// `frames`); `false` while one is missing.
    pub fn frames(
        &mut self,
        rt: &Runtime,
        n: u64,
        frames: &mut Vec<StepFrame>,
    ) -> Result<bool, NodeError> {
        for i in 0..2 {
            if !self.motors[i].ready(rt, n)? || !self.efforts[i].ready(rt, n)? {
                return Ok(false);
            }
        }
        if !self.body.ready(rt, n)? {
            return Ok(false);
        }
        let node = rt.name().to_string();
        let sch = rt.schedule;
        let h = sch.h_ns;
        for i in 0..2 {
            if let Some(m) = self.motors[i].take() {
                window::decode(&m, Kind::MotorRecord, h, &mut self.motor_samples[i])
                    .map_err(|e| malformed_window(&node, self.motors[i].topic(), e))?;
            }
            if let Some(m) = self.efforts[i].take() {
                window::decode(&m, Kind::Effort, h, &mut self.effort_samples[i])
                    .map_err(|e| malformed_window(&node, self.efforts[i].topic(), e))?;
            }
        }
        if let Some(m) = self.body.take() {
            window::decode(&m, Kind::BodyRecord, h, &mut self.body_samples)
                .map_err(|e| malformed_window(&node, self.body.topic(), e))?;
        }
        let len = sch.len(n);
        let lens = [
            self.motor_samples[0].len(),
            self.motor_samples[1].len(),
            self.effort_samples[0].len(),
            self.effort_samples[1].len(),
            self.body_samples.len(),
        ];
        if lens.iter().any(|&l| l != len) {
            return Err(NodeError::Malformed {
                node,
                topic: "window topics".into(),
                what: format!("windows of {lens:?} steps, {len} expected"),
            });
        }
        frames.clear();
        let k0 = sch.first_step(n);
        for j in 0..len {
            let (l, r) = (&self.effort_samples[0][j], &self.effort_samples[1][j]);
            frames.push(assemble(
                (k0 + j as u64) as i64 * h,
                [&self.motor_samples[0][j], &self.motor_samples[1][j]],
                &self.body_samples[j],
                [l.0, r.0],
                [l.1, r.1],
                l.2,
            ));
        }
        Ok(true)
    }
}
