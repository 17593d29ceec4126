//! Bond messages: what one node tells another at step time `stamp_ns`.
//!
//! Frames and units: SI, REP-103 body frame (x forward, y left, z up) at the body CG,
//! world frame ENU. Angles in radians. The bond structs themselves are declared once, with
//! their ROS mirrors, in the message table (`messages.rs`); this module holds the
//! composites ([`WingOutput`], [`StepFrame`]) and the constants they share.

use serde::{Deserialize, Serialize};

/// Strips per half-wing: 5 on the inner section, 10 on the outer (docs/model.md "Wing geometry").
pub const STRIPS: usize = 15;
/// Strips on the inner section.
pub const INNER_STRIPS: usize = 5;
/// Torsion modes kept (eq 63-66).
pub const TORSION_MODES: usize = 3;
// The `WingState` declaration (and `msg/WingState.msg`) spells these lengths as literals.
const _: () = assert!(
    STRIPS == 15 && TORSION_MODES == 3,
    "WingState's arrays in messages.rs and msg/WingState.msg follow STRIPS and TORSION_MODES"
);

/// World frame of the odometry and the `/tf` root (REP-105).
pub const ODOM_FRAME: &str = "odom";
/// Body frame (REP-103, at the CG): the frame of the body's loads and of the wing wrenches.
pub const BODY_FRAME: &str = "base_link";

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

messages!(bond_structs);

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

/// 1/(t_now − t_before), 1/s: the factor of the backward difference of an effort sampled at
/// two step starts (ns), or `None` without an earlier sample or where no time has passed.
/// The wing's modal forcing, the body's wing wrench and the drivetrain's hinge efforts are
/// taken linear over a step with it (docs/convergence.md, "The free body").
#[inline]
pub fn backward_difference_per_s(before_ns: Option<i64>, now_ns: i64) -> Option<f64> {
    let before = before_ns?;
    (now_ns > before).then(|| 1e9 / (now_ns - before) as f64)
}

/// A load component of the other half-wing: −x, with a zero kept +0. A wing's load sums
/// accumulate from +0, and a sum that starts at +0 is never −0 in round-to-nearest, so the
/// other side's sum of the negated terms is −x for x ≠ 0 and +0 for x = 0: `0.0 - x`, which
/// no optimisation folds into `-x`.
#[inline]
pub fn reflected_sum(x: f64) -> f64 {
    0.0 - x
}

/// A half-wing's load sums (force, moment about the CG) as the other half-wing's under the
/// reflection y → −y: the force changes sign in y, the moment (an axial vector) in x and z,
/// each as [`reflected_sum`].
pub fn reflected_load(force: [f64; 3], torque: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let r = reflected_sum;
    (
        [force[0], r(force[1]), force[2]],
        [r(torque[0]), torque[1], r(torque[2])],
    )
}

impl Wrench {
    /// The other half-wing's wrench in symmetric flight ([`reflected_load`]).
    pub fn mirrored(&self) -> Self {
        let (force_n, torque_nm) = reflected_load(self.force_n, self.torque_nm);
        Self {
            stamp_ns: self.stamp_ns,
            force_n,
            torque_nm,
        }
    }
}

impl WingOutput {
    /// The other half-wing's answer in symmetric flight: the reflection y → −y of the body
    /// frame maps one half-wing's flows, state and loads onto the other's, so the hinge
    /// efforts and the report are the same numbers and the wrench is reflected
    /// ([`Wrench::mirrored`]). The right wing's own result, bit for bit (docs/coupling.md,
    /// "Symmetric flight").
    pub fn mirrored(&self) -> Self {
        Self {
            wrench: self.wrench.mirrored(),
            ..*self
        }
    }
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
