//! Bond windows: the samples of one exchange step of a bond packed into one
//! [`BondWindow`] message (`docs/ros.md`, "Bond windows").
//!
//! Each step's sample is a fixed number of `f64` values ([`Pack::WIDTH`]) in the field
//! order of its struct (arrays element by element); the stamps are not sent: step j of a
//! window has t = (first_step + j)·h. Every layout is declared once, by the `packed!` macro below.

use crate::ros::msg::BondWindow;
use crate::ros::std_msgs::Header;
use crate::{
    BodyState, HingeEffort, JointFlow, MotorState, Odometry, WingOutput, WingState, Wrench,
};

/// A struct sent as a fixed number of `f64` per step.
pub trait Pack: Sized {
    /// Values per step.
    const WIDTH: usize;
    /// Appends the values (the stamp excluded).
    fn pack(&self, out: &mut Vec<f64>);
    /// Reads a sample from exactly [`Pack::WIDTH`] values, with the stamp given.
    fn unpack(values: &[f64], stamp_ns: i64) -> Self;
}

/// Declares the layout of a stamped bond struct: its fields in order with their counts.
macro_rules! packed {
    ($ty:ty { $($field:ident: $n:tt),* $(,)? }) => {
        impl Pack for $ty {
            const WIDTH: usize = 0 $(+ $n)*;
            fn pack(&self, out: &mut Vec<f64>) {
                $(packed!(@put out, self.$field, $n);)*
            }
            // The cursor's last advance is not read: the width check covers it.
            #[allow(unused_assignments)]
            fn unpack(values: &[f64], stamp_ns: i64) -> Self {
                let mut at = 0;
                Self {
                    stamp_ns,
                    $($field: packed!(@get values, at, $n),)*
                }
            }
        }
    };
    (@put $out:ident, $e:expr, 1) => {
        $out.push($e)
    };
    (@put $out:ident, $e:expr, $n:tt) => {
        $out.extend_from_slice(&$e)
    };
    (@get $v:ident, $at:ident, 1) => {{
        let x = $v[$at];
        $at += 1;
        x
    }};
    (@get $v:ident, $at:ident, $n:tt) => {{
        let mut a = [0.0; $n];
        a.copy_from_slice(&$v[$at..$at + $n]);
        $at += $n;
        a
    }};
}

packed!(JointFlow {
    gamma_rad: 2,
    dgamma_radps: 2,
    lambda_rad: 1,
    dlambda_radps: 1,
});
packed!(Odometry {
    position_m: 3,
    orientation_xyzw: 4,
    velocity_mps: 3,
    angular_velocity_radps: 3,
});
packed!(HingeEffort { q_nm: 2 });
packed!(Wrench {
    force_n: 3,
    torque_nm: 3,
});
packed!(MotorState {
    voltage_v: 1,
    current_a: 1,
    motor_speed_radps: 1,
    motor_torque_nm: 1,
    electrical_power_w: 1,
    drive_power_w: 1,
    crank_angle_rad: 1,
    crank_rate_radps: 1,
    energy_in_j: 1,
    resistive_loss_j: 1,
    friction_loss_j: 1,
    stored_energy_j: 1,
    flap_work_j: 1,
});
packed!(BodyState {
    tail_force_n: 3,
    tail_torque_nm: 3,
    drag_force_n: 3,
    euler_rad: 3,
    kinetic_energy_j: 1,
    potential_energy_j: 1,
    external_work_j: 1,
});
packed!(WingState {
    alpha_rad: 15,
    twist_rad: 15,
    alpha_tip_rad: 1,
    twist_tip_rad: 1,
    flap_power_w: 1,
    modal_rad: 3,
    modal_rate_radps: 3,
    torsion_energy_j: 1,
    torsion_damping_loss_j: 1,
    torsion_aero_work_j: 1,
});

