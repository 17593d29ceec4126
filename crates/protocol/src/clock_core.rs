//! The `/sim_clock` decisions as a pure state machine: grant, pace, pause, and naming a
//! participant that is missing, lost, stalled or failed. Wall time is passed in.

use std::collections::BTreeMap;
use std::time::Duration;

use crate::command::SimCommand;
use crate::params::LockstepParams;
use crate::stamps::{NO_EPOCH, NO_STEP};

/// Why the sim clock ends the run unsuccessfully.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ClockFault {
    /// Expected participants never announced themselves.
    #[error("participants missing at start after {after_s:.1} s: {nodes:?}")]
    Missing {
        /// Their names.
        nodes: Vec<String>,
        /// Startup timeout, s.
        after_s: f64,
    },
    /// A participant stopped sending heartbeats.
    #[error(
        "node {node} lost: no heartbeat for {silent_s:.1} s (last completed step {last_step})"
    )]
    Lost {
        /// Its name.
        node: String,
        /// Time since its last message, s.
        silent_s: f64,
        /// Its last acknowledged step (`-1` before the first).
        last_step: i64,
    },
    /// Participants alive but not progressing while the grant allows it.
    #[error(
        "node {node} stalled at step {step} for {stalled_s:.1} s (granted up to step {granted})"
    )]
    Stalled {
        /// The slowest participant.
        node: String,
        /// The step it is stuck on.
        step: u64,
        /// How long, s.
        stalled_s: f64,
        /// The grant.
        granted: u64,
    },
    /// A rollback was not acknowledged by every participant within the stall timeout.
    #[error(
        "rollback to step {resume} (epoch {epoch}) not acknowledged by {node} within {after_s:.1} s"
    )]
    RollbackStalled {
        /// The first participant that did not join the epoch.
        node: String,
        /// The epoch.
        epoch: u32,
        /// Its first step.
        resume: u64,
        /// The stall timeout, s.
        after_s: f64,
    },
    /// A participant reported a fatal error of its own.
    #[error("node {node} failed: {reason}")]
    Failed {
        /// Its name.
        node: String,
        /// Its report.
        reason: String,
    },
}

#[derive(Debug, Clone, Copy)]
struct Participant {
    /// Steps completed (k + 1 after completing step k); `None` before the first heartbeat.
    completed: Option<u64>,
    last_seen: Duration,
    /// The process it runs in (`None` before its first heartbeat); a new one is a restart.
    incarnation: Option<u64>,
    /// Whether it has joined the current epoch.
    joined: bool,
    /// Latest step whose checkpoint it reported in the current epoch.
    checkpoint: Option<u64>,
}

impl Participant {
    fn new(now: Duration) -> Self {
        Self {
            completed: None,
            last_seen: now,
            incarnation: None,
            joined: false,
            checkpoint: None,
        }
    }
}

/// A participant's heartbeat or acknowledgement on `/sim/done`, as the clock reads it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Done {
    /// Last step completed ([`NO_STEP`]: none).
    pub step: u64,
    /// Epoch it is in ([`NO_EPOCH`]: not joined).
    pub epoch: u32,
    /// Its process.
    pub incarnation: u64,
    /// Latest step whose checkpoint it wrote ([`NO_STEP`]: none).
    pub checkpoint: u64,
}

impl Done {
    /// An acknowledgement of `step` in epoch 0 by process 0, without checkpoints (tests).
    pub fn step(step: u64) -> Self {
        Self {
            step,
            epoch: 0,
            incarnation: 0,
            checkpoint: NO_STEP,
        }
    }
}

/// What the clock learnt from one [`Done`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Heard {
    /// Not a participant of this run.
    Unknown,
    /// A heartbeat or acknowledgement.
    Ok,
    /// The participant runs in a new process: the clock started epoch `epoch`, rolling
    /// every participant back to `resume` (its first step).
    Restarted {
        /// The new epoch.
        epoch: u32,
        /// Its first step.
        resume: u64,
    },
}

