//! Symmetric flight: when the body moves in its plane of symmetry, the right half of the
//! suite is the mirror image of the left, so the embedded [`Engine`](crate::Engine) computes
//! the left side only (docs/coupling.md, "Symmetric flight").
//!
//! Both drivetrains and both wings are built from one config, and each wing's strips are laid
//! out with the side's sign of body y (`StripTable::side_sign`), the same formulas otherwise.
//! The reflection y → −y maps the left half's flows onto the right's, provided the body's
//! motion is its own mirror image: no lateral position or velocity, no roll or yaw rate, an
//! attitude that is a pure pitch. Then the right drivetrain's state and flows are the left's
//! numbers, the right wing's state, hinge efforts and report too, and its wrench is the
//! left's reflected ([`WingOutput::mirrored`](ornithopter_msgs::WingOutput::mirrored)).
//! Negation is exact in floating point and every product and sum of the two sides' arithmetic
//! differs by signs only (a zero load sum is +0 on both sides:
//! [`reflected_sum`](ornithopter_msgs::reflected_sum)), so the mirror image is the right side's
//! result to the bit
//! (`crates/lockstep/tests/engine.rs`, `a_mirrored_run_gives_the_frames_of_both_sides`). The
//! reflected wrenches sum to no lateral force or roll and yaw moment, exactly, so a symmetric
//! body stays symmetric; the engine checks every predicted odometry anyway, and computes both
//! sides from the first exchange step whose motion or voltage commands are not symmetric.

use ornithopter_msgs::Odometry;

/// Whether `o` lies in the body's plane of symmetry: y = 0, Vy = 0, ωx = ωz = 0, and the
/// attitude a rotation about y (quaternion x = z = 0).
pub(crate) fn symmetric(o: &Odometry) -> bool {
    let [_, y, _] = o.position_m;
    let [_, vy, _] = o.velocity_mps;
    let [wx, _, wz] = o.angular_velocity_radps;
    let [qx, _, qz, _] = o.orientation_xyzw;
    [y, vy, wx, wz, qx, qz].iter().all(|&v| v == 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Level flight is symmetric; each lateral component alone breaks it.
    #[test]
    fn each_lateral_component_breaks_the_symmetry() {
        let level = Odometry {
            stamp_ns: 0,
            position_m: [1.0, 0.0, 10.0],
            orientation_xyzw: [0.0, 0.1f64.sin(), 0.0, 0.1f64.cos()],
            velocity_mps: [6.0, 0.0, -0.5],
            angular_velocity_radps: [0.0, 0.3, 0.0],
        };
        assert!(symmetric(&level));
        let broken = [
            Odometry {
                position_m: [1.0, 1e-300, 10.0],
                ..level
            },
            Odometry {
                velocity_mps: [6.0, -1e-12, -0.5],
                ..level
            },
            Odometry {
                angular_velocity_radps: [1e-9, 0.3, 0.0],
                ..level
            },
            Odometry {
                angular_velocity_radps: [0.0, 0.3, 1e-9],
                ..level
            },
            Odometry {
                orientation_xyzw: [1e-9, 0.1f64.sin(), 0.0, 0.1f64.cos()],
                ..level
            },
            Odometry {
                orientation_xyzw: [0.0, 0.1f64.sin(), 1e-9, 0.1f64.cos()],
                ..level
            },
        ];
        for o in broken {
            assert!(!symmetric(&o), "{o:?}");
        }
    }
}
