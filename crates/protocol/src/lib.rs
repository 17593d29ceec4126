//! The lock-step protocol as pure state machines (no DDS, no clock reads: wall time is
//! passed in as a [`Duration`](std::time::Duration) since an origin the caller chose).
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

mod clock_core;
mod command;
mod params;
mod stamps;

pub use clock_core::{ClockCore, ClockFault, ClockState};
pub use command::SimCommand;
pub use params::{LockstepParams, LOCKSTEP_DEPTH};
pub use stamps::{ProtocolError, StampSequence, NO_STEP};