/// What the clock does next.
#[derive(Debug, Clone, PartialEq)]
pub enum ClockState {
    /// Waiting for every participant's first heartbeat.
    Starting,
    /// An epoch begins (the start, or a rollback): waiting for every participant to
    /// acknowledge it, nothing new granted.
    Admitting,
    /// Granting steps.
    Running,
    /// Paused (grant frozen; `step N` adds N).
    Paused,
    /// Every participant completed the last step (or a stop was commanded and reached).
    Finished,
    /// A fault ended the run.
    Failed(ClockFault),
}

/// The sim clock's decisions: grant, pace, pause, stall detection.
#[derive(Debug, Clone)]
pub struct ClockCore {
    params: LockstepParams,
    h_ns: i64,
    last_step: u64,
    realtime_factor: f64,
    participants: BTreeMap<String, Participant>,
    state: ClockState,
    /// Exclusive limit on steps granted: steps `< granted_end` may run.
    granted_end: u64,
    /// Pause limit (exclusive) while paused.
    pause_end: u64,
    /// Pace origin: (wall time, steps granted then).
    pace_origin: Option<(Duration, u64)>,
    /// Slowest completed count and since when it has not moved.
    progress: (u64, Duration),
    /// Steps per exchange: grants end at exchange boundaries (nodes run whole windows).
    m: u64,
    /// Current epoch and its first step.
    epoch: u32,
    resume: u64,
    /// Since when the current epoch waits for acknowledgements, and whether the run was
    /// paused when it began (it stays paused after the rollback).
    admitting_since: Duration,
    paused_before: bool,
    /// Latest checkpoint every participant has (monotonic within an epoch).
    common: Option<u64>,
    /// Rollbacks so far.
    rollbacks: u32,
}

impl ClockCore {
    /// A clock for steps 0..=`last_step` of `h_ns`, at `realtime_factor` (0 = flat out),
    /// expecting `participants`.
    pub fn new(
        params: LockstepParams,
        h_ns: i64,
        last_step: u64,
        realtime_factor: f64,
        participants: &[String],
        now: Duration,
    ) -> Self {
        Self {
            params,
            h_ns,
            last_step,
            realtime_factor,
            participants: participants
                .iter()
                .map(|n| (n.clone(), Participant::new(now)))
                .collect(),
            state: ClockState::Starting,
            granted_end: 0,
            pause_end: 0,
            pace_origin: None,
            progress: (0, now),
            m: 1,
            epoch: 0,
            resume: 0,
            admitting_since: now,
            paused_before: false,
            common: None,
            rollbacks: 0,
        }
    }

    /// The current epoch and its first step.
    pub fn epoch(&self) -> (u32, u64) {
        (self.epoch, self.resume)
    }

    /// Latest checkpoint step every participant has (`None`: none yet).
    pub fn common_checkpoint(&self) -> Option<u64> {
        self.common
    }

    /// The incarnations of every participant heard (the processes an epoch admits).
    pub fn incarnations(&self) -> Vec<u64> {
        self.participants
            .values()
            .filter_map(|p| p.incarnation)
            .collect()
    }

    /// Rollbacks so far.
    pub fn rollbacks(&self) -> u32 {
        self.rollbacks
    }

    /// Whether the clock waits for every participant to join the current epoch (the grant
    /// then allows nothing past `resume − 1`).
    pub fn admitting(&self) -> bool {
        self.state == ClockState::Admitting
    }

    /// Grants whole exchange steps of `m` steps: a grant ends at a multiple of `m` (or at
    /// the end of the run), and `step N` while paused rounds up to whole exchange steps.
    pub fn with_steps_per_exchange(mut self, m: u64) -> Self {
        self.m = m.max(1);
        self
    }

    /// Current state.
    pub fn state(&self) -> &ClockState {
        &self.state
    }

    /// Whether the run is over (finished or failed).
    pub fn is_over(&self) -> bool {
        matches!(self.state, ClockState::Finished | ClockState::Failed(_))
    }

    /// Steps every participant has completed.
    pub fn completed(&self) -> u64 {
        self.participants
            .values()
            .map(|p| p.completed.unwrap_or(0))
            .min()
            .unwrap_or(0)
    }

    /// The last step index granted (inclusive), `None` before the first grant.
    pub fn grant(&self) -> Option<u64> {
        self.granted_end.checked_sub(1)
    }

