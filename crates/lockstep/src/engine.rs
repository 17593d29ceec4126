//! The embedded engine: every node in one process, run exchange step by exchange step in the
//! lock-step order (`docs/coupling.md`).

use ornithopter_body::Body;
use ornithopter_config::{Config, ConfigError};
use ornithopter_motor::Drivetrain;
use ornithopter_msgs::{
    BodyState, HingeEffort, JointFlow, MotorState, NumericalError, Odometry, Side, StepFrame,
    WingOutput, Wrench,
};
use ornithopter_wing::Wing;

use crate::command::{check_voltage, VoltageRejected};
use crate::coupling::{respond_window, BodyPort, MechanismPort, PortState, Schedule, StateError};
use crate::symmetry;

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
    schedule: Schedule,
    /// Next exchange step n.
    exchange: u64,
    mechanisms: [MechanismPort; 2],
    wings: [Wing; 2],
    body: BodyPort,
    supply_limit_v: f64,
    pending_v: [Option<f64>; 2],
    /// (step, side, volts) of every applied command, for exact replay.
    applied: Vec<(u64, Side, f64)>,
    /// Whether the right side is the mirror image of the left (module `symmetry`): only the
    /// left mechanism and wing are advanced, the right's records are the left's reflected.
    mirrored: bool,
    scratch: Scratch,
}

/// Every node's state between two exchange steps (a checkpoint of the whole suite):
/// what [`Engine::save_state`] returns.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EngineState {
    /// Next exchange step n.
    pub exchange: u64,
    /// Left and right mechanisms.
    pub mechanisms: [PortState<ornithopter_motor::snapshot::DrivetrainState>; 2],
    /// Left and right wings.
    pub wings: [ornithopter_wing::snapshot::WingSnapshot; 2],
    /// The body.
    pub body: PortState<ornithopter_body::snapshot::BodySnapshot>,
    /// Voltage commands waiting for the next boundary, per side.
    pub pending_v: [Option<f64>; 2],
    /// (step, side, volts) of every applied command.
    pub applied: Vec<(u64, Side, f64)>,
}

/// Buffers of one exchange step, kept to avoid allocating per step.
#[derive(Debug, Clone, Default)]
struct Scratch {
    flows: [Vec<JointFlow>; 2],
    odometry: Vec<Odometry>,
    outputs: [Vec<WingOutput>; 2],
    efforts: [Vec<HingeEffort>; 2],
    wrenches: Vec<[Wrench; 2]>,
}

impl Engine {
    /// Builds every node from the checked config.
    pub fn new(cfg: &Config) -> Result<Self, EngineError> {
        let schedule = Schedule::of(cfg);
        let left = Drivetrain::new(Side::Left, cfg)?;
        let right = left.for_side(Side::Right);
        Ok(Self {
            schedule,
            exchange: 0,
            mechanisms: [
                MechanismPort::new(left, &schedule),
                MechanismPort::new(right, &schedule),
            ],
            wings: [Wing::new(Side::Left, cfg)?, Wing::new(Side::Right, cfg)?],
            body: BodyPort::new(Body::new(cfg)?, &schedule),
            supply_limit_v: cfg.drive.supply_limit_v,
            pending_v: [None; 2],
            applied: Vec::new(),
            mirrored: true,
            scratch: Scratch::default(),
        })
    }

    /// Whether the right side is computed as the mirror image of the left (symmetric flight,
    /// docs/coupling.md): true from the start while the body's motion and the commands stay
    /// symmetric; false for good from the first exchange step that is not.
    pub fn mirrored(&self) -> bool {
        self.mirrored
    }

    /// Computes both sides from now on (the right side's nodes take the left's state, which
    /// is theirs while the flight is symmetric). For the comparison with the mirrored run.
    pub fn stop_mirroring(&mut self) {
        if self.mirrored {
            self.mechanisms[1] = self.mechanisms[0].for_side(Side::Right);
            let wing = self.wings[0].save_state().mirrored();
            self.wings[1].restore_state(&wing);
            self.mirrored = false;
        }
    }

    /// The exchange schedule.
    pub fn schedule(&self) -> &Schedule {
        &self.schedule
    }

    /// Step index k of the next frame.
    pub fn step_index(&self) -> u64 {
        self.schedule.first_step(self.exchange)
    }

