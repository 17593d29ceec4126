//! Strip aerodynamics against exact limits (docs/model.md "Aerodynamics"): Garrick's quasi-steady
//! limit, the static wing under both projections, mirror symmetry, the rigid option and
//! non-finite inputs.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::f64::consts::PI;

use common::{fixed_odometry, harmonic_flow};
use ornithopter_config::{Config, Projection, TorsionMode};
use ornithopter_msgs::{JointFlow, Odometry, Side, INNER_STRIPS, STRIPS};
use ornithopter_wing::Wing;

/// Rigid wing, linear lift cl = 2π·α (stall out of reach), no drag, welded straight (γ2 ≡ 0),
/// body held at U along x.
fn inviscid_plunge_config(frequency_hz: f64) -> Config {
    let mut cfg = Config::default();
    cfg.wing.torsion = TorsionMode::Rigid;
    cfg.aero.lift_slope_per_rad = 2.0 * PI;
    cfg.aero.stall_angle_deg = 89.0;
    cfg.aero.cd0 = 0.0;
    cfg.aero.cd_stall = 0.0;
    cfg.aero.cd_max = 0.0;
    cfg.flight.incidence_deg = 0.0;
    cfg.kinematics.frequency_hz = frequency_hz;
    cfg
}

/// Cycle means over N equally spaced crank angles λk = 2πk/N of γ1 = A sin λ, γ2 = 0:
/// (mean Fx, mean Fx·U, mean P_flap).
fn plunge_means(cfg: &Config, amplitude_rad: f64, n: usize) -> (f64, f64, f64) {
    let mut wing = Wing::new(Side::Left, cfg).expect("wing");
    let w = 2.0 * PI * cfg.kinematics.frequency_hz;
    let u = cfg.flight.speed_mps;
    let (mut fx, mut useful, mut flap) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let l = 2.0 * PI * k as f64 / n as f64;
        let joint = JointFlow {
            stamp_ns: k as i64,
            gamma_rad: [amplitude_rad * l.sin(), 0.0],
            dgamma_radps: [amplitude_rad * w * l.cos(), 0.0],
            lambda_rad: l,
            dlambda_radps: w,
        };
        let out = wing.respond(&joint, &fixed_odometry(u, k as i64));
        fx += out.wrench.force_n[0];
        useful += out.wrench.force_n[0] * u;
        flap += out.state.flap_power_w;
        wing.advance(1).expect("finite");
    }
    let n = n as f64;
    (fx / n, useful / n, flap / n)
}

