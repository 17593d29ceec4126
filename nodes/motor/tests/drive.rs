//! The DC motor and crank (eq 1) in the three drive modes: exact solutions of the motor
//! equations, the energy balance of the drivetrain, and the speed loop.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::*;
use ornithopter_motor::{Drivetrain, Integrator};
use ornithopter_msgs::{HingeEffort, Side};
use std::f64::consts::TAU;

/// Locked rotor (crank inertia 1e9 kg·m²: over 2 ms the crank gains ω ≈ N·Kt·I·t/J ≈ 1e-12 rad/s,
/// so the back-EMF Kv·N·ω is ~1e-14 V). Then La·İ = V − ra·I from I(0) = 0 gives
/// I(t) = V/ra·(1 − e^{−t·ra/La}). The coupling step is h = 10·La/ra (667 µs ≫ the time
/// constant): the sub-stepping must still follow the exponential to 1e-9 relative at every step,
/// and after 30 time constants the current is the stall current V/ra.
#[test]
fn locked_rotor_current_is_exponential() {
    let cfg = config(&["drive.mode=voltage", "motor.crank_inertia_kgm2=1e9"]);
    let (r, l, v) = (
        cfg.motor.resistance_ohm,
        cfg.motor.inductance_h,
        cfg.drive.voltage_v,
    );
    let h_ns = (10.0 * l / r * 1e9).round() as i64;
    let mut d = Drivetrain::new(Side::Left, &cfg).unwrap();
    let zero = HingeEffort::default();
    for k in 1..=3 {
        d.advance(&zero, h_ns).unwrap();
        let t = (k * h_ns) as f64 * 1e-9;
        let exact = v / r * (1.0 - (-t * r / l).exp());
        let i = d.state().current_a;
        assert!(
            (i - exact).abs() < 1e-9 * exact,
            "step {k}: I = {i}, exact {exact}"
        );
    }
    let stall = v / r;
    assert!((d.state().current_a - stall).abs() < 1e-9 * stall);
}

/// No load (massless wings, so Jeff is constant; no hinge effort): the steady state of eq 1 has
/// İ = 0, λ̈ = 0: Kt·I = B·ωm and V = ra·I + Kv·ωm, so ωm = V / (Kv + ra·B/Kt) and
/// I = B·ωm/Kt. The mechanical time constant Jeff·ra/(N²·Kt·Kv) is 30 ms, so after 1 s the
/// transient is e^{−33}: the speed must match to 1e-9 relative.
#[test]
fn no_load_speed_matches_steady_state() {
    let cfg = config(&[
        "drive.mode=voltage",
        "wing.inner_mass_kg=0",
        "wing.outer_mass_kg=0",
    ]);
    let m = &cfg.motor;
    let v = cfg.drive.voltage_v;
    let mut d = Drivetrain::new(Side::Left, &cfg).unwrap();
    for _ in 0..2000 {
        d.advance(&HingeEffort::default(), H_NS).unwrap();
    }
    let s = d.state();
    let wm = v
        / (m.back_emf_v_per_radps
            + m.resistance_ohm * m.friction_nms_per_rad / m.torque_constant_nm_per_a);
    assert!(
        (s.motor_speed_radps - wm).abs() < 1e-9 * wm,
        "{} vs {wm}",
        s.motor_speed_radps
    );
    let i = m.friction_nms_per_rad * wm / m.torque_constant_nm_per_a;
    assert!((s.current_a - i).abs() < 1e-8 * i, "{} vs {i}", s.current_a);
    assert!((s.crank_rate_radps * m.gear_ratio - s.motor_speed_radps).abs() < 1e-12 * wm);
    assert_eq!(s.voltage_v, v);
}

