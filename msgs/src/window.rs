//! Bond windows: the samples of one exchange step of a bond packed into one
//! [`BondWindow`] message (`docs/ros.md`, "Bond windows").
//!
//! Each step's sample is a fixed number of `f64` values ([`Pack::WIDTH`]) in the field
//! order of its struct (arrays element by element); the stamps are not sent: step j of a
//! window has t = (first_step + j)·h. Every bond's layout follows from its one declaration in the
//! message table (`messages.rs`); the composite samples below concatenate those.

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

// Every stamped bond's layout: its declared fields in order (the message table).
messages!(pack_impls);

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
    /// (JointFlow 6, Odometry 13, MotorState 13, BodyState 15, WingOutput 2 + 6 + 43), and
    /// each value lands in its own field: packing a sample built from distinct values gives
    /// those values back in order (a field listed twice or left out would break it).
    #[test]
    fn layouts_round_trip_every_field() {
        assert_eq!(JointFlow::WIDTH, 6);
        assert_eq!(Odometry::WIDTH, 13);
        assert_eq!(MotorState::WIDTH, 13);
        assert_eq!(BodyState::WIDTH, 15);
        assert_eq!(WingOutput::WIDTH, 51);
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
