//! The body's own air loads: the horizontal tail (eq 54-55, vector form) and the fuselage
//! parasite drag. Both depend only on the body's velocity V and rate ω (body frame, still
//! air), so the body re-evaluates them inside every integration stage.
//!
//! # Tail
//! The tail is a flat plate along body x at r_t = (−l, 0, 0), set at the elevator angle δe
//! (trailing edge down positive: more tail lift). Its velocity through the air is
//! v_t = V + ω × r_t = (Vx, Vy − l·ωz, Vz + l·ωy); the spanwise (y) part is dropped, as for
//! the wing strips. With U = v_t,x (air running from leading to trailing edge) and
//! W = −v_t,z (air rising through the tail),
//!
//! α_tail = δe + atan2(W, U),  L = ½ρ·c_lmax·(U² + W²)·sin(2α_tail)·S_tail,
//!
//! the lift L acting perpendicular to the relative wind in the x–z plane, along
//! (W, 0, U)/|v| (up for positive α in level flight). For level flight (Vz = 0) this is eq 54
//! exactly: −atan(Vz/Vx) is the climb term and, with the paper's pitch rate Q = −ωy
//! (REP-103's +ωy is nose-down), atan2(W, U) = atan(Q·l/Vx); and U² + W² = Vx² + (Q·l)² is
//! eq 55's dynamic pressure. The vector form keeps the combined angle and tilts the lift
//! with the inflow instead of adding all of it to Fz (the paper's small-angle form).
//!
//! The tail has no drag: the paper gives none, and none is added. A lift-only surface
//! does no work: F·v_t = 0, so the tail's power F·V + τ·ω vanishes identically.
//!
//! The force acts at r_t; its moment about the CG is τ = r_t × F = (0, l·Fz, 0): tail lift up
//! gives +My, nose-down in REP-103.
//!
//! # Body drag
//! F_d = −½ρ·CdA·|V|·V at the CG (body frame).

use nalgebra::Vector3;

use ornithopter_config::{FlightParams, TailParams};

/// Tail and drag forces and moments on the body at one instant, body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OwnLoads {
    /// Tail force, N.
    pub tail_force_n: Vector3<f64>,
    /// Tail moment about the CG, N·m.
    pub tail_torque_nm: Vector3<f64>,
    /// Fuselage parasite drag, N.
    pub drag_force_n: Vector3<f64>,
}

/// The horizontal tail (eq 54-55) with its constants precomputed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tail {
    enabled: bool,
    /// l_tail, m.
    arm_m: f64,
    /// ½ρ·c_lmax·S_tail, kg/m.
    half_rho_cl_s_kgpm: f64,
    /// δe, rad.
    elevator_rad: f64,
    /// sin 2δe.
    sin_2de: f64,
    /// cos 2δe.
    cos_2de: f64,
}

impl Tail {
    /// From the tail section and the air density of the flight section.
    pub fn new(tail: &TailParams, flight: &FlightParams) -> Self {
        let elevator_rad = tail.elevator_deg.to_radians();
        let (sin_2de, cos_2de) = (2.0 * elevator_rad).sin_cos();
        Tail {
            enabled: tail.enabled,
            arm_m: tail.arm_m,
            half_rho_cl_s_kgpm: 0.5 * flight.air_density_kgpm3 * tail.cl_max * tail.area_m2,
            elevator_rad,
            sin_2de,
            cos_2de,
        }
    }

    /// Whether the tail acts at all (`tail.enabled`).
    pub fn enabled(&self) -> bool {
        self.enabled
    }

    /// Distance l_tail of the tail behind the CG, m.
    pub fn arm_m(&self) -> f64 {
        self.arm_m
    }

    /// ½ρ·c_lmax·S_tail, kg/m: the lift per |v|²·sin 2α.
    pub fn half_rho_cl_s_kgpm(&self) -> f64 {
        self.half_rho_cl_s_kgpm
    }

    /// (U, W): the tail's inflow components in its own x–z plane, m/s (see module doc).
    #[inline]
    fn inflow(&self, v_mps: &Vector3<f64>, w_radps: &Vector3<f64>) -> (f64, f64) {
        (v_mps.x, -(v_mps.z + self.arm_m * w_radps.y))
    }

