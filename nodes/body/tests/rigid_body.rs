//! Rigid-body mechanics of the body node: conservation laws and exact solutions of the
//! Newton-Euler equations (eq 25-30), the quaternion attitude and the Euler angles (eq 31-37).
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::*;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use ornithopter_body::{Body, Quat};

/// World angular momentum L = R·J·ω, kg·m²/s.
fn world_momentum(body: &Body, j: [f64; 3]) -> Vector3<f64> {
    let o = body.odometry();
    let w = o.angular_velocity_radps;
    to_world(&o, [j[0] * w[0], j[1] * w[1], j[2] * w[2]])
}

/// Torque-free, force-free body (no gravity, tail, drag, wrench) with distinct inertias
/// J = diag(4.5, 7.2, 9.0)e-3 kg·m², spun near the intermediate (y) axis, ω0 = (0.3, 6, 0.2)
/// rad/s, so it flips (tennis-racket instability, growth rate
/// ωy·√((Jy−Jx)(Jz−Jy)/(JxJz)) ≈ 2.1/s: the flip happens within the 5 s run), and at a
/// general ω0 = (4, −3, 5) rad/s. With no external moment dL/dt = 0 in the world frame, and
/// with no work done the kinetic energy is constant; the translation is uniform,
/// r(t) = r0 + R0·V0·t, with V0 = (3, 0, 0) m/s.
///
/// Tolerances (RK4 is not symplectic: these are truncation errors, O(h⁴) globally):
/// - L and KE: measured ≤ 6.2e-13 relative over the 5 s; we require 5e-12.
/// - r: the world velocity R·V is constant only to RK4's error in R and V; the position
///   error grows as c·t·|V|·(|ω|h)⁴ with c ≈ 1/8 (measured 2.4e-9, 1.5e-10, 1.0e-11 m at
///   h = 1, 0.5, 0.25 ms for the first case: the h⁴ law); we require c ≤ 1/4.
///
/// The flip check makes sure the run really crossed the unstable regime.
#[test]
fn torque_free_body_conserves_world_angular_momentum_and_energy() {
    let j = [4.5e-3, 7.2e-3, 9.0e-3];
    let cfg = vacuum(&[
        "body.inertia_xx_kgm2=4.5e-3",
        "body.inertia_yy_kgm2=7.2e-3",
        "body.inertia_zz_kgm2=9.0e-3",
    ]);
    for (w0, must_flip) in [([0.3, 6.0, 0.2], true), ([4.0, -3.0, 5.0], false)] {
        let q0 = Quat::from_euler(0.2, -0.3, 0.4).to_xyzw();
        let mut body = body_at(&cfg, [3.0, 0.0, 0.0], w0, q0, [1.0, 2.0, 3.0]);
        let l0 = world_momentum(&body, j);
        let e0 = body.state().kinetic_energy_j;
        let v_world = to_world(&body.odometry(), [3.0, 0.0, 0.0]);
        let (mut dl, mut de, mut dr) = (0.0f64, 0.0f64, 0.0f64);
        let mut min_wy = f64::INFINITY;
        let steps = 10_000;
        for k in 1..=steps {
            body.advance(&no_wrench(), H_NS).unwrap();
            let l = world_momentum(&body, j);
            dl = dl.max((l - l0).norm() / l0.norm());
            de = de.max((body.state().kinetic_energy_j - e0).abs() / e0);
            let t = k as f64 * H_NS as f64 * 1e-9;
            let r = v3(body.odometry().position_m);
            dr = dr.max((r - Vector3::new(1.0, 2.0, 3.0) - v_world * t).norm());
            min_wy = min_wy.min(body.odometry().angular_velocity_radps[1]);
        }
        eprintln!("ω0 = {w0:?}: max |ΔL|/|L| = {dl:.3e}, max |ΔKE|/KE = {de:.3e}, max |Δr| = {dr:.3e} m, min ωy = {min_wy:.3}");
        assert!(dl < 5e-12, "angular momentum drift {dl:e}");
        assert!(de < 5e-12, "kinetic energy drift {de:e}");
        let wh = v3(w0).norm() * H_NS as f64 * 1e-9;
        let r_bound = 0.25 * 5.0 * 3.0 * wh.powi(4);
        assert!(dr < r_bound, "translation error {dr:e} m > {r_bound:e} m");
        if must_flip {
            assert!(
                min_wy < -3.0,
                "the intermediate-axis spin did not flip: min ωy = {min_wy}"
            );
        }
    }
}

