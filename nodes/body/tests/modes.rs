//! `body.mode` semantics, sub-stepping, determinism and the numerical-error contract.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::*;
use ornithopter_body::{Body, NODE_NAME};

/// `fixed` (the default, wind tunnel): V and ω are held exactly (bit for bit) whatever the
/// wrench; the position advances at the held velocity, x = V·t (exact up to round-off of the
/// sum, 1e-12 m over 1 s); the loads are still reported, and the work at the held velocity
/// is W = (Fx_wings + Fx_drag)·V·t, the level tail at δe = 0 carrying no load and the body
/// drag being −½ρ·CdA·V² (exact: constant loads; 1e-12 relative).
#[test]
fn fixed_mode_holds_velocity_and_rate() {
    let cfg = config(&[]);
    let v = cfg.flight.speed_mps;
    let mut body = Body::new(&cfg).unwrap();
    let start = body.odometry();
    let w = wrenches(
        [3.0, 1.0, 20.0],
        [0.5, -0.3, 0.2],
        [2.0, -1.0, 15.0],
        [0.1, 0.2, 0.3],
    );
    for _ in 0..2000 {
        body.advance(&w, H_NS).unwrap();
    }
    let o = body.odometry();
    let s = body.state();
    assert_eq!(o.velocity_mps, start.velocity_mps);
    assert_eq!(o.angular_velocity_radps, start.angular_velocity_radps);
    assert_eq!(o.orientation_xyzw, start.orientation_xyzw);
    assert_eq!(o.stamp_ns, 2000 * H_NS);
    assert!((o.position_m[0] - v * 1.0).abs() < 1e-12);
    assert_eq!(o.position_m[1], 0.0);
    assert_eq!(o.position_m[2], cfg.body.initial_altitude_m);
    let drag = 0.5 * cfg.flight.air_density_kgpm3 * cfg.body.drag_area_m2 * v * v;
    assert!((s.drag_force_n[0] + drag).abs() < 1e-15);
    let expected_work = (5.0 - drag) * v * 1.0;
    assert!((s.external_work_j - expected_work).abs() < 1e-12 * expected_work.abs());
    assert_eq!(s.potential_energy_j, start_pe(&cfg));
}

fn start_pe(cfg: &ornithopter_config::Config) -> f64 {
    cfg.body.mass_kg * cfg.flight.gravity_mps2 * cfg.body.initial_altitude_m
}

/// `longitudinal`: with an asymmetric wrench (side force, roll and yaw moments, different on
/// the two wings) and gravity, tail and drag on, y, Vy, ωx, ωz, roll and yaw stay exactly
/// zero: the equations keep the x–z plane invariant and the out-of-plane loads are masked.
/// The in-plane motion must equal that of a `free` body driven by the in-plane part of the
/// same wrench (same equations, 1e-12 relative) and must really move (pitch > 0.01 rad).
#[test]
fn longitudinal_mode_stays_in_the_plane() {
    let asym = wrenches(
        [0.4, 0.7, 2.5],
        [0.05, -2e-3, 0.03],
        [0.3, -0.2, 2.0],
        [-0.01, -1e-3, 0.02],
    );
    let sym = wrenches(
        [0.4, 0.0, 2.5],
        [0.0, -2e-3, 0.0],
        [0.3, 0.0, 2.0],
        [0.0, -1e-3, 0.0],
    );
    let mut lon = Body::new(&config(&["body.mode=longitudinal"])).unwrap();
    let mut free = Body::new(&config(&["body.mode=free"])).unwrap();
    for _ in 0..2000 {
        lon.advance(&asym, H_NS).unwrap();
        free.advance(&sym, H_NS).unwrap();
        let o = lon.odometry();
        let s = lon.state();
        assert_eq!(o.position_m[1], 0.0);
        assert_eq!(o.velocity_mps[1], 0.0);
        assert_eq!(o.angular_velocity_radps[0], 0.0);
        assert_eq!(o.angular_velocity_radps[2], 0.0);
        assert_eq!((o.orientation_xyzw[0], o.orientation_xyzw[2]), (0.0, 0.0));
        assert_eq!((s.euler_rad[0], s.euler_rad[2]), (0.0, 0.0));
        assert_eq!((s.tail_force_n[1], s.drag_force_n[1]), (0.0, 0.0));
    }
    let (a, b) = (lon.odometry(), free.odometry());
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * (1.0 + y.abs());
    for i in 0..3 {
        assert!(close(a.position_m[i], b.position_m[i]));
        assert!(close(a.velocity_mps[i], b.velocity_mps[i]));
        assert!(close(
            a.angular_velocity_radps[i],
            b.angular_velocity_radps[i]
        ));
    }
    let pitch = lon.state().euler_rad[1];
    eprintln!(
        "longitudinal: pitch after 1 s = {pitch:.4} rad, z = {:.4} m",
        a.position_m[2]
    );
    assert!(pitch.abs() > 0.01);
}

