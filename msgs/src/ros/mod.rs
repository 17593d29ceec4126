//! Rust mirrors of the `ornithopter_msgs` ROS interfaces (`msg/*.msg`).
//!
//! ros2-client sends a message as plain CDR of its serde representation, field by field in
//! declaration order, so each struct here declares exactly the fields of its `.msg` file,
//! in the same order and with the same types (`float64[15]` ↔ `[f64; 15]`, `uint64` ↔ `u64`,
//! `std_msgs/Header` ↔ [`std_msgs::Header`]). Every struct describes itself in
//! [`RosMessage::FIELDS`]; `tests/ros_interfaces.rs` parses the `.msg` files and checks
//! those lists and the serde field order against them.
//!
//! Conversions from and to the bond structs of [`crate::bonds`] are `From` impls: the bond's
//! `stamp_ns` becomes `header.stamp` (split into sec/nanosec, exact), every other field is
//! copied unchanged, so a bond survives the round trip bit for bit.
//!
//! Layout: [`builtin_interfaces`] and [`std_msgs`] mirror the standard types our messages embed,
//! [`msg`] the `ornithopter_msgs` types with their [`RosMessage`] descriptions, and a private
//! `convert` module the bond conversions; the last two, and [`ORNITHOPTER_MSGS`], are derived
//! from the one declaration of each message in the message table (`messages.rs`).

pub mod builtin_interfaces;
mod convert;
pub mod msg;
pub mod std_msgs;

/// A ROS message type mirrored in Rust.
pub trait RosMessage {
    /// ROS type name, e.g. `ornithopter_msgs/msg/MotorState`.
    const TYPE_NAME: &'static str;
    /// DDS type name, e.g. `ornithopter_msgs::msg::dds_::MotorState_`.
    const DDS_TYPE_NAME: &'static str;
    /// `(field name, .msg type)` in wire order, e.g. `("alpha_rad", "float64[15]")`.
    const FIELDS: &'static [(&'static str, &'static str)];
}

messages!(ros_list);
