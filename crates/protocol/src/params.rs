//! The tuning of the lock-step: run-ahead window, acknowledgement interval, timeouts.

use std::time::Duration;

/// History of the lock-step topics, samples. Must exceed the run-ahead window plus the
/// acknowledgement interval (checked by [`LockstepParams::validate`]).
pub const LOCKSTEP_DEPTH: usize = 1024;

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

#[cfg(test)]
mod tests {
    use super::*;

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