/// Energy balance of eq 1 with the crank equation: for Kt = Kv,
/// d/dt(½La·I² + ½Jeff·λ̇²) = V·I − ra·I² − B·ωm² + Q·γ̇ exactly, so
/// in − resistive − friction − Δstored − flap work = 0 up to the integration error. A spin-up
/// from rest at 7.4 V against hinge dampers Q = −c·γ̇ (held over each step), with the full
/// inertia (varying Jeff: wing sections, and the couplers in the linkage mode), for 2 s: the
/// residual must be below 1e-7 of the energy in, in both kinematics modes (measured 8.5e-9
/// and 7.0e-9 with one exponential sub-step per 0.5 ms step; 1e-6 is what the drivetrain's
/// audit promises, and a scheme of second order instead of fourth would leave about 1e-5).
/// A voltage change mid-run (a new armature transient) is included.
#[test]
fn voltage_drive_energy_audit_closes() {
    for kin in ["harmonic", "linkage"] {
        let cfg = config(&["drive.mode=voltage", &format!("kinematics.mode={kin}")]);
        let mut d = Drivetrain::new(Side::Left, &cfg).unwrap();
        let mut states = run_damped(&mut d, [0.005, 0.002], 2000);
        d.set_voltage(9.0);
        states.extend(run_damped(&mut d, [0.005, 0.002], 2000));
        let (first, last) = (states[0], *states.last().unwrap());
        let e_in = last.energy_in_j - first.energy_in_j;
        let res = residual_j(&first, &last);
        println!(
            "{kin}: energy in {e_in:.6} J, residual {res:.3e} J ({:.3e})",
            res / e_in
        );
        assert!(e_in > 1.0);
        assert!(res.abs() < 1e-7 * e_in, "{kin}: residual {res} of {e_in}");
        // Every account is a positive flow of energy.
        assert!(last.resistive_loss_j > 0.0 && last.friction_loss_j > 0.0);
        assert!(last.flap_work_j > 0.0);
    }
}

/// `ideal` with the linkage: the accounts of the inverse model close to rounding against
/// dampers (the converted work ½λ̇²·ΔJeff + B·ωm²·h − Q·Δγ is exact at constant λ̇). With no
/// hinge effort, I(λ) and Jeff(λ) are 2π-periodic, so after exactly 6 cycles (1 s at 6 Hz,
/// λ = 12π from the integer clock) the stored energy is back to its start (to 1e-9 relative)
/// and the energy in is all loss: ∫V·I dt = ∫ra·I² dt + B·ωm²·t.
#[test]
fn ideal_drive_with_linkage_balances() {
    let cfg = config(&["kinematics.mode=linkage"]);
    let mut d = Drivetrain::new(Side::Left, &cfg).unwrap();
    let states = run_damped(&mut d, [0.005, 0.002], 2000);
    let (first, last) = (states[0], states[2000]);
    let e_in = last.energy_in_j - first.energy_in_j;
    assert!(residual_j(&first, &last).abs() < 1e-12 * e_in);

    let mut d = Drivetrain::new(Side::Left, &cfg).unwrap();
    let states = run_damped(&mut d, [0.0, 0.0], 2000);
    let (first, last) = (states[0], states[2000]);
    let e_in = last.energy_in_j - first.energy_in_j;
    let stored = last.stored_energy_j - first.stored_energy_j;
    assert!(stored.abs() < 1e-9 * first.stored_energy_j, "{stored}");
    let wm = last.motor_speed_radps;
    let friction = cfg.motor.friction_nms_per_rad * wm * wm * 1.0;
    assert!((last.friction_loss_j - friction).abs() < 1e-12 * friction);
    let resistive = last.resistive_loss_j - first.resistive_loss_j;
    assert!((e_in - resistive - friction).abs() < 1e-9 * e_in);
}

/// `ideal`: λ = 2πf·t from the integer clock (no drift: equal to the formula to rounding after
/// 2000 steps) and λ̇ = 2πf. With only the inner section massive (m2 = 0, no links) in the
/// harmonic mode, Jeff = J0 + I1·A1²·cos²λ, Jeff′ = −I1·A1²·sin 2λ, and the torque balance
/// with λ̈ = 0 under a held Q1 gives I = (½·Jeff′·ω² − Q1·A1·cos λ)/(N·Kt) + B·ωm/Kt,
/// İ = ω·(−I1·A1²·ω²·cos 2λ + Q1·A1·sin λ)/(N·Kt), V = ra·I + La·İ + Kv·ωm. The reported
/// voltage and V·I must match these closed forms (1e-9), and the energy accounts close (1e-12).
#[test]
fn ideal_drive_is_a_flow_source_with_the_inverse_model_power() {
    let cfg = config(&["wing.outer_mass_kg=0"]);
    let m = &cfg.motor;
    let w = TAU * cfg.kinematics.frequency_hz;
    let a1 = cfg.kinematics.amplitude_inner_deg.to_radians();
    let l1 = cfg.wing.inner_length_m;
    let i1 = cfg.wing.inner_mass_kg * l1 * l1 / 3.0;
    let nk = m.gear_ratio * m.torque_constant_nm_per_a;
    let wm = m.gear_ratio * w;
    let q1 = -0.01;
    let mut d = Drivetrain::new(Side::Left, &cfg).unwrap();
    let first = d.state();
    for k in 1..=2000i64 {
        d.advance(
            &HingeEffort {
                stamp_ns: 0,
                q_nm: [q1, 0.0],
            },
            H_NS,
        )
        .unwrap();
        let s = d.state();
        let lam = w * (k * H_NS) as f64 * 1e-9;
        assert!((s.crank_angle_rad - lam).abs() <= 4.0 * f64::EPSILON * lam);
        assert_eq!(s.crank_rate_radps, w);
        if k % 97 == 0 {
            let djp = -i1 * a1 * a1 * (2.0 * lam).sin();
            let i = (0.5 * djp * w * w - q1 * a1 * lam.cos()) / nk
                + m.friction_nms_per_rad * wm / m.torque_constant_nm_per_a;
            let di = w * (-i1 * a1 * a1 * w * w * (2.0 * lam).cos() + q1 * a1 * lam.sin()) / nk;
            let v = m.resistance_ohm * i + m.inductance_h * di + m.back_emf_v_per_radps * wm;
            assert!((s.current_a - i).abs() < 1e-9 * i.abs().max(1.0), "{k}");
            assert!(
                (s.voltage_v - v).abs() < 1e-9 * v.abs(),
                "{k}: {} vs {v}",
                s.voltage_v
            );
            assert!((s.electrical_power_w - v * i).abs() < 1e-8 * (v * i).abs());
        }
    }
    let last = d.state();
    let e_in = last.energy_in_j - first.energy_in_j;
    assert!(e_in > 0.0);
    assert!(residual_j(&first, &last).abs() < 1e-12 * e_in);
}

