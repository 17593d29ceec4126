//! The tail (eq 54-55, vector form) and the fuselage drag: limits, signs (REP-103: +My is
//! nose-down, +ωy is a nose-down rate), derivatives and exact solutions.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::*;
use nalgebra::{Matrix2, Vector2, Vector3};
use ornithopter_body::Tail;
use ornithopter_config::Config;

/// ½ρ·c_lmax·S_tail of a config, kg/m.
fn half_rho_cl_s(cfg: &Config) -> f64 {
    0.5 * cfg.flight.air_density_kgpm3 * cfg.tail.cl_max * cfg.tail.area_m2
}

/// Level flight V = (6, 0, 0) m/s, ω = 0 (fixed mode): eq 54 gives α_tail = δe, eq 55
/// L = ½ρ·c_lmax·V²·sin 2δe·S, straight up (the relative wind is along −x): F = (0, 0, L).
/// The moment of a force at r_t = (−l, 0, 0) is r_t × F = (0, l·L, 0): δe > 0 (more tail
/// lift) pitches nose-down (+My in REP-103), δe < 0 nose-up. Exact up to round-off (1e-15
/// relative).
#[test]
fn level_flight_tail_lift_is_eq_55_with_the_right_pitch_sign() {
    for de in [-10.0f64, -3.0, 0.0, 4.0, 15.0] {
        let cfg = config(&[&format!("tail.elevator_deg={de}")]);
        let body = ornithopter_body::Body::new(&cfg).unwrap();
        let s = body.state();
        let v = cfg.flight.speed_mps;
        let lift = half_rho_cl_s(&cfg) * v * v * (2.0 * de.to_radians()).sin();
        let tol = 1e-15 * half_rho_cl_s(&cfg) * v * v;
        assert!(s.tail_force_n[0].abs() < tol && s.tail_force_n[1] == 0.0);
        assert!(
            (s.tail_force_n[2] - lift).abs() < tol,
            "δe {de}: {} vs {lift}",
            s.tail_force_n[2]
        );
        assert!((s.tail_torque_nm[1] - cfg.tail.arm_m * lift).abs() < tol);
        assert_eq!((s.tail_torque_nm[0], s.tail_torque_nm[2]), (0.0, 0.0));
        assert_eq!(
            s.tail_torque_nm[1] > 0.0,
            de > 0.0,
            "δe > 0 must pitch nose-down"
        );
        assert_eq!(
            s.tail_torque_nm[1] < 0.0,
            de < 0.0,
            "δe < 0 must pitch nose-up"
        );
    }
}

/// Pitch rate in level flight, δe = 0: with the paper's nose-up pitch rate Q = −ωy, eq 54 is
/// α = atan(Q·l/Vx), eq 55 L = ½ρ·c_lmax·((Q·l)² + Vx²)·sin 2α·S. The vector form must give
/// the same angle and the same lift magnitude (to 1e-14), the lift being perpendicular to
/// the tail's wind: My = l·Fz = l·L·cos α. And it damps: ωy > 0 (nose-down) gives My < 0.
#[test]
fn pitch_rate_matches_eq_54_55_and_damps() {
    let cfg = config(&[]);
    let tail = Tail::new(&cfg.tail, &cfg.flight);
    let (vx, l) = (6.0, cfg.tail.arm_m);
    for wy in [-4.0, -0.5, 0.2, 3.0] {
        let q = -wy;
        let v = Vector3::new(vx, 0.0, 0.0);
        let w = Vector3::new(0.0, wy, 0.0);
        let alpha54 = (q * l / vx).atan();
        let lift55 = half_rho_cl_s(&cfg) * ((q * l).powi(2) + vx * vx) * (2.0 * alpha54).sin();
        assert!((tail.angle_of_attack_rad(&v, &w) - alpha54).abs() < 1e-15);
        let (f, m) = tail.loads(&v, &w);
        let scale = half_rho_cl_s(&cfg) * vx * vx;
        assert!((f.norm() - lift55.abs()).abs() < 1e-14 * scale);
        assert!((m.y - l * lift55 * alpha54.cos()).abs() < 1e-14 * scale * l);
        assert!(
            m.y * wy < 0.0,
            "pitch rate {wy} must be damped, My = {}",
            m.y
        );
    }
}