/// Garrick's low-frequency limit. Theory (Garrick 1936, inviscid plunging plate): the mean
/// thrust per span of a plate of chord c plunging as h = h0 sin ωt at speed U is
/// πρ(c/2)ω²h0²(F² + G²), and as k = ωc/(2U) → 0, F → 1, G → 0: T̄ = q·c·π·(ωh0/U)².
///
/// The strips: with γ2 ≡ 0 a strip at span s (arm from the hinge) moves along its own normal,
/// v_flap = s·γ̇1·n̂, so U = V exactly and W = −s·γ̇1; φ = atan(x), x = W/U,
/// α = φ, cl = 2π·φ, cd = 0, and the inflow projection gives dT = dL·sin φ =
/// q·c·ds·2π·φ·sin φ = ½ρU²·c·ds·2π·x·atan(x)·√(1 + x²). Expanding,
/// x·atan(x)·√(1 + x²) = x² + x⁴/6 + O(x⁶). With x = X cos λ, X = s·A·ω/U, and the means of
/// cos² and cos⁴ over N ≥ 5 equally spaced λ being exactly 1/2 and 3/8:
/// mean dT = q·c·ds·π·X²·(1 + X²/8) + O(X⁶) (the next term is −0.057·X⁴ relative).
/// The leading term is Garrick's limit with h0 = s·A (the plunge amplitude of the strip).
///
/// Checked: (i) against the two-term expansion to 1e-7 relative for A = 0.01 rad (X ≤ 0.031
/// at the tip, next term ≤ 6e-8); (ii) the relative excess over Garrick's limit is
/// Σw·X²/8 to 2 % and falls by 4 each time A halves (A = 0.04, 0.02, 0.01), i.e. the model
/// tends to Garrick's limit as the plunge goes to zero. At 6 Hz (k = ωc/2U ≈ 0.63 at c = 0.2)
/// Garrick's F² + G² ≈ 0.43 would lower the thrust: the quasi-steady strips are the k → 0
/// limit and ignore this unsteady loss.
#[test]
fn garrick_low_frequency_thrust_limit() {
    let cfg = inviscid_plunge_config(6.0);
    let wing = Wing::new(Side::Left, &cfg).expect("wing");
    let u = cfg.flight.speed_mps;
    let q = 0.5 * cfg.flight.air_density_kgpm3 * u * u;
    let w = 2.0 * PI * cfg.kinematics.frequency_hz;
    let strips = wing.strip_table().strips;
    let mut excess = Vec::new();
    for a in [0.04, 0.02, 0.01] {
        let (mut garrick, mut two_term, mut weighted_x2) = (0.0, 0.0, 0.0);
        for st in &strips {
            let x = st.span_m * a * w / u;
            let lead = q * st.chord_m * st.width_m * PI * x * x;
            garrick += lead;
            two_term += lead * (1.0 + x * x / 8.0);
            weighted_x2 += lead * x * x / 8.0;
        }
        let (fx, _, _) = plunge_means(&cfg, a, 400);
        if a == 0.01 {
            assert!(
                (fx - two_term).abs() < 1e-7 * two_term,
                "{fx} vs {two_term}"
            );
        }
        let rel = fx / garrick - 1.0;
        let predicted = weighted_x2 / garrick;
        assert!(
            (rel - predicted).abs() < 0.02 * predicted,
            "A {a}: {rel} vs {predicted}"
        );
        excess.push(rel);
    }
    for p in excess.windows(2) {
        let ratio = p[0] / p[1];
        assert!((ratio - 4.0).abs() < 0.05, "{excess:?}");
    }
}

/// Propulsive efficiency without drag. Lift is perpendicular to the relative wind w and,
/// here, w has no spanwise part (v_flap ∥ n̂, V ∥ x̂), so dF·w = 0 at every strip and
/// instant: dF·(V + v_flap) = 0, i.e. Fx·U = −Σ dF·v_flap = P_flap. Hence η = P_useful/P_flap
/// = 1 exactly (to 1e-12) at any amplitude and frequency: the quasi-steady model is Garrick's
/// k → 0 limit (η → 1) at every k. Checked for k = ωc/(2U) from 0.05 to 1.3
/// (f = 0.5-12 Hz, c = 0.2 m, U = 6 m/s) and amplitudes up to 0.3 rad. With friction drag
/// (Cd0 = 0.02) the efficiency must fall below 1.
#[test]
fn efficiency_is_one_without_drag() {
    for f in [0.5, 2.0, 6.0, 12.0] {
        let cfg = inviscid_plunge_config(f);
        for a in [0.01, 0.1, 0.3] {
            let (_, useful, flap) = plunge_means(&cfg, a, 360);
            assert!(flap > 0.0, "flapping must cost power");
            assert!(
                (useful / flap - 1.0).abs() < 1e-12,
                "f {f} A {a}: η {}",
                useful / flap
            );
        }
        let mut with_drag = cfg.clone();
        with_drag.aero.cd0 = 0.02;
        let (_, useful, flap) = plunge_means(&with_drag, 0.3, 360);
        assert!(useful / flap < 1.0 - 1e-3, "f {f}: η {}", useful / flap);
    }
}

