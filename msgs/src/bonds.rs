//! Bond messages: what one node tells another at step time `stamp_ns`.
//!
//! Frames and units: SI, REP-103 body frame (x forward, y left, z up) at the body CG,
//! world frame ENU. Angles in radians.

use serde::{Deserialize, Serialize};

/// Strips per half-wing: 5 on the inner section, 10 on the outer (docs/model.md "Wing geometry").
pub const STRIPS: usize = 15;
/// Strips on the inner section.
pub const INNER_STRIPS: usize = 5;
/// Torsion modes kept (eq 63-66).
pub const TORSION_MODES: usize = 3;

/// Which half-wing (and its motor and mechanism).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Side {
    /// +y side of the body.
    Left,
    /// −y side of the body.
    Right,
}

impl Side {
    /// Both sides, left first (the fixed order of every loop over wings).
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// +1 for left, −1 for right: the sign of body y of this wing's span direction.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    /// `left` or `right`: the ROS namespace of this side's nodes.
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }

    /// 0 for left, 1 for right.
    pub fn index(self) -> usize {
        match self {
            Side::Left => 0,
            Side::Right => 1,
        }
    }
}

/// Flow bond mechanism → wing: the joint angles and rates at the step time.
///
/// `gamma_rad[0]` = γ1, inner section's flapping angle about body x (up positive on each
/// side, the right wing mirrored); `gamma_rad[1]` = γ2, outer section relative to the inner.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct JointFlow {
    /// Step time, ns.
    pub stamp_ns: i64,
    /// [γ1, γ2], rad.
    pub gamma_rad: [f64; 2],
    /// [γ̇1, γ̇2], rad/s.
    pub dgamma_radps: [f64; 2],
    /// Crank angle λ (unwrapped), rad.
    pub lambda_rad: f64,
    /// Crank rate λ̇, rad/s.
    pub dlambda_radps: f64,
}

/// Effort bond wing → mechanism: aerodynamic generalised forces on γ1 and γ2.
///
/// Q1 = Σ_all strips dF·∂r/∂γ1, Q2 = Σ_outer strips dF·∂r/∂γ2, so that
/// Q1·γ̇1 + Q2·γ̇2 is the power the air delivers to the mechanism.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct HingeEffort {
    /// Step time, ns.
    pub stamp_ns: i64,
    /// [Q1, Q2], N·m.
    pub q_nm: [f64; 2],
}

/// Effort bond wing → body: force and moment of one wing's air loads at the body CG, body frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Wrench {
    /// Step time, ns.
    pub stamp_ns: i64,
    /// Force, N.
    pub force_n: [f64; 3],
    /// Moment about the CG, N·m.
    pub torque_nm: [f64; 3],
}

/// Flow bond body → wings: pose in the world frame and twist in the body frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Odometry {
    /// Step time, ns.
    pub stamp_ns: i64,
    /// CG position in the world (ENU) frame, m.
    pub position_m: [f64; 3],
    /// Attitude body → world as a unit quaternion [x, y, z, w].
    pub orientation_xyzw: [f64; 4],
    /// CG velocity in the body frame, m/s.
    pub velocity_mps: [f64; 3],
    /// Angular velocity in the body frame, rad/s.
    pub angular_velocity_radps: [f64; 3],
}

/// The body's own loads and energies at the step time (tail and fuselage drag).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct BodyState {
    /// Step time, ns.
    pub stamp_ns: i64,
    /// Tail force at the CG, body frame, N.
    pub tail_force_n: [f64; 3],
    /// Tail moment about the CG, body frame, N·m.
    pub tail_torque_nm: [f64; 3],
    /// Fuselage parasite drag force, body frame, N.
    pub drag_force_n: [f64; 3],
    /// Roll φ, pitch θ, yaw ψ (eq 31-37 convention: world = Ψ·Θ·Φ·body), rad.
    pub euler_rad: [f64; 3],
    /// Translational + rotational kinetic energy, J.
    pub kinetic_energy_j: f64,
    /// Gravitational potential energy m·g·z, J.
    pub potential_energy_j: f64,
    /// Work done on the body by all external loads except gravity since t = 0, J.
    pub external_work_j: f64,
}

