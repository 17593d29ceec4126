//! Messages of the ornithopter suite.
//!
//! [`bonds`] holds the power bonds exchanged every lock-step step (efforts and flows) and
//! the node state reports. They are plain data, identical in the embedded engine and on
//! DDS, where the transport maps them to standard ROS messages (`sensor_msgs/JointState`,
//! `geometry_msgs/WrenchStamped`, `nav_msgs/Odometry`) or to the `ornithopter_msgs`
//! interfaces of `msg/`, mirrored field by field in [`ros`] (with `From` conversions from
//! and to the bond structs).
//!
//! Each message is declared once, in the table of `messages.rs`; the bond struct, its
//! bond-window layout, its ROS mirror with the field list and the conversions are derived
//! from that declaration (`declare.rs`).
#![warn(missing_docs)]

#[macro_use]
mod declare;
#[macro_use]
mod messages;

pub mod bonds;
pub mod ros;
pub mod type_hash;
pub mod window;

pub use bonds::*;

mod error;
pub use error::NumericalError;