/// Axisymmetric free top, exact solution. With the default inertias Jy = Jz = Jt,
/// Jx = Ja, Euler's equations J·ω̇ = −ω × J·ω give ωx = const and, with
/// k = (Jt − Ja)·ωx/Jt: ω̇y = k·ωz, ω̇z = −k·ωy, so
/// ωy(t) = ωy0·cos kt + ωz0·sin kt, ωz(t) = ωz0·cos kt − ωy0·sin kt.
/// At h = 0.5 ms the error must stay below 1e-11 rad/s over 2 s. At the coarse steps
/// h = 6 ms and 3 ms (|ω|h ≤ 0.049: one sub-step each, checked) RK4's global error must fall
/// by 2⁴ = 16 per halving: we require the ratio of the worst errors over 1.98 s to lie in
/// [14, 18] (a lower-order error, e.g. a wrong stage weight, gives ≤ 8).
#[test]
fn axisymmetric_top_matches_exact_precession_and_rk4_is_fourth_order() {
    let cfg = vacuum(&[]);
    let (ja, jt) = (cfg.body.inertia_xx_kgm2, cfg.body.inertia_yy_kgm2);
    let w0 = [8.0, 1.5, -0.5];
    let k = (jt - ja) * w0[0] / jt;
    let exact = |t: f64| {
        let (s, c) = (k * t).sin_cos();
        Vector3::new(w0[0], w0[1] * c + w0[2] * s, w0[2] * c - w0[1] * s)
    };
    let error_at = |h_ns: i64, t_end: f64| {
        let mut body = body_at(&cfg, [0.0; 3], w0, [0.0, 0.0, 0.0, 1.0], [0.0; 3]);
        let n = (t_end / (h_ns as f64 * 1e-9)).round() as usize;
        let mut worst = 0.0f64;
        for i in 1..=n {
            body.advance(&no_wrench(), h_ns).unwrap();
            let w = v3(body.odometry().angular_velocity_radps);
            worst = worst.max((w - exact(i as f64 * h_ns as f64 * 1e-9)).norm());
        }
        worst
    };
    let one = body_at(&cfg, [0.0; 3], w0, [0.0, 0.0, 0.0, 1.0], [0.0; 3]);
    assert_eq!(one.substeps(6e-3), 1);
    let fine = error_at(H_NS, 2.0);
    let coarse = error_at(6_000_000, 1.98);
    let half = error_at(3_000_000, 1.98);
    eprintln!(
        "max |ω − exact|: h=0.5 ms {fine:.3e}, 6 ms {coarse:.3e}, 3 ms {half:.3e}, ratio {:.2}",
        coarse / half
    );
    assert!(fine < 1e-11, "error at the default step {fine:e}");
    let ratio = coarse / half;
    assert!(
        (14.0..18.0).contains(&ratio),
        "RK4 convergence ratio {ratio}"
    );
}