/// Motor, gear and crank state of one wing's drivetrain, with its energy accounts.
///
/// Balance: `energy_in_j` = `resistive_loss_j` + `friction_loss_j` plus
/// (`stored_energy_j` − initial) plus `flap_work_j`, where `flap_work_j` is the work the
/// mechanism did against the hinge efforts (= −∫(Q1·γ̇1 + Q2·γ̇2) dt as the mechanism saw them).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct MotorState {
    /// Step time, ns.
    pub stamp_ns: i64,
    /// Terminal voltage, V.
    pub voltage_v: f64,
    /// Armature current, A.
    pub current_a: f64,
    /// Rotor speed ωm = N·λ̇, rad/s.
    pub motor_speed_radps: f64,
    /// Electromagnetic torque Kt·I at the rotor, N·m.
    pub motor_torque_nm: f64,
    /// Electrical input power V·I, W.
    pub electrical_power_w: f64,
    /// Mechanical power the drive delivers to the crank, W (flow-source power in `ideal`).
    pub drive_power_w: f64,
    /// Crank angle λ, rad.
    pub crank_angle_rad: f64,
    /// Crank rate λ̇, rad/s.
    pub crank_rate_radps: f64,
    /// ∫ input power dt (electrical; the flow source's in `ideal`), J.
    pub energy_in_j: f64,
    /// ∫ ra·I² dt, J.
    pub resistive_loss_j: f64,
    /// ∫ B·ωm² dt, J.
    pub friction_loss_j: f64,
    /// ½La·I² + ½Jeff(λ)·λ̇², J.
    pub stored_energy_j: f64,
    /// Work done by the mechanism on the air through the hinges, J.
    pub flap_work_j: f64,
}

/// Aerodynamic and elastic state of one half-wing at the step time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WingState {
    /// Step time, ns.
    pub stamp_ns: i64,
    /// Angle of attack of each strip, root to tip, rad.
    pub alpha_rad: [f64; STRIPS],
    /// Elastic twist of each strip (nose-up positive), rad.
    pub twist_rad: [f64; STRIPS],
    /// Angle of attack of the tip strip, rad.
    pub alpha_tip_rad: f64,
    /// Elastic twist at the tip (s = b), rad.
    pub twist_tip_rad: f64,
    /// Power delivered by the mechanism to the air, P_flap = −(Q1·γ̇1 + Q2·γ̇2), W.
    pub flap_power_w: f64,
    /// Modal coordinates Yj, rad.
    pub modal_rad: [f64; TORSION_MODES],
    /// Modal rates Ẏj, rad/s.
    pub modal_rate_radps: [f64; TORSION_MODES],
    /// Kinetic + elastic energy of the torsion modes, J.
    pub torsion_energy_j: f64,
    /// ∫ modal damping power dt, J.
    pub torsion_damping_loss_j: f64,
    /// ∫ aerodynamic torque · twist rate dt (work of the air on the twist), J.
    pub torsion_aero_work_j: f64,
}

impl Default for WingState {
    fn default() -> Self {
        Self {
            stamp_ns: 0,
            alpha_rad: [0.0; STRIPS],
            twist_rad: [0.0; STRIPS],
            alpha_tip_rad: 0.0,
            twist_tip_rad: 0.0,
            flap_power_w: 0.0,
            modal_rad: [0.0; TORSION_MODES],
            modal_rate_radps: [0.0; TORSION_MODES],
            torsion_energy_j: 0.0,
            torsion_damping_loss_j: 0.0,
            torsion_aero_work_j: 0.0,
        }
    }
}

/// What a wing answers to its flows at one step.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct WingOutput {
    /// Effort back to the mechanism.
    pub hinge: HingeEffort,
    /// Effort on the body.
    pub wrench: Wrench,
    /// Report.
    pub state: WingState,
}