    /// Sim time of the slowest participant's last completed step, ns (for `/clock`).
    pub fn sim_time_ns(&self) -> i64 {
        (self.completed().saturating_sub(1)) as i64 * self.h_ns
    }

    /// A heartbeat or acknowledgement of `node`. Progress and checkpoints count only in the
    /// current epoch; a new incarnation of a participant once the run has begun starts a new
    /// epoch that rolls every participant back to the latest common checkpoint (the start
    /// when there is none). Unknown names are ignored.
    pub fn on_done(&mut self, node: &str, done: Done, now: Duration) -> Heard {
        let Some(p) = self.participants.get_mut(node) else {
            return Heard::Unknown;
        };
        p.last_seen = now;
        let restarted = p.incarnation.is_some_and(|i| i != done.incarnation);
        p.incarnation = Some(done.incarnation);
        let begun = !matches!(
            self.state,
            ClockState::Starting | ClockState::Finished | ClockState::Failed(_)
        );
        if restarted && begun {
            self.begin_epoch(now);
            return Heard::Restarted {
                epoch: self.epoch,
                resume: self.resume,
            };
        }
        if done.epoch == NO_EPOCH || done.epoch != self.epoch {
            return Heard::Ok;
        }
        p.joined = true;
        let completed = if done.step == NO_STEP {
            0
        } else {
            done.step + 1
        };
        p.completed = Some(p.completed.map_or(completed, |c| c.max(completed)));
        if done.checkpoint != NO_STEP {
            p.checkpoint = Some(
                p.checkpoint
                    .map_or(done.checkpoint, |c| c.max(done.checkpoint)),
            );
        }
        let common = self
            .participants
            .values()
            .map(|p| p.checkpoint)
            .min()
            .flatten();
        self.common = self.common.max(common);
        Heard::Ok
    }

    /// Starts the next epoch from the latest common checkpoint (or the start).
    fn begin_epoch(&mut self, now: Duration) {
        self.epoch += 1;
        self.rollbacks += 1;
        self.resume = self.common.map_or(0, |c| c + 1);
        self.paused_before = self.state == ClockState::Paused;
        for p in self.participants.values_mut() {
            p.joined = false;
            p.completed = Some(self.resume);
            p.checkpoint = self.common;
        }
        self.granted_end = self.resume;
        self.pause_end = self.resume;
        self.state = ClockState::Admitting;
        self.admitting_since = now;
        self.progress = (self.resume, now);
    }

    /// A participant's own fatal error.
    pub fn on_failure(&mut self, node: &str, reason: &str) {
        if !self.is_over() {
            self.state = ClockState::Failed(ClockFault::Failed {
                node: node.to_string(),
                reason: reason.to_string(),
            });
        }
    }

    /// A user command.
    pub fn on_command(&mut self, cmd: SimCommand, now: Duration) {
        match (cmd, &self.state) {
            (_, ClockState::Finished | ClockState::Failed(_)) => {}
            (SimCommand::Stop, _) => {
                self.last_step = self.last_step.min(self.granted_end.saturating_sub(1));
            }
            (SimCommand::Pause, ClockState::Running) => {
                self.state = ClockState::Paused;
                self.pause_end = self.granted_end;
            }
            (SimCommand::Pause, ClockState::Admitting) => {
                self.paused_before = true;
                self.pause_end = self.granted_end;
            }
            (SimCommand::Pause, _) => {}
            (SimCommand::Resume, ClockState::Paused) => {
                self.state = ClockState::Running;
                self.pace_origin = Some((now, self.granted_end));
            }
            (SimCommand::Resume, _) => {}
            (SimCommand::Step(n), ClockState::Paused) => {
                let end = self.pause_end.max(self.granted_end).saturating_add(n);
                self.pause_end = end.div_ceil(self.m).saturating_mul(self.m);
            }
            (SimCommand::Step(_), _) => {}
        }
        self.progress.1 = now;
    }

