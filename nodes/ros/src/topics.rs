//! The topic map as built: names, ROS types and QoS of every topic of the suite.
//!
//! QoS classes (see `docs/ros.md`):
//! - **lock-step** (bonds and the per-step reports the aggregator and recorders consume):
//!   reliable, transient-local, keep-last [`LOCKSTEP_DEPTH`]. Transient-local with a history
//!   longer than the run-ahead window means a reader that matches late still receives every
//!   step it has not consumed, so no start-up handshake on matching is needed: the window
//!   (granted by `/sim_clock` from the slowest consumer's acknowledgement) bounds how far any
//!   writer can run ahead of any reader. A reliable writer also serves best-effort readers.
//! - **telemetry** (`/tf`, `/power_flow`, `/clock`): reliable, volatile, keep-last 100 (as
//!   ROS's `/tf`); nobody in the suite waits for them.
//! - **control** (`/sim/grant`, `/sim/status`): reliable, transient-local, keep-last 1 (a late
//!   joiner gets the current grant); `/sim/command`, `/sim/fault` and the voltage commands:
//!   reliable, volatile, keep-last 64 (as `ros2 topic pub` sends by default).
//! - **heartbeat** (`/sim/done`): best-effort, volatile, keep-last 64.

use std::time::Duration;

use ornithopter_msgs::Side;
use ros2_client::qos::{Durability, History, Reliability, WhenFull};
use ros2_client::QosProfile;

pub use ornithopter_protocol::{LOCKSTEP_DEPTH, LOCKSTEP_READER_DEPTH};

/// A topic's ROS type `(package, type)` and QoS.
#[derive(Debug, Clone)]
pub struct TopicSpec {
    /// `("sensor_msgs", "JointState")`: DDS type `sensor_msgs::msg::dds_::JointState_`.
    pub type_name: (&'static str, &'static str),
    /// Writers and readers of the suite use this QoS.
    pub qos: QosProfile,
}

/// How long one `publish` may wait for room in a full reliable send window before the node
/// gets control back (heartbeats, abort checks), then retries.
const WRITE_SLICE: Duration = Duration::from_millis(20);

fn reliable(durability: Durability, depth: usize) -> QosProfile {
    QosProfile::subscription_default()
        .reliability(Reliability::Reliable {
            when_full: WhenFull::Wait(WRITE_SLICE),
        })
        .durability(durability)
        .history(History::KeepLast { depth })
}

/// Lock-step QoS (bonds and per-step reports) of the writers.
pub fn lockstep_qos() -> QosProfile {
    reliable(Durability::TransientLocal, LOCKSTEP_DEPTH)
}

/// Lock-step QoS of the readers: the writers' with a shorter history
/// ([`LOCKSTEP_READER_DEPTH`]; history is not part of QoS matching).
pub fn lockstep_reader_qos() -> QosProfile {
    reliable(Durability::TransientLocal, LOCKSTEP_READER_DEPTH)
}

/// A lock-step spec for any type (benchmarks and tests of the transport).
pub fn lockstep_qos_spec() -> TopicSpec {
    spec(("std_msgs", "Float64"), lockstep_qos())
}

/// Telemetry QoS.
pub fn telemetry_qos() -> QosProfile {
    reliable(Durability::Volatile, 100)
}

/// Latched control QoS (grant, status).
pub fn latched_qos() -> QosProfile {
    reliable(Durability::TransientLocal, 1)
}

/// Command QoS (acknowledgements, commands).
pub fn command_qos() -> QosProfile {
    reliable(Durability::Volatile, 64)
}

/// rcl's service QoS (`rmw_qos_profile_services_default`) for requests and replies:
/// reliable, volatile, keep-last 10. A reply never waits for room in the send window (a
/// client that stopped acknowledging loses its reply, the node goes on).
pub fn service_qos() -> QosProfile {
    QosProfile::subscription_default()
        .reliability(Reliability::Reliable {
            when_full: WhenFull::Wait(Duration::ZERO),
        })
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 10 })
}

/// Heartbeat QoS (`/sim/done`): best-effort, volatile, keep-last 64. A lost sample is
/// repaired by the next heartbeat (every 0.2 s, carrying the latest completed step), and no
/// reliable send window can silence a participant's heartbeats.
pub fn heartbeat_qos() -> QosProfile {
    QosProfile::subscription_default()
        .reliability(Reliability::BestEffort)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 64 })
}

fn spec(type_name: (&'static str, &'static str), qos: QosProfile) -> TopicSpec {
    TopicSpec { type_name, qos }
}

/// `sensor_msgs/JointState`, telemetry (at least one sample per exchange step).
pub fn joint_state() -> TopicSpec {
    spec(("sensor_msgs", "JointState"), telemetry_qos())
}
/// `geometry_msgs/WrenchStamped`, telemetry (at least one sample per exchange step).
pub fn wrench() -> TopicSpec {
    spec(("geometry_msgs", "WrenchStamped"), telemetry_qos())
}
/// `nav_msgs/Odometry`, telemetry (at least one sample per exchange step).
pub fn odometry() -> TopicSpec {
    spec(("nav_msgs", "Odometry"), telemetry_qos())
}
/// `ornithopter_msgs/MotorState`, telemetry (at least one sample per exchange step).
pub fn motor_state() -> TopicSpec {
    spec(("ornithopter_msgs", "MotorState"), telemetry_qos())
}
/// `ornithopter_msgs/WingState`, telemetry (at least one sample per exchange step).
pub fn wing_state() -> TopicSpec {
    spec(("ornithopter_msgs", "WingState"), telemetry_qos())
}
/// `ornithopter_msgs/BodyState`, telemetry (at least one sample per exchange step).
pub fn body_state() -> TopicSpec {
    spec(("ornithopter_msgs", "BodyState"), telemetry_qos())
}
/// A bond window (`ornithopter_msgs/BondWindow`): lock-step QoS, for its writers.
pub fn bond_window() -> TopicSpec {
    spec(("ornithopter_msgs", "BondWindow"), lockstep_qos())
}