/// Climb and dive, ω = 0: eq 54's first term α = δe − atan(Vz/Vx) (the body rising through
/// the air sees the wind from above, a lower angle). The vector form uses the whole x–z
/// speed, L = ½ρ·c_lmax·(Vx² + Vz²)·sin 2α·S (eq 55 keeps Vx² only, its small-angle form),
/// perpendicular to that wind: F ∝ (−Vz, 0, Vx). To 1e-14.
#[test]
fn climb_angle_follows_eq_54() {
    let cfg = config(&["tail.elevator_deg=5.0"]);
    let tail = Tail::new(&cfg.tail, &cfg.flight);
    let de = 5.0f64.to_radians();
    for vz in [-2.0, -0.3, 0.7, 1.5] {
        let v = Vector3::new(6.0, 0.0, vz);
        let w = Vector3::zeros();
        let alpha54 = de - (vz / 6.0f64).atan();
        assert!((tail.angle_of_attack_rad(&v, &w) - alpha54).abs() < 1e-15);
        let lift = half_rho_cl_s(&cfg) * (36.0 + vz * vz) * (2.0 * alpha54).sin();
        let (f, _) = tail.loads(&v, &w);
        let dir = Vector3::new(-vz, 0.0, 6.0).normalize();
        assert!((f - dir * lift).norm() < 1e-14 * half_rho_cl_s(&cfg) * 36.0);
    }
}

/// Lift does no work: the tail force is perpendicular to the tail's velocity through the air
/// (in its x–z plane, and it has no y part), so its power on the body F·V + τ·ω = F·v_t
/// vanishes, at any state (general V, ω, δe): to round-off, 1e-14 of |F|·|v_t|.
#[test]
fn tail_does_no_work() {
    let cfg = config(&["tail.elevator_deg=-7.0"]);
    let tail = Tail::new(&cfg.tail, &cfg.flight);
    for i in 0..50 {
        let a = i as f64 * 0.37;
        let v = Vector3::new(6.0 * a.cos(), 1.5 * a.sin(), 3.0 * (1.3 * a).sin());
        let w = Vector3::new(
            2.0 * (0.7 * a).cos(),
            5.0 * (1.1 * a).sin(),
            -1.0 + 0.05 * i as f64,
        );
        let (f, m) = tail.loads(&v, &w);
        let vt = v + w.cross(&Vector3::new(-tail.arm_m(), 0.0, 0.0));
        let p = f.dot(&v) + m.dot(&w);
        assert!(
            p.abs() <= 1e-14 * f.norm() * vt.norm() + 1e-300,
            "power {p}"
        );
    }
}

/// Pitch damping derivative: linearising about level flight (sin 2α ≈ 2α, α ≈ −l·ωy/V,
/// cos α ≈ 1), My = l·Fz = −ρ·c_lmax·S·V·l²·ωy, i.e. ∂My/∂ωy = −ρ·c_lmax·S·V·l². Central
/// difference with δ = 1e-4 rad/s: the odd cubic term gives a relative error O((lδ/V)²)
/// ≈ 1e-11, round-off ≈ 1e-16·My/δ ≈ 1e-12 relative; we require 1e-8.
#[test]
fn pitch_damping_derivative() {
    let cfg = config(&[]);
    let tail = Tail::new(&cfg.tail, &cfg.flight);
    let (v, l, d) = (6.0, cfg.tail.arm_m, 1e-4);
    let my = |wy: f64| {
        tail.loads(&Vector3::new(v, 0.0, 0.0), &Vector3::new(0.0, wy, 0.0))
            .1
            .y
    };
    let fd = (my(d) - my(-d)) / (2.0 * d);
    let exact = -2.0 * half_rho_cl_s(&cfg) * v * l * l;
    assert!((fd - exact).abs() < 1e-8 * exact.abs(), "{fd} vs {exact}");
}