/// A wing held still at incidence α0 in a stream U. Nothing flaps, so φ = 0, α = α0 and
/// n̂ = ẑ: with the inflow projection the strip force is pure drag along x and lift along z,
/// Fx = −q·S·cd(α0), Fz = q·S·cl(α0), S = 0.095 m² the half-wing area: no thrust. The
/// paper's projection (eq 48-50 with α in place of φ) gives Fx = q·S·(cl sin α0 − cd cos α0),
/// Fz = q·S·(cl cos α0 + cd sin α0): at α0 = 8° (cl = 4.5·α0 = 0.628, cd = 2 sin²α0 + 0.02
/// = 0.0587) a forward force of +0.029·q·S = +0.061 N from a motionless wing, which is why
/// the inflow projection is the default. Exact to 1e-13 relative.
#[test]
fn static_wing_has_no_thrust_with_inflow_projection() {
    let a0 = 8f64.to_radians();
    let q = 0.5 * 1.225 * 36.0;
    let s = 0.095;
    let (cl, cd) = (4.5 * a0, 2.0 * a0.sin().powi(2) + 0.02);
    let still = JointFlow::default();
    for (projection, fx, fz) in [
        (Projection::Inflow, -q * s * cd, q * s * cl),
        (
            Projection::Paper,
            q * s * (cl * a0.sin() - cd * a0.cos()),
            q * s * (cl * a0.cos() + cd * a0.sin()),
        ),
    ] {
        let mut cfg = Config::default();
        cfg.flight.incidence_deg = 8.0;
        cfg.aero.projection = projection;
        cfg.wing.torsion = TorsionMode::Rigid;
        let mut wing = Wing::new(Side::Left, &cfg).expect("wing");
        let out = wing.respond(&still, &fixed_odometry(6.0, 0));
        let f = out.wrench.force_n;
        assert!(
            (f[0] - fx).abs() < 1e-13 * fz,
            "{projection:?}: Fx {} vs {fx}",
            f[0]
        );
        assert!(
            (f[2] - fz).abs() < 1e-13 * fz,
            "{projection:?}: Fz {} vs {fz}",
            f[2]
        );
        assert!(f[1].abs() < 1e-15 * fz);
        // At γ = 0, ∂r/∂γ1 = arm·ẑ and ∂r/∂γ2 = s·ẑ (outer): Q1 = Σ dFz·span, Q2 = Σ_outer dFz·s.
        let loads = wing.strip_loads();
        let strips = wing.strip_table().strips;
        let q1: f64 = (0..STRIPS)
            .map(|i| loads.force_n[i].z * strips[i].span_m)
            .sum();
        let q2: f64 = (INNER_STRIPS..STRIPS)
            .map(|i| loads.force_n[i].z * strips[i].s_m)
            .sum();
        assert!((out.hinge.q_nm[0] - q1).abs() < 1e-14 && (out.hinge.q_nm[1] - q2).abs() < 1e-14);
        assert!(q2 > 0.0 && q1 > q2);
        match projection {
            Projection::Inflow => assert!(f[0] < 0.0),
            Projection::Paper => assert!((f[0] - 0.0293 * q * s).abs() < 1e-3 * q * s),
        }
    }
}

/// Mirror symmetry about the body's x-z plane. Reflecting y → −y maps a velocity (vx, vy, vz)
/// to (vx, −vy, vz) and an angular velocity (an axial vector) to (−ωx, ωy, −ωz); the right
/// wing is the mirror image of the left with the same joint angles. Then the right wing's
/// force is (Fx, −Fy, Fz), its moment (−Mx, My, −Mz), and the hinge efforts, α and twist
/// equal the left's. The arithmetic is mirrored term by term, so the equalities are exact;
/// checked over 2 nominal cycles with modal torsion (the twist histories must stay mirrored)
/// under an asymmetric body motion (sideslip, roll, pitch and yaw rates).
#[test]
fn left_and_right_wings_are_mirror_images() {
    let cfg = Config::default();
    let h_ns = cfg.step_ns();
    let mut left = Wing::new(Side::Left, &cfg).expect("wing");
    let mut right = Wing::new(Side::Right, &cfg).expect("wing");
    let mut max_fy: f64 = 0.0;
    for k in 0..667 {
        let t_ns = k * h_ns;
        let joint = harmonic_flow(&cfg, t_ns);
        let odom = |m: f64| Odometry {
            stamp_ns: t_ns,
            orientation_xyzw: [0.0, 0.0, 0.0, 1.0],
            velocity_mps: [6.0, m * 0.7, -0.4],
            angular_velocity_radps: [m * 0.5, 0.3, m * -0.6],
            ..Odometry::default()
        };
        let l = left.respond(&joint, &odom(1.0));
        let r = right.respond(&joint, &odom(-1.0));
        let (fl, fr) = (l.wrench.force_n, r.wrench.force_n);
        let (ml, mr) = (l.wrench.torque_nm, r.wrench.torque_nm);
        assert_eq!([fr[0], -fr[1], fr[2]], fl, "force at step {k}");
        assert_eq!([-mr[0], mr[1], -mr[2]], ml, "moment at step {k}");
        assert_eq!(l.hinge.q_nm, r.hinge.q_nm);
        assert_eq!(l.state.alpha_rad, r.state.alpha_rad);
        assert_eq!(l.state.twist_rad, r.state.twist_rad);
        max_fy = max_fy.max(fl[1].abs());
        left.advance(h_ns).expect("finite");
        right.advance(h_ns).expect("finite");
    }
    assert!(max_fy > 0.1, "the test needs a side force: {max_fy}");
}

