//! `/sim_clock`: the lock-step on DDS — grants, `/clock`, `/sim/status`, `/sim/command`.
//!
//! It drives a [`ClockCore`] with the acknowledgements and heartbeats on `/sim/done`, the
//! failures on `/sim/fault` and the commands on `/sim/command`, publishes the grant on
//! `/sim/grant` (again every heartbeat, so the nodes know the clock is alive), the sim time
//! of the slowest participant on `/clock`, and each state change on `/sim/status`.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use ornithopter_config::Config;
use ornithopter_msgs::ros::msg::{StepDone, StepGrant};
use ornithopter_msgs::ros::std_msgs::Header;
use ros2_interfaces_jazzy::rosgraph_msgs::msg::Clock;
use ros2_interfaces_jazzy::std_msgs::msg::String as RosString;

use crate::convert;
use crate::protocol::{
    split_run, tag_run, ClockCore, ClockFault, ClockState, Done, Heard, LockstepParams, SimCommand,
    NO_STEP,
};
use crate::topics::{self, name};
use crate::transport::{DdsNode, In, Out, TransportError};

/// Options of the sim clock beyond the config.
#[derive(Debug, Clone)]
pub struct ClockOptions {
    /// The run id every participant of this run carries.
    pub run_id: u64,
    /// Lock-step tuning.
    pub params: LockstepParams,
    /// Participants the clock waits for and bounds the window by (fully qualified names).
    pub participants: Vec<String>,
    /// Set by the caller to end the run at the current grant (as `stop` on `/sim/command`).
    pub stop: Option<Arc<AtomicBool>>,
    /// Set by the caller to abandon the run at once.
    pub abort: Option<Arc<AtomicBool>>,
}

/// How the run ended, seen from the clock.
#[derive(Debug, Clone, PartialEq)]
pub enum ClockOutcome {
    /// Every participant completed the last step (`steps` = steps run).
    Finished {
        /// Steps every participant completed.
        steps: u64,
    },
    /// A participant was missing, lost, stalled or failed.
    Failed(ClockFault),
    /// The caller aborted.
    Aborted,
    /// The process received a stop signal ([`crate::stop_signal`]): the clock asked for a
    /// stop at the last granted step and waited at most [`SIGNAL_GRACE`] for it.
    Stopped {
        /// The signal number.
        signal: i32,
        /// Steps every participant completed.
        steps: u64,
    },
}

/// How long a clock that received a stop signal waits for the participants to complete the
/// steps already granted before it ends the run as failed ("stopped by SIGINT").
pub const SIGNAL_GRACE: Duration = Duration::from_secs(1);

struct Endpoints {
    done_rx: In<StepDone>,
    fault_rx: In<RosString>,
    command_rx: In<RosString>,
    grant_tx: Out<StepGrant>,
    status_tx: Out<RosString>,
    clock_tx: Out<Clock>,
}

/// The status line; `run_start` is the step at which the current running phase began, so the
/// text changes only when the state does (not with every acknowledged step).
fn status_text(core: &ClockCore, run_start: u64) -> String {
    let k = core.completed();
    match core.state() {
        ClockState::Starting => "starting: waiting for every participant".to_string(),
        ClockState::Admitting => match core.epoch() {
            (0, _) => "starting: every participant joins".to_string(),
            (e, r) => format!("rolling back: epoch {e} from step {r}"),
        },
        ClockState::Running => format!("running from step {run_start}"),
        ClockState::Paused => format!("paused at step {k}"),
        ClockState::Finished => format!("finished at step {}", k.saturating_sub(1)),
        ClockState::Failed(f) => format!("failed: {f}"),
    }
}

