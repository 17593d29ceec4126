//! The embedded engine: every node in one process, stepped in the lock-step order.

use ornithopter_body::Body;
use ornithopter_config::{Config, ConfigError};
use ornithopter_motor::Drivetrain;
use ornithopter_msgs::{NumericalError, Side, StepFrame, WingOutput};
use ornithopter_wing::Wing;

use crate::command::{check_voltage, VoltageRejected};

/// Why a run stopped early.
#[derive(Debug, thiserror::Error)]
pub enum EngineError {
    /// The config cannot build the nodes (e.g. an unreachable linkage).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A node's state became non-finite.
    #[error(transparent)]
    Numerical(#[from] NumericalError),
}

/// What an observer wants after a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Go on.
    Continue,
    /// Stop after this frame.
    Stop,
}

/// Every node of the suite, owned by one process.
#[derive(Debug, Clone)]
pub struct Engine {
    h_ns: i64,
    step: u64,
    drivetrains: [Drivetrain; 2],
    wings: [Wing; 2],
    body: Body,
    supply_limit_v: f64,
    voltage_v: [f64; 2],
    pending_v: [Option<f64>; 2],
    /// (step, side, volts) of every applied command, for exact replay.
    applied: Vec<(u64, Side, f64)>,
}

impl Engine {
    /// Builds every node from the checked config.
    pub fn new(cfg: &Config) -> Result<Self, EngineError> {
        Ok(Self {
            h_ns: cfg.step_ns(),
            step: 0,
            drivetrains: [
                Drivetrain::new(Side::Left, cfg)?,
                Drivetrain::new(Side::Right, cfg)?,
            ],
            wings: [Wing::new(Side::Left, cfg)?, Wing::new(Side::Right, cfg)?],
            body: Body::new(cfg)?,
            supply_limit_v: cfg.drive.supply_limit_v,
            voltage_v: [cfg.drive.voltage_v; 2],
            pending_v: [None; 2],
            applied: Vec::new(),
        })
    }

    /// Step index k of the next frame.
    pub fn step_index(&self) -> u64 {
        self.step
    }

    /// Sim time of the next frame, ns.
    pub fn time_ns(&self) -> i64 {
        self.step as i64 * self.h_ns
    }

    /// Queues a voltage command for `side`; it is applied at the next step boundary.
    pub fn command_voltage(&mut self, side: Side, volts: f64) -> Result<(), VoltageRejected> {
        let v = check_voltage(volts, self.supply_limit_v)?;
        self.pending_v[side.index()] = Some(v);
        Ok(())
    }

    /// The commands applied so far: (step, side, volts).
    pub fn applied_commands(&self) -> &[(u64, Side, f64)] {
        &self.applied
    }

    /// Publishes the flows and efforts of the current step t_k (steps 1-3 of the lock-step).
    pub fn frame(&mut self) -> StepFrame {
        for side in Side::BOTH {
            if let Some(v) = self.pending_v[side.index()].take() {
                self.drivetrains[side.index()].set_voltage(v);
                self.voltage_v[side.index()] = v;
                self.applied.push((self.step, side, v));
            }
        }
        let joints = [self.drivetrains[0].flow(), self.drivetrains[1].flow()];
        let motors = [self.drivetrains[0].state(), self.drivetrains[1].state()];
        let odometry = self.body.odometry();
        let body = self.body.state();
        let wings: [WingOutput; 2] = [
            self.wings[0].respond(&joints[0], &odometry),
            self.wings[1].respond(&joints[1], &odometry),
        ];
        StepFrame {
            stamp_ns: self.time_ns(),
            joints,
            motors,
            odometry,
            body,
            wings,
            voltage_v: [motors[0].voltage_v, motors[1].voltage_v],
        }
    }

    /// Advances every node from t_k to t_k+1 with the inputs of `frame` (step 4).
    pub fn advance(&mut self, frame: &StepFrame) -> Result<(), NumericalError> {
        for i in 0..2 {
            self.drivetrains[i].advance(&frame.wings[i].hinge, self.h_ns)?;
            self.wings[i].advance(self.h_ns)?;
        }
        self.body
            .advance(&[frame.wings[0].wrench, frame.wings[1].wrench], self.h_ns)?;
        self.step += 1;
        Ok(())
    }
}

/// Outcome of a completed embedded run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Frames delivered (steps 0..=N).
    pub frames: u64,
    /// Sim time of the last frame, ns.
    pub end_ns: i64,
    /// Whether an observer stopped the run early.
    pub stopped: bool,
}

/// Runs the suite embedded for `cfg.sim.duration_s`, giving every frame to `sink` in order.
///
/// Frames are delivered for k = 0..=N with N = ⌊duration / h⌋ in integer nanoseconds, so
/// the last frame is the last step boundary not after the end time (at the end time when h
/// divides it, closing a cycle that ends there).
pub fn run_embedded(
    cfg: &Config,
    sink: &mut dyn FnMut(&StepFrame) -> Control,
) -> Result<RunSummary, EngineError> {
    let mut engine = Engine::new(cfg)?;
    let n = cfg.sim.last_step_index();
    let mut frames = 0;
    loop {
        let frame = engine.frame();
        frames += 1;
        let control = sink(&frame);
        if control == Control::Stop {
            return Ok(RunSummary {
                frames,
                end_ns: frame.stamp_ns,
                stopped: true,
            });
        }
        if engine.step_index() >= n {
            return Ok(RunSummary {
                frames,
                end_ns: frame.stamp_ns,
                stopped: false,
            });
        }
        engine.advance(&frame)?;
    }
}
