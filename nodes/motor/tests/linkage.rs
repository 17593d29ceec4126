//! The 4-bar / 5-bar linkage (eq 2-24): loop closure, its jet derivatives, the effective
//! inertia, and the synthesis for the kinematics targets.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::*;
use ornithopter_config::ConfigError;
use ornithopter_motor::inertia::Inertia;
use ornithopter_motor::kinematics::{Harmonic, Mechanism};
use ornithopter_motor::linkage::Linkage;
use ornithopter_motor::synthesis::Targets;
use ornithopter_motor::table::{Table, NODES};
use ornithopter_motor::Drivetrain;
use ornithopter_msgs::Side;
use std::f64::consts::TAU;

fn nominal_linkage(sets: &[&str]) -> Linkage {
    let mut all = vec!["kinematics.mode=linkage"];
    all.extend_from_slice(sets);
    let cfg = config(&all);
    Linkage::from_config(&cfg).expect("synthesis")
}

/// Exact loop closure: the coupler ends stay exactly d1 and d2 apart (|B − A| − d = 0 to
/// rounding, < 1e-12 m) at 3600 crank angles over a revolution, including angles between the
/// closure check's samples.
#[test]
fn loop_closure_residual_is_rounding() {
    let l = nominal_linkage(&[]);
    let mut worst = 0.0f64;
    for i in 0..3600 {
        let lam = TAU * (i as f64 + 0.37) / 3600.0;
        for r in l.residual_m(lam) {
            worst = worst.max(r.abs());
        }
    }
    println!("max closure residual {worst:.2e} m");
    assert!(worst < 1e-12, "{worst}");
}

/// Transformer moduli ∂γ/∂λ and their rates ∂²γ/∂λ² from the jets against central
/// differences of the closure's angles: f′ ≈ (f(λ+ε) − f(λ−ε))/2ε with error ε²f‴/6 + u/ε,
/// f″ ≈ (f(λ+ε) − 2f + f(λ−ε))/ε² with error ε²f⁗/12 + u/ε²; with ε = 1e-4 and f of order
/// 1 rad with O(10) higher derivatives these are below 1e-7 and 1e-5.
#[test]
fn jet_derivatives_match_central_differences() {
    for sets in [
        &[][..],
        &[
            "kinematics.phase_deg=120",
            "kinematics.amplitude_outer_deg=40",
        ][..],
    ] {
        let l = nominal_linkage(sets);
        for i in 0..36 {
            let lam = TAU * i as f64 / 36.0 + 0.05;
            let p = l.pose(lam);
            let e = 1e-4;
            let (pp, pm) = (l.pose(lam + e), l.pose(lam - e));
            for k in 0..2 {
                let d_fd = (pp.gamma[k].v - pm.gamma[k].v) / (2.0 * e);
                let dd_fd = (pp.gamma[k].v - 2.0 * p.gamma[k].v + pm.gamma[k].v) / (e * e);
                assert!(
                    (p.gamma[k].d - d_fd).abs() < 1e-7,
                    "γ{k}′ at {lam}: {} vs {d_fd}",
                    p.gamma[k].d
                );
                assert!(
                    (p.gamma[k].dd - dd_fd).abs() < 1e-5,
                    "γ{k}″ at {lam}: {} vs {dd_fd}",
                    p.gamma[k].dd
                );
            }
        }
    }
}

/// Jeff′(λ) from the jets against a central difference of Jeff(λ) (ε = 1e-5: error
/// ε²·Jeff‴/6 + u·Jeff/ε ≪ 1e-9 kg·m²), for the linkage (couplers and both sections) and the
/// harmonic mode (sections only).
#[test]
fn effective_inertia_slope_matches_central_difference() {
    let cfg = config(&["kinematics.mode=linkage"]);
    let inertia = Inertia::from_config(&cfg);
    for mech in [
        Mechanism::Linkage(Linkage::from_config(&cfg).unwrap()),
        Mechanism::Harmonic(Harmonic::from_config(&cfg)),
    ] {
        for i in 0..24 {
            let lam = TAU * i as f64 / 24.0 + 0.1;
            let (j, dj) = inertia.effective(&mech.pose(lam));
            let e = 1e-5;
            let fd = (inertia.effective(&mech.pose(lam + e)).0
                - inertia.effective(&mech.pose(lam - e)).0)
                / (2.0 * e);
            assert!(j > inertia.rotating_kgm2);
            assert!((dj - fd).abs() < 1e-9, "{lam}: {dj} vs {fd}");
        }
    }
}

