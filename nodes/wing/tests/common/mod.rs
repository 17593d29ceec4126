//! Shared helpers of the wing tests: flows, odometry and a small deterministic generator.
// Test support: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]
#![allow(dead_code)]

use ornithopter_config::Config;
use ornithopter_msgs::{JointFlow, Odometry};

/// Harmonic kinematics of docs/model.md "Flapping kinematics" at time `t_ns`:
/// γ1 = A1 sin λ, γ2 = γ_fold + A2 sin(λ − Ω), λ = 2πf·t, with the rates their exact
/// derivatives.
pub fn harmonic_flow(cfg: &Config, t_ns: i64) -> JointFlow {
    let k = &cfg.kinematics;
    let w = 2.0 * std::f64::consts::PI * k.frequency_hz;
    let (a1, a2) = (
        k.amplitude_inner_deg.to_radians(),
        k.amplitude_outer_deg.to_radians(),
    );
    let (om, fold) = (k.phase_deg.to_radians(), k.fold_deg.to_radians());
    let l = w * t_ns as f64 * 1e-9;
    JointFlow {
        stamp_ns: t_ns,
        gamma_rad: [a1 * l.sin(), fold + a2 * (l - om).sin()],
        dgamma_radps: [a1 * w * l.cos(), a2 * w * (l - om).cos()],
        lambda_rad: l,
        dlambda_radps: w,
    }
}

/// Body held at `speed_mps` along body x, level, not rotating (the wind-tunnel case).
pub fn fixed_odometry(speed_mps: f64, t_ns: i64) -> Odometry {
    Odometry {
        stamp_ns: t_ns,
        orientation_xyzw: [0.0, 0.0, 0.0, 1.0],
        velocity_mps: [speed_mps, 0.0, 0.0],
        ..Odometry::default()
    }
}

/// 64-bit linear congruential generator (Knuth's MMIX constants): deterministic test states.
pub struct Lcg(pub u64);

impl Lcg {
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let u = (self.0 >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}