impl Pack for WingOutput {
    const WIDTH: usize = HingeEffort::WIDTH + Wrench::WIDTH + WingState::WIDTH;
    fn pack(&self, out: &mut Vec<f64>) {
        self.hinge.pack(out);
        self.wrench.pack(out);
        self.state.pack(out);
    }
    fn unpack(values: &[f64], stamp_ns: i64) -> Self {
        let (h, rest) = values.split_at(HingeEffort::WIDTH);
        let (w, s) = rest.split_at(Wrench::WIDTH);
        Self {
            hinge: HingeEffort::unpack(h, stamp_ns),
            wrench: Wrench::unpack(w, stamp_ns),
            state: WingState::unpack(s, stamp_ns),
        }
    }
}

impl<A: Pack, B: Pack> Pack for (A, B) {
    const WIDTH: usize = A::WIDTH + B::WIDTH;
    fn pack(&self, out: &mut Vec<f64>) {
        self.0.pack(out);
        self.1.pack(out);
    }
    fn unpack(values: &[f64], stamp_ns: i64) -> Self {
        let (a, b) = values.split_at(A::WIDTH);
        (A::unpack(a, stamp_ns), B::unpack(b, stamp_ns))
    }
}

impl<A: Pack, B: Pack, C: Pack> Pack for (A, B, C) {
    const WIDTH: usize = A::WIDTH + B::WIDTH + C::WIDTH;
    fn pack(&self, out: &mut Vec<f64>) {
        self.0.pack(out);
        self.1.pack(out);
        self.2.pack(out);
    }
    fn unpack(values: &[f64], stamp_ns: i64) -> Self {
        let (a, rest) = values.split_at(A::WIDTH);
        let (b, c) = rest.split_at(B::WIDTH);
        (
            A::unpack(a, stamp_ns),
            B::unpack(b, stamp_ns),
            C::unpack(c, stamp_ns),
        )
    }
}

/// What a window carries, and the sample type of each layout.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Mechanism → wing: the predicted [`JointFlow`] of each step.
    Flow,
    /// Body → wings: the predicted [`Odometry`] of each step.
    Odometry,
    /// Wing → mechanism, body, observers: per step the [`WingOutput`] and the flows it was
    /// given, `(WingOutput, JointFlow, Odometry)`.
    Effort,
    /// Mechanism → observers: per step `(JointFlow, MotorState)` as the mechanism moved.
    MotorRecord,
    /// Body → observers: per step `(Odometry, BodyState)` as the body moved.
    BodyRecord,
}

impl Kind {
    /// The `kind` string of the message.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Flow => "flow",
            Kind::Odometry => "odometry",
            Kind::Effort => "effort",
            Kind::MotorRecord => "motor_record",
            Kind::BodyRecord => "body_record",
        }
    }
}

/// Sample of an [`Kind::Effort`] window.
pub type EffortSample = (WingOutput, JointFlow, Odometry);
/// Sample of a [`Kind::MotorRecord`] window.
pub type MotorSample = (JointFlow, MotorState);
/// Sample of a [`Kind::BodyRecord`] window.
pub type BodySample = (Odometry, BodyState);

/// A window that does not hold what its topic carries.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum WindowError {
    /// Another layout than the topic's.
    #[error("window of kind `{got}` where `{expected}` was expected")]
    Kind {
        /// The topic's layout.
        expected: &'static str,
        /// What the message says.
        got: String,
    },
    /// The width or the number of values does not fit the layout.
    #[error("window `{kind}` has width {width} and {values} values; the layout needs width {expected} and a whole number of steps")]
    Shape {
        /// Layout.
        kind: &'static str,
        /// Width in the message.
        width: u32,
        /// Values in the message.
        values: usize,
        /// Width of the layout.
        expected: usize,
    },
}

