//! The vectorised strip loop (`lanes`) against the scalar reference path (`aero::evaluate`).
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::Lcg;
use ornithopter_config::Config;
use ornithopter_msgs::{JointFlow, Odometry, Side, STRIPS};
use ornithopter_wing::aero::{self, LoadTotals, Separation, StripLoads, Weights};
use ornithopter_wing::lanes::{self, StripKernel, StripLanes};
use ornithopter_wing::trig::wrap_full_turn;
use ornithopter_wing::Wing;

/// A random state: joint angles over ±1.2 rad and rates to ±40 rad/s, body velocities from
/// hover to 12 m/s in any direction and rotations to ±6 rad/s, twists to ±1.5 rad. Every
/// tenth state is extreme: the body at rest and still wings (U = W = 0 at every strip, the
/// special case of atan2), or twists of several turns (α far outside (−π/2, π/2]).
fn random_state(rng: &mut Lcg, k: usize) -> (JointFlow, Odometry, [f64; STRIPS]) {
    let mut joint = JointFlow {
        stamp_ns: 0,
        gamma_rad: [rng.uniform(-1.2, 1.2), rng.uniform(-1.2, 1.2)],
        dgamma_radps: [rng.uniform(-40.0, 40.0), rng.uniform(-40.0, 40.0)],
        lambda_rad: 0.0,
        dlambda_radps: 0.0,
    };
    let mut odom = Odometry {
        orientation_xyzw: [0.0, 0.0, 0.0, 1.0],
        velocity_mps: [
            rng.uniform(-4.0, 12.0),
            rng.uniform(-4.0, 4.0),
            rng.uniform(-6.0, 6.0),
        ],
        angular_velocity_radps: [
            rng.uniform(-6.0, 6.0),
            rng.uniform(-6.0, 6.0),
            rng.uniform(-6.0, 6.0),
        ],
        ..Odometry::default()
    };
    let mut twist = [0.0; STRIPS];
    for t in twist.iter_mut() {
        *t = rng.uniform(-1.5, 1.5);
    }
    match k % 10 {
        3 => {
            joint.dgamma_radps = [0.0; 2];
            odom.velocity_mps = [0.0; 3];
            odom.angular_velocity_radps = [0.0; 3];
        }
        7 => {
            for t in twist.iter_mut() {
                *t *= 8.0;
            }
        }
        _ => {}
    }
    (joint, odom, twist)
}

fn bits(t: &LoadTotals) -> Vec<u64> {
    let mut v: Vec<f64> = Vec::new();
    v.extend(t.force_n.iter());
    v.extend(t.torque_nm.iter());
    v.extend(t.hinge_nm.iter());
    v.extend(t.modal_force_nm.iter());
    v.into_iter().map(f64::to_bits).collect()
}

/// Same bits. Each lane of the vectorised loop performs the scalar path's IEEE-754
/// operations in the same order (no fused multiply-add, the stall branches replaced by
/// selects between values both paths compute alike), lanes that leave the fast path are
/// recomputed by the scalar code, and the sums are formed in strip order: so the totals and
/// the reported α must agree bit for bit, not to a tolerance. 4000 random states per wing
/// and setting: both sides, the stall jumps and a 4° transition, α0 = 0 and 5°, on the
/// instruction set the CPU offers and on the baseline one.
#[test]
fn lanes_give_the_scalar_bits() {
    let mut rng = Lcg(11);
    for blend in [0.0, 4.0] {
        for incidence in [0.0, 5.0] {
            let mut cfg = Config::default();
            cfg.aero.stall_blend_deg = blend;
            cfg.flight.incidence_deg = incidence;
            for side in Side::BOTH {
                let wing = Wing::new(side, &cfg).expect("wing");
                let table = wing.strip_table();
                let model = wing.aero_model();
                for strip_lanes in [StripLanes::new(table), StripLanes::baseline(table)] {
                    for k in 0..4000 {
                        let (joint, odom, twist) = random_state(&mut rng, k);
                        let mut loads = StripLoads::default();
                        let want = aero::evaluate(table, model, &joint, &odom, &twist, &mut loads);
                        let mut alpha = [0.0; STRIPS];
                        let got = lanes::evaluate(
                            &strip_lanes,
                            table,
                            model,
                            &joint,
                            &odom,
                            &twist,
                            &mut alpha,
                        );
                        assert_eq!(
                            bits(&got),
                            bits(&want),
                            "{} {side:?} blend {blend} state {k}: {got:?} vs {want:?}",
                            strip_lanes.isa()
                        );
                        assert_eq!(
                            alpha.map(f64::to_bits),
                            loads.alpha_rad.map(f64::to_bits),
                            "{} α, state {k}",
                            strip_lanes.isa()
                        );
                    }
                }
            }
        }
    }
}

