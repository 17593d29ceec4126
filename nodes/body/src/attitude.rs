//! Attitude as a unit quaternion body → world, and the roll-pitch-yaw angles of eq 31-37.
//!
//! A world vector is `a_w = R(q)·a_b` with `R(q)` the rotation of `q`. The paper's Euler
//! angles are the z-y-x sequence `R = Ψ(ψ)·Θ(θ)·Φ(φ)` of eq 31-35 (matrices about world z,
//! then y, then x). With REP-103 axes (y left) a positive pitch θ turns the nose *down*.

use nalgebra::Vector3;

/// A quaternion `w + v` (scalar `w`, vector part `v`); unit when it is an attitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quat {
    /// Vector part (x, y, z).
    pub v: Vector3<f64>,
    /// Scalar part.
    pub w: f64,
}

impl Quat {
    /// The identity attitude (body axes = world axes: level, nose east).
    pub const IDENTITY: Quat = Quat {
        v: Vector3::new(0.0, 0.0, 0.0),
        w: 1.0,
    };

    /// From `[x, y, z, w]` (ROS order), not normalised.
    pub fn from_xyzw(q: [f64; 4]) -> Self {
        Quat {
            v: Vector3::new(q[0], q[1], q[2]),
            w: q[3],
        }
    }

    /// As `[x, y, z, w]` (ROS order).
    pub fn to_xyzw(&self) -> [f64; 4] {
        [self.v.x, self.v.y, self.v.z, self.w]
    }

    /// Rotation by `angle_rad` about the unit vector `axis`.
    pub fn from_axis_angle(axis: &Vector3<f64>, angle_rad: f64) -> Self {
        let (s, c) = (0.5 * angle_rad).sin_cos();
        Quat { v: axis * s, w: c }
    }

    /// `Ψ(ψ)·Θ(θ)·Φ(φ)` of eq 31-35 from roll φ, pitch θ, yaw ψ, rad.
    pub fn from_euler(roll_rad: f64, pitch_rad: f64, yaw_rad: f64) -> Self {
        let qx = Self::from_axis_angle(&Vector3::x(), roll_rad);
        let qy = Self::from_axis_angle(&Vector3::y(), pitch_rad);
        let qz = Self::from_axis_angle(&Vector3::z(), yaw_rad);
        qz.mul(&qy).mul(&qx)
    }

    /// Hamilton product `self ⊗ rhs` (rotation `rhs` first, then `self`).
    pub fn mul(&self, rhs: &Quat) -> Quat {
        Quat {
            v: rhs.v * self.w + self.v * rhs.w + self.v.cross(&rhs.v),
            w: self.w * rhs.w - self.v.dot(&rhs.v),
        }
    }

    /// Euclidean norm.
    pub fn norm(&self) -> f64 {
        (self.v.norm_squared() + self.w * self.w).sqrt()
    }

    /// Scaled to unit norm (the caller guarantees a non-zero norm).
    pub fn normalized(&self) -> Quat {
        let inv = 1.0 / self.norm();
        Quat {
            v: self.v * inv,
            w: self.w * inv,
        }
    }

    /// `R(q)·a`: a body vector in the world frame, `a + 2w(v×a) + 2v×(v×a)`.
    ///
    /// Exact for a unit `q`; off the unit sphere it is still a smooth (polynomial) function
    /// of `q`, which is all the Runge-Kutta stages need.
    #[inline]
    pub fn rotate(&self, a: &Vector3<f64>) -> Vector3<f64> {
        let t = self.v.cross(a) * 2.0;
        a + t * self.w + self.v.cross(&t)
    }

    /// `R(q)ᵀ·a`: a world vector in the body frame.
    #[inline]
    pub fn rotate_inv(&self, a: &Vector3<f64>) -> Vector3<f64> {
        let t = self.v.cross(a) * 2.0;
        a - t * self.w + self.v.cross(&t)
    }

    /// The world's z axis in the body frame, Rᵀ·ẑ = (2(xz − wy), 2(yz + wx), 1 − 2(x² + y²)):
    /// the third row of R, what [`Quat::rotate_inv`] gives for ẑ, in 11 operations instead
    /// of about 30 (the gravity of every rate evaluation, module `dynamics`).
    #[inline]
    pub fn world_z_in_body(&self) -> Vector3<f64> {
        let (x, y, z, w) = (self.v.x, self.v.y, self.v.z, self.w);
        Vector3::new(
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        )
    }

    /// Attitude kinematics `q̇ = ½·q ⊗ (0, ω)` with ω in the body frame, rad/s.
    #[inline]
    pub fn derivative(&self, omega_body: &Vector3<f64>) -> Quat {
        Quat {
            v: (omega_body * self.w + self.v.cross(omega_body)) * 0.5,
            w: -0.5 * self.v.dot(omega_body),
        }
    }

    /// `self + k·h` component-wise (a Runge-Kutta stage).
    #[inline]
    pub(crate) fn add_scaled(&self, k: &Quat, h: f64) -> Quat {
        Quat {
            v: self.v + k.v * h,
            w: self.w + k.w * h,
        }
    }

    /// Roll φ, pitch θ, yaw ψ of `R = Ψ·Θ·Φ` (eq 31-35), rad; θ in [−π/2, π/2].
    ///
    /// θ = asin(−R₃₁), φ = atan2(R₃₂, R₃₃), ψ = atan2(R₂₁, R₁₁). At θ = ±π/2 only φ ∓ ψ is
    /// defined (the gimbal lock of the angles, not of the quaternion state).
    pub fn euler_rad(&self) -> [f64; 3] {
        let (x, y, z, w) = (self.v.x, self.v.y, self.v.z, self.w);
        let sin_pitch = (2.0 * (w * y - x * z)).clamp(-1.0, 1.0);
        let roll = (2.0 * (w * x + y * z)).atan2(1.0 - 2.0 * (x * x + y * y));
        let yaw = (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z));
        [roll, sin_pitch.asin(), yaw]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `rotate` and `rotate_inv` are inverse to round-off, and `rotate` preserves length:
    /// R is orthogonal for a unit quaternion.
    #[test]
    fn rotation_is_orthogonal() {
        let q = Quat::from_xyzw([0.3, -0.5, 0.2, 0.7]).normalized();
        let a = Vector3::new(1.5, -2.0, 0.25);
        let back = q.rotate_inv(&q.rotate(&a));
        assert!((back - a).norm() < 1e-15 * 4.0);
        assert!((q.rotate(&a).norm() - a.norm()).abs() < 1e-15 * 4.0);
    }

    /// The third row of R (`world_z_in_body`) is `rotate_inv` of ẑ, to round-off, at many
    /// attitudes (a wrong sign or index in the closed form is an error of order 1).
    #[test]
    fn world_z_in_body_is_the_inverse_rotation_of_z() {
        for i in 0..50 {
            let t = i as f64 * 0.37;
            let q =
                Quat::from_xyzw([t.sin(), (2.0 * t).cos(), 0.3 * t - 1.0, t.cos()]).normalized();
            let d = q.world_z_in_body() - q.rotate_inv(&Vector3::z());
            assert!(d.norm() < 1e-15 * 4.0, "{q:?}: {d:?}");
        }
    }

    /// A quarter turn about world z sends body x (nose) to world y (north).
    #[test]
    fn quarter_turn_about_z() {
        let q = Quat::from_axis_angle(&Vector3::z(), std::f64::consts::FRAC_PI_2);
        let r = q.rotate(&Vector3::x());
        assert!((r - Vector3::y()).norm() < 1e-15 * 2.0);
    }
}
