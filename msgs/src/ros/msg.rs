//! The `ornithopter_msgs/msg/*` types.

use serde::{Deserialize, Serialize};

use super::std_msgs::Header;
use crate::bonds::{STRIPS, TORSION_MODES};

/// Frame of the body's loads (REP-103 body frame at the CG).
pub const BODY_FRAME: &str = "base_link";

/// `MotorState.msg`: mirror of [`crate::bonds::MotorState`] (see it for the fields).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MotorState {
    /// Stamp = step time; frame empty.
    pub header: Header,
    /// V.
    pub voltage_v: f64,
    /// A.
    pub current_a: f64,
    /// rad/s.
    pub motor_speed_radps: f64,
    /// N·m.
    pub motor_torque_nm: f64,
    /// W.
    pub electrical_power_w: f64,
    /// W.
    pub drive_power_w: f64,
    /// rad.
    pub crank_angle_rad: f64,
    /// rad/s.
    pub crank_rate_radps: f64,
    /// J.
    pub energy_in_j: f64,
    /// J.
    pub resistive_loss_j: f64,
    /// J.
    pub friction_loss_j: f64,
    /// J.
    pub stored_energy_j: f64,
    /// J.
    pub flap_work_j: f64,
}

/// `WingState.msg`: mirror of [`crate::bonds::WingState`] (see it for the fields).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct WingState {
    /// Stamp = step time; frame empty.
    pub header: Header,
    /// Per strip, root to tip, rad.
    pub alpha_rad: [f64; STRIPS],
    /// Per strip, nose-up positive, rad.
    pub twist_rad: [f64; STRIPS],
    /// rad.
    pub alpha_tip_rad: f64,
    /// rad.
    pub twist_tip_rad: f64,
    /// W.
    pub flap_power_w: f64,
    /// rad.
    pub modal_rad: [f64; TORSION_MODES],
    /// rad/s.
    pub modal_rate_radps: [f64; TORSION_MODES],
    /// J.
    pub torsion_energy_j: f64,
    /// J.
    pub torsion_damping_loss_j: f64,
    /// J.
    pub torsion_aero_work_j: f64,
}

/// `BodyState.msg`: mirror of [`crate::bonds::BodyState`] (see it for the fields).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct BodyState {
    /// Stamp = step time; frame [`BODY_FRAME`].
    pub header: Header,
    /// Body frame, N.
    pub tail_force_n: [f64; 3],
    /// Body frame, N·m.
    pub tail_torque_nm: [f64; 3],
    /// Body frame, N.
    pub drag_force_n: [f64; 3],
    /// [roll, pitch, yaw], rad.
    pub euler_rad: [f64; 3],
    /// J.
    pub kinetic_energy_j: f64,
    /// J.
    pub potential_energy_j: f64,
    /// J.
    pub external_work_j: f64,
}

/// `PerformanceMetrics.msg`: mirror of [`crate::bonds::CycleMetrics`] (eq 67-70).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PerformanceMetrics {
    /// Stamp = step time at which the cycle was closed.
    pub header: Header,
    /// Cycle index, 0 = first complete cycle.
    pub cycle: u32,
    /// Cycle start, s.
    pub t_start_s: f64,
    /// Cycle end, s.
    pub t_end_s: f64,
    /// 1 / cycle duration, Hz.
    pub frequency_hz: f64,
    /// Mean net Fx (wings + tail + body drag), body frame, N.
    pub mean_fx_n: f64,
    /// Mean Fz (wings + tail), body frame, N.
    pub mean_fz_n: f64,
    /// Mean pitch moment about body y (+ nose-down), N·m.
    pub mean_my_nm: f64,
    /// Mean mechanism → air power, both wings (eq 67), W.
    pub p_flap_w: f64,
    /// Mean Fx·Vx (eq 70), W.
    pub p_useful_w: f64,
    /// p_useful / p_flap (eq 69), dimensionless.
    pub efficiency: f64,
    /// Mean electrical power, both motors, W.
    pub p_elec_w: f64,
    /// p_flap / p_elec, dimensionless.
    pub drivetrain_efficiency: f64,
    /// |energy in − losses − Δstored − flap work| / energy in since t = 0, dimensionless.
    pub energy_audit_residual: f64,
    /// The cycle means moved less than the tolerance from the previous cycle.
    pub steady: bool,
}