    /// Sim time of the next frame, ns.
    pub fn time_ns(&self) -> i64 {
        self.step_index() as i64 * self.schedule.h_ns
    }

    /// Whether every frame of the run has been computed.
    pub fn finished(&self) -> bool {
        self.schedule.len(self.exchange) == 0
    }

    /// Queues a voltage command for `side`; it is applied at the next exchange boundary.
    pub fn command_voltage(&mut self, side: Side, volts: f64) -> Result<(), VoltageRejected> {
        let v = check_voltage(volts, self.supply_limit_v)?;
        self.pending_v[side.index()] = Some(v);
        Ok(())
    }

    /// The commands applied so far: (step, side, volts).
    pub fn applied_commands(&self) -> &[(u64, Side, f64)] {
        &self.applied
    }

    /// Every node's state before the next exchange step.
    pub fn save_state(&self) -> EngineState {
        EngineState {
            exchange: self.exchange,
            mechanisms: [0, 1].map(|i| self.mechanisms[self.source(i)].save_state()),
            wings: [
                self.wings[0].save_state(),
                match self.mirrored {
                    true => self.wings[0].save_state().mirrored(),
                    false => self.wings[1].save_state(),
                },
            ],
            body: self.body.save_state(),
            pending_v: self.pending_v,
            applied: self.applied.clone(),
        }
    }

    /// Puts this engine (built from the run's config) back into `state`: the next exchange
    /// step is the one after the state's, and the run continues as it did from there.
    pub fn restore_state(&mut self, state: &EngineState) -> Result<(), StateError> {
        for i in 0..2 {
            self.mechanisms[i].restore_state(&state.mechanisms[i])?;
            self.wings[i].restore_state(&state.wings[i]);
        }
        self.body.restore_state(&state.body)?;
        self.exchange = state.exchange;
        self.pending_v = state.pending_v;
        self.applied = state.applied.clone();
        // Both sides as restored: a checkpoint does not say whether they are mirror images.
        self.mirrored = false;
        Ok(())
    }

    /// The side whose nodes hold side `i`'s state: the left while mirrored.
    fn source(&self, i: usize) -> usize {
        if self.mirrored {
            0
        } else {
            i
        }
    }

    /// Runs the next exchange step (`docs/coupling.md`), replacing `frames` with its frames,
    /// one per step in order; leaves `frames` empty once the run is complete.
    pub fn exchange(&mut self, frames: &mut Vec<StepFrame>) -> Result<(), NumericalError> {
        let result = self.exchange_into(frames);
        if result.is_err() {
            frames.clear();
        }
        result
    }

