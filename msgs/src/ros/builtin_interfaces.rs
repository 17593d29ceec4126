//! Mirror of the `builtin_interfaces` package.

use serde::{Deserialize, Serialize};

/// Nanoseconds per second.
const NS_PER_S: i64 = 1_000_000_000;

/// `builtin_interfaces/msg/Time`: seconds and nanoseconds since the epoch (sim time here).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default, Serialize, Deserialize,
)]
pub struct Time {
    /// Whole seconds, s (negative before the epoch).
    pub sec: i32,
    /// Nanoseconds within the second, ns, in [0, 1e9).
    pub nanosec: u32,
}

impl Time {
    /// Splits an integer time in ns into sec/nanosec (floor division, so `nanosec` is
    /// always in [0, 1e9)). Exact for |t| < 2³¹ s ≈ 68 years; beyond that the time
    /// saturates at the representable extreme.
    pub fn from_ns(t_ns: i64) -> Self {
        let sec = t_ns.div_euclid(NS_PER_S);
        let nanosec = t_ns.rem_euclid(NS_PER_S);
        if sec > i64::from(i32::MAX) {
            Self {
                sec: i32::MAX,
                nanosec: (NS_PER_S - 1) as u32,
            }
        } else if sec < i64::from(i32::MIN) {
            Self {
                sec: i32::MIN,
                nanosec: 0,
            }
        } else {
            // Both casts are in range: checked above, and 0 ≤ nanosec < 1e9 < 2³².
            Self {
                sec: sec as i32,
                nanosec: nanosec as u32,
            }
        }
    }

    /// The time in integer ns (exact inverse of [`Time::from_ns`] inside its range).
    pub fn to_ns(self) -> i64 {
        i64::from(self.sec) * NS_PER_S + i64::from(self.nanosec)
    }
}

impl super::RosMessage for Time {
    const TYPE_NAME: &'static str = "builtin_interfaces/msg/Time";
    const DDS_TYPE_NAME: &'static str = "builtin_interfaces::msg::dds_::Time_";
    const FIELDS: &'static [(&'static str, &'static str)] =
        &[("sec", "int32"), ("nanosec", "uint32")];
}

#[cfg(test)]
mod tests {
    use super::Time;

    /// Time::from_ns is floor division by 1e9, so: 1.5 s → (1, 5e8); −1 ns → (−1, 999 999 999)
    /// (−1 s + 0.999999999 s = −1 ns); and to_ns inverts it exactly (integer arithmetic).
    #[test]
    fn time_splits_ns_exactly() {
        assert_eq!(
            Time::from_ns(1_500_000_000),
            Time {
                sec: 1,
                nanosec: 500_000_000
            }
        );
        assert_eq!(
            Time::from_ns(-1),
            Time {
                sec: -1,
                nanosec: 999_999_999
            }
        );
        for t in [
            0,
            1,
            999_999_999,
            1_000_000_000,
            123_456_789_012,
            -1_000_000_001,
        ] {
            assert_eq!(Time::from_ns(t).to_ns(), t);
        }
        let max = i64::from(i32::MAX) * 1_000_000_000 + 999_999_999;
        assert_eq!(Time::from_ns(max).to_ns(), max);
        // One ns past the range saturates at the largest representable time.
        assert_eq!(Time::from_ns(max + 1).to_ns(), max);
        let min = i64::from(i32::MIN) * 1_000_000_000;
        assert_eq!(Time::from_ns(min - 1).to_ns(), min);
    }
}