/// Free fall from rest under gravity only (tail and drag off), from a tilted attitude:
/// the body frame sees g rotated, V̇ = Rᵀ(0, 0, −g); in the world R·V = (0, 0, −g·t), so
/// z(t) = z0 − ½g·t², x and y constant. The solution is a polynomial of degree 2 in t, which
/// RK4 integrates exactly: only round-off remains. z ≈ 10 m has an ulp of 1.8e-15 m, so 2000
/// steps accumulate at most ~4e-12 m: we require 1e-11 m (the brief asks 1e-9); the world
/// velocity stays vertical to 1e-12 m/s; the attitude does not change (ω = 0) beyond the
/// renormalisation's round-off (1e-13 rad).
#[test]
fn free_fall_is_exact_parabola_with_vertical_world_velocity() {
    let cfg = config(&[
        "body.mode=free",
        "flight.speed_mps=0.0",
        "tail.enabled=false",
        "body.drag_area_m2=0.0",
    ]);
    let g = cfg.flight.gravity_mps2;
    let q0 = Quat::from_euler(0.3, -0.4, 1.0).to_xyzw();
    let mut body = body_at(&cfg, [0.0; 3], [0.0; 3], q0, [1.0, -2.0, 10.0]);
    let start = body.odometry();
    let mut worst = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in 1..=2000 {
        body.advance(&no_wrench(), H_NS).unwrap();
        let t = k as f64 * 0.5e-3;
        let o = body.odometry();
        let vw = to_world(&o, o.velocity_mps);
        worst.0 = worst
            .0
            .max((o.position_m[2] - (10.0 - 0.5 * g * t * t)).abs());
        worst.1 = worst.1.max(
            (o.position_m[0] - 1.0)
                .abs()
                .max((o.position_m[1] + 2.0).abs()),
        );
        worst.2 = worst.2.max((vw - Vector3::new(0.0, 0.0, -g * t)).norm());
        worst.3 = worst.3.max(attitude(&o).angle_to(&attitude(&start)));
    }
    eprintln!(
        "free fall: |Δz| {:.3e} m, |Δx,y| {:.3e} m, |ΔV_world| {:.3e} m/s, attitude {:.3e} rad",
        worst.0, worst.1, worst.2, worst.3
    );
    assert!(worst.0 < 1e-11);
    assert!(worst.1 < 1e-12);
    assert!(worst.2 < 1e-12);
    assert!(worst.3 < 1e-13);
}

/// Energy balance in `free` mode with every load on (gravity, tail, drag) and a constant
/// asymmetric wing wrench: d(KE + PE)/dt = F·V + τ·ω for the non-gravity loads, because the
/// gyroscopic terms do no work (V·(ω×V) = 0, ω·(ω×Jω) = 0) and gravity's power is −m·g·ż.
/// The reported external work integrates that power with the same RK4 as the state, so the
/// residual ΔKE + ΔPE − W is the scheme's truncation error, (λh)⁵/5! per step relative
/// (λ ≲ 10/s here: ≲1e-14 J per step at KE ≈ 7 J, ≲1e-10 J after 4000 steps at worst;
/// measured 4.5e-14 of the scale). We require |ΔKE + ΔPE − W| < 1e-12 × (the larger of |W|,
/// |ΔPE| and 1 J). The run must really exchange energy: |W| > 1 J and |ΔPE| > 1 J.
#[test]
fn constant_wrench_energy_balance_closes_in_free_mode() {
    let cfg = config(&["body.mode=free"]);
    let w = wrenches(
        [0.4, 0.1, 2.6],
        [1.0e-3, -2.0e-3, 0.5e-3],
        [0.3, -0.05, 2.4],
        [-0.5e-3, -1.0e-3, 0.0],
    );
    let mut body = Body::new(&cfg).unwrap();
    let s0 = body.state();
    let mut worst = 0.0f64;
    for _ in 0..4000 {
        body.advance(&w, H_NS).unwrap();
        let s = body.state();
        let d_e = (s.kinetic_energy_j - s0.kinetic_energy_j)
            + (s.potential_energy_j - s0.potential_energy_j);
        let scale = s
            .external_work_j
            .abs()
            .max((s.potential_energy_j - s0.potential_energy_j).abs())
            .max(1.0);
        worst = worst.max((d_e - s.external_work_j).abs() / scale);
    }
    let s = body.state();
    eprintln!(
        "energy: W = {:.6} J, ΔKE = {:.6} J, ΔPE = {:.6} J, worst residual/scale = {worst:.3e}",
        s.external_work_j,
        s.kinetic_energy_j - s0.kinetic_energy_j,
        s.potential_energy_j - s0.potential_energy_j
    );
    assert!(
        s.external_work_j.abs() > 1.0 && (s.potential_energy_j - s0.potential_energy_j).abs() > 1.0
    );
    assert!(worst < 1e-12, "energy residual {worst:e}");
}

