//! Shared helpers of the body tests: configs from overrides, wrenches, runs, world vectors.
#![allow(dead_code)]

use nalgebra::{UnitQuaternion, Vector3};
use ornithopter_body::{Body, InitialState};
use ornithopter_config::{Config, Overrides};
use ornithopter_msgs::{Odometry, Wrench};

/// Default lock-step step, ns (0.5 ms).
pub const H_NS: i64 = 500_000;

/// The defaults with `KEY=VALUE` overrides applied.
pub fn config(sets: &[&str]) -> Config {
    let overrides = Overrides::parse_all(sets).expect("overrides parse");
    Config::from_overrides(&overrides).expect("config valid")
}

/// A free body with neither gravity, tail nor drag: only the applied wrenches act.
pub fn vacuum(extra: &[&str]) -> Config {
    let mut sets = vec![
        "body.mode=free",
        "flight.gravity_mps2=0.0",
        "tail.enabled=false",
        "body.drag_area_m2=0.0",
    ];
    sets.extend_from_slice(extra);
    config(&sets)
}

/// A body at an explicit initial state.
pub fn body_at(cfg: &Config, v: [f64; 3], w: [f64; 3], q_xyzw: [f64; 4], r: [f64; 3]) -> Body {
    let init = InitialState {
        position_m: r,
        orientation_xyzw: q_xyzw,
        velocity_mps: v,
        angular_velocity_radps: w,
    };
    Body::with_initial_state(cfg, &init).expect("initial state valid")
}

/// Both wings' wrenches: (left force, left torque), (right force, right torque).
pub fn wrenches(fl: [f64; 3], tl: [f64; 3], fr: [f64; 3], tr: [f64; 3]) -> [Wrench; 2] {
    [
        Wrench {
            stamp_ns: 0,
            force_n: fl,
            torque_nm: tl,
        },
        Wrench {
            stamp_ns: 0,
            force_n: fr,
            torque_nm: tr,
        },
    ]
}

/// No wing loads.
pub fn no_wrench() -> [Wrench; 2] {
    [Wrench::default(); 2]
}

/// Attitude of an odometry as an nalgebra unit quaternion.
pub fn attitude(o: &Odometry) -> UnitQuaternion<f64> {
    let [x, y, z, w] = o.orientation_xyzw;
    UnitQuaternion::new_normalize(nalgebra::Quaternion::new(w, x, y, z))
}

/// A body-frame vector of the odometry seen in the world frame (nalgebra's rotation).
pub fn to_world(o: &Odometry, a: [f64; 3]) -> Vector3<f64> {
    attitude(o) * Vector3::new(a[0], a[1], a[2])
}

pub fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}