/// `PowerFlow.msg`: mirror of [`crate::bonds::PowerFlow`]; arrays are [left, right].
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PowerFlow {
    /// Stamp = step time.
    pub header: Header,
    /// V·I per motor, W.
    pub electrical_in_w: [f64; 2],
    /// ra·I² per motor, W.
    pub resistive_loss_w: [f64; 2],
    /// B·ωm² per motor, W.
    pub friction_loss_w: [f64; 2],
    /// Drive → crank per drivetrain, W.
    pub drive_w: [f64; 2],
    /// Mechanism → air through the hinges, −(Q1·γ̇1 + Q2·γ̇2), per wing, W.
    pub hinge_w: [f64; 2],
    /// Wing → body, F·V + M·ω, per wing, W.
    pub wrench_w: [f64; 2],
    /// Tail → body, W.
    pub tail_w: f64,
    /// Fuselage drag → body (≤ 0), W.
    pub drag_w: f64,
    /// Fx·Vx of the net x force (eq 70), W.
    pub useful_w: f64,
    /// Energy audit residual since t = 0 relative to the energy in, dimensionless.
    pub energy_audit_residual: f64,
    /// Energy the exchange-step coupling created on the hinge bonds since t = 0, J.
    pub coupling_energy_j: f64,
}

/// `StepGrant.msg`: nodes may compute up to and including step `step`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct StepGrant {
    /// Stamp = `step`·h.
    pub header: Header,
    /// Last step index the nodes may compute (inclusive).
    pub step: u64,
    /// Run this grant belongs to.
    pub run_id: u64,
    /// Rollback epoch (0 from the start).
    pub epoch: u32,
    /// First step of the epoch (participants start it from their checkpoint of the step
    /// before, or from their initial state when 0).
    pub resume_step: u64,
    /// Checkpoint interval, steps (0 = none).
    pub checkpoint_every: u64,
    /// Latest checkpoint step every participant has (`u64::MAX`: none).
    pub checkpoint_common: u64,
    /// While an epoch is admitted: the incarnations of the processes it admits.
    pub admitted: Vec<u64>,
}

/// `StepDone.msg`: node `node` has published every output of step `step`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct StepDone {
    /// Stamp = `step`·h.
    pub header: Header,
    /// Fully qualified node name, e.g. `/left/motor`.
    pub node: String,
    /// Step index completed.
    pub step: u64,
    /// Run of the participant.
    pub run_id: u64,
    /// Epoch the participant is in (`u32::MAX`: not joined yet).
    pub epoch: u32,
    /// The participant's process (a new value after a restart).
    pub incarnation: u64,
    /// Latest step whose checkpoint the participant has written (`u64::MAX`: none).
    pub checkpoint: u64,
}

/// `BondWindow.msg`: one node's samples of a bond over one exchange step, step-major
/// (layouts: [`crate::window`]).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct BondWindow {
    /// Stamp = `first_step`·h.
    pub header: Header,
    /// Index k of the window's first step.
    pub first_step: u64,
    /// Layout of `values` (a [`crate::window::Kind`] name).
    pub kind: String,
    /// Values per step.
    pub width: u32,
    /// steps × width values.
    pub values: Vec<f64>,
    /// Run of the sender.
    pub run_id: u64,
    /// Rollback epoch of the sender.
    pub epoch: u32,
}

/// Implements [`RosMessage`] for an `ornithopter_msgs` type.
macro_rules! ros_message {
    ($ty:ident, [$(($name:literal, $kind:literal)),* $(,)?]) => {
        impl super::RosMessage for $ty {
            const TYPE_NAME: &'static str = concat!("ornithopter_msgs/msg/", stringify!($ty));
            const DDS_TYPE_NAME: &'static str =
                concat!("ornithopter_msgs::msg::dds_::", stringify!($ty), "_");
            const FIELDS: &'static [(&'static str, &'static str)] = &[$(($name, $kind)),*];
        }
    };
}

