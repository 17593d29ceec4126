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
use crate::protocol::{ClockCore, ClockFault, ClockState, LockstepParams, SimCommand};
use crate::topics::{self, name};
use crate::transport::{DdsNode, In, Out, TransportError};

/// Options of the sim clock beyond the config.
#[derive(Debug, Clone)]
pub struct ClockOptions {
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
}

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
    let h = cfg.step_ns();
    let last_step = cfg.sim.last_step_index();
    let ep = Endpoints {
        done_rx: dds.reader(&topics::done(), name::DONE)?,
        fault_rx: dds.reader(&topics::fault(), name::FAULT)?,
        command_rx: dds.reader(&topics::command(), name::COMMAND)?,
        grant_tx: dds.writer(&topics::grant(), name::GRANT)?,
        status_tx: dds.writer(&topics::status(), name::STATUS)?,
        clock_tx: dds.writer(&topics::clock(), name::CLOCK)?,
    };
    let start = Instant::now();
    let m = cfg.sim.steps_per_exchange();
    let mut core = ClockCore::new(
        opts.params.in_steps(m),
        h,
        last_step,
        cfg.sim.realtime_factor,
        &opts.participants,
        Duration::ZERO,
    )
    .with_steps_per_exchange(m);
    let mut status = String::new();
    let (mut run_start, mut was_running) = (0u64, false);
    let mut last_beat: Option<Instant> = None;
    let mut last_completed = u64::MAX;
    let mut clock_sent: u64 = 0;
    let mut stop_sent = false;
    tracing::info!(
        node = me,
        "waiting for {:?}; last step {last_step}",
        opts.participants
    );
    loop {
        dds.answer_requests();
        let now = start.elapsed();
        while let Some(d) = ep.done_rx.take(&me)? {
            if !core.on_done(&d.node, d.step, now) {
                tracing::debug!(node = me, "ignoring acknowledgement of {}", d.node);
            }
        }
        while let Some(f) = ep.fault_rx.take(&me)? {
            let (node, reason) = f.data.split_once(": ").unwrap_or(("unknown node", &f.data));
            core.on_failure(node, reason);
        }
        while let Some(c) = ep.command_rx.take(&me)? {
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
        if !stop_sent
            && opts
                .stop
                .as_ref()
                .is_some_and(|s| s.load(Ordering::Relaxed))
        {
            core.on_command(SimCommand::Stop, now);
            stop_sent = true;
        }
        if opts
            .abort
            .as_ref()
            .is_some_and(|a| a.load(Ordering::Relaxed))
        {
            return Ok(ClockOutcome::Aborted);
        }
        let moved = core.update(now);
        if *core.state() == ClockState::Running {
            if !was_running {
                run_start = core.completed();
            }
            was_running = true;
        } else {
            was_running = false;
        }
        let text = status_text(&core, run_start);
        let beat_due = last_beat.is_none_or(|t| t.elapsed() >= opts.params.heartbeat);
        if text != status {
            match core.state() {
                ClockState::Failed(_) => tracing::error!(node = me, "{text}"),
                _ => tracing::info!(node = me, "{text}"),
            }
            ep.status_tx
                .publish_lossy(&me, RosString { data: text.clone() })?;
            status = text;
        } else if beat_due && *core.state() != ClockState::Running {
            ep.status_tx.publish_lossy(&me, RosString { data: text })?;
        }
        if let Some(g) = core.grant() {
            if moved.is_some() || beat_due {
                let msg = StepGrant {
                    header: Header::stamped(g as i64 * h, ""),
                    step: g,
                };
                ep.grant_tx.publish_lossy(&me, msg)?;
            }
        }
        if beat_due {
            last_beat = Some(Instant::now());
        }
        let completed = core.completed();
        if completed != last_completed && completed > 0 {
            last_completed = completed;
            // One /clock per exchange step, for every exchange step every participant has
            // completed since the last publication: its last step k, at t_k = k·h.
            for k in clock_sent..completed {
                if (k + 1).is_multiple_of(m) || k == last_step {
                    let clock = Clock {
                        clock: convert::time(k as i64 * h),
                    };
                    ep.clock_tx.publish_lossy(&me, clock)?;
                }
            }
            clock_sent = completed;
        }
        if core.is_over() {
            linger(dds, &ep, &me, &status, &opts.params)?;
            return Ok(match core.state() {
                ClockState::Failed(f) => ClockOutcome::Failed(f.clone()),
                _ => ClockOutcome::Finished { steps: completed },
            });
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