/// `speed`: the PI loop brings the crank from rest to 2πf (λ_ref = 2πf·t) against hinge
/// dampers. The initial error (Kp·2πf ≈ 19 V) saturates the loop at the 11.1 V supply; with
/// anti-windup it settles without a large overshoot. Checked: |V| never exceeds the supply,
/// the limit is reached at start, the crank rate peaks below 1.1·2πf, the mean crank rate over
/// the last cycle of a 2 s run is within 1 % of 2πf, and the energy audit closes to 1e-9.
#[test]
fn speed_drive_settles_to_frequency_within_supply() {
    let cfg = config(&["drive.mode=speed"]);
    let lim = cfg.drive.supply_limit_v;
    let f = cfg.kinematics.frequency_hz;
    let mut d = Drivetrain::new(Side::Left, &cfg).unwrap();
    let states = run_damped(&mut d, [0.005, 0.002], 4000);
    let vmax = states.iter().map(|s| s.voltage_v.abs()).fold(0.0, f64::max);
    let rmax = states
        .iter()
        .map(|s| s.crank_rate_radps)
        .fold(0.0, f64::max);
    println!("max crank rate {rmax:.4} rad/s");
    // Anti-windup: the peak stays within 10 % of the set point (6.5 % here, including the
    // ripple of Jeff(λ); without it the wound-up integral overshoots by 18 %).
    assert!(rmax < 1.1 * TAU * f, "{rmax}");
    assert!(vmax <= lim, "{vmax}");
    assert!(states.iter().any(|s| s.voltage_v == lim));
    let per_cycle = (1.0 / f / (H_NS as f64 * 1e-9)).round() as usize;
    let n = states.len();
    let (a, b) = (states[n - 1 - per_cycle], states[n - 1]);
    let mean_rate =
        (b.crank_angle_rad - a.crank_angle_rad) / (per_cycle as f64 * H_NS as f64 * 1e-9);
    println!("mean crank rate {mean_rate:.5} rad/s vs {:.5}", TAU * f);
    assert!((mean_rate / (TAU * f) - 1.0).abs() < 0.01);
    let e_in = b.energy_in_j - states[0].energy_in_j;
    assert!(residual_j(&states[0], &b).abs() < 1e-9 * e_in);
}

/// A non-finite hinge effort is a numerical error naming the node and the input.
#[test]
fn non_finite_effort_names_node_and_state() {
    let cfg = config(&["drive.mode=voltage"]);
    let mut d = Drivetrain::new(Side::Right, &cfg).unwrap();
    let e = d
        .advance(
            &HingeEffort {
                stamp_ns: 0,
                q_nm: [0.0, f64::NAN],
            },
            H_NS,
        )
        .unwrap_err();
    assert_eq!(e.node, "/right/motor");
    assert_eq!(e.state, "hinge_effort.q2_nm");
}

