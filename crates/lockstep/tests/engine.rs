//! Whole-model tests of the embedded lock-step engine.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ornithopter_aggregator::{record, Aggregator};
use ornithopter_config::{Config, Overrides};
use ornithopter_lockstep::{run_embedded, Control, Engine};
use ornithopter_msgs::{Side, StepFrame};

fn config(items: &[&str]) -> Config {
    Config::from_overrides(&Overrides::parse_all(items).expect("overrides")).expect("config")
}

fn csv_of(cfg: &Config) -> String {
    let mut out = record::header();
    out.push('\n');
    run_embedded(cfg, &mut |f| {
        record::write_row(&mut out, f);
        Control::Continue
    })
    .expect("run");
    out
}

fn frames_of(cfg: &Config) -> Vec<StepFrame> {
    let mut frames = Vec::new();
    run_embedded(cfg, &mut |f| {
        frames.push(*f);
        Control::Continue
    })
    .expect("run");
    frames
}

/// Determinism: the engine reads no clock and no global state, so two runs of the full model
/// (voltage drive, linkage, modal torsion, free body) give the same CSV byte for byte, and
/// the same frames bit for bit (the CSV's floats round-trip exactly).
#[test]
fn two_runs_are_bit_identical() {
    let cfg = config(&[
        "drive.mode=voltage",
        "kinematics.mode=linkage",
        "body.mode=free",
        "sim.duration_s=0.4",
    ]);
    let a = csv_of(&cfg);
    let b = csv_of(&cfg);
    assert!(a.lines().count() > 100);
    assert!(a == b, "two runs differ");
    let fa = frames_of(&cfg);
    let fb = frames_of(&cfg);
    assert_eq!(fa.len(), fb.len());
    for (x, y) in fa.iter().zip(&fb) {
        // PartialEq on f64 would accept -0.0 == 0.0; compare the serialised bits.
        assert_eq!(format!("{x:?}"), format!("{y:?}"));
    }
}

/// Frames carry t_k = k·h exactly as integers: no floating-point drift of the clock.
#[test]
fn stamps_are_integer_multiples_of_the_step() {
    let cfg = config(&["sim.duration_s=0.05", "sim.step_s=0.0003"]);
    let frames = frames_of(&cfg);
    for (k, f) in frames.iter().enumerate() {
        assert_eq!(f.stamp_ns, k as i64 * 300_000);
        assert_eq!(f.joints[0].stamp_ns, f.stamp_ns);
        assert_eq!(f.wings[1].wrench.stamp_ns, f.stamp_ns);
        assert_eq!(f.odometry.stamp_ns, f.stamp_ns);
    }
    assert_eq!(
        frames.last().map(|f| f.stamp_ns),
        Some(50_000_000 - 50_000_000 % 300_000)
    );
}

/// Nominal case (Table 2, ideal drive, fixed body, α0 = 0): the flapping is symmetric
/// between up- and downstroke except for the outer-section phase, so the mean vertical force
/// is near zero compared to its cycle amplitude; the propulsive force peaks on both strokes,
/// so its dominant harmonic is 2f (paper section 4.2).
#[test]
fn nominal_mean_fz_small_and_fx_at_twice_the_flapping_frequency() {
    let cfg = config(&["sim.duration_s=1.0"]);
    let frames = frames_of(&cfg);
    let mut agg = Aggregator::new(&cfg);
    for f in &frames {
        agg.ingest(f);
    }
    let last = *agg.last_cycle().expect("a cycle");
    let rows: Vec<[f64; 40]> = frames
        .iter()
        .map(record::row_values)
        .filter(|r| r[0] >= last.t_start_s && r[0] < last.t_end_s)
        .collect();
    let fx: Vec<f64> = rows.iter().map(|r| r[7]).collect();
    let fz: Vec<f64> = rows.iter().map(|r| r[8]).collect();
    let fz_amp = fz.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(
        last.mean_fz_n.abs() < 0.05 * fz_amp,
        "mean Fz {} vs amplitude {fz_amp}",
        last.mean_fz_n
    );
    // DFT over the cycle (samples uniform in time, the cycle holds ≈ an integer period).
    let n = fx.len() as f64;
    let harmonic = |m: f64| {
        let (mut re, mut im) = (0.0, 0.0);
        for (j, v) in fx.iter().enumerate() {
            let ph = 2.0 * std::f64::consts::PI * m * j as f64 / n;
            re += v * ph.cos();
            im += v * ph.sin();
        }
        (re * re + im * im).sqrt()
    };
    let amps: Vec<f64> = (1..=6).map(|m| harmonic(m as f64)).collect();
    let (best, _) = amps.iter().enumerate().fold(
        (0, 0.0),
        |acc, (i, &a)| if a > acc.1 { (i, a) } else { acc },
    );
    assert_eq!(best + 1, 2, "harmonic amplitudes of Fx: {amps:?}");
    assert!(last.mean_fx_n.is_finite());
}

