//! Conversions between the bond structs of [`crate::bonds`] and their ROS mirrors, derived
//! from the message table (`messages.rs`): the bond's `stamp_ns` becomes `header.stamp`
//! (sec/nanosec, exact), every other field is copied unchanged.

messages!(ros_conversions);
