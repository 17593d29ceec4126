//! What every lock-step participant shares: the grant, acknowledgements and heartbeats,
//! the end-of-run signals, and stamped inputs checked for gaps.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use ornithopter_msgs::ros::msg::{StepDone, StepGrant};
use ornithopter_msgs::ros::std_msgs::Header;
use ornithopter_msgs::NumericalError;
use ros2_interfaces_jazzy::std_msgs::msg::String as RosString;
use serde::de::DeserializeOwned;

use ornithopter_lockstep::Schedule;

use crate::protocol::{LockstepParams, ProtocolError, StampSequence, NO_STEP};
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
    ornithopter_msgs::ros::msg::BodyState,
    ornithopter_msgs::ros::msg::BondWindow
);

/// A lock-step input: a reader whose samples must be steps 0, 1, 2, … in order.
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

    /// The sample of step `k` if it has arrived. Takes at most one sample from DDS; any
    /// other step than the next in sequence is an error.
    pub fn peek(&mut self, node: &str, k: u64) -> Result<Option<&M>, NodeError> {
        if self.pending.is_none() {
            if let Some(m) = self.reader.take(node)? {
                let step = self.seq.accept(m.stamp_ns())?;
                self.pending = Some(m);
                debug_assert_eq!(step + 1, self.seq.expected());
            }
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
    pub fn ready(&mut self, node: &str, k: u64) -> Result<bool, NodeError> {
        Ok(self.peek(node, k)?.is_some())
    }

    /// Removes the pending sample (after [`Input::ready`] said it is there).
    pub fn take(&mut self) -> Option<M> {
        self.pending.take()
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
        })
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

    /// Records that step `k` is complete; acknowledges it at the ack interval and at the grant.
    pub fn complete(&mut self, k: u64) -> Result<(), NodeError> {
        self.completed = Some(k);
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
        let now = Instant::now();
        while let Some(g) = self.grant_rx.take(&self.name)? {
            self.heard_clock = Some(now);
            self.granted = Some(self.granted.map_or(g.step, |old| old.max(g.step)));
        }
        while let Some(s) = self.status_rx.take(&self.name)? {
            self.heard_clock = Some(now);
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
        let _ = self.fault_tx.publish_lossy(
            &self.name,
            RosString {
                data: format!("{}: {err}", self.name),
            },
        );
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
}

/// Runs a participant until the run is over; on failure, reports it to the sim clock.
pub fn drive(rt: &mut Runtime, node: &mut dyn Stepper) -> Result<Exit, NodeError> {
    let result = (|| loop {
        if let Some(exit) = rt.service()? {
            return Ok(exit);
        }
        let mut progressed = false;
        while node.try_step(rt)? {
            progressed = true;
            if rt.service_due() && rt.service()?.is_some() {
                return Ok(Exit::Finished);
            }
        }
        if !progressed {
            rt.wait();
        }
    })();
    if let Err(e) = &result {
        if !matches!(e, NodeError::RunFailed { .. } | NodeError::Aborted { .. }) {
            tracing::error!(node = rt.name(), "{e}");
            rt.report_failure(e);
        }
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