/// Energy audit over a voltage-driven run: each motor node integrates electrical energy in,
/// ra·I² and B·ωm² losses, stored ½La·I² + ½Jeff·λ̇² and the work against the hinge efforts;
/// the balance in = losses + Δstored + flap work holds to the integrator's accuracy, far
/// below the 1e-6 of the input energy that docs/model.md "Performance" asks.
#[test]
fn energy_audit_closes_over_a_voltage_driven_run() {
    for kin in ["harmonic", "linkage"] {
        let cfg = config(&[
            "drive.mode=voltage",
            &format!("kinematics.mode={kin}"),
            "sim.duration_s=1.0",
        ]);
        let mut agg = Aggregator::new(&cfg);
        run_embedded(&cfg, &mut |f| {
            agg.ingest(f);
            Control::Continue
        })
        .expect("run");
        let audit = agg.audit();
        assert!(
            audit.energy_in_j() > 0.1,
            "{kin}: {} J",
            audit.energy_in_j()
        );
        assert!(
            audit.residual() < 1e-6,
            "{kin}: residual {}",
            audit.residual()
        );
    }
}

/// A voltage command enters at the next exchange boundary and is logged with its step; a
/// rejected one changes nothing.
#[test]
fn voltage_commands_apply_at_the_next_boundary() {
    let cfg = config(&[
        "drive.mode=voltage",
        "sim.duration_s=0.01",
        "sim.step_s=0.000125",
        "sim.exchange_step_s=0.0005",
    ]);
    let m = cfg.sim.steps_per_exchange();
    assert_eq!(m, 4);
    let mut engine = Engine::new(&cfg).expect("engine");
    let mut frames = Vec::new();
    engine.exchange(&mut frames).expect("exchange");
    assert_eq!(frames.len() as u64, m);
    engine.command_voltage(Side::Left, 5.0).expect("accepted");
    assert!(engine.command_voltage(Side::Right, f64::NAN).is_err());
    assert!(engine.command_voltage(Side::Right, 99.0).is_err());
    engine.exchange(&mut frames).expect("exchange");
    assert_eq!(engine.applied_commands(), &[(m, Side::Left, 5.0)]);
    assert_eq!(frames[0].stamp_ns, m as i64 * cfg.step_ns());
    for f in &frames {
        assert_eq!(f.voltage_v[0], 5.0);
        assert_eq!(f.voltage_v[1], cfg.drive.voltage_v);
    }
}