/// In `free` mode the same asymmetric wrench does roll and yaw the body (the control for
/// the test above: the mask, not the wrench, keeps `longitudinal` in the plane).
#[test]
fn free_mode_rolls_and_yaws_with_an_asymmetric_wrench() {
    let asym = wrenches(
        [0.4, 0.7, 2.5],
        [0.05, -2e-3, 0.03],
        [0.3, -0.2, 2.0],
        [-0.01, -1e-3, 0.02],
    );
    let mut free = Body::new(&config(&["body.mode=free"])).unwrap();
    for _ in 0..2000 {
        free.advance(&asym, H_NS).unwrap();
    }
    let s = free.state();
    assert!(
        s.euler_rad[0].abs() > 0.01
            && s.euler_rad[2].abs() > 0.01
            && free.odometry().position_m[1].abs() > 0.01
    );
}

/// Sub-stepping keeps the tail's short-period mode stable at a coarse coupling step: at
/// 100 m/s its frequency is √(ρ·c_lmax·S·V²·l/Jy) ≈ 64 rad/s, so a single RK4 step of
/// 0.1 s (λh ≈ 8, beyond RK4's stability limit 2.8) would blow up. With sub-steps
/// (⌈λh/0.05⌉ = 161 of them, 0.62 ms each) the run must match a fine reference (h = 1 ms,
/// 2 sub-steps of 0.5 ms) at every 0.1 s, in `longitudinal` mode without gravity (a pure
/// pitch-heave transient from ωy0 = 0.5 rad/s). Both carry RK4 errors of (λh)⁵/5! ≲ 3e-9 per
/// sub-step relative; measured difference 9e-9 rad/s; we require 1e-7 (2e-7 of ωy0).
#[test]
fn substeps_keep_coarse_steps_stable_and_accurate() {
    let cfg = config(&[
        "body.mode=longitudinal",
        "flight.speed_mps=100.0",
        "flight.gravity_mps2=0.0",
    ]);
    let start = || {
        body_at(
            &cfg,
            [100.0, 0.0, 0.0],
            [0.0, 0.5, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [0.0; 3],
        )
    };
    let (mut coarse, mut fine) = (start(), start());
    let n = coarse.substeps(0.1);
    assert!(n >= 100, "sub-steps {n}");
    let mut worst = 0.0f64;
    for _ in 0..10 {
        coarse.advance(&no_wrench(), 100_000_000).unwrap();
        for _ in 0..100 {
            fine.advance(&no_wrench(), 1_000_000).unwrap();
        }
        let (a, b) = (coarse.odometry(), fine.odometry());
        worst = worst.max((a.angular_velocity_radps[1] - b.angular_velocity_radps[1]).abs());
        worst = worst.max((a.velocity_mps[2] - b.velocity_mps[2]).abs() / 100.0);
    }
    eprintln!("coarse 0.1 s ({n} sub-steps) vs fine 1 ms: max |Δωy|, |ΔVz|/V = {worst:.3e}");
    assert!(worst < 1e-7);
}

/// At the defaults the body needs one sub-step per 0.5 ms step (λh ≈ 3e-3): the cost
/// budget of the speed requirement assumes it.
#[test]
fn one_substep_at_the_defaults() {
    let body = Body::new(&config(&["body.mode=free"])).unwrap();
    assert_eq!(body.substeps(0.5e-3), 1);
}

/// Determinism: two bodies fed the same (varying, asymmetric) wrench sequence give
/// bit-identical odometry and states, and a clone taken mid-run continues identically.
#[test]
fn runs_are_deterministic() {
    let cfg = config(&["body.mode=free"]);
    let seq = |k: usize| {
        let t = k as f64 * 0.5e-3;
        let s = (37.7 * t).sin();
        wrenches(
            [0.5 * s, 0.1, 2.0 + s],
            [1e-3 * s, -2e-3, 0.0],
            [0.4, -0.1 * s, 2.2],
            [0.0, -1e-3 * s, 5e-4],
        )
    };
    let mut a = Body::new(&cfg).unwrap();
    let mut b = Body::new(&cfg).unwrap();
    let mut c = None;
    for k in 0..3000 {
        if k == 1500 {
            c = Some(a.clone());
        }
        if let Some(c) = c.as_mut() {
            c.advance(&seq(k), H_NS).unwrap();
        }
        a.advance(&seq(k), H_NS).unwrap();
        b.advance(&seq(k), H_NS).unwrap();
    }
    assert_eq!(a.odometry(), b.odometry());
    assert_eq!(a.state(), b.state());
    let c = c.unwrap();
    assert_eq!(a.odometry(), c.odometry());
    assert_eq!(a.state(), c.state());
}

/// A non-finite wing wrench is refused with a [`NumericalError`] naming `/body` and the
/// input, and the body keeps its state; an overflowing state (a 1e308 N force on 0.4 kg) is
/// named too; a negative step is refused.
#[test]
fn non_finite_inputs_and_states_are_named() {
    let mut body = Body::new(&config(&["body.mode=free"])).unwrap();
    body.advance(&no_wrench(), H_NS).unwrap();
    let before = (body.odometry(), body.state());
    let bad = wrenches([f64::NAN, 0.0, 0.0], [0.0; 3], [0.0; 3], [0.0; 3]);
    let e = body.advance(&bad, H_NS).unwrap_err();
    assert_eq!(e.node, NODE_NAME);
    assert_eq!(e.state, "wrench_left.force_n.x");
    assert!((e.time_s - 0.5e-3).abs() < 1e-15);
    assert_eq!((body.odometry(), body.state()), before);
    let huge = wrenches([1e308, 0.0, 0.0], [0.0; 3], [1e308, 0.0, 0.0], [0.0; 3]);
    let e = body.advance(&huge, H_NS).unwrap_err();
    assert_eq!(e.node, "/body");
    assert!(
        e.state.starts_with("position_m") || e.state.starts_with("velocity_mps"),
        "{}",
        e.state
    );
    assert!(body.advance(&no_wrench(), -1).is_err());
    assert_eq!((body.odometry(), body.state()), before);
}

/// The flows-only advance of the exchange step's prediction (`Body::advance_flows`) against
/// the full advance. In `fixed` two bodies under the same (nonzero) wrenches must give the
/// same odometry, bit for bit, at every one of 400 steps, and the flows-only pass skips the
/// loads' work, which the full one accumulates: the last check fails if `advance_flows` ever
/// fell back to the full advance there. In `free` and `longitudinal` the prediction is Heun's
/// method and the full advance RK4: from the same state after 200 steps, their difference
/// over one step is Heun's local error C·h³ + O(h⁴), so halving h from 0.5 ms to 0.25 and
/// 0.125 ms must divide the largest velocity difference by about 8 (6-10), and it must not
/// vanish (it would with the full advance, the ratio would be 4 for a first-order step).
#[test]
fn flows_only_advance_gives_the_odometry_of_the_full_advance() {
    let bits = |b: &Body| {
        let o = b.odometry();
        let mut v = vec![o.stamp_ns as u64];
        v.extend(
            o.position_m
                .iter()
                .chain(&o.orientation_xyzw)
                .chain(&o.velocity_mps)
                .chain(&o.angular_velocity_radps)
                .map(|x| x.to_bits()),
        );
        v
    };
    let w = wrenches(
        [3.0, 1.0, 20.0],
        [0.05, -0.03, 0.02],
        [2.0, -1.0, 15.0],
        [0.01, 0.02, 0.03],
    );
    let cfg = config(&["body.mode=fixed"]);
    let mut full = Body::new(&cfg).unwrap();
    let mut flows = Body::new(&cfg).unwrap();
    for k in 0..400 {
        assert_eq!(bits(&full), bits(&flows), "fixed: step {k}");
        full.advance(&w, H_NS).unwrap();
        flows.advance_flows(&w, H_NS).unwrap();
    }
    assert_eq!(bits(&full), bits(&flows), "fixed: last step");
    let (w_full, w_flows) = (full.state().external_work_j, flows.state().external_work_j);
    assert!(w_full != 0.0 && w_flows == 0.0, "{w_full} {w_flows}");
    for mode in ["free", "longitudinal"] {
        let cfg = config(&[&format!("body.mode={mode}")]);
        let mut body = Body::new(&cfg).unwrap();
        for _ in 0..200 {
            body.advance(&w, H_NS).unwrap();
        }
        let diff = |h_ns: i64| {
            let (mut full, mut flows) = (body.clone(), body.clone());
            full.advance(&w, h_ns).unwrap();
            flows.advance_flows(&w, h_ns).unwrap();
            let (a, b) = (full.odometry(), flows.odometry());
            assert_eq!(a.stamp_ns, b.stamp_ns);
            let d = a
                .velocity_mps
                .iter()
                .zip(&b.velocity_mps)
                .chain(
                    a.angular_velocity_radps
                        .iter()
                        .zip(&b.angular_velocity_radps),
                )
                .map(|(x, y)| (x - y).abs());
            d.fold(0.0, f64::max)
        };
        let d = [500_000, 250_000, 125_000].map(diff);
        println!("{mode}: largest velocity difference {d:?}");
        assert!(d[2] > 0.0, "{mode}: {d:?}");
        for pair in d.windows(2) {
            let ratio = pair[0] / pair[1];
            assert!((6.0..10.0).contains(&ratio), "{mode}: {d:?}");
        }
    }
}
