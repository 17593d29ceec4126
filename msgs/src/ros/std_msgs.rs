//! Mirror of the `std_msgs` types our messages embed.

use serde::{Deserialize, Serialize};

use super::builtin_interfaces::Time;

/// `std_msgs/msg/Header`: stamp and coordinate frame.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Header {
    /// Sim time of the step the message belongs to.
    pub stamp: Time,
    /// Coordinate frame of the data (`base_link`, `odom`, or empty when frameless).
    pub frame_id: String,
}

impl Header {
    /// A header stamped `t_ns` (integer ns) in frame `frame_id`.
    pub fn stamped(t_ns: i64, frame_id: &str) -> Self {
        Self {
            stamp: Time::from_ns(t_ns),
            frame_id: frame_id.to_string(),
        }
    }

    /// The stamp in integer ns.
    pub fn stamp_ns(&self) -> i64 {
        self.stamp.to_ns()
    }
}

impl super::RosMessage for Header {
    const TYPE_NAME: &'static str = "std_msgs/msg/Header";
    const DDS_TYPE_NAME: &'static str = "std_msgs::msg::dds_::Header_";
    const FIELDS: &'static [(&'static str, &'static str)] =
        &[("stamp", "builtin_interfaces/Time"), ("frame_id", "string")];
}