/// The synthesis meets the targets: γ1's fundamental is A1·sin λ (the datum sets its phase,
/// the amplitude is synthesised), γ2's mean is γ_fold and its fundamental A2·sin(λ − Ω), all
/// within 0.1° (the Newton tolerance is 1e-9 rad), for the nominal targets, the improved
/// design of Table 3 (A2 = 35°) and a folded, phase-shifted case, with the crank turning
/// either way.
#[test]
fn synthesis_hits_the_targets() {
    let cases: [&[&str]; 3] = [
        &[],
        &["kinematics.amplitude_outer_deg=35"],
        &[
            "kinematics.amplitude_inner_deg=25",
            "kinematics.amplitude_outer_deg=20",
            "kinematics.phase_deg=135",
            "kinematics.fold_deg=10",
        ],
    ];
    for (sets, direction) in cases
        .iter()
        .flat_map(|s| [(*s, "forward"), (*s, "reverse")])
    {
        let crank = format!("linkage.crank_direction={direction}");
        let mut all = vec!["kinematics.mode=linkage", crank.as_str()];
        all.extend_from_slice(sets);
        let cfg = config(&all);
        let t = Targets::from_config(&cfg);
        let l = Linkage::from_config(&cfg).unwrap();
        let (m1, a1, b1) = l.harmonics(0);
        let (m2, a2, b2) = l.harmonics(1);
        let tol = 0.1f64.to_radians();
        assert!(m1.abs() < tol && a1.abs() < tol, "{sets:?}");
        assert!(
            (b1 - t.amplitude_inner_rad).abs() < tol,
            "{sets:?}: A1 {b1}"
        );
        assert!((m2 - t.fold_rad).abs() < tol, "{sets:?}: fold {m2}");
        assert!(
            (a2.hypot(b2) - t.amplitude_outer_rad).abs() < tol,
            "{sets:?}: A2"
        );
        // Phase of γ2's fundamental behind γ1's: A2·sin(λ − Ω) = a·cos λ + b·sin λ.
        let omega = (-a2).atan2(b2);
        let d = (omega - t.phase_rad).rem_euclid(TAU);
        assert!(d.min(TAU - d) < tol, "{sets:?}: Ω {}", omega.to_degrees());
        // The nominal case is the parallelogram (outer pin on the crank axis); the others
        // need a crank stroke on the outer pin.
        let g = l.geometry();
        assert!(g.crank_radius_m[0] > 0.0);
        assert_eq!(g.crank_radius_m[1] == 0.0, sets.is_empty(), "{sets:?}");
    }
}

