//! Bond structs ↔ standard ROS messages (`ros2-interfaces-jazzy` structs, CDR by field order).
//!
//! Every conversion copies the f64 values unchanged and puts the bond's `stamp_ns` in
//! `header.stamp` (sec/nanosec, exact), so a bond survives the round trip bit for bit; the
//! DDS run therefore feeds the node code exactly the values the embedded engine does.

use ornithopter_msgs::ros::builtin_interfaces::Time as MsgTime;
use ornithopter_msgs::{HingeEffort, JointFlow, Odometry, Side, Wrench};
use ros2_interfaces_jazzy::builtin_interfaces::msg::Time;
use ros2_interfaces_jazzy::geometry_msgs::msg::{
    Point, Pose, PoseWithCovariance, Quaternion, Transform, TransformStamped, Twist,
    TwistWithCovariance, Vector3, Wrench as RosWrench, WrenchStamped,
};
use ros2_interfaces_jazzy::nav_msgs::msg::Odometry as RosOdometry;
use ros2_interfaces_jazzy::sensor_msgs::msg::JointState;
use ros2_interfaces_jazzy::std_msgs::msg::Header;

/// The frames of the bonds (defined with the bonds, `ornithopter_msgs`).
pub use ornithopter_msgs::{BODY_FRAME, ODOM_FRAME};

/// `builtin_interfaces/Time` of an integer-ns sim time (exact).
pub fn time(t_ns: i64) -> Time {
    let t = MsgTime::from_ns(t_ns);
    Time {
        sec: t.sec,
        nanosec: t.nanosec,
    }
}

/// Integer ns of a `builtin_interfaces/Time`.
pub fn time_ns(t: &Time) -> i64 {
    MsgTime {
        sec: t.sec,
        nanosec: t.nanosec,
    }
    .to_ns()
}

fn header(t_ns: i64, frame: &str) -> Header {
    Header {
        stamp: time(t_ns),
        frame_id: frame.to_string(),
    }
}

fn v3(a: [f64; 3]) -> Vector3 {
    Vector3 {
        x: a[0],
        y: a[1],
        z: a[2],
    }
}

