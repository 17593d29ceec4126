//! The deterministic lock-step of the suite and its embedded (one process, no DDS) engine.
//!
//! Sim time is an integer number of nanoseconds, t_k = k·h. The nodes exchange their bonds
//! every exchange step H = M·h ([`coupling`]); as seen from step k:
//! 1. the nodes whose outputs depend only on their state publish their flows: each
//!    mechanism's [`JointFlow`](ornithopter_msgs::JointFlow) and motor state, the body's
//!    odometry and loads;
//! 2. each wing answers with its efforts at the same t_k;
//! 3. the frame of t_k goes to the observers (aggregator, recorders);
//! 4. every node advances its own state from t_k to t_k+1 with the inputs of t_k.
//!
//! Nodes talk only through these bond messages; the DDS suite runs the same calls in the
//! same order on the messages it receives, so both transports give the same frames.
#![warn(missing_docs)]

mod command;
pub mod coupling;
mod engine;
pub mod ladder;
mod steady;
mod symmetry;

pub use command::{check_voltage, VoltageRejected};
pub use coupling::{
    respond_window, BodyPort, Extrapolator, ExtrapolatorState, MechanismPort, PortState, Schedule,
    StateError,
};
pub use engine::{assemble, run_embedded, Control, Engine, EngineError, EngineState, RunSummary};
pub use steady::{run_to_steady, SteadyOutcome};