/// Runs the sim clock for `cfg.sim.duration_s` (steps 0..=N, N = ⌊duration / h⌋).
pub fn run_clock(
    dds: &mut DdsNode,
    cfg: &Config,
    opts: &ClockOptions,
) -> Result<ClockOutcome, TransportError> {
    let me = dds.fqn().to_string();
    let ep = Endpoints {
        done_rx: dds.reader(&topics::done(), name::DONE)?,
        fault_rx: dds.reader(&topics::fault(), name::FAULT)?,
        command_rx: dds.reader(&topics::command(), name::COMMAND)?,
        grant_tx: dds.writer(&topics::grant(), name::GRANT)?,
        status_tx: dds.writer(&topics::status(), name::STATUS)?,
        clock_tx: dds.writer(&topics::clock(), name::CLOCK)?,
    };
    let start = Instant::now();
    let domain = dds.domain_id();
    let mut lp = ClockLoop::new(me, ep, cfg, opts, domain);
    let mut core = ClockCore::new(
        opts.params.in_steps(lp.m),
        lp.h,
        lp.last_step,
        cfg.sim.realtime_factor,
        &opts.participants,
        Duration::ZERO,
    )
    .with_steps_per_exchange(lp.m);
    tracing::info!(
        node = lp.me,
        "run {:016x}: waiting for {:?}; last step {}",
        opts.run_id,
        opts.participants,
        lp.last_step
    );
    loop {
        dds.answer_requests();
        let now = start.elapsed();
        if lp.read_inputs(&mut core, now)? {
            return Ok(ClockOutcome::Aborted);
        }
        let moved = core.update(now);
        let beat_due = lp
            .last_beat
            .is_none_or(|t| t.elapsed() >= opts.params.heartbeat);
        lp.publish_status(&core, beat_due)?;
        lp.publish_grant(&core, moved.is_some() || beat_due)?;
        if beat_due {
            lp.last_beat = Some(Instant::now());
        }
        lp.publish_clock(&core)?;
        let signal = crate::stop_signal::received();
        if core.is_over() {
            if core.rollbacks() > 0 {
                tracing::info!(node = lp.me, "{} rollbacks in this run", core.rollbacks());
            }
            let status = tag_run(&lp.status, opts.run_id);
            linger(dds, &lp.ep, &lp.me, &status, &opts.params)?;
            let steps = core.completed();
            return Ok(match (core.state(), signal) {
                // A participant lost while stopping was most likely stopped too.
                (_, Some(signal)) => ClockOutcome::Stopped { signal, steps },
                (ClockState::Failed(f), None) => ClockOutcome::Failed(f.clone()),
                _ => ClockOutcome::Finished { steps },
            });
        }
        if let Some(signal) = signal {
            let since = *lp.signalled.get_or_insert_with(Instant::now);
            if since.elapsed() >= SIGNAL_GRACE {
                let steps = core.completed();
                let text = format!(
                    "failed: {} stopped by {} at step {steps}",
                    lp.me,
                    crate::stop_signal::name(signal)
                );
                linger(
                    dds,
                    &lp.ep,
                    &lp.me,
                    &tag_run(&text, opts.run_id),
                    &opts.params,
                )?;
                return Ok(ClockOutcome::Stopped { signal, steps });
            }
        }
        // Paced: wake at most every millisecond (grants move in chunks, not one message
        // per step); otherwise acknowledgements wake the clock.
        let wait = core
            .pace_wait(now)
            .map_or(Duration::from_millis(20), |w| {
                w.max(Duration::from_millis(1))
            })
            .min(Duration::from_millis(20));
        if moved.is_none() {
            dds.wait(wait);
        }
    }
}

