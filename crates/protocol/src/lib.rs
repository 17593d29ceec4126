//! The lock-step protocol as pure state machines (no DDS, no clock reads: wall time is
//! passed in as a [`Duration`] since an origin the caller chose).
//!
//! - [`StampSequence`]: every lock-step input is a sequence t_0, t_1, … (t_k = k·h); the
//!   next sample must carry exactly the next stamp. A gap (a lost sample) or an earlier
//!   stamp (a duplicate or a reordering) is a [`ProtocolError`] naming the topic and the
//!   step: a node never computes with a wrong input.
//! - [`ClockCore`] (in `clock_core`): the `/sim_clock` logic. It grants a bounded run-ahead window
//!   (`grant = min(slowest acknowledged step + window, last step, pace limit, pause limit)`),
//!   follows `/sim/command` (pause, resume, step N, stop), and names a participant that is
//!   missing at start, stops sending heartbeats, or stops making progress.
//!
//! The DDS shell (`ornithopter_ros`, re-exported there as `ornithopter_ros::protocol`) drives
//! these machines from its readers; they need no DDS, so they are tested here on their own.
#![warn(missing_docs)]

use std::time::Duration;

mod clock_core;
pub use clock_core::{ClockCore, ClockFault, ClockState};

/// History of the lock-step topics, samples. Must exceed the run-ahead window plus the
/// acknowledgement interval (checked by [`LockstepParams::validate`]).
pub const LOCKSTEP_DEPTH: usize = 1024;

/// `StepDone.step` of a heartbeat sent before the first step was completed.
pub const NO_STEP: u64 = u64::MAX;

/// A lock-step protocol violation. Fatal for the node that detects it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ProtocolError {
    /// Samples were lost: the next one is later than expected.
    #[error("gap on {topic}: expected the sample of step {expected}, got step {got} (steps lost in transport)")]
    Gap {
        /// Topic name.
        topic: String,
        /// Step the node needs.
        expected: u64,
        /// Step of the sample received.
        got: u64,
    },
    /// A sample for an earlier step (duplicate or out of order).
    #[error("out-of-order sample on {topic}: expected step {expected}, got step {got}")]
    OutOfOrder {
        /// Topic name.
        topic: String,
        /// Step the node needs.
        expected: u64,
        /// Step of the sample received.
        got: u64,
    },
    /// A stamp that is not a multiple of the step h.
    #[error("stamp {stamp_ns} ns on {topic} is not a step time (h = {h_ns} ns)")]
    OffGrid {
        /// Topic name.
        topic: String,
        /// The stamp received.
        stamp_ns: i64,
        /// The coupling step.
        h_ns: i64,
    },
}

/// Checks that one topic's stamps run t_0, t_1, … without gap or repetition.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StampSequence {
    topic: String,
    h_ns: i64,
    next: u64,
}

impl StampSequence {
    /// A sequence on `topic` with step `h_ns` (> 0), expecting step 0 first.
    pub fn new(topic: &str, h_ns: i64) -> Self {
        Self {
            topic: topic.to_string(),
            h_ns: h_ns.max(1),
            next: 0,
        }
    }

    /// The step the next sample must carry.
    pub fn expected(&self) -> u64 {
        self.next
    }

    /// Topic name.
    pub fn topic(&self) -> &str {
        &self.topic
    }

    /// Accepts the sample stamped `stamp_ns` if it is the next step; returns its index.
    pub fn accept(&mut self, stamp_ns: i64) -> Result<u64, ProtocolError> {
        if stamp_ns < 0 || stamp_ns % self.h_ns != 0 {
            return Err(ProtocolError::OffGrid {
                topic: self.topic.clone(),
                stamp_ns,
                h_ns: self.h_ns,
            });
        }
        let got = (stamp_ns / self.h_ns) as u64;
        match got.cmp(&self.next) {
            std::cmp::Ordering::Equal => {
                self.next += 1;
                Ok(got)
            }
            std::cmp::Ordering::Greater => Err(ProtocolError::Gap {
                topic: self.topic.clone(),
                expected: self.next,
                got,
            }),
            std::cmp::Ordering::Less => Err(ProtocolError::OutOfOrder {
                topic: self.topic.clone(),
                expected: self.next,
                got,
            }),
        }
    }
}

/// Tuning of the lock-step, with the defaults the node binaries use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LockstepParams {
    /// Exchange steps any node may run ahead of the slowest participant's acknowledgement.
    /// Default 64.
    pub window_steps: u64,
    /// A node acknowledges every this many exchange steps (and whenever it waits for a
    /// grant). Default 16.
    pub ack_every_steps: u64,
    /// Wall time between heartbeats of every participant (and grant re-sends). Default 0.2 s.
    pub heartbeat: Duration,
    /// A participant silent (or not progressing while others wait) this long is reported.
    /// Default 3 s.
    pub stall_timeout: Duration,
    /// Every expected participant must have announced itself within this. Default 30 s.
    pub startup_timeout: Duration,
}