/// The `voltage` drive's fixed-step exponential scheme (Krogstad's ETD-RK4, one sub-step per
/// 0.5 ms step, module `etd`) against the adaptive Dormand–Prince 5(4) reference (rtol
/// 1e-10), for both kinematics, from rest against the hinge dampers, 1 s. Both solve the same
/// equations; the fixed scheme's global error is O(h⁴) in the smooth crank dynamics (λ̇
/// ripple at 2f–4f, the 30 ms mechanical time constant; λ̇·h ≤ 0.025 rad per sub-step) and
/// independent of the stiff a·h = 7.6 (the decay is exact). Means over the last 0.5 s
/// (3 cycles) of the crank rate, the current, the electrical power and the flap power must
/// agree to 1e-7 relative (measured: ≤ 2.7e-8, the current's; the target of the scheme is
/// 1e-6), and its energy audit must close to 1e-7 of the energy in (measured: 1.4e-8). Both
/// follow the h⁴ law: with four sub-steps of 0.125 ms the same means agreed to ≤ 3.9e-9 and
/// the audit closed to 1.6e-10 (6.5e-11 with five, 4.6e-10 with three), 4⁴ = 256 times
/// less than one sub-step's audit predicts, 90 measured; a second-order scheme would miss
/// both bounds by orders of magnitude.
#[test]
fn fixed_step_scheme_matches_the_adaptive_reference() {
    for kin in ["harmonic", "linkage"] {
        let cfg = config(&["drive.mode=voltage", &format!("kinematics.mode={kin}")]);
        let runs = [Integrator::Default, Integrator::Adaptive].map(|integrator| {
            let mut d = Drivetrain::new(Side::Left, &cfg).unwrap();
            d.set_integrator(integrator);
            run_damped(&mut d, [0.005, 0.002], 2000)
        });
        let means = runs.each_ref().map(|states| {
            let (a, b) = (&states[1000], &states[2000]);
            let t = 1000.0 * H_NS as f64 * 1e-9;
            let tail = &states[1000..];
            let n = tail.len() as f64;
            [
                (b.crank_angle_rad - a.crank_angle_rad) / t,
                tail.iter().map(|s| s.current_a).sum::<f64>() / n,
                (b.energy_in_j - a.energy_in_j) / t,
                (b.flap_work_j - a.flap_work_j) / t,
            ]
        });
        for (k, (fixed, reference)) in means[0].iter().zip(&means[1]).enumerate() {
            let rel = (fixed - reference).abs() / reference.abs();
            println!("{kin} mean {k}: {fixed:.9e} vs {reference:.9e} ({rel:.1e})");
            assert!(rel < 1e-7, "{kin} mean {k}: {rel}");
        }
        let (first, last) = (&runs[0][0], &runs[0][2000]);
        let e_in = last.energy_in_j - first.energy_in_j;
        let res = residual_j(first, last);
        println!("{kin}: fixed-step audit {:.2e}", res / e_in);
        assert!(res.abs() < 1e-7 * e_in, "{kin}: {res} of {e_in}");
    }
}

/// The flows-only advance of the exchange step's prediction (`Drivetrain::advance_flows`)
/// against the full advance, in every drive mode on both mechanisms: two drivetrains under
/// the same damper load (computed from each one's own flow, so equal flows give equal
/// efforts), 400 steps of 0.5 ms. In `ideal` and `speed` the flows are the full advance's, bit
/// for bit, at every step; in `ideal` the flows-only pass skips the energy accounts, which the
/// full one moves (the last check fails if `advance_flows` ever fell back to the full
/// advance there). In `voltage` they are bit for bit only over the start-up steps (the
/// adaptive integrator, the same in both); from then on the prediction is the second-order
/// exponential scheme, checked by [`voltage_prediction_is_second_order`].
#[test]
fn flows_only_advance_gives_the_flows_of_the_full_advance() {
    let bits = |d: &Drivetrain| {
        let f = d.flow();
        let mut v = vec![
            f.stamp_ns as u64,
            f.lambda_rad.to_bits(),
            f.dlambda_radps.to_bits(),
        ];
        v.extend(
            f.gamma_rad
                .iter()
                .chain(&f.dgamma_radps)
                .map(|x| x.to_bits()),
        );
        v
    };
    for (mode, mechanism, cfg) in every_drive_and_mechanism() {
        let mut full = Drivetrain::new(Side::Left, &cfg).unwrap();
        let mut flows = Drivetrain::new(Side::Left, &cfg).unwrap();
        let mut equal_steps = 0;
        for k in 0..400 {
            if bits(&full) != bits(&flows) {
                assert_eq!(mode, "voltage", "{mechanism}: step {k}");
                break;
            }
            equal_steps += 1;
            full.advance(&damper(&full, [0.005, 0.002]), H_NS).unwrap();
            let q = damper(&flows, [0.005, 0.002]);
            flows.advance_flows(&q, H_NS).unwrap();
        }
        if mode == "voltage" {
            // The adaptive start-up covers 30 armature time constants La/ra (2 ms): the
            // states of steps 0-4 are equal, the fifth advance is the first prediction.
            assert_eq!(equal_steps, 5, "{mechanism}");
            continue;
        }
        assert_eq!(bits(&full), bits(&flows), "{mode}, {mechanism}: last step");
        let (e_full, e_flows) = (full.state().energy_in_j, flows.state().energy_in_j);
        if mode == "ideal" {
            assert!(e_full != 0.0 && e_flows == 0.0, "{e_full} {e_flows}");
        } else {
            assert_eq!(e_full.to_bits(), e_flows.to_bits(), "{mode}, {mechanism}");
        }
    }
}