/// Whole runs agree bit for bit: two wings, one on each kernel, stepped through 2000 steps
/// of the nominal flapping (respond, then advance with the modal forcing), report the same
/// outputs at every step, so the torsion state they integrate is the same too.
#[test]
fn wing_runs_agree_bit_for_bit_across_kernels() {
    let mut cfg = Config::default();
    cfg.wing.torsion = ornithopter_config::TorsionMode::Modal;
    both_kernels(&cfg, |_, _, _| {});
}

/// Two wings of `cfg`, one on each kernel, through 2000 steps of the nominal flapping: the
/// outputs must agree at every step; `check` sees both wings after each step's `advance`.
/// Returns the lanes wing.
fn both_kernels(cfg: &Config, check: impl Fn(u64, &Wing, &Wing)) -> Wing {
    let mut a = Wing::new(Side::Left, cfg).expect("wing");
    let mut b = a.clone();
    a.set_strip_kernel(StripKernel::Lanes);
    b.set_strip_kernel(StripKernel::Scalar);
    let h = cfg.step_ns();
    for k in 0..2000 {
        let joint = common::harmonic_flow(cfg, k * h);
        let odom = common::fixed_odometry(cfg.flight.speed_mps, k * h);
        let (oa, ob) = (a.respond(&joint, &odom), b.respond(&joint, &odom));
        assert_eq!(format!("{oa:?}"), format!("{ob:?}"), "step {k}");
        a.advance(h).expect("finite");
        b.advance(h).expect("finite");
        check(k as u64, &a, &b);
    }
    a
}

/// An α one step earlier for every strip of state `k` whose α is `alpha_rad`: α minus a
/// random change of up to ±0.3 rad (every tenth state a change beyond a quarter turn, 1.6-3
/// rad), wrapped to (−π, π] as the wing's history keeps it; and the changes.
fn earlier_alpha(
    rng: &mut Lcg,
    k: usize,
    alpha_rad: &[f64; STRIPS],
) -> ([f64; STRIPS], [f64; STRIPS]) {
    let change = alpha_rad.map(|_| match k % 10 {
        5 => rng.uniform(1.6, 3.0),
        _ => rng.uniform(-0.3, 0.3),
    });
    let mut prev = [0.0; STRIPS];
    for ((p, a), c) in prev.iter_mut().zip(alpha_rad).zip(&change) {
        *p = wrap_full_turn(a - c);
    }
    (prev, change)
}

/// The lagged separation on the lanes gives the scalar bits too: the same interpolation of
/// the two branches at each strip's attached fraction, and the same x0 and |w| handed to the
/// wing's `advance`. 2000 random states per setting (jumps and a 4° transition), with random
/// attached fractions in [0, 1], on both instruction sets, every other state with an α one
/// step earlier (each strip's own minus a change of up to ±0.3 rad, every tenth a change
/// beyond a quarter turn, wrapped to (−π, π]: the stalled lift is then averaged where α
/// passes 0, more than 100 strips here); then two lagged wings, one per kernel, through 2000
/// steps of the nominal flapping, whose outputs and separation states must agree at every
/// step.
#[test]
fn lagged_separation_gives_the_scalar_bits() {
    let mut rng = Lcg(23);
    let mut across_zero = 0;
    for blend in [0.0, 4.0] {
        let mut cfg = Config::default();
        cfg.aero.stall_blend_deg = blend;
        cfg.aero.separation_lag_chords = 1.5;
        let wing = Wing::new(Side::Right, &cfg).expect("wing");
        let (table, model) = (wing.strip_table(), wing.aero_model());
        for strip_lanes in [StripLanes::new(table), StripLanes::baseline(table)] {
            for k in 0..2000 {
                let (joint, odom, twist) = random_state(&mut rng, k);
                let mut sep = Separation::default();
                for x in sep.attached.iter_mut() {
                    *x = rng.uniform(0.0, 1.0);
                }
                if k % 2 == 1 {
                    let mut loads = StripLoads::default();
                    aero::evaluate(table, model, &joint, &odom, &twist, &mut loads);
                    let (prev, change) = earlier_alpha(&mut rng, k, &loads.alpha_rad);
                    across_zero += (loads.alpha_rad.iter().zip(change.iter()))
                        .filter(|(a, c)| a.abs() < 0.5 * c.abs())
                        .count();
                    sep.prev_alpha_rad = Some(prev);
                }
                let mut sep_scalar = sep;
                let (mut a1, mut a2) = ([0.0; STRIPS], [0.0; STRIPS]);
                let flows = (&joint, &odom);
                let lagged = Weights::Lagged(&mut sep_scalar);
                let want =
                    aero::evaluate_totals_weighted(table, model, flows, &twist, lagged, &mut a1);
                let lagged = Weights::Lagged(&mut sep);
                let got = lanes::evaluate_weighted(
                    &strip_lanes,
                    table,
                    model,
                    flows,
                    &twist,
                    lagged,
                    &mut a2,
                );
                let tag = format!("{} blend {blend} state {k}", strip_lanes.isa());
                assert_eq!(bits(&got), bits(&want), "{tag}");
                assert_eq!(a1.map(f64::to_bits), a2.map(f64::to_bits), "{tag}");
                assert_eq!(format!("{sep:?}"), format!("{sep_scalar:?}"), "{tag}");
            }
        }
        let a = both_kernels(&cfg, |k, a, b| {
            assert_eq!(a.separation(), b.separation(), "step {k}");
        });
        let x = a.separation().expect("lagged").state.attached;
        assert!(x.iter().any(|&v| v > 0.0 && v < 1.0), "{x:?}");
    }
    assert!(
        across_zero > 100,
        "only {across_zero} strips whose α passes 0"
    );
}