impl Default for LockstepParams {
    fn default() -> Self {
        Self {
            window_steps: 64,
            ack_every_steps: 16,
            heartbeat: Duration::from_millis(200),
            stall_timeout: Duration::from_secs(3),
            startup_timeout: Duration::from_secs(30),
        }
    }
}

impl LockstepParams {
    /// The window must cover two acknowledgement intervals (so acknowledging at the grant
    /// always reopens it) and fit in the lock-step history of the topics.
    pub fn validate(&self) -> Result<(), String> {
        if self.ack_every_steps == 0 {
            return Err("ack interval must be at least 1 step".into());
        }
        if self.window_steps < 2 * self.ack_every_steps {
            return Err(format!(
                "window {} steps must be at least twice the ack interval {}",
                self.window_steps, self.ack_every_steps
            ));
        }
        if self.window_steps + self.ack_every_steps >= LOCKSTEP_DEPTH as u64 {
            return Err(format!(
                "window {} steps must stay below the lock-step history {}",
                self.window_steps, LOCKSTEP_DEPTH
            ));
        }
        Ok(())
    }

    /// The window and acknowledgement interval, given in exchange steps, in steps of an
    /// exchange of `m` steps (the grant and the acknowledgements count steps).
    pub fn in_steps(self, m: u64) -> Self {
        Self {
            window_steps: self.window_steps * m.max(1),
            ack_every_steps: self.ack_every_steps * m.max(1),
            ..self
        }
    }

    /// Whether a node acknowledges step `k` (besides when it waits for a grant).
    pub fn acks(&self, k: u64) -> bool {
        (k + 1).is_multiple_of(self.ack_every_steps)
    }
}

/// A user command on `/sim/command`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SimCommand {
    /// Stop granting new steps (the already granted ones still run).
    Pause,
    /// Run on (at the configured pace).
    Resume,
    /// While paused: grant `n` more steps.
    Step(u64),
    /// End the run at the slowest participant's current step.
    Stop,
}

impl SimCommand {
    /// Parses `pause`, `resume`, `step`, `step N`, `stop` (surrounding blanks ignored).
    pub fn parse(text: &str) -> Result<Self, String> {
        let words: Vec<&str> = text.split_whitespace().collect();
        match words.as_slice() {
            ["pause"] => Ok(Self::Pause),
            ["resume"] => Ok(Self::Resume),
            ["stop"] => Ok(Self::Stop),
            ["step"] => Ok(Self::Step(1)),
            ["step", n] => match n.parse::<u64>() {
                Ok(n) if n > 0 => Ok(Self::Step(n)),
                _ => Err(format!("`step {n}`: N must be a positive integer")),
            },
            _ => Err(format!(
                "unknown sim command `{text}` (pause, resume, step, step N, stop)"
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const H: i64 = 500_000;

    /// Stamps k·h in order are accepted; a skipped step is a gap naming the topic and both
    /// steps; a repeated step is out of order; a stamp between steps is off the grid.
    #[test]
    fn stamp_sequence_detects_gaps_repeats_and_off_grid() {
        let mut s = StampSequence::new("/left/wing/joint_states", H);
        assert_eq!(s.accept(0), Ok(0));
        assert_eq!(s.accept(H), Ok(1));
        let gap = s.accept(3 * H).unwrap_err();
        assert_eq!(
            gap,
            ProtocolError::Gap {
                topic: "/left/wing/joint_states".into(),
                expected: 2,
                got: 3
            }
        );
        assert!(gap.to_string().contains("/left/wing/joint_states"));
        assert!(gap.to_string().contains("step 2"));
        // The failed sample was not consumed: step 2 is still what is expected.
        assert_eq!(s.expected(), 2);
        assert!(matches!(
            s.accept(H),
            Err(ProtocolError::OutOfOrder {
                expected: 2,
                got: 1,
                ..
            })
        ));
        assert!(matches!(
            s.accept(2 * H + 1),
            Err(ProtocolError::OffGrid { .. })
        ));
        assert_eq!(s.accept(2 * H), Ok(2));
    }

    /// Defaults are consistent; a window under two ack intervals is refused.
    #[test]
    fn params_validate() {
        assert_eq!(LockstepParams::default().validate(), Ok(()));
        let bad = LockstepParams {
            window_steps: 16,
            ack_every_steps: 16,
            ..LockstepParams::default()
        };
        assert!(bad.validate().is_err());
    }
}