/// Everything published at one step, in the fixed order of the lock-step:
/// what the aggregator and the recorders consume (left first, then right).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct StepFrame {
    /// Step time, ns.
    pub stamp_ns: i64,
    /// Mechanism flows, [left, right].
    pub joints: [JointFlow; 2],
    /// Motor states, [left, right].
    pub motors: [MotorState; 2],
    /// Body flow.
    pub odometry: Odometry,
    /// Body loads.
    pub body: BodyState,
    /// Wing answers, [left, right].
    pub wings: [WingOutput; 2],
    /// Terminal voltage applied from this step on, [left, right], V.
    pub voltage_v: [f64; 2],
    /// The mechanism flows as the wings were given them (the prediction of the exchange
    /// step; equal to `joints` where the flows do not depend on the efforts), [left, right].
    pub seen_joints: [JointFlow; 2],
    /// The body odometry as the wings were given it (the prediction of the exchange step).
    pub seen_odometry: Odometry,
}

/// Performance of one flapping cycle (eq 67-70), published on `/performance`.
///
/// Means are time averages over the cycle [t_start_s, t_end_s), cut where the left crank
/// angle crosses a multiple of 2π (interpolated).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct CycleMetrics {
    /// Cycle index, 0 for the first complete cycle.
    pub cycle: u32,
    /// Start of the cycle, s.
    pub t_start_s: f64,
    /// End of the cycle, s.
    pub t_end_s: f64,
    /// 1 / cycle duration, Hz.
    pub frequency_hz: f64,
    /// Mean net propulsive force along body x (wings + tail + body drag), N.
    pub mean_fx_n: f64,
    /// Mean vertical force along body z (wings + tail), N.
    pub mean_fz_n: f64,
    /// Mean pitch moment about body y (REP-103: + is nose-down), N·m.
    pub mean_my_nm: f64,
    /// Mean flapping power the mechanisms deliver to the air, both wings (eq 67), W.
    pub p_flap_w: f64,
    /// Mean useful power, mean(Fx·Vx) (eq 70), W.
    pub p_useful_w: f64,
    /// Propulsive efficiency P_useful / P_flap (eq 69).
    pub efficiency: f64,
    /// Mean electrical power of both motors (V·I), W.
    pub p_elec_w: f64,
    /// Drivetrain efficiency P_flap / P_elec.
    pub drivetrain_efficiency: f64,
    /// |energy in − losses − Δstored − flap work| / energy in, both drivetrains, since t = 0.
    pub energy_audit_residual: f64,
    /// The cycle's means moved less than `sim.steady_tolerance` from the previous cycle's.
    pub steady: bool,
}

/// Power on every bond at one step, W (positive in the direction named), and the audit.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PowerFlow {
    /// Step time, ns.
    pub stamp_ns: i64,
    /// Electrical power into each motor, V·I, [left, right].
    pub electrical_in_w: [f64; 2],
    /// Armature resistive loss ra·I², [left, right].
    pub resistive_loss_w: [f64; 2],
    /// Rotor friction loss B·ωm², [left, right].
    pub friction_loss_w: [f64; 2],
    /// Mechanical power delivered to the crank by the drive, [left, right].
    pub drive_w: [f64; 2],
    /// Mechanism → air through the hinges, P_flap = −(Q1·γ̇1 + Q2·γ̇2), [left, right].
    pub hinge_w: [f64; 2],
    /// Wing → body, F·V + M·ω, [left, right].
    pub wrench_w: [f64; 2],
    /// Tail → body, F·V + M·ω.
    pub tail_w: f64,
    /// Fuselage drag → body, F·V (≤ 0).
    pub drag_w: f64,
    /// Useful propulsive power Fx·Vx of the net x force (eq 70).
    pub useful_w: f64,
    /// Energy audit residual of both drivetrains since t = 0, relative to the energy in.
    pub energy_audit_residual: f64,
    /// Energy the exchange-step coupling created on the hinge bonds since t = 0, J
    /// (`docs/coupling.md`, "Energy").
    pub coupling_energy_j: f64,
}