/// The step mean of the stall jump (`aero.stall_sampling: step_mean`) on the lanes gives the
/// scalar bits: the same weight θ from each strip's α and its α one step earlier, the same
/// interpolation of the branches where 0 < θ < 1, the branch itself elsewhere. 2000 random
/// states per instruction set, with the earlier α each strip's own minus a random change of
/// up to ±0.3 rad (every tenth state a change beyond a quarter turn), wrapped to (−π, π] as
/// the wing's history keeps it: where it or the change lies beyond ±π/2 (near ±90° a change
/// of 0.3 rad crosses it; more than 100 such earlier α here) the lanes hand the strip to the
/// scalar code, which wraps both with the plate's period π (the difference is the same angle
/// either way, but its wrapped form is rounded differently). Then two wings, one per kernel,
/// through 2000 steps of the nominal flapping, whose outputs and α histories must agree at
/// every step, and which must have loaded some strip with a partial weight.
#[test]
fn step_mean_gives_the_scalar_bits() {
    use ornithopter_config::StallSampling;
    use std::f64::consts::FRAC_PI_2;
    let mut rng = Lcg(37);
    let mut beyond = 0;
    let mut cfg = Config::default();
    cfg.aero.stall_sampling = StallSampling::StepMean;
    let wing = Wing::new(Side::Left, &cfg).expect("wing");
    let (table, model) = (wing.strip_table(), wing.aero_model());
    let mut partial = 0;
    for strip_lanes in [StripLanes::new(table), StripLanes::baseline(table)] {
        for k in 0..2000 {
            let (joint, odom, twist) = random_state(&mut rng, k);
            let mut loads = StripLoads::default();
            aero::evaluate(table, model, &joint, &odom, &twist, &mut loads);
            let (prev, _) = earlier_alpha(&mut rng, k, &loads.alpha_rad);
            beyond += prev.iter().filter(|p| p.abs() > FRAC_PI_2).count();
            let (mut a1, mut a2) = ([0.0; STRIPS], [0.0; STRIPS]);
            let flows = (&joint, &odom);
            let mean = Weights::StepMean(&prev);
            let want = aero::evaluate_totals_weighted(table, model, flows, &twist, mean, &mut a1);
            let mean = Weights::StepMean(&prev);
            let got =
                lanes::evaluate_weighted(&strip_lanes, table, model, flows, &twist, mean, &mut a2);
            let tag = format!("{} state {k}", strip_lanes.isa());
            assert_eq!(bits(&got), bits(&want), "{tag}: {got:?} vs {want:?}");
            assert_eq!(a1.map(f64::to_bits), a2.map(f64::to_bits), "{tag}");
            let curves = &model.curves;
            partial += a1
                .iter()
                .zip(prev.iter())
                .filter(|(a, p)| {
                    let theta = curves.coefficients_step_mean(**a, **p).2;
                    theta > 0.0 && theta < 1.0
                })
                .count();
        }
    }
    assert!(partial > 100, "only {partial} strips with a partial weight");
    assert!(beyond > 100, "only {beyond} earlier α beyond ±π/2");
    let a = both_kernels(&cfg, |k, a, b| {
        assert_eq!(a.step_mean(), b.step_mean(), "step {k}");
    });
    assert!(a.step_mean().and_then(|m| m.prev_rad).is_some());
}