/// The clock's endpoints and what its loop remembers from one pass to the next.
struct ClockLoop<'a> {
    me: String,
    ep: Endpoints,
    opts: &'a ClockOptions,
    /// Step h, ns.
    h: i64,
    /// Steps per exchange step.
    m: u64,
    last_step: u64,
    /// The status line last published.
    status: String,
    /// Step at which the current running phase began.
    run_start: u64,
    was_running: bool,
    last_beat: Option<Instant>,
    /// Steps completed by every participant when `/clock` was last looked at.
    last_completed: u64,
    /// Steps whose `/clock` is published.
    clock_sent: u64,
    /// The caller's stop was passed to the core.
    stop_sent: bool,
    /// When a stop signal was first seen.
    signalled: Option<Instant>,
    /// Epoch and first step of the last grant published.
    last_epoch: (u32, u64),
    /// Other runs heard on the domain (each named once in the log).
    foreign: std::collections::BTreeSet<u64>,
    /// The domain, for the log.
    domain: u16,
}

impl<'a> ClockLoop<'a> {
    fn new(me: String, ep: Endpoints, cfg: &Config, opts: &'a ClockOptions, domain: u16) -> Self {
        Self {
            me,
            ep,
            opts,
            h: cfg.step_ns(),
            m: cfg.sim.steps_per_exchange(),
            last_step: cfg.sim.last_step_index(),
            status: String::new(),
            run_start: 0,
            was_running: false,
            last_beat: None,
            last_completed: u64::MAX,
            clock_sent: 0,
            stop_sent: false,
            signalled: None,
            last_epoch: (u32::MAX, 0),
            foreign: std::collections::BTreeSet::new(),
            domain,
        }
    }

    /// Whether `run` is this run's (a participant not told its run announces 0 and joins
    /// the run of the first grant it hears); names another run once in the log.
    fn own(&mut self, run: u64) -> bool {
        if run == self.opts.run_id || run == 0 {
            return true;
        }
        if self.foreign.insert(run) {
            tracing::warn!(
                node = self.me,
                "another suite (run {run:016x}) is on domain {}; its messages are ignored",
                self.domain
            );
        }
        false
    }

    /// Hands the core every acknowledgement, failure and command that arrived, and the
    /// caller's stop or a stop signal; `true` if the caller aborted.
    fn read_inputs(&mut self, core: &mut ClockCore, now: Duration) -> Result<bool, TransportError> {
        while let Some(d) = self.ep.done_rx.take(&self.me)? {
            if !self.own(d.run_id) {
                continue;
            }
            let done = Done {
                step: d.step,
                epoch: d.epoch,
                incarnation: d.incarnation,
                checkpoint: d.checkpoint,
            };
            let me = &self.me;
            match core.on_done(&d.node, done, now) {
                Heard::Unknown => {
                    tracing::debug!(node = me, "ignoring acknowledgement of {}", d.node)
                }
                Heard::Ok => {}
                Heard::Restarted { epoch, resume } => tracing::warn!(
                    node = me,
                    "{} restarted (process {:016x}): rolling every participant back to \
                     step {resume}, epoch {epoch}",
                    d.node,
                    d.incarnation
                ),
            }
        }
        while let Some(f) = self.ep.fault_rx.take(&self.me)? {
            let (tag, text) = split_run(&f.data);
            if tag.is_some_and(|t| !self.own(t)) {
                continue;
            }
            let (node, reason) = text.split_once(": ").unwrap_or(("unknown node", text));
            core.on_failure(node, reason);
        }
        let me = &self.me;
        while let Some(c) = self.ep.command_rx.take(me)? {
            match SimCommand::parse(&c.data) {
                Ok(cmd) => {
                    tracing::info!(
                        node = me,
                        "command `{}` at step {}",
                        c.data.trim(),
                        core.completed()
                    );
                    core.on_command(cmd, now);
                }
                Err(e) => tracing::warn!(node = me, "{e}"),
            }
        }
        let stop_asked = self
            .opts
            .stop
            .as_ref()
            .is_some_and(|s| s.load(Ordering::Relaxed));
        if !self.stop_sent && (stop_asked || crate::stop_signal::received().is_some()) {
            core.on_command(SimCommand::Stop, now);
            self.stop_sent = true;
        }
        Ok(self
            .opts
            .abort
            .as_ref()
            .is_some_and(|a| a.load(Ordering::Relaxed)))
    }

