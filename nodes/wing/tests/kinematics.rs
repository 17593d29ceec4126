//! Strip kinematics and the power bond to the mechanism (docs/model.md "Wing geometry",
//! "Aerodynamics").
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{fixed_odometry, Lcg};
use nalgebra::Vector3;
use ornithopter_config::{Config, Projection};
use ornithopter_msgs::{JointFlow, Odometry, Side, INNER_STRIPS, STRIPS};
use ornithopter_wing::Wing;

fn random_state(rng: &mut Lcg) -> (JointFlow, Odometry, [f64; 3], [f64; 3]) {
    let joint = JointFlow {
        stamp_ns: 0,
        gamma_rad: [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)],
        dgamma_radps: [rng.uniform(-20.0, 20.0), rng.uniform(-20.0, 20.0)],
        lambda_rad: 0.0,
        dlambda_radps: 0.0,
    };
    let odom = Odometry {
        orientation_xyzw: [0.0, 0.0, 0.0, 1.0],
        velocity_mps: [
            rng.uniform(-2.0, 10.0),
            rng.uniform(-2.0, 2.0),
            rng.uniform(-3.0, 3.0),
        ],
        angular_velocity_radps: [
            rng.uniform(-3.0, 3.0),
            rng.uniform(-3.0, 3.0),
            rng.uniform(-3.0, 3.0),
        ],
        ..Odometry::default()
    };
    let modal = [
        rng.uniform(-0.3, 0.3),
        rng.uniform(-0.1, 0.1),
        rng.uniform(-0.05, 0.05),
    ];
    let rates = [rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), 0.0];
    (joint, odom, modal, rates)
}

/// Power identity of the hinge bond. With Q1 = Σ_all dF·∂r/∂γ1, Q2 = Σ_outer dF·∂r/∂γ2 and
/// v_flap = ∂r/∂γ1·γ̇1 + ∂r/∂γ2·γ̇2 (∂r/∂γ2 = 0 on the inner section),
/// Q1·γ̇1 + Q2·γ̇2 = Σ dF·(∂r/∂γ1·γ̇1 + ∂r/∂γ2·γ̇2) = Σ dF·v_flap: the power the mechanism
/// sees equals the power of the air loads on the flapping motion of every strip. Only the
/// order of the sums differs, so the two agree to rounding: 1e-12 of Σ|dF|·|v_flap|. Random
/// joint states, body velocities and rotations, twists (which change α and hence every dF),
/// both sides and both projections, so stall, reversed flow and every branch are visited.
#[test]
fn hinge_power_equals_strip_power() {
    let mut rng = Lcg(7);
    for projection in [Projection::Inflow, Projection::Paper] {
        let mut cfg = Config::default();
        cfg.aero.projection = projection;
        for side in Side::BOTH {
            let mut wing = Wing::new(side, &cfg).expect("wing");
            for _ in 0..500 {
                let (joint, odom, modal, rates) = random_state(&mut rng);
                wing.set_torsion_state(modal, rates);
                let out = wing.respond(&joint, &odom);
                let loads = wing.strip_loads();
                let q = out.hinge.q_nm;
                let hinge_power = q[0] * joint.dgamma_radps[0] + q[1] * joint.dgamma_radps[1];
                let mut strip_power = 0.0;
                let mut scale = 0.0;
                for i in 0..STRIPS {
                    strip_power += loads.force_n[i].dot(&loads.flap_velocity_mps[i]);
                    scale += loads.force_n[i].norm() * loads.flap_velocity_mps[i].norm();
                }
                assert!(scale > 0.0);
                assert!(
                    (hinge_power - strip_power).abs() <= 1e-12 * scale,
                    "{side:?} {projection:?}: {hinge_power} vs {strip_power} (scale {scale})"
                );
                // The published flapping power is its negative (power into the air).
                assert_eq!(out.state.flap_power_w, -hinge_power);
            }
        }
    }
}

