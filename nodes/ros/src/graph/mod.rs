//! ROS graph conventions beyond pub/sub that a Jazzy user relies on (docs/ros.md, ROS graph
//! conventions): node logs on `/rosout`, the parameter services.

pub mod parameters;
pub mod rosout;
