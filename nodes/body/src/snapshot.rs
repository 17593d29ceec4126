//! The body's exact state at a step boundary, for coordinated checkpoints
//! ([`Body::save_state`], [`Body::restore_state`]): time, the rigid state and its external
//! work, the wing wrench of the last step's start (the backward difference of the next), and
//! the loads and attitude held in `fixed` mode (which follow from the initial
//! state, so a body started with [`Body::with_initial_state`] keeps them too). The mass,
//! inertia, tail and masks follow from the `Config` and are not saved.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::attitude::Quat;
use crate::loads::OwnLoads;
use crate::{Body, WingSample};

/// The run-dependent state of a [`Body`] (every float kept to the bit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BodySnapshot {
    /// Time of the state, ns.
    pub time_ns: i64,
    /// CG position, world, m.
    pub position_m: [f64; 3],
    /// Attitude body → world `[x, y, z, w]`.
    pub orientation_xyzw: [f64; 4],
    /// CG velocity, body, m/s.
    pub velocity_mps: [f64; 3],
    /// Angular velocity, body, rad/s.
    pub angular_velocity_radps: [f64; 3],
    /// External work since t = 0, J.
    pub work_j: f64,
    /// Held tail force, tail moment and drag (`fixed` mode), N and N·m.
    pub held_loads: [[f64; 3]; 3],
    /// Euler angles of the held attitude, rad.
    pub held_euler_rad: [f64; 3],
    /// The wings' summed wrench at the start of the last step: its time (ns), force (N) and
    /// moment (N·m), body frame (absent before the first step).
    #[serde(default)]
    pub last_wing: Option<(i64, [f64; 3], [f64; 3])>,
}

fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

impl Body {
    /// The state at the current step (see the module doc).
    pub fn save_state(&self) -> BodySnapshot {
        let x = &self.x;
        let l = &self.held_loads;
        BodySnapshot {
            time_ns: self.time_ns,
            position_m: arr(&x.r),
            orientation_xyzw: [x.q.v.x, x.q.v.y, x.q.v.z, x.q.w],
            velocity_mps: arr(&x.v),
            angular_velocity_radps: arr(&x.w),
            work_j: x.work,
            held_loads: [
                arr(&l.tail_force_n),
                arr(&l.tail_torque_nm),
                arr(&l.drag_force_n),
            ],
            held_euler_rad: self.held_euler_rad,
            last_wing: self
                .last_wing
                .map(|w| (w.time_ns, arr(&w.force_n), arr(&w.torque_nm))),
        }
    }

    /// Puts this body (built from the run's config) back into `state`.
    pub fn restore_state(&mut self, s: &BodySnapshot) {
        let [qx, qy, qz, qw] = s.orientation_xyzw;
        self.time_ns = s.time_ns;
        self.x.r = s.position_m.into();
        self.x.q = Quat {
            v: Vector3::new(qx, qy, qz),
            w: qw,
        };
        self.x.v = s.velocity_mps.into();
        self.x.w = s.angular_velocity_radps.into();
        self.x.work = s.work_j;
        let [tf, tm, d] = s.held_loads;
        self.held_loads = OwnLoads {
            tail_force_n: tf.into(),
            tail_torque_nm: tm.into(),
            drag_force_n: d.into(),
        };
        self.held_euler_rad = s.held_euler_rad;
        self.last_wing = s.last_wing.map(|(time_ns, f, t)| WingSample {
            time_ns,
            force_n: f.into(),
            torque_nm: t.into(),
        });
    }
}

#[cfg(test)]
mod tests {
    use ornithopter_config::{BodyMode, Config};
    use ornithopter_msgs::Wrench;

    use crate::Body;

    fn wrenches(k: i64) -> [Wrench; 2] {
        let t = k as f64 * 1e-3;
        let one = |s: f64| Wrench {
            stamp_ns: 0,
            force_n: [
                0.05 * (8.0 * t).sin(),
                0.01 * s,
                0.2 + 0.1 * (8.0 * t).cos(),
            ],
            torque_nm: [0.001 * s, 0.002 * (3.0 * t).sin(), -0.001 * s],
        };
        [one(1.0), one(-1.0)]
    }

    /// Run N steps, save, run M, restore into a fresh body, run the same M again: the
    /// odometry and reports of the M steps are equal bit for bit, in every mode.
    #[test]
    fn save_run_restore_rerun_is_bit_identical() {
        for mode in [BodyMode::Free, BodyMode::Longitudinal, BodyMode::Fixed] {
            let mut cfg = Config::default();
            cfg.body.mode = mode;
            let h = cfg.step_ns();
            let mut a = Body::new(&cfg).unwrap();
            for k in 0..40 {
                a.advance(&wrenches(k), h).unwrap();
            }
            let saved = a.save_state();
            let run = |b: &mut Body| {
                (40..80)
                    .map(|k| {
                        b.advance(&wrenches(k), h).unwrap();
                        format!("{:?} {:?}", b.odometry(), b.state())
                    })
                    .collect::<Vec<_>>()
            };
            let first = run(&mut a);
            let mut b = Body::new(&cfg).unwrap();
            b.restore_state(&saved);
            assert_eq!(b.save_state(), saved);
            assert_eq!(first, run(&mut b), "{mode:?}");
        }
    }
}