ros_message!(
    MotorState,
    [
        ("header", "std_msgs/Header"),
        ("voltage_v", "float64"),
        ("current_a", "float64"),
        ("motor_speed_radps", "float64"),
        ("motor_torque_nm", "float64"),
        ("electrical_power_w", "float64"),
        ("drive_power_w", "float64"),
        ("crank_angle_rad", "float64"),
        ("crank_rate_radps", "float64"),
        ("energy_in_j", "float64"),
        ("resistive_loss_j", "float64"),
        ("friction_loss_j", "float64"),
        ("stored_energy_j", "float64"),
        ("flap_work_j", "float64"),
    ]
);

ros_message!(
    WingState,
    [
        ("header", "std_msgs/Header"),
        ("alpha_rad", "float64[15]"),
        ("twist_rad", "float64[15]"),
        ("alpha_tip_rad", "float64"),
        ("twist_tip_rad", "float64"),
        ("flap_power_w", "float64"),
        ("modal_rad", "float64[3]"),
        ("modal_rate_radps", "float64[3]"),
        ("torsion_energy_j", "float64"),
        ("torsion_damping_loss_j", "float64"),
        ("torsion_aero_work_j", "float64"),
    ]
);

ros_message!(
    BodyState,
    [
        ("header", "std_msgs/Header"),
        ("tail_force_n", "float64[3]"),
        ("tail_torque_nm", "float64[3]"),
        ("drag_force_n", "float64[3]"),
        ("euler_rad", "float64[3]"),
        ("kinetic_energy_j", "float64"),
        ("potential_energy_j", "float64"),
        ("external_work_j", "float64"),
    ]
);

ros_message!(
    PerformanceMetrics,
    [
        ("header", "std_msgs/Header"),
        ("cycle", "uint32"),
        ("t_start_s", "float64"),
        ("t_end_s", "float64"),
        ("frequency_hz", "float64"),
        ("mean_fx_n", "float64"),
        ("mean_fz_n", "float64"),
        ("mean_my_nm", "float64"),
        ("p_flap_w", "float64"),
        ("p_useful_w", "float64"),
        ("efficiency", "float64"),
        ("p_elec_w", "float64"),
        ("drivetrain_efficiency", "float64"),
        ("energy_audit_residual", "float64"),
        ("steady", "bool"),
    ]
);

ros_message!(
    PowerFlow,
    [
        ("header", "std_msgs/Header"),
        ("electrical_in_w", "float64[2]"),
        ("resistive_loss_w", "float64[2]"),
        ("friction_loss_w", "float64[2]"),
        ("drive_w", "float64[2]"),
        ("hinge_w", "float64[2]"),
        ("wrench_w", "float64[2]"),
        ("tail_w", "float64"),
        ("drag_w", "float64"),
        ("useful_w", "float64"),
        ("energy_audit_residual", "float64"),
        ("coupling_energy_j", "float64"),
    ]
);

ros_message!(
    StepGrant,
    [
        ("header", "std_msgs/Header"),
        ("step", "uint64"),
        ("run_id", "uint64"),
        ("epoch", "uint32"),
        ("resume_step", "uint64"),
        ("checkpoint_every", "uint64"),
        ("checkpoint_common", "uint64"),
        ("admitted", "uint64[]"),
    ]
);

ros_message!(
    StepDone,
    [
        ("header", "std_msgs/Header"),
        ("node", "string"),
        ("step", "uint64"),
        ("run_id", "uint64"),
        ("epoch", "uint32"),
        ("incarnation", "uint64"),
        ("checkpoint", "uint64"),
    ]
);

ros_message!(
    BondWindow,
    [
        ("header", "std_msgs/Header"),
        ("first_step", "uint64"),
        ("kind", "string"),
        ("width", "uint32"),
        ("values", "float64[]"),
        ("run_id", "uint64"),
        ("epoch", "uint32"),
    ]
);
