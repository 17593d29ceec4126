//! The modal torsion integrator alone (eq 56-66): modal constants from the beam energies,
//! exactness of the one-step propagator for constant and linear forcing.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::PI;

use ornithopter_config::WingParams;
use ornithopter_wing::torsion::{ModalTorsion, ModeConstants, StepPropagator};

/// Modal constants from the beam's energies, by quadrature. For θ(s) = Y·φ(s),
/// φ = sin(αs), kinetic energy ½∫ρIp·θ̇² ds = ½·m·Ẏ² and strain energy ½∫GJ·θ′² ds = ½·k·Y²,
/// so m = ρIp·∫φ² ds and k = GJ·∫φ′² ds. Midpoint rule with 20 000 cells (error
/// ~ (αb)²/(24·n²) relative ≈ 1e-9 for mode 3) against mj = ρIp·b/2, kj = GJ·αj²·b/2, and
/// ωj = √(kj/mj) = αj·√(GJ/ρIp) (eq 64) with αj = (2j − 1)π/(2b) typed in here, not taken
/// from the crate: with the defaults b = 0.5 m, √(GJ/ρIp) = 50 m/s, ω = 157.08, 471.24,
/// 785.40 rad/s. Also on a non-default wing (b = 0.6 m, GJ = 0.07, ρIp = 3e-4).
#[test]
fn modal_constants_follow_from_the_beam_energies() {
    let other = WingParams {
        inner_length_m: 0.2,
        outer_length_m: 0.4,
        torsional_stiffness_nm2: 0.07,
        torsional_inertia_kgm: 3e-4,
        ..WingParams::default()
    };
    for wing in [WingParams::default(), other] {
        let b = wing.inner_length_m + wing.outer_length_m;
        let (gj, rip) = (wing.torsional_stiffness_nm2, wing.torsional_inertia_kgm);
        for j in 1..=3 {
            let a = (2 * j - 1) as f64 * PI / (2.0 * b);
            let n = 20_000;
            let ds = b / n as f64;
            let (mut m, mut k) = (0.0, 0.0);
            for i in 0..n {
                let s = (i as f64 + 0.5) * ds;
                m += rip * (a * s).sin().powi(2) * ds;
                k += gj * (a * (a * s).cos()).powi(2) * ds;
            }
            let mc = ModeConstants::new(j - 1, &wing);
            assert!(
                (mc.mass_kgm2 - m).abs() < 1e-8 * m,
                "m{j}: {} vs {m}",
                mc.mass_kgm2
            );
            assert!(
                (mc.stiffness_nm - k).abs() < 1e-8 * k,
                "k{j}: {} vs {k}",
                mc.stiffness_nm
            );
            let w = a * (gj / rip).sqrt();
            assert!((mc.natural_frequency_radps - w).abs() < 1e-13 * w);
            let c = 2.0 * wing.torsion_damping_ratio * (m * k).sqrt();
            assert!((mc.damping_nms - c).abs() < 1e-7 * c);
        }
        if b == 0.5 {
            let w1 = ModeConstants::new(0, &wing).natural_frequency_radps;
            assert!((w1 - 50.0 * PI).abs() < 1e-12, "{w1}");
        }
    }
}

/// The modal integrator is exact for forcing linear in time. Step response from rest,
/// f = f0 (constant): Y = f0/k·[1 − e^{−σt}(cos ωd t + σ/ωd·sin ωd t)], σ = ζω. Ramp from
/// rest, f = f1·t: particular solution a + b·t with b = f1/k, a = −c·f1/k², plus the
/// homogeneous part with z0 = −a, ż0 = −b: Y = a + b·t + e^{−σt}[z0 cos ωd t +
/// (ż0 + σ z0)/ωd sin ωd t]. Each step is given f(t_k) and ḟ, so there is no modelling error:
/// after 4000 steps (h = 0.5 ms, 2 s, 50 periods of mode 1) Y and Ẏ of all three modes must
/// agree with these formulas to 1e-11 of the static deflection scale (rounding accumulates
/// ~√steps·1e-16 per step). ζ = 0.05 and 0.5.
#[test]
fn integrator_is_exact_for_constant_and_linear_forcing() {
    for zeta in [0.05, 0.5] {
        let wing = WingParams {
            torsion_damping_ratio: zeta,
            ..WingParams::default()
        };
        let h_ns = 500_000;
        let h = 5e-4;
        let (f0, f1) = ([0.02, -0.01, 0.005], [0.3, 0.2, -0.1]);
        let mut step = ModalTorsion::new(&wing, h_ns);
        let mut ramp = ModalTorsion::new(&wing, h_ns);
        let modes = *step.modes();
        for k in 0..4000 {
            let t = k as f64 * h;
            step.step(&f0, &[0.0; 3], h_ns);
            let ft = [f1[0] * t, f1[1] * t, f1[2] * t];
            ramp.step(&ft, &f1, h_ns);
        }
        let t = 4000.0 * h;
        for (j, m) in modes.iter().enumerate() {
            let (k, c, w) = (m.stiffness_nm, m.damping_nms, m.natural_frequency_radps);
            let s = zeta * w;
            let wd = w * (1.0 - zeta * zeta).sqrt();
            let (e, (sn, cs)) = ((-s * t).exp(), (wd * t).sin_cos());
            let y_step = f0[j] / k * (1.0 - e * (cs + s / wd * sn));
            let v_step = f0[j] / k * e * (w * w / wd) * sn;
            let scale = (f0[j] / k).abs();
            assert!(
                (step.modal_rad()[j] - y_step).abs() < 1e-11 * scale,
                "step mode {j}"
            );
            assert!((step.modal_rate_radps()[j] - v_step).abs() < 1e-11 * scale * w);
            let b = f1[j] / k;
            let a = -c * f1[j] / (k * k);
            let (z0, zd0) = (-a, -b);
            let y = a + b * t + e * (z0 * cs + (zd0 + s * z0) / wd * sn);
            let v = b + e * (zd0 * cs - (s * zd0 + w * w * z0) / wd * sn);
            let scale = (b * t).abs();
            assert!(
                (ramp.modal_rad()[j] - y).abs() < 1e-11 * scale,
                "ramp mode {j}"
            );
            assert!((ramp.modal_rate_radps()[j] - v).abs() < 1e-11 * scale * w);
        }
    }
}