/// The attitude quaternion stays unit: a fast tumble (|ω| ≈ 40 rad/s, with a torque) at a
/// coarse 4 ms step, 4 sub-steps each (λh ≈ 0.16). Unnormalised RK4 on q̇ = ½q⊗ω shrinks
/// |q| by about θ⁶/144 per sub-step, θ = |ω|h/2 = 0.02 (4e-13), i.e. ~2e-9 after the run;
/// renormalised, | |q| − 1 | stays at round-off, < 1e-15.
#[test]
fn quaternion_stays_unit() {
    let cfg = vacuum(&[]);
    let mut body = body_at(
        &cfg,
        [2.0, 0.0, 0.0],
        [25.0, -20.0, 22.0],
        [0.1, 0.2, 0.3, 0.9],
        [0.0; 3],
    );
    let w = wrenches([0.0; 3], [0.02, 0.0, -0.01], [0.0; 3], [0.0; 3]);
    let mut worst = 0.0f64;
    for _ in 0..1000 {
        body.advance(&w, 4_000_000).unwrap();
        let q = body.odometry().orientation_xyzw;
        let n = q.iter().map(|c| c * c).sum::<f64>().sqrt();
        worst = worst.max((n - 1.0).abs());
    }
    eprintln!("max | |q| − 1 | = {worst:.3e}");
    assert!(worst < 1e-15);
}

/// Spin about a principal axis (body y, ω = (0, 2, 0) rad/s, torque-free) has the exact
/// attitude q(t) = rotation by 2t about y; pitch reaches 90° at t = π/4 s, where the Euler
/// angles lock but the quaternion state does not. We follow it through 4 rad of pitch and
/// require q to 1e-12 (RK4's error on a pure rotation is (ωh/2)⁵/5! per step ≈ 1e-17) and the
/// reported pitch = asin(sin 2t) to 1e-9 (asin amplifies round-off near ±90°: we skip
/// |cos 2t| < 1e-3 there).
#[test]
fn principal_spin_follows_exact_rotation_through_gimbal_lock() {
    let cfg = vacuum(&[]);
    let mut body = body_at(
        &cfg,
        [0.0; 3],
        [0.0, 2.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [0.0; 3],
    );
    for k in 1..=4000 {
        body.advance(&no_wrench(), H_NS).unwrap();
        let t = k as f64 * 0.5e-3;
        let exact = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 2.0 * t);
        let got = attitude(&body.odometry());
        assert!(
            got.angle_to(&exact) < 1e-12,
            "t = {t}: {}",
            got.angle_to(&exact)
        );
        if (2.0 * t).cos().abs() > 1e-3 {
            let pitch = body.state().euler_rad[1];
            assert!(
                (pitch - (2.0 * t).sin().asin()).abs() < 1e-9,
                "t = {t}: pitch {pitch}"
            );
        }
    }
}