/// Dynamic pitch damping, exact linear solution. `longitudinal`, no gravity, no drag, level
/// at V = 6 m/s with a small pitch rate ωy0 = 1e-3 rad/s. Linearised (a = ρ·c_lmax·S·V):
/// Fz = −a·(Vz + l·ωy), m·V̇z = Fz + m·ωy·V (the −ω×V term), Jy·ω̇y = l·Fz, so
/// d/dt (Vz, ωy) = A·(Vz, ωy), A = [[−a/m, V − a·l/m], [−a·l/Jy, −a·l²/Jy]]: a damped short-
/// period mode (≈3.8 rad/s, ζ ≈ 0.12). With s = tr A / 2, β = √(det A − s²),
/// e^{At} = e^{st}·(cos βt·I + sin βt/β·(A − sI)) (Cayley-Hamilton). The neglected terms are
/// O(amplitude²): (l·ωy/V)² ≈ 1e-8 relative; we require |ωy − exact| < 1e-6·ωy0 over 3 s, and
/// that ωy has decayed below 0.5·ωy0 (the tail damps).
#[test]
fn pitch_transient_matches_linear_short_period() {
    let cfg = config(&[
        "body.mode=longitudinal",
        "flight.gravity_mps2=0.0",
        "body.drag_area_m2=0.0",
    ]);
    let (m, jy, l, v) = (
        cfg.body.mass_kg,
        cfg.body.inertia_yy_kgm2,
        cfg.tail.arm_m,
        6.0,
    );
    let a = 2.0 * half_rho_cl_s(&cfg) * v;
    let big_a = Matrix2::new(-a / m, v - a * l / m, -a * l / jy, -a * l * l / jy);
    let s = big_a.trace() / 2.0;
    let beta = (big_a.determinant() - s * s).sqrt();
    let x0 = Vector2::new(0.0, 1e-3);
    let exact = |t: f64| {
        let e = (beta * t).cos() * Matrix2::identity()
            + (beta * t).sin() / beta * (big_a - s * Matrix2::identity());
        (s * t).exp() * e * x0
    };
    let mut body = body_at(
        &cfg,
        [v, 0.0, 0.0],
        [0.0, 1e-3, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [0.0; 3],
    );
    let mut worst = 0.0f64;
    for k in 1..=6000 {
        body.advance(&no_wrench(), H_NS).unwrap();
        let ex = exact(k as f64 * 0.5e-3);
        let o = body.odometry();
        worst = worst.max((o.angular_velocity_radps[1] - ex[1]).abs());
    }
    eprintln!(
        "short period: ω_d = {beta:.4} rad/s, s = {s:.4}/s, max |ωy − linear| = {worst:.3e} rad/s"
    );
    assert!(worst < 1e-9, "{worst:e}");
    assert!(body.odometry().angular_velocity_radps[1].abs() < 0.5e-3);
}

/// Body drag at arbitrary V (tail off): F = −½ρ·CdA·|V|·V, i.e. opposite to V with
/// magnitude ½ρ·CdA·|V|² (to 1e-15 relative).
#[test]
fn body_drag_direction_and_magnitude() {
    let cfg = config(&[
        "body.mode=free",
        "tail.enabled=false",
        "body.drag_area_m2=0.004",
    ]);
    for v in [[6.0, 0.0, 0.0], [3.0, -2.0, 1.0], [-1.0, 0.5, -4.0]] {
        let body = body_at(&cfg, v, [0.3, 0.2, 0.1], [0.0, 0.0, 0.0, 1.0], [0.0; 3]);
        let f = v3(body.state().drag_force_n);
        let vv = v3(v);
        let mag = 0.5 * cfg.flight.air_density_kgpm3 * 0.004 * vv.norm_squared();
        assert!((f.norm() - mag).abs() < 1e-15 * mag);
        assert!((f.normalize() + vv.normalize()).norm() < 1e-15);
    }
}

/// Drag-only deceleration, exact: m·V̇ = −½ρ·CdA·V² along x (no gravity, tail off), so
/// V(t) = V0/(1 + c·V0·t), x(t) = ln(1 + c·V0·t)/c with c = ½ρ·CdA/m; the work equals ΔKE
/// (drag is the only load). Rate c·V0 ≈ 0.06/s: RK4's error is far below round-off; we
/// require 1e-12 relative over 2 s.
#[test]
fn drag_deceleration_is_exact() {
    let cfg = vacuum(&["body.drag_area_m2=0.004", "flight.speed_mps=8.0"]);
    let c = 0.5 * cfg.flight.air_density_kgpm3 * 0.004 / cfg.body.mass_kg;
    let mut body = ornithopter_body::Body::new(&cfg).unwrap();
    let e0 = body.state().kinetic_energy_j;
    for _ in 0..4000 {
        body.advance(&no_wrench(), H_NS).unwrap();
    }
    let (o, s) = (body.odometry(), body.state());
    let v_exact = 8.0 / (1.0 + c * 8.0 * 2.0);
    let x_exact = (1.0 + c * 8.0 * 2.0).ln() / c;
    assert!((o.velocity_mps[0] - v_exact).abs() < 1e-12 * v_exact);
    assert!((o.position_m[0] - x_exact).abs() < 1e-12 * x_exact);
    assert!((s.external_work_j - (s.kinetic_energy_j - e0)).abs() < 1e-12 * e0);
}