/// A reversed crank runs the same loops backwards. The pins sit at the crank angle
/// θ = σ·(λ + λ0), so with the geometry and branches kept, γ_f(λ) = G(λ + λ0f) forward and
/// γ_r(λ) = G(−λ − λ0r) in reverse: γ_r(λ) = γ_f(c − λ) with c = −(λ0r + λ0f), and by the chain
/// rule γ_r′(λ) = −γ_f′(c − λ), γ_r″(λ) = γ_f″(c − λ). Both datums put γ1's fundamental at
/// A1·sin λ, and sin(c − λ) = sin λ needs c = π (mod 2π); then a harmonic
/// a·cos 2λ + b·sin 2λ of the forward stroke becomes a·cos 2λ − b·sin 2λ: the term even about
/// the turning points stays, the quick-return term changes sign, and the downstroke (γ̇1 < 0)
/// of one lasts as long as the upstroke of the other. Checked at 720 crank angles for the Table 3 design (A2 = 35°,
/// an outer pin off the crank axis) and a geometry with a 13 % departure from the harmonic
/// law (config/paper_linkage.yaml's arms), whose strokes are visibly unequal.
#[test]
fn reversed_crank_runs_the_strokes_backwards() {
    use ornithopter_config::CrankDirection;
    use ornithopter_motor::linkage::Geometry;
    let cases: [&[&str]; 2] = [
        &["kinematics.amplitude_outer_deg=35"],
        &[
            "linkage.ground_offset_e_m=0.005057",
            "linkage.ground_offset_h_m=0.07841",
            "linkage.rocker_inner_m=0.03199",
            "linkage.rocker_outer_m=0.1287",
            "linkage.rocker_outer_angle_deg=-81.96",
        ],
    ];
    for sets in cases {
        let fwd = nominal_linkage(sets);
        let rev = Linkage::new(
            Geometry {
                crank_direction: CrankDirection::Reverse,
                ..*fwd.geometry()
            },
            [0.0, 0.0],
        )
        .expect("the reversed loops close");
        assert_eq!(rev.branch(), fwd.branch(), "{sets:?}");
        let c = -(rev.datum_rad() + fwd.datum_rad());
        let off = (c - std::f64::consts::PI).rem_euclid(TAU);
        assert!(off.min(TAU - off) < 1e-9, "{sets:?}: c = {c}");
        let n = 720;
        let (mut down_f, mut down_r) = (0usize, 0usize);
        let mut h2 = [[0.0f64; 2]; 2]; // [forward, reverse] × [cos 2λ, sin 2λ] of γ1
        for i in 0..n {
            let lam = TAU * (i as f64 + 0.25) / n as f64;
            let (r, f) = (rev.pose(lam), fwd.pose(c - lam));
            for k in 0..2 {
                assert!((r.gamma[k].v - f.gamma[k].v).abs() < 1e-12, "{sets:?} γ{k}");
                assert!((r.gamma[k].d + f.gamma[k].d).abs() < 1e-9, "{sets:?} γ{k}′");
                assert!(
                    (r.gamma[k].dd - f.gamma[k].dd).abs() < 1e-8,
                    "{sets:?} γ{k}″"
                );
            }
            let (f_here, r_here) = (fwd.pose(lam).gamma[0], r.gamma[0]);
            down_f += usize::from(f_here.d < 0.0);
            down_r += usize::from(r_here.d < 0.0);
            let (s2, c2) = (2.0 * lam).sin_cos();
            h2[0][0] += f_here.v * c2;
            h2[0][1] += f_here.v * s2;
            h2[1][0] += r_here.v * c2;
            h2[1][1] += r_here.v * s2;
        }
        let h2 = h2.map(|h| h.map(|x| 2.0 * x / n as f64));
        println!(
            "{sets:?}: downstroke {:.1} % forward, {:.1} % reversed; γ1 2nd harmonic (cos, sin) \
             {:?} forward, {:?} reversed, rad",
            100.0 * down_f as f64 / n as f64,
            100.0 * down_r as f64 / n as f64,
            h2[0],
            h2[1]
        );
        assert!((h2[1][0] - h2[0][0]).abs() < 1e-9, "{sets:?}: even term");
        assert!(
            (h2[1][1] + h2[0][1]).abs() < 1e-9,
            "{sets:?}: quick-return term"
        );
        assert!(h2[0][1].abs() > 1e-4, "{sets:?}: the strokes are unequal");
        assert!(
            down_f.abs_diff(n - down_r) <= 2,
            "{sets:?}: {down_f} vs {down_r}"
        );
    }
}

/// Targets the linkage cannot reach give a config error naming the target key: an inner
/// amplitude of 80° needs r1 ≈ l1·sin 80°, where the inner coupler passes its toggle; an outer
/// amplitude of 60° at Ω = 180° needs the outer arm to swing ±30° absolute on top of the
/// inner section's ±30°, beyond what the outer loop follows with a transmission angle ≥ 5°.
#[test]
fn unreachable_targets_name_the_key() {
    for (set, key) in [
        (
            "kinematics.amplitude_inner_deg=80",
            "kinematics.amplitude_inner_deg",
        ),
        (
            "kinematics.amplitude_outer_deg=60",
            "kinematics.amplitude_outer_deg",
        ),
    ] {
        let cfg = config(&["kinematics.mode=linkage", set]);
        match Drivetrain::new(Side::Left, &cfg) {
            Err(ConfigError::Invalid { key: k, rule, .. }) => {
                assert_eq!(k, key);
                assert!(rule.contains("unreachable"), "{rule}");
            }
            other => panic!("expected an invalid target, got {other:?}"),
        }
    }
}

