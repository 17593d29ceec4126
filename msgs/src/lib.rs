//! Messages of the ornithopter suite.
//!
//! [`bonds`] holds the power bonds exchanged every lock-step step (efforts and flows) and
//! the node state reports. They are plain data, identical in the embedded engine and on
//! DDS, where the transport maps them to standard ROS messages (`sensor_msgs/JointState`,
//! `geometry_msgs/WrenchStamped`, `nav_msgs/Odometry`) or to the `ornithopter_msgs`
//! interfaces of `msg/`, mirrored field by field in [`ros`] (with `From` conversions from
//! and to the bond structs).
#![warn(missing_docs)]

pub mod bonds;
pub mod ros;
pub mod type_hash;
pub mod window;

pub use bonds::*;

mod error;
pub use error::NumericalError;