    /// Re-evaluates at wall time `now`; returns the new grant if it moved.
    pub fn update(&mut self, now: Duration) -> Option<u64> {
        if self.is_over() {
            return None;
        }
        if self.state == ClockState::Starting {
            let missing: Vec<String> = self
                .participants
                .iter()
                .filter(|(_, p)| p.incarnation.is_none())
                .map(|(n, _)| n.clone())
                .collect();
            if missing.is_empty() {
                self.state = ClockState::Admitting;
                self.admitting_since = now;
            } else {
                if now >= self.params.startup_timeout {
                    self.state = ClockState::Failed(ClockFault::Missing {
                        nodes: missing,
                        after_s: now.as_secs_f64(),
                    });
                }
                return None;
            }
        }
        if self.state == ClockState::Admitting {
            if let Some(fault) = self.check_lost(now) {
                self.state = ClockState::Failed(fault);
                return None;
            }
            let waiting = self.participants.iter().find(|(_, p)| !p.joined);
            match waiting {
                Some((node, _)) => {
                    let after = now.saturating_sub(self.admitting_since);
                    if after > self.params.stall_timeout {
                        self.state = ClockState::Failed(ClockFault::RollbackStalled {
                            node: node.clone(),
                            epoch: self.epoch,
                            resume: self.resume,
                            after_s: after.as_secs_f64(),
                        });
                    }
                    return None;
                }
                None => {
                    self.state = if self.paused_before {
                        self.pause_end = self.pause_end.max(self.resume);
                        ClockState::Paused
                    } else {
                        ClockState::Running
                    };
                    self.pace_origin = Some((now, self.resume));
                    self.progress = (self.completed(), now);
                }
            }
        }
        let completed = self.completed();
        if completed > self.last_step {
            self.state = ClockState::Finished;
            return None;
        }
        if let Some(fault) = self.check_liveness(completed, now) {
            self.state = ClockState::Failed(fault);
            return None;
        }
        let mut end = (completed + self.params.window_steps).min(self.last_step + 1);
        if self.state == ClockState::Paused {
            end = end.min(self.pause_end);
        } else if self.realtime_factor > 0.0 {
            if let Some((t0, k0)) = self.pace_origin {
                let elapsed_ns = (now.saturating_sub(t0)).as_secs_f64() * 1e9;
                let paced = k0 + (elapsed_ns * self.realtime_factor / self.h_ns as f64) as u64 + 1;
                end = end.min(paced);
            }
        }
        if end <= self.last_step {
            end = end / self.m * self.m;
        }
        if end > self.granted_end {
            self.granted_end = end;
            return self.grant();
        }
        None
    }

    /// Wall time until the pace allows the next step (for the caller's poll timeout).
    pub fn pace_wait(&self, now: Duration) -> Option<Duration> {
        if self.realtime_factor <= 0.0 || self.state != ClockState::Running {
            return None;
        }
        let (t0, k0) = self.pace_origin?;
        let next = self.granted_end.saturating_sub(k0) as f64;
        let at = t0
            + Duration::from_nanos((next * self.h_ns as f64 / self.realtime_factor).ceil() as u64);
        Some(at.saturating_sub(now))
    }

    fn check_lost(&self, now: Duration) -> Option<ClockFault> {
        let timeout = self.params.stall_timeout;
        for (name, p) in &self.participants {
            let silent = now.saturating_sub(p.last_seen);
            if silent > timeout {
                return Some(ClockFault::Lost {
                    node: name.clone(),
                    silent_s: silent.as_secs_f64(),
                    last_step: p.completed.map_or(-1, |c| c as i64 - 1),
                });
            }
        }
        None
    }

