//! What every lock-step participant shares: the grant, acknowledgements and heartbeats,
//! the end-of-run signals, and stamped inputs checked for gaps.

use std::cell::RefCell;
use std::collections::BTreeSet;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use ornithopter_msgs::ros::msg::{BondWindow, StepDone, StepGrant};
use ornithopter_msgs::ros::std_msgs::Header;
use ornithopter_msgs::NumericalError;
use ros2_interfaces_jazzy::std_msgs::msg::String as RosString;
use serde::de::DeserializeOwned;

use ornithopter_lockstep::Schedule;

use crate::checkpoint::{self, CheckpointError, CheckpointStore};
use crate::protocol::{split_run, LockstepParams, ProtocolError, StampSequence, NO_EPOCH, NO_STEP};
use crate::topics::{self, name, TopicSpec};
use crate::transport::{DdsNode, In, Out, TransportError};

/// Why a node stopped other than by the end of the run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NodeError {
    /// The config cannot build the node's physics.
    #[error(transparent)]
    Config(#[from] ornithopter_config::ConfigError),
    /// DDS failed.
    #[error(transparent)]
    Transport(#[from] TransportError),
    /// An input broke the step sequence.
    #[error(transparent)]
    Protocol(#[from] ProtocolError),
    /// The node's state became non-finite.
    #[error(transparent)]
    Numerical(#[from] NumericalError),
    /// A sample that cannot be a bond (e.g. a JointState with too few joints).
    #[error("{node}: malformed sample on {topic}: {what}")]
    Malformed {
        /// Node name.
        node: String,
        /// Topic.
        topic: String,
        /// What is wrong.
        what: String,
    },
    /// The sim clock went silent.
    #[error("{node}: sim clock lost (no grant for {silent_s:.1} s)")]
    ClockLost {
        /// Node name.
        node: String,
        /// Silence, s.
        silent_s: f64,
    },
    /// The sim clock ended the run with a failure (its status text).
    #[error("{node}: run failed: {status}")]
    RunFailed {
        /// Node name.
        node: String,
        /// `/sim/status`.
        status: String,
    },
    /// Another thread of the in-process suite failed.
    #[error("{node}: aborted")]
    Aborted {
        /// Node name.
        node: String,
    },
    /// The process received a stop signal ([`crate::stop_signal`]); its checkpoints are
    /// kept, so that it can be started again into the same run.
    #[error("{node}: stopped by {}", crate::stop_signal::name(*signal))]
    Stopped {
        /// Node name.
        node: String,
        /// The signal number.
        signal: i32,
    },
    /// A checkpoint could not be written or read back.
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
    /// A checkpoint does not fit the node.
    #[error("{node}: {error}")]
    State {
        /// Node name.
        node: String,
        /// What does not fit.
        error: ornithopter_lockstep::StateError,
    },
}

/// A bond window that does not fit its topic, as a node error.
pub fn malformed_window(
    node: &str,
    topic: &str,
    e: ornithopter_msgs::window::WindowError,
) -> NodeError {
    NodeError::Malformed {
        node: node.to_string(),
        topic: topic.to_string(),
        what: e.to_string(),
    }
}

/// A message with a step stamp.
pub trait Stamped {
    /// `header.stamp` in integer ns.
    fn stamp_ns(&self) -> i64;
    /// The run and rollback epoch of its sender, for messages that carry them.
    fn run_epoch(&self) -> Option<(u64, u32)> {
        None
    }
}

macro_rules! stamped_std {
    ($($ty:ty),*) => {$(
        impl Stamped for $ty {
            fn stamp_ns(&self) -> i64 {
                crate::convert::time_ns(&self.header.stamp)
            }
        }
    )*};
}
stamped_std!(
    ros2_interfaces_jazzy::sensor_msgs::msg::JointState,
    ros2_interfaces_jazzy::geometry_msgs::msg::WrenchStamped,
    ros2_interfaces_jazzy::nav_msgs::msg::Odometry
);

macro_rules! stamped_own {
    ($($ty:ty),*) => {$(
        impl Stamped for $ty {
            fn stamp_ns(&self) -> i64 {
                self.header.stamp_ns()
            }
        }
    )*};
}
stamped_own!(
    ornithopter_msgs::ros::msg::MotorState,
    ornithopter_msgs::ros::msg::WingState,
    ornithopter_msgs::ros::msg::BodyState
);

impl Stamped for BondWindow {
    fn stamp_ns(&self) -> i64 {
        self.header.stamp_ns()
    }
    fn run_epoch(&self) -> Option<(u64, u32)> {
        Some((self.run_id, self.epoch))
    }
}

/// A lock-step input: a reader whose samples must be steps 0, 1, 2, … in order (from the
/// epoch's first exchange step on, after a rollback). Samples of another run are ignored
/// (the runtime names that run once in the log); samples of an earlier epoch are dropped
/// unread: they were sent before the rollback.
pub struct Input<M> {
    reader: In<M>,
    seq: StampSequence,
    pending: Option<M>,
}

impl<M: DeserializeOwned + Stamped + 'static> Input<M> {
    /// Subscribes to `topic` (lock-step QoS) on `node`.
    pub fn new(
        node: &mut DdsNode,
        spec: &TopicSpec,
        topic: &str,
        h_ns: i64,
    ) -> Result<Self, TransportError> {
        let reader = node.reader::<M>(spec, topic)?;
        let seq = StampSequence::new(reader.topic(), h_ns);
        Ok(Self {
            reader,
            seq,
            pending: None,
        })
    }

    /// The sample of step `k` if it has arrived. Takes samples from DDS until one of this
    /// run and epoch is pending; any other step than the next in sequence is an error.
    pub fn peek(&mut self, rt: &Runtime, k: u64) -> Result<Option<&M>, NodeError> {
        while self.pending.is_none() {
            let Some(m) = self.reader.take(rt.name())? else {
                break;
            };
            if let Some((run, epoch)) = m.run_epoch() {
                if !rt.is_own_run(run) {
                    tracing::trace!(
                        node = rt.name(),
                        topic = self.seq.topic(),
                        "foreign sample {}",
                        m.stamp_ns()
                    );
                    continue;
                }
                tracing::trace!(
                    node = rt.name(),
                    topic = self.seq.topic(),
                    "own sample {} epoch {epoch}",
                    m.stamp_ns()
                );
                match rt.epoch() {
                    Some(mine) if epoch < mine => continue,
                    Some(mine) if epoch == mine => {}
                    _ => {
                        return Err(ProtocolError::Epoch {
                            topic: self.seq.topic().to_string(),
                            got: epoch,
                            mine: rt.epoch().unwrap_or(NO_EPOCH),
                        }
                        .into())
                    }
                }
            }
            let step = self.seq.accept(m.stamp_ns())?;
            self.pending = Some(m);
            debug_assert_eq!(step + 1, self.seq.expected());
        }
        match &self.pending {
            Some(_) if self.seq.expected() != k + 1 => Err(ProtocolError::OutOfOrder {
                topic: self.seq.topic().to_string(),
                expected: k,
                got: self.seq.expected() - 1,
            }
            .into()),
            p => Ok(p.as_ref()),
        }
    }

    /// Whether the sample of step `k` is here.
    pub fn ready(&mut self, rt: &Runtime, k: u64) -> Result<bool, NodeError> {
        Ok(self.peek(rt, k)?.is_some())
    }

    /// Removes the pending sample (after [`Input::ready`] said it is there).
    pub fn take(&mut self) -> Option<M> {
        self.pending.take()
    }

    /// After a rollback: the next sample must be that of step `k`; a pending one is dropped.
    pub fn restart_at(&mut self, k: u64) {
        self.pending = None;
        self.seq.restart_at(k);
    }

    /// Topic name.
    pub fn topic(&self) -> &str {
        self.seq.topic()
    }
}

/// How a participant's run ended well.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exit {
    /// The sim clock reported the run finished.
    Finished,
}

/// The lock-step side of a participant: grant, acknowledgements, heartbeats, end signals.
pub struct Runtime {
    name: String,
    params: LockstepParams,
    /// Integration step, ns.
    pub h_ns: i64,
    /// The exchange schedule of the run.
    pub schedule: Schedule,
    grant_rx: In<StepGrant>,
    status_rx: In<RosString>,
    done_tx: Out<StepDone>,
    fault_tx: Out<RosString>,
    granted: Option<u64>,
    heard_clock: Option<Instant>,
    started: Instant,
    last_heartbeat: Option<Instant>,
    completed: Option<u64>,
    acked: Option<u64>,
    abort: Option<Arc<AtomicBool>>,
    finished: bool,
    /// Last [`Runtime::service`], for [`Runtime::service_due`].
    last_service: Instant,
    /// Observers: nap this long before waiting, so one wake-up serves several samples.
    batch: Option<Duration>,
    /// The run (`None` until the first grant names it, when none was given).
    run_id: Option<u64>,
    /// This process (a restarted participant has a new one).
    incarnation: u64,
    /// Epoch joined (`None` before the first).
    epoch: Option<u32>,
    /// A newer epoch the clock asked to join: (epoch, first step).
    rollback: Option<(u32, u64)>,
    /// Checkpoint interval, steps (from the grant; 0 = none).
    checkpoint_every: u64,
    /// Latest checkpoint every participant has (from the grant).
    common: Option<u64>,
    /// Latest checkpoint of this participant in the epoch.
    checkpointed: Option<u64>,
    /// A checkpoint is due after step k (set by [`Runtime::complete`]).
    checkpoint_due: Option<u64>,
    /// Checkpoints written and their cost (count, total µs, bytes of the last).
    pub checkpoint_stats: (u64, u128, usize),
    store: Option<CheckpointStore>,
    /// Runs heard on the domain besides ours (each named once in the log).
    foreign: RefCell<BTreeSet<u64>>,
    /// The DDS node (last: dropped after the endpoints above).
    pub dds: DdsNode,
}

impl Runtime {
    /// Sets up the lock-step endpoints on `dds` for `schedule`; `params` count exchange
    /// steps (window, acknowledgement interval).
    pub fn new(
        mut dds: DdsNode,
        params: LockstepParams,
        schedule: Schedule,
        abort: Option<Arc<AtomicBool>>,
        run_id: Option<u64>,
    ) -> Result<Self, TransportError> {
        let params = params.in_steps(schedule.m);
        let h_ns = schedule.h_ns;
        let grant_rx = dds.reader(&topics::grant(), name::GRANT)?;
        let status_rx = dds.reader(&topics::status(), name::STATUS)?;
        let done_tx = dds.writer(&topics::done(), name::DONE)?;
        let fault_tx = dds.writer(&topics::fault(), name::FAULT)?;
        Ok(Self {
            name: dds.fqn().to_string(),
            dds,
            params,
            h_ns,
            schedule,
            grant_rx,
            status_rx,
            done_tx,
            fault_tx,
            granted: None,
            heard_clock: None,
            started: Instant::now(),
            last_heartbeat: None,
            completed: None,
            acked: None,
            abort,
            finished: false,
            batch: None,
            last_service: Instant::now(),
            run_id,
            incarnation: checkpoint::fresh_id(),
            epoch: None,
            rollback: None,
            checkpoint_every: 0,
            common: None,
            checkpointed: None,
            checkpoint_due: None,
            checkpoint_stats: (0, 0, 0),
            store: None,
            foreign: RefCell::new(BTreeSet::new()),
        })
    }

    /// The run this participant belongs to (`None` until known).
    pub fn run_id(&self) -> Option<u64> {
        self.run_id
    }

    /// The epoch joined (`None` before the first).
    pub fn epoch(&self) -> Option<u32> {
        self.epoch
    }

    /// Whether `run` is this participant's run; names another run once in the log.
    pub fn is_own_run(&self, run: u64) -> bool {
        if self.run_id == Some(run) {
            return true;
        }
        if self.foreign.borrow_mut().insert(run) {
            tracing::warn!(
                node = self.name,
                "another suite (run {run:016x}) is on domain {}; its messages are ignored",
                self.dds.domain_id()
            );
        }
        false
    }

    /// Takes the grant's run as ours if none was given.
    fn adopt_run(&mut self, run: u64) -> bool {
        if self.run_id.is_none() {
            tracing::info!(node = self.name, "joining run {run:016x}");
            self.run_id = Some(run);
        }
        self.is_own_run(run)
    }

    fn store(&mut self) -> Result<&CheckpointStore, NodeError> {
        let store = match self.store.take() {
            Some(s) => s,
            None => CheckpointStore::open(
                &checkpoint::base_dir(),
                self.run_id.unwrap_or(0),
                &self.name,
            )?,
        };
        Ok(self.store.insert(store))
    }

    /// The participant's checkpoint files (opened on first use, in the run's directory).
    pub fn checkpoints(&mut self) -> Result<&CheckpointStore, NodeError> {
        self.store()
    }

    /// A rollback the clock asked for, if any: (epoch, first step).
    pub fn take_rollback(&mut self) -> Option<(u32, u64)> {
        self.rollback.take()
    }

    /// Whether a rollback is waiting.
    pub fn rollback_pending(&self) -> bool {
        self.rollback.is_some()
    }

    /// The step after which a checkpoint is due, once.
    pub fn take_checkpoint_due(&mut self) -> Option<u64> {
        self.checkpoint_due.take()
    }

    /// Saves `state` as this participant's checkpoint of step `k` (`None`: a participant
    /// with nothing to keep, e.g. a recorder, only acknowledges it), prunes the files the
    /// run no longer needs, and acknowledges the checkpoint with the next heartbeat.
    pub fn checkpoint(&mut self, k: u64, state: Option<&[u8]>) -> Result<(), NodeError> {
        if let Some(bytes) = state {
            let t0 = Instant::now();
            let common = self.common;
            let store = self.store()?;
            let written = store.write(k, bytes)?;
            if let Some(c) = common {
                store.remove_where(|s| s < c);
            }
            let us = t0.elapsed().as_micros();
            let (n, total, _) = self.checkpoint_stats;
            self.checkpoint_stats = (n + 1, total + us, written);
        }
        self.checkpointed = Some(k);
        Ok(())
    }

    /// Joins `epoch` starting at step `resume` once the stepper restored its state: nothing
    /// is granted yet, the checkpoints after `resume − 1` are dropped, and the clock hears
    /// the acknowledgement at once.
    pub fn join(&mut self, epoch: u32, resume: u64) -> Result<(), NodeError> {
        let before = resume.checked_sub(1);
        if self.store.is_some() || before.is_some() {
            self.store()?.remove_where(|s| before.is_none_or(|b| s > b));
        }
        self.epoch = Some(epoch);
        self.granted = before;
        self.completed = before;
        self.acked = None;
        self.checkpointed = before.filter(|_| self.checkpoint_every > 0);
        self.checkpoint_due = None;
        if epoch > 0 {
            tracing::info!(
                node = self.name,
                "rolled back: epoch {epoch} from step {resume}"
            );
        }
        self.send_done(before.unwrap_or(NO_STEP))
    }

    /// Removes this participant's checkpoint files (the run finished).
    pub fn discard_checkpoints(&mut self) {
        if let Some(s) = &self.store {
            s.remove_all();
        }
    }

    /// Fully qualified node name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Whether step `k` is granted.
    pub fn granted(&self, k: u64) -> bool {
        self.granted.is_some_and(|g| k <= g)
    }

    /// Lock-step parameters.
    pub fn params(&self) -> &LockstepParams {
        &self.params
    }

    /// Records that step `k` is complete; acknowledges it at the ack interval and at the
    /// grant; marks a checkpoint due when `k` ends a checkpoint interval (not the last step).
    pub fn complete(&mut self, k: u64) -> Result<(), NodeError> {
        self.completed = Some(k);
        let every = self.checkpoint_every;
        if every > 0 && (k + 1).is_multiple_of(every) && k < self.schedule.last_step {
            self.checkpoint_due = Some(k);
        }
        if self.params.acks(k) || self.granted == Some(k) {
            self.send_done(k)?;
        }
        Ok(())
    }

    fn send_done(&mut self, step: u64) -> Result<(), NodeError> {
        let msg = StepDone {
            header: Header::stamped(
                if step == NO_STEP {
                    0
                } else {
                    step as i64 * self.h_ns
                },
                "",
            ),
            node: self.name.clone(),
            step,
            run_id: self.run_id.unwrap_or(0),
            epoch: self.epoch.unwrap_or(NO_EPOCH),
            incarnation: self.incarnation,
            checkpoint: self.checkpointed.unwrap_or(NO_STEP),
        };
        self.done_tx.publish_lossy(&self.name, msg)?;
        self.last_heartbeat = Some(Instant::now());
        if step != NO_STEP {
            self.acked = Some(step);
        }
        Ok(())
    }

    /// Drains the grant and status, heartbeats when due, checks the clock's liveness and the
    /// abort flag. `Ok(Some(Exit))` when the run is over.
    pub fn service(&mut self) -> Result<Option<Exit>, NodeError> {
        self.last_service = Instant::now();
        self.dds.answer_requests();
        if self
            .abort
            .as_ref()
            .is_some_and(|a| a.load(Ordering::Relaxed))
        {
            return Err(NodeError::Aborted {
                node: self.name.clone(),
            });
        }
        if let Some(signal) = crate::stop_signal::received() {
            return Err(NodeError::Stopped {
                node: self.name.clone(),
                signal,
            });
        }
        let now = Instant::now();
        while let Some(g) = self.grant_rx.take(&self.name)? {
            if !self.adopt_run(g.run_id) {
                continue;
            }
            self.heard_clock = Some(now);
            self.checkpoint_every = g.checkpoint_every;
            let admission =
                g.step.wrapping_add(1) == g.resume_step && g.admitted.contains(&self.incarnation);
            match self.epoch {
                Some(e) if g.epoch == e => {
                    if g.step != NO_STEP {
                        self.granted = Some(self.granted.map_or(g.step, |old| old.max(g.step)));
                    }
                    if g.checkpoint_common != NO_STEP {
                        self.common = self.common.max(Some(g.checkpoint_common));
                    }
                }
                Some(e) if g.epoch < e => {}
                // A newer epoch (or the first): join it while the clock admits it.
                _ if admission => self.rollback = Some((g.epoch, g.resume_step)),
                _ => {}
            }
        }
        while let Some(s) = self.status_rx.take(&self.name)? {
            let (run, text) = split_run(&s.data);
            match (run, self.run_id) {
                (Some(r), Some(_)) if !self.is_own_run(r) => continue,
                (Some(_), None) => continue,
                _ => {}
            }
            self.heard_clock = Some(now);
            let s = RosString {
                data: text.to_string(),
            };
            if s.data.starts_with("finished") {
                self.finished = true;
            } else if s.data.starts_with("failed") {
                return Err(NodeError::RunFailed {
                    node: self.name.clone(),
                    status: s.data,
                });
            }
        }
        if self.finished {
            return Ok(Some(Exit::Finished));
        }
        // Acknowledge what was completed when the grant caught up with us.
        if let (Some(c), Some(g)) = (self.completed, self.granted) {
            if c >= g && self.acked != Some(c) {
                self.send_done(c)?;
            }
        }
        let due = self
            .last_heartbeat
            .is_none_or(|t| now.duration_since(t) >= self.params.heartbeat);
        if due {
            self.send_done(self.completed.unwrap_or(NO_STEP))?;
        }
        let (since, limit) = match self.heard_clock {
            Some(t) => (t, self.params.stall_timeout),
            None => (self.started, self.params.startup_timeout),
        };
        let silent = now.duration_since(since);
        if silent > limit + self.params.heartbeat * 2 {
            return Err(NodeError::ClockLost {
                node: self.name.clone(),
                silent_s: silent.as_secs_f64(),
            });
        }
        Ok(None)
    }

    /// Whether [`Runtime::service`] is due while the node is making progress (every
    /// millisecond: each look at an empty reader costs a system call, and while inputs keep
    /// coming the grant and status need no faster polling).
    pub fn service_due(&self) -> bool {
        self.last_service.elapsed() >= SERVICE_PERIOD
    }

    /// Tells the sim clock (and the log) this node failed, best effort.
    pub fn report_failure(&self, err: &NodeError) {
        let text = format!("{}: {err}", self.name);
        let data = match self.run_id {
            Some(r) => crate::protocol::tag_run(&text, r),
            None => text,
        };
        let _ = self.fault_tx.publish_lossy(&self.name, RosString { data });
    }

    /// Publishes a bond window stamped with this participant's run and epoch (see
    /// [`Runtime::publish`]).
    pub fn publish_window(
        &mut self,
        out: &Out<BondWindow>,
        mut m: BondWindow,
    ) -> Result<(), NodeError> {
        m.run_id = self.run_id.unwrap_or(0);
        m.epoch = self.epoch.unwrap_or(NO_EPOCH);
        self.publish(out, m)
    }

    /// Sleeps until data may be there or the heartbeat is due.
    pub fn wait(&mut self) {
        if let Some(nap) = self.batch {
            std::thread::sleep(nap);
        }
        let t = self.params.heartbeat.min(Duration::from_millis(50));
        self.dds.wait(t);
    }

    /// Makes this participant an observer that takes its samples in batches: before each
    /// wait it naps `nap`, so one wake-up of its thread serves the samples of several steps
    /// (it lags the physics by about that much, well inside the run-ahead window).
    pub fn batch_wakeups(&mut self, nap: Duration) {
        self.batch = Some(nap);
    }

    /// Publishes a lock-step sample, waiting while the reliable window is full (a reader
    /// lags), heartbeating meanwhile. After half the stall timeout it gives up with an error
    /// naming the topic, so the sim clock hears the reason before it would call the node lost.
    pub fn publish<M: serde::Serialize>(&mut self, out: &Out<M>, m: M) -> Result<(), NodeError> {
        let deadline = Instant::now() + self.params.stall_timeout / 2;
        let name = self.name.clone();
        let beat = self.params.heartbeat;
        let step = self.completed.unwrap_or(NO_STEP);
        let h_ns = self.h_ns;
        let (run_id, epoch) = (self.run_id.unwrap_or(0), self.epoch.unwrap_or(NO_EPOCH));
        let (incarnation, checkpoint) = (self.incarnation, self.checkpointed.unwrap_or(NO_STEP));
        let done_tx = &self.done_tx;
        let last = &mut self.last_heartbeat;
        out.publish_or_wait(&name, m, deadline, &mut || {
            if last.is_none_or(|t| t.elapsed() >= beat) {
                let stamp = if step == NO_STEP {
                    0
                } else {
                    step as i64 * h_ns
                };
                let msg = StepDone {
                    header: Header::stamped(stamp, ""),
                    node: name.clone(),
                    step,
                    run_id,
                    epoch,
                    incarnation,
                    checkpoint,
                };
                done_tx.publish_lossy(&name, msg)?;
                *last = Some(Instant::now());
            }
            Ok(())
        })?;
        Ok(())
    }
}

/// Period of [`Runtime::service`] while a node is making progress.
const SERVICE_PERIOD: Duration = Duration::from_millis(1);

/// A participant's per-step work, driven by [`drive`].
pub trait Stepper {
    /// Makes whatever progress the inputs at hand allow; returns whether it did any.
    fn try_step(&mut self, rt: &mut Runtime) -> Result<bool, NodeError>;
    /// Whether it has a state to checkpoint (false: a recorder, which only skips the frames
    /// it already handed over after a rollback).
    fn keeps_state(&self) -> bool {
        true
    }
    /// Its state between exchange steps, serialised ([`crate::checkpoint::encode`]);
    /// `None` for a participant with nothing to restore (a recorder).
    fn save(&self, rt: &Runtime) -> Result<Option<Vec<u8>>, NodeError>;
    /// Goes back to the start of step `resume` (an exchange boundary): to the state `saved`
    /// at step `resume − 1` (as [`Stepper::save`] gave it), or to its initial state when
    /// `saved` is `None` (`resume` = 0); its inputs then expect the windows from `resume`.
    fn restore(
        &mut self,
        rt: &mut Runtime,
        saved: Option<&[u8]>,
        resume: u64,
    ) -> Result<(), NodeError>;
}

/// Runs a participant until the run is over; on failure, reports it to the sim clock.
///
/// The participant acts only in an epoch it has joined: when the sim clock admits an
/// epoch (the start, or a rollback after a participant restarted), the stepper restores the
/// checkpoint of the step before the epoch's first (or its initial state) and the runtime
/// acknowledges; after every step that ends a checkpoint interval the stepper's state is
/// saved.
pub fn drive(rt: &mut Runtime, node: &mut dyn Stepper) -> Result<Exit, NodeError> {
    let result = (|| loop {
        if let Some(exit) = rt.service()? {
            return Ok(exit);
        }
        if let Some((epoch, resume)) = rt.take_rollback() {
            let saved = match resume.checked_sub(1) {
                Some(before) if node.keeps_state() => Some(rt.checkpoints()?.read(before)?),
                _ => None,
            };
            node.restore(rt, saved.as_deref(), resume)?;
            rt.join(epoch, resume)?;
            continue;
        }
        if rt.epoch.is_none() {
            rt.wait();
            continue;
        }
        let mut progressed = false;
        while node.try_step(rt)? {
            progressed = true;
            if let Some(k) = rt.take_checkpoint_due() {
                let state = node.save(rt)?;
                rt.checkpoint(k, state.as_deref())?;
            }
            if rt.service_due() {
                if rt.service()?.is_some() {
                    return Ok(Exit::Finished);
                }
                if rt.rollback_pending() {
                    break;
                }
            }
        }
        if !progressed {
            rt.wait();
        }
    })();
    // The run is over when it finished, the sim clock failed it or went silent, or the
    // in-process suite is torn down: the checkpoints are of no further use. After an error
    // of its own the participant may be restarted, and needs them.
    match &result {
        Ok(_) => rt.discard_checkpoints(),
        Err(e) => {
            if !matches!(
                e,
                NodeError::RunFailed { .. } | NodeError::Aborted { .. } | NodeError::Stopped { .. }
            ) {
                tracing::error!(node = rt.name(), "{e}");
                rt.report_failure(e);
            }
            let over = matches!(
                e,
                NodeError::RunFailed { .. }
                    | NodeError::Aborted { .. }
                    | NodeError::ClockLost { .. }
            );
            if over {
                rt.discard_checkpoints();
            }
        }
    }
    let (n, us, bytes) = rt.checkpoint_stats;
    if n > 0 {
        tracing::info!(
            node = rt.name(),
            "{n} checkpoints, {:.0} µs each on average, {bytes} bytes",
            us as f64 / n as f64
        );
    }
    result
}

/// A telemetry sample is due at step `k` every `period_ns` of sim time.
pub fn telemetry_due(k: u64, h_ns: i64, period_ns: i64) -> bool {
    let per = (period_ns / h_ns.max(1)).max(1) as u64;
    k.is_multiple_of(per)
}

/// Whether a telemetry sample is due at some step of exchange step `n`.
pub fn telemetry_in_window(schedule: &Schedule, n: u64, period_ns: i64) -> bool {
    let first = schedule.first_step(n);
    (first..first + schedule.len(n) as u64).any(|k| telemetry_due(k, schedule.h_ns, period_ns))
}
