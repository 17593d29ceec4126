//! The parameter file of the ornithopter suite.
//!
//! One ROS 2 parameter file (`/**: ros__parameters:` at the top) holds every parameter of
//! every node. This crate owns its schema (one struct per section, units in the key names,
//! documented defaults), reads it, applies `--set key=value` / `-p key:=value` overrides and
//! validates it once into a [`Config`] that the nodes take as checked input.
//!
//! Errors name the key by its full dotted path, the offending value and the rule.
#![warn(missing_docs)]

mod body;
mod check;
mod error;
mod flight;
mod kinematics;
mod load;
mod schema;
mod sim;
mod wing;

pub use body::{BodyMode, BodyParams, TailParams};
pub use error::ConfigError;
pub use flight::FlightParams;
pub use kinematics::{
    CrankDirection, DriveMode, DriveParams, KinematicsMode, KinematicsParams, LinkageParams,
    MotorParams,
};
pub use load::{parse_override, Overrides};
pub use schema::Config;
pub use sim::{Coupling, SimParams, AUTO_EXCHANGE_STEP_S, MAX_STEPS_PER_EXCHANGE};
pub use wing::{AeroParams, Projection, StallSampling, TorsionMode, WingParams};