    /// [`Engine::exchange`], leaving `frames` as it was where it fails.
    fn exchange_into(&mut self, frames: &mut Vec<StepFrame>) -> Result<(), NumericalError> {
        let sch = self.schedule;
        let n = self.exchange;
        if sch.len(n) == 0 {
            frames.clear();
            return Ok(());
        }
        let k0 = sch.first_step(n);
        if self.mirrored && self.pending_v[0] != self.pending_v[1] {
            self.stop_mirroring();
        }
        for side in Side::BOTH {
            if let Some(v) = self.pending_v[side.index()].take() {
                self.mechanisms[side.index()].set_voltage(v);
                self.applied.push((k0, side, v));
            }
        }
        // 1. Flow side predicts (the body first: whether its motion stays symmetric decides
        // which sides are computed; the predictions are independent of one another).
        self.scratch.odometry.clear();
        self.body.predict(&sch, n, &mut self.scratch.odometry)?;
        if self.mirrored && !self.scratch.odometry.iter().all(symmetry::symmetric) {
            self.stop_mirroring();
        }
        let sides = if self.mirrored { 1 } else { 2 };
        let sc = &mut self.scratch;
        for i in 0..sides {
            sc.flows[i].clear();
            self.mechanisms[i].predict(&sch, n, &mut sc.flows[i])?;
        }
        // 2. Wings answer every step.
        for i in 0..sides {
            sc.outputs[i].clear();
            respond_window(
                &mut self.wings[i],
                &sch,
                n,
                &sc.flows[i],
                &sc.odometry,
                &mut sc.outputs[i],
            )?;
            sc.efforts[i].clear();
            sc.efforts[i].extend(sc.outputs[i].iter().map(|o| o.hinge));
        }
        // While mirrored the right side's flows are the left's and its outputs the left's
        // reflected, made where they are used (no window of copies).
        let mirrored = self.mirrored;
        sc.wrenches.clear();
        sc.wrenches
            .extend(sc.outputs[0].iter().enumerate().map(|(j, l)| {
                let r = match mirrored {
                    true => l.wrench.mirrored(),
                    false => sc.outputs[1][j].wrench,
                };
                [l.wrench, r]
            }));
        // 3. Flow side completes.
        let [ml, mr] = &mut self.mechanisms;
        let left = ml.complete(&sch, n, &sc.efforts[0])?;
        let right = if self.mirrored {
            left
        } else {
            mr.complete(&sch, n, &sc.efforts[1])?
        };
        let body = self.body.complete(&sch, n, &sc.wrenches)?;
        let right_flows = &sc.flows[usize::from(!mirrored)];
        // Each frame is written in place, field by field (a frame is about 1.7 kB: building
        // it whole and moving it into the window cost two more copies per step).
        frames.resize(sch.len(n), StepFrame::default());
        for (j, frame) in frames.iter_mut().enumerate() {
            // While mirrored: the left wing's output, its wrench reflected below.
            let right_wing = &sc.outputs[usize::from(!mirrored)][j];
            fill(
                frame,
                (k0 + j as u64) as i64 * sch.h_ns,
                [&left[j], &right[j]],
                &body[j],
                [&sc.outputs[0][j], right_wing],
                [&sc.flows[0][j], &right_flows[j]],
                &sc.odometry[j],
            );
            if mirrored {
                frame.wings[1].wrench = sc.wrenches[j][1];
            }
        }
        self.exchange += 1;
        Ok(())
    }
}

/// The frame of one step from the records of every node.
pub fn assemble(
    stamp_ns: i64,
    mechanisms: [&(JointFlow, MotorState); 2],
    body: &(Odometry, BodyState),
    wings: [WingOutput; 2],
    seen_joints: [JointFlow; 2],
    seen_odometry: Odometry,
) -> StepFrame {
    let mut frame = StepFrame::default();
    fill(
        &mut frame,
        stamp_ns,
        mechanisms,
        body,
        [&wings[0], &wings[1]],
        [&seen_joints[0], &seen_joints[1]],
        &seen_odometry,
    );
    frame
}

/// [`assemble`] into an existing frame, every field overwritten.
#[inline]
fn fill(
    frame: &mut StepFrame,
    stamp_ns: i64,
    mechanisms: [&(JointFlow, MotorState); 2],
    body: &(Odometry, BodyState),
    wings: [&WingOutput; 2],
    seen_joints: [&JointFlow; 2],
    seen_odometry: &Odometry,
) {
    // Every field by name: a field added to the frame fails to compile here until it is set.
    let StepFrame {
        stamp_ns: f_stamp,
        joints: f_joints,
        motors: f_motors,
        odometry: f_odometry,
        body: f_body,
        wings: f_wings,
        voltage_v: f_voltage,
        seen_joints: f_seen_joints,
        seen_odometry: f_seen_odometry,
    } = frame;
    *f_stamp = stamp_ns;
    for i in 0..2 {
        f_joints[i] = mechanisms[i].0;
        f_motors[i] = mechanisms[i].1;
        f_voltage[i] = mechanisms[i].1.voltage_v;
        f_wings[i] = *wings[i];
        f_seen_joints[i] = *seen_joints[i];
    }
    *f_odometry = body.0;
    *f_body = body.1;
    *f_seen_odometry = *seen_odometry;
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
    let mut frames = Vec::new();
    let mut delivered = 0;
    let mut end_ns = 0;
    loop {
        engine.exchange(&mut frames)?;
        if frames.is_empty() {
            return Ok(RunSummary {
                frames: delivered,
                end_ns,
                stopped: false,
            });
        }
        for frame in &frames {
            delivered += 1;
            end_ns = frame.stamp_ns;
            if sink(frame) == Control::Stop {
                return Ok(RunSummary {
                    frames: delivered,
                    end_ns,
                    stopped: true,
                });
            }
        }
    }
}