/// The `voltage` drive's prediction (ETD2RK, `Exponential::predict`) against its full
/// advance (Krogstad's fourth-order scheme) over one step from the same state, 0.2 s into a
/// damped run on both mechanisms. Both are exact on the armature's linear decay; the
/// predictor's local error in the smooth forcing is C·h³ and the full one's O(h⁵), so their
/// difference in the crank rate is C·h³ + O(h⁴): halving h from 0.5 ms to 0.25 and 0.125 ms
/// must divide it by about 8 (6-10 allowed), and it must not vanish. It fails if the
/// prediction were the full advance (0), first order (ratio 4) or third (16).
#[test]
fn voltage_prediction_is_second_order() {
    for mechanism in ["harmonic", "linkage"] {
        let cfg = config(&[
            "drive.mode=voltage",
            &format!("kinematics.mode={mechanism}"),
        ]);
        let mut d = Drivetrain::new(Side::Left, &cfg).unwrap();
        for _ in 0..400 {
            d.advance(&damper(&d, [0.005, 0.002]), H_NS).unwrap();
        }
        let q = damper(&d, [0.005, 0.002]);
        let diff = |h_ns: i64| {
            let (mut full, mut flows) = (d.clone(), d.clone());
            full.advance(&q, h_ns).unwrap();
            flows.advance_flows(&q, h_ns).unwrap();
            (full.flow().dlambda_radps - flows.flow().dlambda_radps).abs()
        };
        let d = [500_000, 250_000, 125_000].map(diff);
        println!("{mechanism}: |Δλ̇| {d:?}");
        assert!(d[2] > 0.0, "{mechanism}: {d:?}");
        for pair in d.windows(2) {
            let ratio = pair[0] / pair[1];
            assert!((6.0..10.0).contains(&ratio), "{mechanism}: {d:?}");
        }
    }
}

/// `for_side` (the engine builds the right drivetrain from the left one instead of
/// synthesising the linkage again) against `Drivetrain::new` for the right side, in every
/// drive mode on both mechanisms: the same node name, the same table, and the same flow and
/// report bits over 200 damped steps. It fails if any part of the construction depended on
/// the side.
#[test]
fn the_other_side_built_from_one_drivetrain_is_the_one_built_afresh() {
    let bits = |d: &Drivetrain| {
        let (f, s) = (d.flow(), d.state());
        let mut v: Vec<u64> = f
            .gamma_rad
            .iter()
            .chain(&f.dgamma_radps)
            .map(|x| x.to_bits())
            .collect();
        v.extend([s.current_a, s.voltage_v, s.energy_in_j, s.crank_rate_radps].map(f64::to_bits));
        v
    };
    for (mode, mechanism, cfg) in every_drive_and_mechanism() {
        let mut fresh = Drivetrain::new(Side::Right, &cfg).unwrap();
        let mut mirrored = Drivetrain::new(Side::Left, &cfg)
            .unwrap()
            .for_side(Side::Right);
        assert_eq!(fresh.node_name(), mirrored.node_name());
        assert!(
            fresh.table() == mirrored.table(),
            "{mode}, {mechanism}: tables differ"
        );
        for k in 0..200 {
            assert_eq!(
                bits(&fresh),
                bits(&mirrored),
                "{mode}, {mechanism}: step {k}"
            );
            fresh
                .advance(&damper(&fresh, [0.005, 0.002]), H_NS)
                .unwrap();
            mirrored
                .advance(&damper(&mirrored, [0.005, 0.002]), H_NS)
                .unwrap();
        }
        assert_eq!(
            fresh.save_state(),
            mirrored.save_state(),
            "{mode}, {mechanism}"
        );
    }
}