/// Coordinated checkpoint of the whole suite: run N exchange steps, save every node's state
/// (engine and aggregator), run M more, restore both into freshly built ones, run the same M
/// again. The M exchange steps' frames, CSV rows and closed cycles are identical (CSV byte
/// for byte; the frames' floats round-trip exactly through it). A voltage command applied
/// after the save is replayed at the same step. The full model (voltage drive, linkage,
/// modal torsion, free body, second-order extrapolation, `correct`) is used, so every
/// integrator memory and the effort history feed the continuation; a field missing from
/// any state would change it.
#[test]
fn save_run_restore_rerun_is_bit_identical() {
    let cfg = config(&[
        "drive.mode=voltage",
        "kinematics.mode=linkage",
        "body.mode=free",
        "sim.coupling_order=2",
        "sim.duration_s=1.0",
    ]);
    let mut engine = Engine::new(&cfg).unwrap();
    let mut agg = Aggregator::new(&cfg);
    let mut frames = Vec::new();
    for _ in 0..150 {
        engine.exchange(&mut frames).unwrap();
        frames.iter().for_each(|f| {
            agg.ingest(f);
        });
    }
    let (saved, saved_agg) = (engine.save_state(), agg.save_state());
    let cycles_before = agg.cycles().len();
    let run = |engine: &mut Engine, agg: &mut Aggregator| {
        let mut out = String::new();
        let mut closed = Vec::new();
        let mut frames = Vec::new();
        for n in 0..300 {
            if n == 7 {
                engine.command_voltage(Side::Right, 5.25).unwrap();
            }
            engine.exchange(&mut frames).unwrap();
            for f in &frames {
                record::write_row(&mut out, f);
                closed.extend(agg.ingest(f).map(|c| format!("{c:?}")));
            }
        }
        (out, closed, format!("{:?}", agg.power_flow()))
    };
    let first = run(&mut engine, &mut agg);
    assert!(first.1.len() >= 2, "the continuation closes cycles");
    let mut engine2 = Engine::new(&cfg).unwrap();
    let mut agg2 = Aggregator::new(&cfg);
    engine2.restore_state(&saved).unwrap();
    agg2.restore_state(&saved_agg);
    assert_eq!(engine2.save_state(), saved);
    let second = run(&mut engine2, &mut agg2);
    assert!(first == second, "the restored run differs");
    assert_eq!(engine2.applied_commands(), engine.applied_commands());
    // The surviving aggregator rolled back keeps the cycles closed before the state.
    agg.restore_state(&saved_agg);
    assert_eq!(agg.cycles().len(), cycles_before);
}

/// A streaming aggregator (the aggregator node's) hands back, cycle by cycle, exactly the
/// metrics of the one that keeps its cycles (the same code, to the bit: `Debug` text of
/// shortest round-trip floats), and keeps none of them, so a node's memory does not grow
/// with the length of the run. Fails if the streaming one kept its cycles or computed
/// anything differently.
#[test]
fn a_streaming_aggregator_returns_the_same_cycles_and_keeps_none() {
    let cfg = config(&["sim.duration_s=1.0"]);
    let frames = frames_of(&cfg);
    let (mut kept, mut streamed) = (Aggregator::new(&cfg), Aggregator::streaming(&cfg));
    let mut handed = Vec::new();
    for f in &frames {
        let a = kept.ingest(f);
        let b = streamed.ingest(f);
        assert_eq!(format!("{a:?}"), format!("{b:?}"));
        handed.extend(b);
    }
    assert!(kept.cycles().len() >= 4, "{} cycles", kept.cycles().len());
    assert_eq!(format!("{:?}", kept.cycles()), format!("{handed:?}"));
    assert!(streamed.cycles().is_empty());
    assert!(streamed.last_cycle().is_none());
}

