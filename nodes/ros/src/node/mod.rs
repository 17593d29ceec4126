//! The participants of the suite, each a [`Stepper`](crate::runtime::Stepper) over the
//! physics library code (or, for the clock, over [`ClockCore`](crate::protocol::ClockCore)).

pub mod aggregator;
pub mod body;
pub mod clock;
pub mod frames;
pub mod motor;
pub mod recorder;
pub mod wing;
