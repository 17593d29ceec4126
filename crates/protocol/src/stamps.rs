//! Stamp sequences: every lock-step input is the sequence t_0, t_1, … (t_k = k·h), and the
//! next sample must carry exactly the next stamp.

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
}