/// Euler angles follow eq 31-35: build R = Ψ(ψ)·Θ(θ)·Φ(φ) from the paper's matrices, give the
/// body that attitude (through nalgebra's matrix → quaternion, independent of our code), and
/// the reported (φ, θ, ψ) must be the ones we built (1e-12 rad), the odometry's quaternion
/// must map body vectors as R does (1e-14). Includes a negative pitch and a yaw beyond 90°.
#[test]
fn euler_angles_follow_eq_31_to_35() {
    let cfg = config(&["body.mode=free"]);
    for &(phi, theta, psi) in &[
        (0.3, -0.4, 2.5),
        (-1.2, 0.7, -0.3),
        (0.0, 1.5, 0.0),
        (3.0, -1.0, -3.0),
    ] {
        let (s, c) = (f64::sin, f64::cos);
        let big_phi = Matrix3::new(1.0, 0.0, 0.0, 0.0, c(phi), -s(phi), 0.0, s(phi), c(phi));
        let big_theta = Matrix3::new(
            c(theta),
            0.0,
            s(theta),
            0.0,
            1.0,
            0.0,
            -s(theta),
            0.0,
            c(theta),
        );
        let big_psi = Matrix3::new(c(psi), -s(psi), 0.0, s(psi), c(psi), 0.0, 0.0, 0.0, 1.0);
        let r = big_psi * big_theta * big_phi;
        let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
        let body = body_at(
            &cfg,
            [6.0, 0.0, 0.0],
            [0.0; 3],
            [q.i, q.j, q.k, q.w],
            [0.0; 3],
        );
        let e = body.state().euler_rad;
        assert!(
            (e[0] - phi).abs() < 1e-12
                && (e[1] - theta).abs() < 1e-12
                && (e[2] - psi).abs() < 1e-12,
            "{e:?} vs {:?}",
            (phi, theta, psi)
        );
        let a = [0.3, -1.0, 2.0];
        let ours = Quat::from_xyzw(body.odometry().orientation_xyzw).rotate(&v3(a));
        assert!((ours - r * v3(a)).norm() < 1e-14);
    }
}

/// The Euler-angle rates obey eq 37 (the inverse of eq 36): with a general tumbling motion
/// (torque-free, ω0 = (1.0, −0.8, 1.3) rad/s, attitude away from θ = ±90°), the central
/// differences of the reported φ, θ, ψ over two steps (error h²/6·|d³e/dt³| ≈ 1e-7 rad/s
/// for rates of order 1/s) must match eq 37 evaluated with the body rates; we require 1e-6.
#[test]
fn euler_rates_follow_eq_37() {
    let cfg = vacuum(&[]);
    let q0 = Quat::from_euler(0.4, 0.2, -0.5).to_xyzw();
    let mut body = body_at(&cfg, [0.0; 3], [1.0, -0.8, 1.3], q0, [0.0; 3]);
    let h = 0.5e-3;
    let mut prev = body.state().euler_rad;
    body.advance(&no_wrench(), H_NS).unwrap();
    let mut worst = 0.0f64;
    for _ in 0..1000 {
        let mid = body.state().euler_rad;
        let w = body.odometry().angular_velocity_radps;
        body.advance(&no_wrench(), H_NS).unwrap();
        let next = body.state().euler_rad;
        let (phi, theta) = (mid[0], mid[1]);
        let (wx, wy, wz) = (w[0], w[1], w[2]);
        // eq 37: θ̇, ψ̇, φ̇.
        let theta_dot = phi.cos() * wy - phi.sin() * wz;
        let psi_dot = (phi.sin() * wy + phi.cos() * wz) / theta.cos();
        let phi_dot = wx + theta.tan() * (phi.sin() * wy + phi.cos() * wz);
        let fd = |i: usize| {
            let d = next[i] - prev[i];
            // unwrap ±2π jumps of φ and ψ
            let d = d - std::f64::consts::TAU * (d / std::f64::consts::TAU).round();
            d / (2.0 * h)
        };
        worst = worst
            .max((fd(0) - phi_dot).abs())
            .max((fd(1) - theta_dot).abs())
            .max((fd(2) - psi_dot).abs());
        assert!(theta.cos() > 0.2, "test left its validity range");
        prev = mid;
    }
    eprintln!("eq 37 vs finite differences: {worst:.3e} rad/s");
    assert!(worst < 1e-6);
}