fn a3(v: &Vector3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Joint names of one side's flow bond: `{side}_root_joint` (γ1), `{side}_mid_joint` (γ2),
/// `{side}_crank_joint` (λ).
pub fn joint_names(side: Side) -> Vec<String> {
    ["root", "mid", "crank"]
        .iter()
        .map(|j| format!("{}_{j}_joint", side.name()))
        .collect()
}

/// Flow bond as `JointState`: position [γ1, γ2, λ] rad, velocity [γ̇1, γ̇2, λ̇] rad/s.
pub fn joint_state(side: Side, f: &JointFlow) -> JointState {
    JointState {
        header: header(f.stamp_ns, ""),
        name: joint_names(side),
        position: vec![f.gamma_rad[0], f.gamma_rad[1], f.lambda_rad],
        velocity: vec![f.dgamma_radps[0], f.dgamma_radps[1], f.dlambda_radps],
        effort: Vec::new(),
    }
}

/// The flow bond back from its `JointState`; `None` if the arrays are too short.
pub fn joint_flow(m: &JointState) -> Option<JointFlow> {
    let (p, v) = (&m.position, &m.velocity);
    if p.len() < 3 || v.len() < 3 {
        return None;
    }
    Some(JointFlow {
        stamp_ns: time_ns(&m.header.stamp),
        gamma_rad: [p[0], p[1]],
        dgamma_radps: [v[0], v[1]],
        lambda_rad: p[2],
        dlambda_radps: v[2],
    })
}

/// Effort bond as `JointState` on `/{side}/wing/hinge_efforts`: effort [Q1, Q2] N·m for
/// `{side}_root_joint`, `{side}_mid_joint`.
pub fn hinge_state(side: Side, e: &HingeEffort) -> JointState {
    let mut name = joint_names(side);
    name.truncate(2);
    JointState {
        header: header(e.stamp_ns, ""),
        name,
        position: Vec::new(),
        velocity: Vec::new(),
        effort: e.q_nm.to_vec(),
    }
}

/// The effort bond back; `None` if the effort array is too short.
pub fn hinge_effort(m: &JointState) -> Option<HingeEffort> {
    if m.effort.len() < 2 {
        return None;
    }
    Some(HingeEffort {
        stamp_ns: time_ns(&m.header.stamp),
        q_nm: [m.effort[0], m.effort[1]],
    })
}

/// Wing → body effort as `WrenchStamped` in `base_link`.
pub fn wrench_stamped(w: &Wrench) -> WrenchStamped {
    WrenchStamped {
        header: header(w.stamp_ns, BODY_FRAME),
        wrench: RosWrench {
            force: v3(w.force_n),
            torque: v3(w.torque_nm),
        },
    }
}

/// The wrench bond back.
pub fn wrench(m: &WrenchStamped) -> Wrench {
    Wrench {
        stamp_ns: time_ns(&m.header.stamp),
        force_n: a3(&m.wrench.force),
        torque_nm: a3(&m.wrench.torque),
    }
}

/// Body flow as `nav_msgs/Odometry`: pose in `odom`, twist in `base_link` (child frame), as
/// REP-105 has it; covariances zero (exact simulation).
pub fn odometry_msg(o: &Odometry) -> RosOdometry {
    let q = o.orientation_xyzw;
    RosOdometry {
        header: header(o.stamp_ns, ODOM_FRAME),
        child_frame_id: BODY_FRAME.to_string(),
        pose: PoseWithCovariance {
            pose: Pose {
                position: Point {
                    x: o.position_m[0],
                    y: o.position_m[1],
                    z: o.position_m[2],
                },
                orientation: Quaternion {
                    x: q[0],
                    y: q[1],
                    z: q[2],
                    w: q[3],
                },
            },
            covariance: [0.0; 36],
        },
        twist: TwistWithCovariance {
            twist: Twist {
                linear: v3(o.velocity_mps),
                angular: v3(o.angular_velocity_radps),
            },
            covariance: [0.0; 36],
        },
    }
}

/// The body flow back.
pub fn odometry(m: &RosOdometry) -> Odometry {
    let p = &m.pose.pose.position;
    let q = &m.pose.pose.orientation;
    Odometry {
        stamp_ns: time_ns(&m.header.stamp),
        position_m: [p.x, p.y, p.z],
        orientation_xyzw: [q.x, q.y, q.z, q.w],
        velocity_mps: a3(&m.twist.twist.linear),
        angular_velocity_radps: a3(&m.twist.twist.angular),
    }
}

/// `odom → base_link` of the body's pose.
pub fn body_transform(o: &Odometry) -> TransformStamped {
    let q = o.orientation_xyzw;
    TransformStamped {
        header: header(o.stamp_ns, ODOM_FRAME),
        child_frame_id: BODY_FRAME.to_string(),
        transform: Transform {
            translation: v3(o.position_m),
            rotation: Quaternion {
                x: q[0],
                y: q[1],
                z: q[2],
                w: q[3],
            },
        },
    }
}

/// `base_link → {side}_inner` and `{side}_inner → {side}_outer`: rotations about body x by
/// ±γ1 and ±γ2 (up positive on each side, so the right side turns by −γ), the inner section
/// hinged at `root_m` = (x ahead of the CG, |y| from the centre line) and the outer at
/// `inner_length_m` further along the span (as the URDF's `{side}_root_joint` and
/// `{side}_mid_joint`).
pub fn wing_transforms(
    side: Side,
    f: &JointFlow,
    root_m: [f64; 2],
    inner_length_m: f64,
) -> [TransformStamped; 2] {
    let about_x = |angle: f64| {
        let half = 0.5 * side.sign() * angle;
        Quaternion {
            x: half.sin(),
            y: 0.0,
            z: 0.0,
            w: half.cos(),
        }
    };
    let inner = format!("{}_inner", side.name());
    let outer = format!("{}_outer", side.name());
    [
        TransformStamped {
            header: header(f.stamp_ns, BODY_FRAME),
            child_frame_id: inner.clone(),
            transform: Transform {
                translation: v3([root_m[0], side.sign() * root_m[1], 0.0]),
                rotation: about_x(f.gamma_rad[0]),
            },
        },
        TransformStamped {
            header: header(f.stamp_ns, &inner),
            child_frame_id: outer,
            transform: Transform {
                translation: v3([0.0, side.sign() * inner_length_m, 0.0]),
                rotation: about_x(f.gamma_rad[1]),
            },
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values with all bits significant (and a negative zero) survive each conversion pair
    /// unchanged, compared bit by bit; stamps split exactly (1.2345 s = 1 s + 234 500 000 ns).
    #[test]
    fn round_trips_are_bit_exact() {
        let t = 1_234_500_000;
        let x = [0.1 + 0.2, -0.0, std::f64::consts::PI, 1e-300, -7.25e12];
        let flow = JointFlow {
            stamp_ns: t,
            gamma_rad: [x[0], x[1]],
            dgamma_radps: [x[2], x[3]],
            lambda_rad: x[4],
            dlambda_radps: x[0] * 3.0,
        };
        let m = joint_state(Side::Right, &flow);
        assert_eq!(m.header.stamp.sec, 1);
        assert_eq!(m.header.stamp.nanosec, 234_500_000);
        assert_eq!(m.name[2], "right_crank_joint");
        assert_eq!(
            format!("{:?}", joint_flow(&m).unwrap()),
            format!("{flow:?}")
        );
        let hinge = HingeEffort {
            stamp_ns: t,
            q_nm: [x[1], x[2]],
        };
        let back = hinge_effort(&hinge_state(Side::Left, &hinge)).unwrap();
        assert_eq!(back.q_nm[0].to_bits(), (-0.0f64).to_bits());
        assert_eq!(format!("{back:?}"), format!("{hinge:?}"));
        let w = Wrench {
            stamp_ns: t,
            force_n: [x[0], x[1], x[2]],
            torque_nm: [x[3], x[4], x[0]],
        };
        assert_eq!(
            format!("{:?}", wrench(&wrench_stamped(&w))),
            format!("{w:?}")
        );
        let o = Odometry {
            stamp_ns: t,
            position_m: [x[0], x[1], x[2]],
            orientation_xyzw: [x[3], x[4], x[0], x[2]],
            velocity_mps: [x[4], x[3], x[2]],
            angular_velocity_radps: [x[1], x[0], x[4]],
        };
        assert_eq!(
            format!("{:?}", odometry(&odometry_msg(&o))),
            format!("{o:?}")
        );
        assert!(joint_flow(&hinge_state(Side::Left, &hinge)).is_none());
    }

    /// The left inner frame turned by γ1 about +x carries its y axis to (0, cos γ1, sin γ1)
    /// (tip up for γ1 > 0); the right one turned by −γ1 carries −y to (0, −cos γ1, sin γ1),
    /// also up. Quaternion of angle θ about x: (sin θ/2, 0, 0, cos θ/2).
    #[test]
    fn wing_frames_flap_up_on_both_sides() {
        let g = 0.3f64;
        let flow = JointFlow {
            gamma_rad: [g, 0.0],
            ..JointFlow::default()
        };
        for side in Side::BOTH {
            let [inner, _] = wing_transforms(side, &flow, [0.02, 0.01], 0.1);
            let q = &inner.transform.rotation;
            let theta = 2.0 * q.x.atan2(q.w);
            // Span direction s·y rotated by θ about x: (0, s cos θ, s sin θ).
            let z = side.sign() * theta.sin();
            assert!((z - g.sin()).abs() < 1e-15, "{side:?}: tip z {z}");
            assert_eq!(inner.child_frame_id, format!("{}_inner", side.name()));
        }
    }
}
