//! Effective inertia of the drivetrain reduced to the crank: T = ½·Jeff(λ)·λ̇².
//!
//! Jeff = J_crank + N²·J_m + couplers + wing sections, where
//! - a uniform rod of mass m whose ends move with vA = A′λ̇, vB = B′λ̇ has
//!   T = (m/6)(|vA|² + vA·vB + |vB|²), i.e. adds (m/3)(A′·A′ + A′·B′ + B′·B′);
//! - the two wing sections flap about body x as a double pendulum of uniform rods: the inner
//!   one (mass m1, length L1) about the root, I1 = m1·L1²/3; the outer one (m2, L2) hinged at
//!   the inner tip, a point at s along it moving with L1·γ̇1·ê⊥(γ1) + s·θ̇·ê⊥(θ), θ = γ1 + γ2,
//!   so its mean |v|² over s is L1²γ̇1² + (L2²/3)θ̇² + L1·L2·γ̇1·θ̇·cos γ2. With γ̇ = γ′λ̇:
//!   Jwing = I1·γ1′² + m2·(L1²·γ1′² + (L2²/3)·θ′² + L1·L2·γ1′·θ′·cos γ2).
//!
//! Jeff′(λ) follows from the jets' second derivatives. Gravity on the sections is left out
//! (their weight is carried by the body's mass; its work over a cycle is zero), and so is the
//! sections' inertial coupling to body accelerations.

use ornithopter_config::Config;

use crate::jet::Jet2;
use crate::pose::Pose;

/// Inertia data of one drivetrain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// J_crank + N²·J_m, kg·m² at the crank.
    pub rotating_kgm2: f64,
    /// Inner section's inertia about the root hinge, m1·L1²/3, kg·m².
    pub inner_kgm2: f64,
    /// Outer section's mass m2, kg.
    pub outer_mass_kg: f64,
    /// L1, m.
    pub inner_length_m: f64,
    /// L2, m.
    pub outer_length_m: f64,
    /// Coupler masses [d1, d2], kg.
    pub coupler_mass_kg: [f64; 2],
}

impl Inertia {
    /// From the motor, wing and linkage sections of the config.
    pub fn from_config(cfg: &Config) -> Self {
        let m = &cfg.motor;
        let w = &cfg.wing;
        Self {
            rotating_kgm2: m.crank_inertia_kgm2
                + m.gear_ratio * m.gear_ratio * m.rotor_inertia_kgm2,
            inner_kgm2: w.inner_mass_kg * w.inner_length_m * w.inner_length_m / 3.0,
            outer_mass_kg: w.outer_mass_kg,
            inner_length_m: w.inner_length_m,
            outer_length_m: w.outer_length_m,
            coupler_mass_kg: [
                cfg.linkage.coupler_inner_mass_kg,
                cfg.linkage.coupler_outer_mass_kg,
            ],
        }
    }

    /// (Jeff, dJeff/dλ) at `pose`, kg·m² and kg·m²/rad.
    pub fn effective(&self, pose: &Pose) -> (f64, f64) {
        let [g1, g2] = pose.gamma;
        let (l1, l2, m2) = (self.inner_length_m, self.outer_length_m, self.outer_mass_kg);
        // First derivatives γ′ and their rates γ″.
        let (a, da) = (g1.d, g1.dd);
        let (t, dt) = (g1.d + g2.d, g1.dd + g2.dd);
        let (s2, c2) = g2.v.sin_cos();
        let mut j = self.rotating_kgm2
            + self.inner_kgm2 * a * a
            + m2 * (l1 * l1 * a * a + l2 * l2 / 3.0 * t * t + l1 * l2 * a * t * c2);
        let mut dj = 2.0 * self.inner_kgm2 * a * da
            + m2 * (2.0 * l1 * l1 * a * da
                + 2.0 * l2 * l2 / 3.0 * t * dt
                + l1 * l2 * ((da * t + a * dt) * c2 - a * t * s2 * g2.d));
        if let Some(couplers) = &pose.couplers {
            for (k, [pa, pb]) in couplers.iter().enumerate() {
                let (jr, djr) = rod(*pa, *pb);
                j += self.coupler_mass_kg[k] / 3.0 * jr;
                dj += self.coupler_mass_kg[k] / 3.0 * djr;
            }
        }
        (j, dj)
    }
}

/// (A′·A′ + A′·B′ + B′·B′, its λ-derivative) of a rod with ends A, B.
fn rod(a: Jet2, b: Jet2) -> (f64, f64) {
    (
        a.dot_d(a) + a.dot_d(b) + b.dot_d(b),
        a.dot_d_rate(a) + a.dot_d_rate(b) + b.dot_d_rate(b),
    )
}