/// v_flap against the finite difference of the strip positions the wing reports. Along the
/// path γ(τ) = γ + γ̇·τ, [r(γ + γ̇δ) − r(γ − γ̇δ)]/(2δ) = v_flap + δ²/6·d³r/dτ³ + rounding.
/// |d³r/dτ³| ≤ |r − H|·(|γ̇1| + |γ̇2|)³ ≤ 0.5·40³ = 3.2e4 m/s³ for the random rates (≤ 20
/// rad/s each), so with δ = 1e-6 s the truncation is ≤ 5.3e-9 m/s and the rounding
/// ~ 2e-16·0.6 m/δ ≈ 1.2e-10 m/s: the bound 1e-8 m/s is 1e-9 of the speeds (≈ 10 m/s).
#[test]
fn flap_velocity_matches_finite_difference_of_positions() {
    let cfg = Config::default();
    let mut rng = Lcg(11);
    for side in Side::BOTH {
        let mut wing = Wing::new(side, &cfg).expect("wing");
        for _ in 0..200 {
            let (joint, odom, _, _) = random_state(&mut rng);
            let d = 1e-6;
            let shifted = |sign: f64| JointFlow {
                gamma_rad: [
                    joint.gamma_rad[0] + sign * d * joint.dgamma_radps[0],
                    joint.gamma_rad[1] + sign * d * joint.dgamma_radps[1],
                ],
                ..joint
            };
            wing.respond(&shifted(1.0), &odom);
            let plus = wing.strip_loads().position_m;
            wing.respond(&shifted(-1.0), &odom);
            let minus = wing.strip_loads().position_m;
            wing.respond(&joint, &odom);
            let v = wing.strip_loads().flap_velocity_mps;
            for i in 0..STRIPS {
                let fd = (plus[i] - minus[i]) / (2.0 * d);
                assert!(
                    (fd - v[i]).norm() < 1e-8,
                    "{side:?} strip {i}: {fd} vs {}",
                    v[i]
                );
            }
        }
    }
}

/// Strip positions from the spec, written out independently: the quarter-chord point of a
/// strip at mid-span s of the inner section is H + s·ê(γ1) − (c/4)·x̂, on the outer section
/// H + L1·ê(γ1) + s·ê(γ1 + γ2) − (c/4)·x̂, with H = (d, side·y0, 0), ê(θ) = (0, side·cos θ,
/// sin θ), d = 0.02 m, y0 = 0.03 m, L1 = 0.25 m, ds = 0.05 m inner, 0.025 m outer, chords
/// 0.2 (inner) and (0.2, 0.25, 0.2, 0.15, 0.1) in pairs (outer). Exact to rounding (1e-15 m).
#[test]
fn strip_positions_follow_the_spec() {
    let cfg = Config::default();
    let outer_chords = [0.2, 0.25, 0.2, 0.15, 0.1];
    for side in Side::BOTH {
        let sg = side.sign();
        let mut wing = Wing::new(side, &cfg).expect("wing");
        let g = [0.35, -0.6];
        let joint = JointFlow {
            gamma_rad: g,
            ..JointFlow::default()
        };
        wing.respond(&joint, &fixed_odometry(6.0, 0));
        let e = |t: f64| Vector3::new(0.0, sg * t.cos(), t.sin());
        let hinge = Vector3::new(0.02, sg * 0.03, 0.0);
        for i in 0..STRIPS {
            let (r, c) = if i < INNER_STRIPS {
                let s = 0.05 * (i as f64 + 0.5);
                (hinge + e(g[0]) * s, 0.2)
            } else {
                let j = i - INNER_STRIPS;
                let s = 0.025 * (j as f64 + 0.5);
                (
                    hinge + e(g[0]) * 0.25 + e(g[0] + g[1]) * s,
                    outer_chords[j / 2],
                )
            };
            let r = r - Vector3::new(c / 4.0, 0.0, 0.0);
            let got = wing.strip_loads().position_m[i];
            assert!((got - r).norm() < 1e-15, "{side:?} strip {i}: {got} vs {r}");
        }
    }
}