/// Packs `samples` (steps `first_step`, `first_step` + 1, … at step `h_ns`) as a window.
pub fn encode<'a, T: Pack + 'a>(
    kind: Kind,
    first_step: u64,
    h_ns: i64,
    samples: impl IntoIterator<Item = &'a T>,
) -> BondWindow {
    let mut values = Vec::new();
    for s in samples {
        s.pack(&mut values);
    }
    BondWindow {
        header: Header::stamped(first_step as i64 * h_ns, ""),
        first_step,
        kind: kind.name().to_string(),
        width: T::WIDTH as u32,
        values,
        // The sender's run and epoch, set by its lock-step runtime before publishing.
        run_id: 0,
        epoch: 0,
    }
}

/// Unpacks a window of `kind` into `out` (cleared first), stamping step j with
/// (first_step + j)·h.
pub fn decode<T: Pack>(
    msg: &BondWindow,
    kind: Kind,
    h_ns: i64,
    out: &mut Vec<T>,
) -> Result<(), WindowError> {
    if msg.kind != kind.name() {
        return Err(WindowError::Kind {
            expected: kind.name(),
            got: msg.kind.clone(),
        });
    }
    if msg.width as usize != T::WIDTH || !msg.values.len().is_multiple_of(T::WIDTH) {
        return Err(WindowError::Shape {
            kind: kind.name(),
            width: msg.width,
            values: msg.values.len(),
            expected: T::WIDTH,
        });
    }
    out.clear();
    for (j, chunk) in msg.values.chunks_exact(T::WIDTH).enumerate() {
        out.push(T::unpack(chunk, (msg.first_step + j as u64) as i64 * h_ns));
    }
    Ok(())
}

/// Steps in a window (values / width; 0 for a malformed width).
pub fn steps(msg: &BondWindow) -> usize {
    if msg.width == 0 {
        0
    } else {
        msg.values.len() / msg.width as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn distinct<T: Pack>(seed: f64) -> T {
        let values: Vec<f64> = (0..T::WIDTH).map(|i| seed + i as f64 * 0.125).collect();
        T::unpack(&values, 0)
    }

    /// Every layout round-trips exactly, the widths are the field counts of the structs
    /// (JointFlow 6, Odometry 13, MotorState 13, BodyState 15, WingOutput 2 + 6 + 42), and
    /// each value lands in its own field: packing a sample built from distinct values gives
    /// those values back in order (a field listed twice or left out would break it).
    #[test]
    fn layouts_round_trip_every_field() {
        assert_eq!(JointFlow::WIDTH, 6);
        assert_eq!(Odometry::WIDTH, 13);
        assert_eq!(MotorState::WIDTH, 13);
        assert_eq!(BodyState::WIDTH, 15);
        assert_eq!(WingOutput::WIDTH, 50);
        let e: EffortSample = distinct(1.0);
        let msg = encode(Kind::Effort, 40, 125_000, [&e, &e]);
        assert_eq!(msg.values.len(), 2 * EffortSample::WIDTH);
        let expect: Vec<f64> = (0..EffortSample::WIDTH)
            .map(|i| 1.0 + i as f64 * 0.125)
            .collect();
        assert_eq!(&msg.values[..EffortSample::WIDTH], &expect[..]);
        let mut back: Vec<EffortSample> = Vec::new();
        decode(&msg, Kind::Effort, 125_000, &mut back).unwrap();
        assert_eq!(back.len(), 2);
        assert_eq!(back[1].0.hinge.stamp_ns, 41 * 125_000);
        assert_eq!(back[0].0.state.alpha_rad, e.0.state.alpha_rad);
        assert_eq!(back[0].2.orientation_xyzw, e.2.orientation_xyzw);
        assert!(decode::<MotorSample>(&msg, Kind::MotorRecord, 1, &mut Vec::new()).is_err());
        let mut bad = msg.clone();
        bad.values.pop();
        assert!(matches!(
            decode(&bad, Kind::Effort, 1, &mut back),
            Err(WindowError::Shape { .. })
        ));
    }
}
