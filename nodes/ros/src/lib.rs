//! The ornithopter node suite over real DDS (ros2-client on RustDDS).
//!
//! Every node is its own DDS participant (one ros2-client `Context` each), discovering its
//! peers as ROS 2 Jazzy's environment says ([`transport::Discovery`]), runs the same library
//! code as the embedded engine in the same order, and takes part in the lock-step of [`protocol`]: `/sim_clock` grants a bounded run-ahead window,
//! nodes act on step k only when they hold every input stamped t_k, and any gap in a
//! stamp sequence is an error naming the topic and the step. See `docs/ros.md`.
#![warn(missing_docs)]

pub mod args;
pub mod checkpoint;
pub mod convert;
pub mod graph;
pub mod launch;
pub mod node;
pub mod node_binary;
pub mod params;
pub mod roster;
pub mod runtime;
pub mod setup_watchdog;
pub mod stop_signal;
pub mod suite;
pub mod topics;
pub mod transport;

/// The lock-step state machines (the `ornithopter_protocol` crate, no DDS).
pub use ornithopter_protocol as protocol;
pub use suite::{run_suite, SuiteError, SuiteOptions};