/// `wing.torsion: rigid` never twists: every θt and modal coordinate stays exactly zero over a
/// nominal cycle, while the modal wing does twist (tip > 1°). A very stiff modal wing
/// (GJ = 1000 N·m², 4000 times the default) twists by the quasi-static θ ≈ f/k, ~1/4000 of
/// the default's, and its forces match the rigid wing's to 1e-3 relative.
#[test]
fn rigid_option_gives_zero_twist() {
    let run = |cfg: &Config| {
        let h_ns = cfg.step_ns();
        let mut wing = Wing::new(Side::Left, cfg).expect("wing");
        let (mut twist, mut fz) = (0.0f64, Vec::new());
        for k in 0..1000 {
            let t_ns = k * h_ns;
            let out = wing.respond(&harmonic_flow(cfg, t_ns), &fixed_odometry(6.0, t_ns));
            for v in out.state.twist_rad.iter().chain(out.state.modal_rad.iter()) {
                twist = twist.max(v.abs());
            }
            twist = twist.max(out.state.twist_tip_rad.abs());
            fz.push(out.wrench.force_n[2]);
            wing.advance(h_ns).expect("finite");
        }
        (twist, fz)
    };
    let mut rigid = Config::default();
    rigid.wing.torsion = TorsionMode::Rigid;
    let (t_rigid, fz_rigid) = run(&rigid);
    assert_eq!(t_rigid, 0.0);
    let (t_modal, _) = run(&Config::default());
    assert!(t_modal > 1f64.to_radians(), "{t_modal}");
    let mut stiff = Config::default();
    stiff.wing.torsional_stiffness_nm2 = 1000.0;
    let (t_stiff, fz_stiff) = run(&stiff);
    assert!(
        t_stiff > 0.0 && t_stiff < 1e-3 * t_modal,
        "{t_stiff} vs {t_modal}"
    );
    let peak = fz_rigid.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (a, b) in fz_rigid.iter().zip(fz_stiff.iter()) {
        assert!((a - b).abs() < 1e-3 * peak, "{a} vs {b}");
    }
}

/// A non-finite flow (NaN joint angle, infinite body speed) makes every load non-finite; the
/// wing must refuse to advance with a `NumericalError` naming the node and a state, for both
/// torsion options, instead of integrating garbage. A negative step is refused too.
#[test]
fn non_finite_input_is_an_error() {
    for torsion in [TorsionMode::Rigid, TorsionMode::Modal] {
        let mut cfg = Config::default();
        cfg.wing.torsion = torsion;
        for side in Side::BOTH {
            let mut bad_joint = harmonic_flow(&cfg, 0);
            bad_joint.gamma_rad[0] = f64::NAN;
            let mut bad_odom = fixed_odometry(6.0, 0);
            bad_odom.velocity_mps[0] = f64::INFINITY;
            for (joint, odom) in [
                (bad_joint, fixed_odometry(6.0, 0)),
                (harmonic_flow(&cfg, 0), bad_odom),
            ] {
                let mut wing = Wing::new(side, &cfg).expect("wing");
                wing.respond(&joint, &odom);
                let err = wing.advance(cfg.step_ns()).expect_err("must fail");
                assert_eq!(err.node, wing.node_name());
                assert!(!err.value.is_finite(), "{err:?}");
                assert!(!err.state.is_empty());
            }
            let mut wing = Wing::new(side, &cfg).expect("wing");
            wing.respond(&harmonic_flow(&cfg, 0), &fixed_odometry(6.0, 0));
            assert!(wing.advance(-1).is_err());
            assert!(wing.advance(cfg.step_ns()).is_ok());
        }
    }
    assert_eq!(STRIPS, 15);
}