/// A bond window for its readers (lock-step QoS with the readers' history).
pub fn bond_window_reader() -> TopicSpec {
    spec(("ornithopter_msgs", "BondWindow"), lockstep_reader_qos())
}
/// `std_msgs/Float64` voltage command.
pub fn voltage_cmd() -> TopicSpec {
    spec(("std_msgs", "Float64"), command_qos())
}
/// `tf2_msgs/TFMessage` on `/tf`.
pub fn tf() -> TopicSpec {
    spec(("tf2_msgs", "TFMessage"), telemetry_qos())
}
/// `rosgraph_msgs/Clock` on `/clock`.
pub fn clock() -> TopicSpec {
    spec(("rosgraph_msgs", "Clock"), telemetry_qos())
}
/// `ornithopter_msgs/PowerFlow` on `/power_flow`.
pub fn power_flow() -> TopicSpec {
    spec(("ornithopter_msgs", "PowerFlow"), telemetry_qos())
}
/// `ornithopter_msgs/PerformanceMetrics` on `/performance`: transient-local, so a late
/// subscriber still gets the recent cycles.
pub fn performance() -> TopicSpec {
    spec(
        ("ornithopter_msgs", "PerformanceMetrics"),
        reliable(Durability::TransientLocal, 256),
    )
}
/// `ornithopter_msgs/StepGrant` on `/sim/grant`.
pub fn grant() -> TopicSpec {
    spec(("ornithopter_msgs", "StepGrant"), latched_qos())
}
/// `ornithopter_msgs/StepDone` on `/sim/done`.
pub fn done() -> TopicSpec {
    spec(("ornithopter_msgs", "StepDone"), heartbeat_qos())
}
/// `std_msgs/String` on `/sim/command`.
pub fn command() -> TopicSpec {
    spec(("std_msgs", "String"), command_qos())
}
/// `std_msgs/String` on `/sim/fault`: a participant's own fatal error, for the sim clock.
pub fn fault() -> TopicSpec {
    spec(("std_msgs", "String"), command_qos())
}
/// `std_msgs/String` on `/sim/status`.
pub fn status() -> TopicSpec {
    spec(("std_msgs", "String"), latched_qos())
}

/// Topic names. Absolute, so remaps see the documented names.
pub mod name {
    use super::Side;

    /// `/clock`.
    pub const CLOCK: &str = "/clock";
    /// `/tf`.
    pub const TF: &str = "/tf";
    /// `/body/odom`.
    pub const ODOM: &str = "/body/odom";
    /// `/body/state`.
    pub const BODY_STATE: &str = "/body/state";
    /// `/performance`.
    pub const PERFORMANCE: &str = "/performance";
    /// `/power_flow`.
    pub const POWER_FLOW: &str = "/power_flow";
    /// `/sim/grant`: the run-ahead window.
    pub const GRANT: &str = "/sim/grant";
    /// `/sim/done`: acknowledgements and heartbeats of every participant.
    pub const DONE: &str = "/sim/done";
    /// `/sim/command`: `pause`, `resume`, `step [N]`, `stop`.
    pub const COMMAND: &str = "/sim/command";
    /// `/sim/fault`: `NODE: reason` of a participant that failed.
    pub const FAULT: &str = "/sim/fault";
    /// `/sim/status`: human-readable state of the run.
    pub const STATUS: &str = "/sim/status";

    /// Mechanism → wing: predicted flows of each exchange step.
    pub fn flow_window(side: Side) -> String {
        format!("/{}/motor/flow_window", side.name())
    }
    /// Wing → mechanism, body, observers: efforts of each exchange step.
    pub fn effort_window(side: Side) -> String {
        format!("/{}/wing/effort_window", side.name())
    }
    /// Mechanism → observers: its record of each exchange step.
    pub fn motor_record(side: Side) -> String {
        format!("/{}/motor/record", side.name())
    }
    /// Body → wings: predicted odometry of each exchange step.
    pub const ODOM_WINDOW: &str = "/body/odom_window";
    /// Body → observers: its record of each exchange step.
    pub const BODY_RECORD: &str = "/body/record";

    /// `/{side}/motor/voltage_cmd`.
    pub fn voltage_cmd(side: Side) -> String {
        format!("/{}/motor/voltage_cmd", side.name())
    }
    /// `/{side}/motor/state`.
    pub fn motor_state(side: Side) -> String {
        format!("/{}/motor/state", side.name())
    }
    /// `/{side}/wing/joint_states`.
    pub fn joint_states(side: Side) -> String {
        format!("/{}/wing/joint_states", side.name())
    }
    /// `/{side}/wing/hinge_efforts`.
    pub fn hinge_efforts(side: Side) -> String {
        format!("/{}/wing/hinge_efforts", side.name())
    }
    /// `/{side}/wing/wrench`.
    pub fn wrench(side: Side) -> String {
        format!("/{}/wing/wrench", side.name())
    }
    /// `/{side}/wing/state`.
    pub fn wing_state(side: Side) -> String {
        format!("/{}/wing/state", side.name())
    }
}

/// Names (fully qualified) of the participants that are not nodes of the roster
/// ([`crate::roster`] lists those).
pub mod node {
    /// `/sim_clock`.
    pub const SIM_CLOCK: &str = "/sim_clock";
    /// The in-process recorder of [`crate::run_suite`].
    pub const OBSERVER: &str = "/suite_observer";
}