/// With `linkage.synthesize: false` a geometry that cannot close names the coupler: an inner
/// coupler longer than the hinge's distance from the crank plus l1 and r1 cannot reach.
#[test]
fn listed_lengths_that_do_not_close_name_the_coupler() {
    let cfg = config(&[
        "kinematics.mode=linkage",
        "linkage.synthesize=false",
        "linkage.coupler_inner_m=0.5",
    ]);
    match Drivetrain::new(Side::Left, &cfg) {
        Err(ConfigError::Invalid { key, .. }) => assert_eq!(key, "linkage.coupler_inner_m"),
        other => panic!("expected an invalid length, got {other:?}"),
    }
}

/// The harmonic mode's error against the exact linkage, max |γ_link − γ_harm| / A over a
/// cycle (the paper reports about 4 %): printed, and bounded away from both 0 (the linkage is
/// not harmonic) and 25 % (the synthesis matched the fundamentals).
#[test]
fn harmonic_approximation_error_is_printed() {
    let cfg = config(&["kinematics.mode=linkage"]);
    let l = Linkage::from_config(&cfg).unwrap();
    let e = l.harmonic_error(&Targets::from_config(&cfg));
    println!(
        "harmonic vs linkage: γ1 {:.2} %, γ2 {:.2} %",
        100.0 * e[0],
        100.0 * e[1]
    );
    for x in e {
        assert!(x > 1e-4 && x < 0.25, "{e:?}");
    }
}

/// The listed lengths in the defaults (used with `synthesize: false`) are the synthesis's
/// choice for the nominal targets, to the 1e-6 m the YAML rounds them to; used as listed they
/// assemble on the same branches and give the same angles (to 1e-6 rad).
#[test]
fn listed_defaults_are_the_nominal_synthesis() {
    let cfg = config(&["kinematics.mode=linkage"]);
    let l = Linkage::from_config(&cfg).unwrap();
    let g = l.geometry();
    let p = &cfg.linkage;
    let close = |a: f64, b: f64| (a - b).abs() < 1e-6;
    assert!(
        close(g.crank_radius_m[0], p.crank_radius_inner_m),
        "r1 {}",
        g.crank_radius_m[0]
    );
    assert!(
        close(g.crank_radius_m[1], p.crank_radius_outer_m),
        "r2 {}",
        g.crank_radius_m[1]
    );
    assert!(
        close(g.coupler_m[0], p.coupler_inner_m),
        "d1 {}",
        g.coupler_m[0]
    );
    assert!(
        close(g.coupler_m[1], p.coupler_outer_m),
        "d2 {}",
        g.coupler_m[1]
    );
    assert!(
        (g.pin_phase_rad.to_degrees() - p.pin_phase_deg).abs() < 1e-4,
        "φp {}",
        g.pin_phase_rad.to_degrees()
    );
    let listed = Linkage::from_config(&config(&[
        "kinematics.mode=linkage",
        "linkage.synthesize=false",
    ]))
    .unwrap();
    assert_eq!(listed.branch(), l.branch());
    for i in 0..36 {
        let lam = TAU * i as f64 / 36.0;
        let (a, b) = (l.pose(lam), listed.pose(lam));
        for k in 0..2 {
            assert!((a.gamma[k].v - b.gamma[k].v).abs() < 1e-6);
        }
    }
}

/// A straight wing (A2 = 0, fold 0, so γ2 ≡ 0) whose two sections have the same mass per
/// length is one uniform rod of mass m1 + m2 and length L1 + L2 about the root, inertia
/// (m1 + m2)(L1 + L2)²/3; with γ1′ = A1·cos λ the double-pendulum Jeff must reduce to
/// J_crank + N²·J_m + (m1 + m2)(L1 + L2)²/3 · A1²·cos²λ (1e-12 relative).
#[test]
fn straight_wing_inertia_is_one_rod() {
    let cfg = config(&[
        "kinematics.amplitude_outer_deg=0",
        "wing.inner_mass_kg=0.01",
        "wing.outer_mass_kg=0.01",
    ]);
    let inertia = Inertia::from_config(&cfg);
    let mech = Mechanism::Harmonic(Harmonic::from_config(&cfg));
    let m = &cfg.motor;
    let j0 = m.crank_inertia_kgm2 + m.gear_ratio * m.gear_ratio * m.rotor_inertia_kgm2;
    let rod = 0.02 * 0.5f64.powi(2) / 3.0;
    let a1 = cfg.kinematics.amplitude_inner_deg.to_radians();
    for i in 0..12 {
        let lam = TAU * i as f64 / 12.0 + 0.2;
        let (j, _) = inertia.effective(&mech.pose(lam));
        let exact = j0 + rod * (a1 * lam.cos()).powi(2);
        assert!((j - exact).abs() < 1e-12 * exact, "{lam}: {j} vs {exact}");
    }
}