    /// α_tail = δe + atan2(W, U), rad (0 at zero air speed). Diagnostic: the loads below use
    /// the same angle through an exact identity, without trigonometry.
    pub fn angle_of_attack_rad(&self, v_mps: &Vector3<f64>, w_radps: &Vector3<f64>) -> f64 {
        let (u, w) = self.inflow(v_mps, w_radps);
        self.elevator_rad + w.atan2(u)
    }

    /// Tail force at r_t and its moment about the CG, body frame: (N, N·m).
    ///
    /// With φ = atan2(W, U): |v|²·sin 2α = sin 2δe·(U² − W²) + cos 2δe·2UW exactly, since
    /// |v|²·cos 2φ = U² − W² and |v|²·sin 2φ = 2UW. Zero when the tail is off or still.
    #[inline]
    pub fn loads(
        &self,
        v_mps: &Vector3<f64>,
        w_radps: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let zero = Vector3::zeros();
        if !self.enabled {
            return (zero, zero);
        }
        let (u, w) = self.inflow(v_mps, w_radps);
        let v2 = u * u + w * w;
        if v2 == 0.0 {
            return (zero, zero);
        }
        let lift_n =
            self.half_rho_cl_s_kgpm * (self.sin_2de * (u * u - w * w) + self.cos_2de * 2.0 * u * w);
        let k = lift_n / v2.sqrt();
        let force = Vector3::new(k * w, 0.0, k * u);
        // r_t × F with r_t = (−l, 0, 0) and F_y = 0.
        let torque = Vector3::new(0.0, self.arm_m * force.z, 0.0);
        (force, torque)
    }
}

/// Fuselage parasite drag −½ρ·CdA·|V|·V, N (body frame); `half_rho_cda_kgpm` = ½ρ·CdA, kg/m.
#[inline]
pub fn body_drag_n(half_rho_cda_kgpm: f64, v_mps: &Vector3<f64>) -> Vector3<f64> {
    v_mps * (-half_rho_cda_kgpm * v_mps.norm())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tail(elevator_deg: f64) -> Tail {
        let params = TailParams {
            elevator_deg,
            ..TailParams::default()
        };
        Tail::new(&params, &FlightParams::default())
    }

    /// The trig-free lift of `loads` equals the literal ½ρ c_lmax |v|² sin(2α) S with
    /// α = δe + atan2(W, U), in every quadrant of the inflow (reverse flow, climb, dive):
    /// an identity, so agreement to round-off (1e-13 relative to the ½ρc S |v|² scale).
    #[test]
    fn trig_free_lift_equals_literal_formula() {
        for &de in &[-20.0, 0.0, 7.5, 30.0] {
            let t = tail(de);
            for i in 0..24 {
                let ang = i as f64 * std::f64::consts::TAU / 24.0 + 0.1;
                let v = Vector3::new(5.0 * ang.cos(), 0.7, 5.0 * ang.sin());
                let w = Vector3::new(0.3, -2.0 + 0.2 * i as f64, 0.4);
                let (f, _) = t.loads(&v, &w);
                let (u, ww) = t.inflow(&v, &w);
                let v2 = u * u + ww * ww;
                let alpha = t.angle_of_attack_rad(&v, &w);
                let lift = t.half_rho_cl_s_kgpm * v2 * (2.0 * alpha).sin();
                // The force is ±lift along a unit vector; its sign follows (W, U)·F.
                let signed = (f.x * ww + f.z * u) / v2.sqrt();
                let scale = t.half_rho_cl_s_kgpm * v2;
                assert!((signed - lift).abs() < 1e-13 * scale, "{signed} vs {lift}");
                assert!((f.norm() - lift.abs()).abs() < 1e-13 * scale);
            }
        }
    }

    /// A disabled tail carries nothing, and a still tail (no air speed) carries nothing.
    #[test]
    fn disabled_or_still_tail_is_zero() {
        let params = TailParams {
            enabled: false,
            ..TailParams::default()
        };
        let off = Tail::new(&params, &FlightParams::default());
        let (f, m) = off.loads(&Vector3::new(6.0, 0.0, 1.0), &Vector3::new(0.0, 1.0, 0.0));
        assert_eq!((f, m), (Vector3::zeros(), Vector3::zeros()));
        let (f, m) = tail(10.0).loads(&Vector3::zeros(), &Vector3::zeros());
        assert_eq!((f, m), (Vector3::zeros(), Vector3::zeros()));
    }
}