fn mode3(zeta: f64) -> ModeConstants {
    let wing = WingParams {
        torsion_damping_ratio: zeta,
        ..WingParams::default()
    };
    ModeConstants::new(2, &wing)
}

/// Closed-form under-damped response to f = f0 + f1·τ (variation of constants):
/// Y = a + bτ + e^{−στ}[z0 cos ω_d τ + (ż0 + σ z0)/ω_d sin ω_d τ], b = f1/k,
/// a = (f0 − c·b)/k, z0 = Y0 − a, ż0 = Ẏ0 − b. The exponential propagator must agree to
/// rounding (1e-12 relative) for mode 3 of the nominal wing (ω h ≈ 0.39) and a long step
/// (ω h ≈ 6, 12 squarings of the series).
#[test]
fn propagator_matches_closed_form() {
    for zeta in [0.0, 0.05, 0.7] {
        let m = mode3(zeta);
        for h in [0.5e-3, 8e-3] {
            let p = StepPropagator::new(&m, h);
            let (y0, v0, f0, f1) = (0.01, -2.0, 0.03, 5.0);
            let (y1, v1, _, _) = p.apply(y0, v0, f0, f1);
            let (k, c, wn) = (m.stiffness_nm, m.damping_nms, m.natural_frequency_radps);
            let s = zeta * wn;
            let wd = wn * (1.0 - zeta * zeta).sqrt();
            let b = f1 / k;
            let a = (f0 - c * b) / k;
            let (z0, zd0) = (y0 - a, v0 - b);
            let e = (-s * h).exp();
            let (sn, cs) = (wd * h).sin_cos();
            let y = a + b * h + e * (z0 * cs + (zd0 + s * z0) / wd * sn);
            let v = b + e * (zd0 * cs - (s * zd0 + wn * wn * z0) / wd * sn);
            let scale_y = y0.abs() + (v0 / wn).abs() + (f0 / k).abs() + (f1 / (k * wn)).abs();
            assert!(
                (y1 - y).abs() < 1e-12 * scale_y,
                "ζ {zeta} h {h}: {y1} vs {y}"
            );
            assert!(
                (v1 - v).abs() < 1e-12 * scale_y * wn,
                "ζ {zeta} h {h}: {v1} vs {v}"
            );
        }
    }
}

/// Over-damped (ζ = 2) and critically damped (ζ = 1) modes: a constant force f0 drives Y
/// monotonically to the static deflection f0/k without overshoot (no oscillation is
/// possible for ζ ≥ 1) and every step's energy balance ΔE = W − D closes to rounding.
#[test]
fn critical_and_over_damped_settle_without_overshoot() {
    for zeta in [1.0, 2.0] {
        let m = mode3(zeta);
        let p = StepPropagator::new(&m, 0.5e-3);
        let f0 = 0.02;
        let target = f0 / m.stiffness_nm;
        let (mut y, mut v) = (0.0, 0.0);
        for _ in 0..2000 {
            let e0 = 0.5 * (m.mass_kgm2 * v * v + m.stiffness_nm * y * y);
            let (y1, v1, w, d) = p.apply(y, v, f0, 0.0);
            let e1 = 0.5 * (m.mass_kgm2 * v1 * v1 + m.stiffness_nm * y1 * y1);
            // Rounding: 1e-12 of the step's work terms plus a few ulps of E itself
            // (E1 − E0 cancels once Y has settled).
            let tol = 1e-12 * (w.abs() + d.abs()) + 1e-15 * e1;
            assert!(
                ((e1 - e0) - (w - d)).abs() <= tol,
                "ζ {zeta}: dE {} W {w} D {d}",
                e1 - e0
            );
            assert!(y1 >= y - 1e-18 && y1 <= target * (1.0 + 1e-12), "ζ {zeta}");
            (y, v) = (y1, v1);
        }
        assert!((y - target).abs() < 1e-9 * target, "{y} vs {target}");
    }
}