/// The quintic Hermite tables the dynamics uses against the exact closure and inertia, at
/// 7919 crank angles over two turns (off the nodes, plus negative angles): the interpolation
/// error is f⁽⁶⁾·Δλ⁶/46080 for the value, O(Δλ⁵) for f′ and O(Δλ⁴) for f″ (Δλ = 2π/NODES).
/// With 512 nodes the linkage's worst errors are 1.9e-15 rad (γ), 4e-13 (γ′), 1.6e-10 (γ″),
/// 2e-14 (Jeff/Jeff) and 6e-12 (Jeff′/Jeff); the bounds below are ~10× those. Also: the table's Jeff′ and Jeff″ are the derivatives of its own Jeff (a
/// central difference of the interpolant over ±1e-5 rad, truncation ε²·Jeff‴/6 ~ 1e-14 kg·m²,
/// agrees to 1e-9 relative), which is
/// what keeps the crank equation's energy balance exact; and the nodes themselves reproduce
/// the exact values to rounding.
#[test]
fn tabulated_pose_matches_the_exact_closure() {
    let cfg = config(&["kinematics.mode=linkage"]);
    let inertia = Inertia::from_config(&cfg);
    for mech in [
        Mechanism::Linkage(Linkage::from_config(&cfg).unwrap()),
        Mechanism::Harmonic(Harmonic::from_config(&cfg)),
    ] {
        let table = Table::new(&mech, &inertia);
        let mut worst = [0.0f64; 5];
        for i in 0..7919 {
            let lam = -TAU + 2.0 * TAU * (i as f64 + 0.5) / 7919.0;
            let exact = mech.pose(lam);
            let (j, dj) = inertia.effective(&exact);
            let s = table.sample(lam);
            for k in 0..2 {
                worst[0] = worst[0].max((s.gamma[k].v - exact.gamma[k].v).abs());
                worst[1] = worst[1].max((s.gamma[k].d - exact.gamma[k].d).abs());
                worst[2] = worst[2].max((s.gamma[k].dd - exact.gamma[k].dd).abs());
            }
            worst[3] = worst[3].max((s.inertia.v - j).abs() / j);
            worst[4] = worst[4].max((s.inertia.d - dj).abs() / j);
            let slopes = table.slopes(lam);
            assert_eq!(slopes.inertia, s.inertia.v);
            assert_eq!(slopes.gamma_d, [s.gamma[0].d, s.gamma[1].d]);
            let e = 1e-5;
            let fd =
                (table.sample(lam + e).inertia.v - table.sample(lam - e).inertia.v) / (2.0 * e);
            assert!(
                (fd - s.inertia.d).abs() < 1e-9 * j,
                "{lam}: {fd} vs {}",
                s.inertia.d
            );
        }
        println!(
            "{} nodes: |Δγ| {:.2e} rad, |Δγ′| {:.2e}, |Δγ″| {:.2e}, |ΔJ|/J {:.2e}, |ΔJ′|/J {:.2e}",
            NODES, worst[0], worst[1], worst[2], worst[3], worst[4]
        );
        assert!(worst[0] < 1e-14, "{worst:?}");
        assert!(worst[1] < 5e-12 && worst[2] < 2e-9, "{worst:?}");
        assert!(worst[3] < 2e-13 && worst[4] < 5e-11, "{worst:?}");
        let node = table.sample(TAU / NODES as f64 * 17.0);
        let exact = mech.pose(TAU / NODES as f64 * 17.0);
        assert!((node.gamma[0].v - exact.gamma[0].v).abs() < 1e-15);
    }
}