    fn check_liveness(&mut self, completed: u64, now: Duration) -> Option<ClockFault> {
        // Until every participant has completed a step of this running phase, the data paths
        // between them may still be matching: hearing the clock says nothing of a node's
        // readers of its partners, and discovery under loss takes seconds (tests/hosts,
        // 20 %: a recorder waited > 3 s for its first inputs). A participant alive but not
        // past the phase's first step is given the startup timeout; silence is still judged
        // by the stall timeout (`check_lost`).
        let timeout = if completed == self.resume {
            self.params.startup_timeout.max(self.params.stall_timeout)
        } else {
            self.params.stall_timeout
        };
        if let Some(fault) = self.check_lost(now) {
            return Some(fault);
        }
        if completed != self.progress.0 {
            self.progress = (completed, now);
            return None;
        }
        let waiting = self.granted_end > completed;
        let stalled = now.saturating_sub(self.progress.1);
        if waiting && stalled > timeout {
            let (node, _) = self
                .participants
                .iter()
                .min_by_key(|(_, p)| p.completed.unwrap_or(0))?;
            return Some(ClockFault::Stalled {
                node: node.clone(),
                step: completed,
                stalled_s: stalled.as_secs_f64(),
                granted: self.granted_end.saturating_sub(1),
            });
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::{parse_run_id, split_run, tag_run};

    const H: i64 = 500_000;

    fn ms(v: u64) -> Duration {
        Duration::from_millis(v)
    }

    fn clock(window: u64, last: u64, rtf: f64) -> ClockCore {
        let params = LockstepParams {
            window_steps: window,
            ack_every_steps: 4,
            ..LockstepParams::default()
        };
        ClockCore::new(params, H, last, rtf, &["/a".into(), "/b".into()], ms(0))
    }

    /// A clock of window 8 and last step 1000 whose two participants announced themselves at
    /// 0 ms.
    fn announced() -> ClockCore {
        let mut c = clock(8, 1000, 0.0);
        c.on_done("/a", Done::step(NO_STEP), ms(0));
        c.on_done("/b", Done::step(NO_STEP), ms(0));
        c.update(ms(0));
        c
    }

    /// No grant until every participant announced itself; then grant = slowest completed
    /// + window − 1 (inclusive), capped at the last step; finished once all completed it.
    #[test]
    fn grant_follows_the_slowest_participant() {
        let mut c = clock(8, 20, 0.0);
        assert_eq!(c.update(ms(1)), None);
        c.on_done("/a", Done::step(NO_STEP), ms(1));
        assert_eq!(c.update(ms(2)), None, "/b not announced yet");
        assert_eq!(c.state(), &ClockState::Starting);
        c.on_done("/b", Done::step(NO_STEP), ms(2));
        assert_eq!(c.update(ms(3)), Some(7), "steps 0..=7 (window 8)");
        c.on_done("/a", Done::step(15), ms(4));
        c.on_done("/b", Done::step(3), ms(4));
        assert_eq!(
            c.update(ms(5)),
            Some(11),
            "slowest completed 4 steps: 4 + 8 − 1"
        );
        c.on_done("/b", Done::step(19), ms(6));
        c.on_done("/a", Done::step(19), ms(6));
        assert_eq!(c.update(ms(7)), Some(20), "capped at the last step");
        c.on_done("/a", Done::step(20), ms(8));
        c.on_done("/b", Done::step(20), ms(8));
        assert_eq!(c.update(ms(9)), None);
        assert_eq!(c.state(), &ClockState::Finished);
        // An unknown participant does not count.
        assert_eq!(c.on_done("/intruder", Done::step(0), ms(9)), Heard::Unknown);
    }

    /// Pause freezes the grant; `step 3` adds exactly three steps; resume runs on.
    #[test]
    fn pause_step_resume() {
        let mut c = clock(8, 1000, 0.0);
        c.on_done("/a", Done::step(NO_STEP), ms(0));
        c.on_done("/b", Done::step(NO_STEP), ms(0));
        assert_eq!(c.update(ms(1)), Some(7));
        c.on_command(SimCommand::Pause, ms(2));
        c.on_done("/a", Done::step(7), ms(3));
        c.on_done("/b", Done::step(7), ms(3));
        assert_eq!(c.update(ms(4)), None, "paused: nothing new");
        c.on_command(SimCommand::Step(3), ms(5));
        assert_eq!(c.update(ms(6)), Some(10));
        c.on_command(SimCommand::Resume, ms(7));
        assert_eq!(c.update(ms(8)), Some(15));
        assert_eq!(SimCommand::parse(" step 5 "), Ok(SimCommand::Step(5)));
        assert_eq!(SimCommand::parse("step"), Ok(SimCommand::Step(1)));
        assert!(SimCommand::parse("step -2").is_err());
        assert!(SimCommand::parse("jump").is_err());
    }

    /// At real-time factor r the grant after wall time w is floor(w·r/h) + 1 steps: with
    /// h = 0.5 ms and r = 0.5, 10 ms of wall time allow 10 steps (indices 0..=10 granted,
    /// the window being larger).
    #[test]
    fn pace_limits_the_grant() {
        let mut c = clock(1000 - 8, 100_000, 0.5);
        c.on_done("/a", Done::step(NO_STEP), ms(0));
        c.on_done("/b", Done::step(NO_STEP), ms(0));
        assert_eq!(c.update(ms(0)), Some(0));
        assert_eq!(c.update(ms(10)), Some(10));
        assert_eq!(c.update(ms(10)), None);
        let wait = c.pace_wait(ms(10)).unwrap();
        assert_eq!(
            wait,
            ms(1),
            "the 12th step is due 11 steps · 1 ms after start"
        );
    }

    /// A participant silent past the timeout is named as lost; one that heartbeats but
    /// does not progress while steps are granted is named as stalled.
    #[test]
    fn lost_and_stalled_participants_are_named() {
        let mut c = announced();
        c.on_done("/a", Done::step(7), ms(2000));
        c.update(ms(2000));
        c.on_done("/a", Done::step(7), ms(3500));
        c.update(ms(3500));
        match c.state() {
            ClockState::Failed(
                f @ ClockFault::Lost {
                    node, last_step, ..
                },
            ) => {
                assert_eq!(node, "/b");
                assert_eq!(*last_step, -1);
                assert!(f.to_string().contains("/b"));
            }
            s => panic!("expected /b lost, got {s:?}"),
        }

        let mut c = announced();
        c.on_done("/a", Done::step(7), ms(100));
        c.on_done("/b", Done::step(2), ms(100));
        c.update(ms(100));
        for t in (500..=3500).step_by(500) {
            c.on_done("/a", Done::step(7), ms(t));
            c.on_done("/b", Done::step(2), ms(t));
            c.update(ms(t));
        }
        match c.state() {
            ClockState::Failed(ClockFault::Stalled { node, step, .. }) => {
                assert_eq!(node, "/b");
                assert_eq!(*step, 3);
            }
            s => panic!("expected /b stalled, got {s:?}"),
        }
    }

    /// A participant waiting for its first inputs (alive, nothing completed since the run
    /// started running) is not named stalled before the startup timeout (30 s), since its
    /// readers may still be matching (once every participant completed a step, the stall
    /// timeout applies again: `lost_and_stalled_participants_are_named`).
    #[test]
    fn the_first_step_waits_for_discovery_up_to_the_startup_timeout() {
        let mut c = announced();
        c.update(ms(1));
        assert_eq!(c.state(), &ClockState::Running);
        for t in (500..=29_500).step_by(500) {
            c.on_done("/a", Done::step(7), ms(t));
            c.on_done("/b", Done::step(NO_STEP), ms(t));
            c.update(ms(t));
            assert_eq!(c.state(), &ClockState::Running, "at {t} ms");
        }
        c.on_done("/a", Done::step(7), ms(31_000));
        c.on_done("/b", Done::step(NO_STEP), ms(31_000));
        c.update(ms(31_000));
        match c.state() {
            ClockState::Failed(ClockFault::Stalled { node, step, .. }) => {
                assert_eq!((node.as_str(), *step), ("/b", 0));
            }
            s => panic!("expected /b stalled at step 0, got {s:?}"),
        }
    }

    /// Missing at start is reported with the names after the startup timeout; a node's
    /// own failure ends the run with its reason.
    #[test]
    fn missing_and_failed() {
        let mut c = clock(8, 10, 0.0);
        c.on_done("/a", Done::step(NO_STEP), ms(0));
        c.update(ms(31_000));
        assert!(
            matches!(c.state(), ClockState::Failed(ClockFault::Missing { nodes, .. }) if nodes == &["/b".to_string()])
        );
        let mut c = clock(8, 10, 0.0);
        c.on_failure("/a", "gap on /x");
        assert!(c.is_over());
        assert!(matches!(
            c.state(),
            ClockState::Failed(ClockFault::Failed { .. })
        ));
    }

    fn done(step: u64, epoch: u32, incarnation: u64, checkpoint: u64) -> Done {
        Done {
            step,
            epoch,
            incarnation,
            checkpoint,
        }
    }

    /// A participant in a new process after the start begins a new epoch from the latest
    /// checkpoint every participant reported (here step 15: /a has 31, /b only 15), nothing
    /// is granted past it until both joined the epoch, acknowledgements of the old epoch no
    /// longer count (they would grant past the rollback), and the run then goes on from
    /// there and finishes.
    #[test]
    fn restart_rolls_back_to_the_common_checkpoint() {
        let mut c = clock(8, 100, 0.0);
        c.on_done("/a", done(NO_STEP, NO_EPOCH, 1, NO_STEP), ms(0));
        c.on_done("/b", done(NO_STEP, NO_EPOCH, 2, NO_STEP), ms(0));
        assert_eq!(c.update(ms(1)), None);
        assert!(c.admitting(), "epoch 0 admits both before any grant");
        c.on_done("/a", done(NO_STEP, 0, 1, NO_STEP), ms(2));
        c.on_done("/b", done(NO_STEP, 0, 2, NO_STEP), ms(2));
        assert_eq!(c.update(ms(3)), Some(7));
        c.on_done("/a", done(31, 0, 1, 31), ms(4));
        c.on_done("/b", done(20, 0, 2, 15), ms(4));
        assert_eq!(c.common_checkpoint(), Some(15));
        // /b's process dies and a new one (incarnation 3) announces itself.
        let heard = c.on_done("/b", done(NO_STEP, NO_EPOCH, 3, NO_STEP), ms(5));
        assert_eq!(
            heard,
            Heard::Restarted {
                epoch: 1,
                resume: 16
            }
        );
        assert_eq!(c.epoch(), (1, 16));
        assert_eq!(c.incarnations(), [1, 3]);
        assert_eq!(c.update(ms(6)), None, "nothing granted while admitting");
        c.on_done("/a", done(40, 0, 1, 31), ms(7));
        c.on_done("/a", done(15, 1, 1, 15), ms(7));
        assert_eq!(c.update(ms(8)), None, "/b has not joined epoch 1 yet");
        c.on_done("/b", done(15, 1, 3, 15), ms(9));
        assert_eq!(c.update(ms(10)), Some(23), "16 completed + window 8 − 1");
        assert_eq!(c.completed(), 16, "the old epoch's step 40 does not count");
        c.on_done("/a", done(100, 1, 1, 95), ms(11));
        c.on_done("/b", done(100, 1, 3, 95), ms(11));
        c.update(ms(12));
        assert_eq!(c.state(), &ClockState::Finished);
        assert_eq!(c.rollbacks(), 1);
    }

    /// An epoch not joined by every participant within the stall timeout fails the run,
    /// naming the participant and the rollback.
    #[test]
    fn rollback_not_acknowledged_is_named() {
        let mut c = clock(8, 100, 0.0);
        c.on_done("/a", Done::step(NO_STEP), ms(0));
        c.on_done("/b", Done::step(NO_STEP), ms(0));
        c.update(ms(1));
        let heard = c.on_done("/b", done(NO_STEP, NO_EPOCH, 9, NO_STEP), ms(2));
        assert_eq!(
            heard,
            Heard::Restarted {
                epoch: 1,
                resume: 0
            }
        );
        for t in (100..=3500).step_by(100) {
            c.on_done("/a", done(NO_STEP, 1, 0, NO_STEP), ms(t));
            c.on_done("/b", done(NO_STEP, NO_EPOCH, 9, NO_STEP), ms(t));
            c.update(ms(t));
        }
        match c.state() {
            ClockState::Failed(f @ ClockFault::RollbackStalled { node, .. }) => {
                assert_eq!(node, "/b");
                assert!(f.to_string().contains("rollback to step 0"), "{f}");
            }
            s => panic!("expected a stalled rollback, got {s:?}"),
        }
        assert_eq!(
            split_run(&tag_run("finished at step 3", 0xab)),
            (Some(0xab), "finished at step 3")
        );
        assert_eq!(
            split_run("finished at step 3"),
            (None, "finished at step 3")
        );
        assert!(parse_run_id("0").is_err());
        assert_eq!(parse_run_id("00000000000a11ce"), Ok(0xa11ce));
    }
}