/// Force and moment at the CG: F = Σ dF and M = Σ r × dF over the reported strips (eq 51-53
/// in vector form), to rounding (1e-13 of Σ|r||dF|), at random states.
#[test]
fn wrench_is_the_sum_of_strip_loads_about_the_cg() {
    let cfg = Config::default();
    let mut rng = Lcg(3);
    for side in Side::BOTH {
        let mut wing = Wing::new(side, &cfg).expect("wing");
        for _ in 0..100 {
            let (joint, odom, modal, rates) = random_state(&mut rng);
            wing.set_torsion_state(modal, rates);
            let out = wing.respond(&joint, &odom);
            let l = wing.strip_loads();
            let (mut f, mut m, mut scale) = (Vector3::zeros(), Vector3::zeros(), 0.0);
            for i in 0..STRIPS {
                f += l.force_n[i];
                m += l.position_m[i].cross(&l.force_n[i]);
                scale += l.force_n[i].norm() * (1.0 + l.position_m[i].norm());
            }
            let fo = Vector3::from(out.wrench.force_n);
            let mo = Vector3::from(out.wrench.torque_nm);
            assert!((fo - f).norm() <= 1e-13 * scale && (mo - m).norm() <= 1e-13 * scale);
        }
    }
}

/// Every strip's load recomputed from the spec in this test, from the reported quarter-chord
/// point r and flapping velocity v_flap (both checked above) at random states with body
/// rotation: −w = V + ω × r + v_flap, U = −w·x̂, W = w·n̂ with n̂ = (0, −side·sin θ, cos θ)
/// (θ = γ1 inner, γ1 + γ2 outer), φ = atan2(W, U), q = ½ρ(U² + W²), α = α0 + θt + φ,
/// dL = q·c·ds·cl(α), dD = q·c·ds·cd(α), dF = (dL sin φ − dD cos φ)·x̂ + (dL cos φ + dD sin φ)·n̂,
/// and the torque about the leading edge −(c/4)·dN (the modal forcing built from it is
/// checked in `tests/torsion.rs`). Agreement to 1e-12 relative (rounding of two different
/// orders of evaluation; the coefficient slopes ≤ 4.5 amplify φ's rounding).
#[test]
fn strip_loads_follow_the_spec_at_random_states() {
    let mut rng = Lcg(29);
    for projection in [Projection::Inflow, Projection::Paper] {
        let mut cfg = Config::default();
        cfg.aero.projection = projection;
        cfg.flight.incidence_deg = 3.0;
        for side in Side::BOTH {
            let sg = side.sign();
            let mut wing = Wing::new(side, &cfg).expect("wing");
            let curves = wing.aero_model().curves;
            for _ in 0..300 {
                let (joint, odom, modal, rates) = random_state(&mut rng);
                wing.set_torsion_state(modal, rates);
                let out = wing.respond(&joint, &odom);
                let l = wing.strip_loads();
                let strips = wing.strip_table().strips;
                let v = Vector3::from(odom.velocity_mps);
                let om = Vector3::from(odom.angular_velocity_radps);
                for (i, st) in strips.iter().enumerate() {
                    let th = if i < INNER_STRIPS {
                        joint.gamma_rad[0]
                    } else {
                        joint.gamma_rad[0] + joint.gamma_rad[1]
                    };
                    let n = Vector3::new(0.0, -sg * th.sin(), th.cos());
                    let minus_w = v + om.cross(&l.position_m[i]) + l.flap_velocity_mps[i];
                    let (u, wn) = (minus_w.x, -minus_w.dot(&n));
                    let phi = wn.atan2(u);
                    let scale = 1.0 + minus_w.norm();
                    assert!((l.inflow_rad[i] - phi).abs() < 1e-12 * scale, "φ strip {i}");
                    let q = 0.5 * 1.225 * (u * u + wn * wn);
                    assert!((l.dynamic_pressure_pa[i] - q).abs() < 1e-12 * (1.0 + q));
                    let alpha = 3f64.to_radians() + out.state.twist_rad[i] + phi;
                    let (cl, cd) = curves.coefficients(alpha);
                    let area = st.chord_m * st.width_m;
                    let (dl, dd) = (q * area * cl, q * area * cd);
                    let proj = match projection {
                        Projection::Inflow => phi,
                        Projection::Paper => alpha,
                    };
                    let dt = dl * proj.sin() - dd * proj.cos();
                    let dn = dl * proj.cos() + dd * proj.sin();
                    let df = Vector3::new(dt, 0.0, 0.0) + n * dn;
                    let fs = 1e-12 * (1.0 + q * area * 3.0);
                    assert!((l.force_n[i] - df).norm() < fs, "{side:?} strip {i}");
                    let t = -0.25 * st.chord_m * dn;
                    assert!((l.torque_nm[i] - t).abs() < fs);
                }
            }
        }
    }
}