    /// `/sim/status` on every change of the status line, and with every heartbeat while
    /// not running.
    fn publish_status(&mut self, core: &ClockCore, beat_due: bool) -> Result<(), TransportError> {
        if *core.state() == ClockState::Running {
            if !self.was_running {
                self.run_start = core.completed();
            }
            self.was_running = true;
        } else {
            self.was_running = false;
        }
        let me = &self.me;
        let text = status_text(core, self.run_start);
        if text != self.status {
            match core.state() {
                ClockState::Failed(_) => tracing::error!(node = me, "{text}"),
                _ => tracing::info!(node = me, "{text}"),
            }
            let data = tag_run(&text, self.opts.run_id);
            self.ep.status_tx.publish_lossy(me, RosString { data })?;
            self.status = text;
        } else if beat_due && *core.state() != ClockState::Running {
            let data = tag_run(&text, self.opts.run_id);
            self.ep.status_tx.publish_lossy(me, RosString { data })?;
        }
        Ok(())
    }

    /// The grant, if there is one and it moved, a heartbeat is due or the epoch changed.
    /// While an epoch is admitted the grant names its first step, allows nothing new
    /// (step = resume − 1, or none) and lists the incarnations it admits; participants
    /// join the epoch on it.
    fn publish_grant(&mut self, core: &ClockCore, due: bool) -> Result<(), TransportError> {
        let grant = if core.admitting() {
            Some(core.epoch().1.checked_sub(1).unwrap_or(NO_STEP))
        } else {
            core.grant()
        };
        let epoch_changed = core.epoch() != self.last_epoch;
        self.last_epoch = core.epoch();
        if let Some(g) = grant {
            if due || epoch_changed {
                let (epoch, resume_step) = core.epoch();
                let msg = StepGrant {
                    header: Header::stamped(if g == NO_STEP { 0 } else { g as i64 * self.h }, ""),
                    step: g,
                    run_id: self.opts.run_id,
                    epoch,
                    resume_step,
                    checkpoint_every: self.opts.params.in_steps(self.m).checkpoint_every,
                    checkpoint_common: core.common_checkpoint().unwrap_or(NO_STEP),
                    admitted: if core.admitting() {
                        core.incarnations()
                    } else {
                        Vec::new()
                    },
                };
                self.ep.grant_tx.publish_lossy(&self.me, msg)?;
            }
        }
        Ok(())
    }

    /// One `/clock` per exchange step, for every exchange step every participant has
    /// completed since the last publication: its last step k, at t_k = k·h.
    fn publish_clock(&mut self, core: &ClockCore) -> Result<(), TransportError> {
        let completed = core.completed();
        if completed != self.last_completed && completed > 0 {
            self.last_completed = completed;
            for k in self.clock_sent..completed {
                if (k + 1).is_multiple_of(self.m) || k == self.last_step {
                    let clock = Clock {
                        clock: convert::time(k as i64 * self.h),
                    };
                    self.ep.clock_tx.publish_lossy(&self.me, clock)?;
                }
            }
            // /clock never runs backwards: after a rollback the replayed steps are not
            // published again.
            self.clock_sent = self.clock_sent.max(completed);
        }
        Ok(())
    }
}

/// Keeps the final status up for a moment so every participant reads it before the
/// clock's writer leaves the graph.
fn linger(
    dds: &mut DdsNode,
    ep: &Endpoints,
    me: &str,
    status: &str,
    params: &LockstepParams,
) -> Result<(), TransportError> {
    let until = Instant::now() + (params.heartbeat * 3).max(Duration::from_millis(300));
    while Instant::now() < until {
        ep.status_tx.publish_lossy(
            me,
            RosString {
                data: status.to_string(),
            },
        )?;
        while ep.done_rx.take(me)?.is_some() {}
        dds.wait(Duration::from_millis(50));
    }
    Ok(())
}