/// Runs `cfg` for `seconds` of sim time twice, mirrored (the default) and with both halves
/// computed (`stop_mirroring` before the first step), calling `command(n, engine)` before
/// each exchange step n of both. Asserts that every frame is the same to the bit (compared as
/// `{:?}`: Rust prints an f64 with the fewest digits that read back to the same bits, and −0
/// as `-0.0`) and so is the final state; returns whether the first run was still mirrored.
fn mirrored_equals_both_halves(
    cfg: &Config,
    seconds: f64,
    command: &dyn Fn(u64, &mut Engine),
) -> bool {
    let exchange_ns = cfg.sim.steps_per_exchange() as i64 * cfg.step_ns();
    let exchanges = (seconds * 1e9 / exchange_ns as f64).ceil() as u64;
    let mut mirrored = Engine::new(cfg).unwrap();
    let mut both = Engine::new(cfg).unwrap();
    both.stop_mirroring();
    let mut frames = Vec::new();
    for n in 0..exchanges {
        let mut run = |e: &mut Engine| {
            command(n, e);
            e.exchange(&mut frames).unwrap();
            frames.iter().map(|f| format!("{f:?}")).collect::<Vec<_>>()
        };
        let (a, b) = (run(&mut mirrored), run(&mut both));
        assert_eq!(a.len(), b.len(), "exchange {n}");
        for (j, (x, y)) in a.iter().zip(&b).enumerate() {
            assert_eq!(x, y, "exchange {n}, frame {j} of it");
        }
    }
    assert!(!both.mirrored());
    assert_eq!(mirrored.save_state(), both.save_state());
    mirrored.mirrored()
}

/// Symmetric flight (docs/coupling.md): the engine computes the left half only and reflects
/// it. Against the same run with both halves computed, every frame must be the same to the
/// bit, the right wing's wrench (the reflection of the left's) and the right motor's report
/// (the left's numbers) included, in every body mode and drive, on both mechanisms, with the
/// dynamic-stall lag and the smooth stall transition, with the per-step exchange and the
/// explicit scheme: 0.35 s each (2 flapping cycles at the nominal 6 Hz). The mirrored engine
/// must still be mirrored at the end (the free body stays in its plane), or the comparison
/// would not have tested the reflection.
#[test]
fn a_mirrored_run_gives_the_frames_of_both_sides() {
    let cases: [&[&str]; 8] = [
        &[],
        &[
            "aero.stall_sampling=point",
            "sim.step_s=0.000125",
            "drive.mode=voltage",
        ],
        &[
            "drive.mode=voltage",
            "kinematics.mode=linkage",
            "body.mode=free",
        ],
        &[
            "drive.mode=speed",
            "body.mode=longitudinal",
            "aero.separation_lag_chords=1.9",
        ],
        &[
            "aero.stall_blend_deg=4",
            "sim.step_s=0.0005",
            "body.mode=free",
        ],
        &["sim.exchange_step_s=0.0005", "drive.mode=voltage"],
        &[
            "sim.coupling=extrapolate",
            "body.mode=free",
            "flight.incidence_deg=5",
        ],
        &[
            "wing.torsion=rigid",
            "kinematics.fold_deg=20",
            "tail.elevator_deg=-3",
        ],
    ];
    for sets in cases {
        let still_mirrored = mirrored_equals_both_halves(&config(sets), 0.35, &|_, _| {});
        assert!(still_mirrored, "{sets:?}");
    }
}

/// A voltage command to one side breaks the symmetry: the engine computes both sides from
/// that exchange step on, starting the right side from the left's state, and the run is the
/// one computed with both sides all along, to the bit. The same command to both sides at
/// once keeps it mirrored.
#[test]
fn a_one_sided_command_ends_the_mirroring_and_changes_nothing() {
    let cfg = config(&["drive.mode=voltage", "body.mode=free"]);
    let command = |sides: &'static [Side]| {
        move |n: u64, e: &mut Engine| {
            if n == 40 {
                for &side in sides {
                    e.command_voltage(side, 6.0).unwrap();
                }
            }
        }
    };
    assert!(!mirrored_equals_both_halves(
        &cfg,
        0.3,
        &command(&[Side::Left])
    ));
    assert!(mirrored_equals_both_halves(
        &cfg,
        0.3,
        &command(&Side::BOTH)
    ));
}
