//! Elastic torsion of the wing (docs/model.md "Elastic torsion", eq 56-66): free vibration,
//! energy balance, coupling convergence, static aeroelastic equilibrium.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::f64::consts::PI;

use common::{fixed_odometry, harmonic_flow};
use ornithopter_config::Config;
use ornithopter_msgs::{JointFlow, Odometry, Side, STRIPS};
use ornithopter_wing::Wing;

/// Crossings of zero of Y between samples, located on the cubic Hermite interpolant of
/// (Y, Ẏ) at both ends (error O(h⁴) in Y), and the slope Ẏ there.
fn zero_crossings(t: &[f64], y: &[f64], v: &[f64]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for k in 0..t.len() - 1 {
        if (y[k] < 0.0) == (y[k + 1] < 0.0) || y[k] == 0.0 {
            continue;
        }
        let h = t[k + 1] - t[k];
        let p = |u: f64| {
            let (h00, h10) = (
                2.0 * u.powi(3) - 3.0 * u * u + 1.0,
                u.powi(3) - 2.0 * u * u + u,
            );
            let (h01, h11) = (-2.0 * u.powi(3) + 3.0 * u * u, u.powi(3) - u * u);
            h00 * y[k] + h10 * h * v[k] + h01 * y[k + 1] + h11 * h * v[k + 1]
        };
        let dp = |u: f64| {
            let (d00, d10) = (6.0 * u * u - 6.0 * u, 3.0 * u * u - 4.0 * u + 1.0);
            let (d01, d11) = (-6.0 * u * u + 6.0 * u, 3.0 * u * u - 2.0 * u);
            (d00 * y[k] + d01 * y[k + 1]) / h + d10 * v[k] + d11 * v[k + 1]
        };
        let mut u = y[k] / (y[k] - y[k + 1]);
        for _ in 0..30 {
            u -= p(u) / (dp(u) * h);
        }
        out.push((t[k] + u * h, dp(u)));
    }
    out
}

/// Free vibration of each mode. With no air flow (body at rest, wing not flapping: U = W = 0,
/// so every strip load is zero), mode j released from Yj = 0.01 rad obeys
/// mj·Ÿ + cj·Ẏ + kj·Y = 0: Y = A·e^{−ζωj·t}·cos(ωd·t − ψ), ωd = ωj·√(1 − ζ²). Consecutive
/// zero crossings are π/ωd apart, and at a crossing |Ẏ| = A·ωd·e^{−ζωj·t}, so ln|Ẏ| falls
/// linearly with slope −ζωj. Measured through the public wing (respond, advance) over 40
/// periods at h = 0.1 ms: ωd from the first to the last crossing, ζωj by a least-squares fit
/// of ln|Ẏ| at the crossings; expected values from eq 64 typed in (ωj = (2j − 1)·50π rad/s).
/// Both < 1e-6 relative (the Hermite interpolation of the crossings is the only error). The
/// other two modes must stay exactly zero (modes are uncoupled without air). ζ = 0 (no decay
/// at all: the slope must be < 1e-6·ωj) and the default 0.05.
#[test]
fn free_vibration_rings_at_eq_64_and_decays_at_zeta_omega() {
    for zeta in [0.0, 0.05] {
        let mut cfg = Config::default();
        cfg.sim.step_s = 1e-4;
        cfg.wing.torsion_damping_ratio = zeta;
        let h_ns = cfg.step_ns();
        for j in 0..3 {
            let wj = (2 * j + 1) as f64 * 50.0 * PI;
            let wd = wj * (1.0 - zeta * zeta).sqrt();
            let mut wing = Wing::new(Side::Left, &cfg).expect("wing");
            let mut y0 = [0.0; 3];
            y0[j] = 0.01;
            wing.set_torsion_state(y0, [0.0; 3]);
            let steps = (40.0 * 2.0 * PI / wd / 1e-4) as usize;
            let (mut t, mut y, mut v) = (Vec::new(), Vec::new(), Vec::new());
            for k in 0..steps {
                let now = k as i64 * h_ns;
                let joint = JointFlow {
                    stamp_ns: now,
                    ..JointFlow::default()
                };
                let out = wing.respond(&joint, &Odometry::default());
                assert_eq!(out.wrench.force_n, [0.0; 3], "no air, no load");
                for (m, val) in out.state.modal_rad.iter().enumerate() {
                    if m != j {
                        assert_eq!(*val, 0.0);
                    }
                }
                t.push(now as f64 * 1e-9);
                y.push(out.state.modal_rad[j]);
                v.push(out.state.modal_rate_radps[j]);
                wing.advance(h_ns).expect("finite");
            }
            let c = zero_crossings(&t, &y, &v);
            assert!(c.len() >= 79, "{} crossings", c.len());
            let n = (c.len() - 1) as f64;
            let measured_wd = PI * n / (c[c.len() - 1].0 - c[0].0);
            assert!(
                (measured_wd - wd).abs() < 1e-6 * wd,
                "mode {} ζ {zeta}: {measured_wd} vs {wd}",
                j + 1
            );
            // Least-squares slope of ln|Ẏ| against t.
            let pts: Vec<(f64, f64)> = c.iter().map(|(tc, s)| (*tc, s.abs().ln())).collect();
            let mt = pts.iter().map(|p| p.0).sum::<f64>() / pts.len() as f64;
            let ml = pts.iter().map(|p| p.1).sum::<f64>() / pts.len() as f64;
            let num: f64 = pts.iter().map(|p| (p.0 - mt) * (p.1 - ml)).sum();
            let den: f64 = pts.iter().map(|p| (p.0 - mt).powi(2)).sum();
            let decay = -num / den;
            let expect = zeta * wj;
            assert!(
                (decay - expect).abs() < 1e-6 * wj,
                "mode {} ζ {zeta}: decay {decay} vs {expect}",
                j + 1
            );
        }
    }
}

/// Energy balance of the twist at the nominal case: with E = ½Σ(mj·Ẏj² + kj·Yj²), the work
/// of the (linearised in-step) air torque W and the damping loss D accumulated per step,
/// E(t) − E(0) = W − D holds exactly for the integrated forcing, so to rounding: 1e-10 of
/// W + D after 2 s (24 flapping cycles, 4000 steps). The damping loss must be positive and
/// the twist non-trivial (tip |θt| reaching > 0.1°), otherwise the test would prove nothing.
#[test]
fn torsion_energy_balance_closes_at_nominal() {
    let cfg = Config::default();
    let h_ns = cfg.step_ns();
    let mut wing = Wing::new(Side::Left, &cfg).expect("wing");
    let mut peak_twist: f64 = 0.0;
    let mut last = None;
    for k in 0..4001 {
        let t_ns = k * h_ns;
        let out = wing.respond(&harmonic_flow(&cfg, t_ns), &fixed_odometry(6.0, t_ns));
        peak_twist = peak_twist.max(out.state.twist_tip_rad.abs());
        last = Some(out.state);
        wing.advance(h_ns).expect("finite");
    }
    let s = last.expect("ran");
    let (e, w, d) = (
        s.torsion_energy_j,
        s.torsion_aero_work_j,
        s.torsion_damping_loss_j,
    );
    assert!(
        d > 0.0 && peak_twist > 0.1f64.to_radians(),
        "{d} {peak_twist}"
    );
    assert!(
        (e - (w - d)).abs() < 1e-10 * (w.abs() + d),
        "E {e} W {w} D {d}"
    );
}

/// Coupling error of the explicit, linearly extrapolated modal forcing (lib docs): second
/// order in h for a smooth forcing. Stall is moved out of reach (α_s = 89°, where the tip α
/// of ≈ 30° never gets), because the jumps of eq 45-46 at α_s make the forcing discontinuous
/// and any step-based scheme first order there. The tip twist at t = 0.25 s of the nominal
/// case (the start-up transient) is computed with h = 125, 62.5, 31.25 and 15.625 µs; the
/// differences between successive step sizes must shrink by a factor near 4 (measured 5.3,
/// 4.8, 4.5, approaching 4 from above; bounds 3.5-6, while first order would give 2), and the
/// finest two agree to < 1e-6 rad. (At the default h = 0.5 ms the difference to h/2 is
/// 9e-5 rad of a 0.23 rad twist.)
#[test]
fn coupling_error_is_second_order() {
    let twist_at = |h_ns: i64| {
        let mut cfg = Config::default();
        cfg.sim.step_s = h_ns as f64 * 1e-9;
        cfg.aero.stall_angle_deg = 89.0;
        let mut wing = Wing::new(Side::Left, &cfg).expect("wing");
        let end = 250_000_000 / h_ns;
        let mut tip = 0.0;
        for k in 0..=end {
            let t_ns = k * h_ns;
            let out = wing.respond(&harmonic_flow(&cfg, t_ns), &fixed_odometry(6.0, t_ns));
            tip = out.state.twist_rad[STRIPS - 1];
            wing.advance(h_ns).expect("finite");
        }
        tip
    };
    let v: Vec<f64> = [125_000, 62_500, 31_250, 15_625]
        .iter()
        .map(|h| twist_at(*h))
        .collect();
    let d: Vec<f64> = v.windows(2).map(|p| (p[1] - p[0]).abs()).collect();
    for pair in d.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((3.5..6.0).contains(&ratio), "ratios {d:?} values {v:?}");
    }
    assert!(d[2] < 1e-6, "{d:?}");
}

/// Static aeroelastic equilibrium and the sign of the twist. A wing held still at incidence
/// α0 = 6° in the 6 m/s stream (ζ = 0.7 so it settles within 1 s: e^{−ζω1·t} < 1e-40) must
/// come to rest where every mode balances its air torque, kj·Yj = Σᵢ tᵢ·φj(sᵢ) with
/// tᵢ = −(c/4)·dNᵢ and dNᵢ = dFᵢ·n̂ the strip's normal force (to 1e-9 relative). The lift acts
/// c/4 behind the elastic axis, so the twist is nose-down: Y1 < 0 and every strip's α below
/// α0. Mode constants and shapes are recomputed here from the spec, not read from the crate.
#[test]
fn static_aeroelastic_equilibrium_twists_nose_down() {
    let mut cfg = Config::default();
    cfg.flight.incidence_deg = 6.0;
    cfg.wing.torsion_damping_ratio = 0.7;
    let h_ns = cfg.step_ns();
    let mut wing = Wing::new(Side::Left, &cfg).expect("wing");
    let still = JointFlow::default();
    let mut out = None;
    for k in 0..2000 {
        out = Some(wing.respond(&still, &fixed_odometry(6.0, k * h_ns)));
        wing.advance(h_ns).expect("finite");
    }
    let out = out.expect("ran");
    let loads = wing.strip_loads();
    let strips = wing.strip_table().strips;
    let (b, gj) = (0.5, cfg.wing.torsional_stiffness_nm2);
    for j in 0..3 {
        let a = (2 * j + 1) as f64 * PI / (2.0 * b);
        let k = gj * a * a * b / 2.0;
        let mut f = 0.0;
        for (i, st) in strips.iter().enumerate() {
            let dn = loads.force_n[i].z; // n̂ = ẑ at γ = 0
            f += -0.25 * st.chord_m * dn * (a * st.span_m).sin();
        }
        let y = out.state.modal_rad[j];
        assert!(
            (k * y - f).abs() < 1e-9 * f.abs(),
            "mode {}: k·Y {} vs f {f}",
            j + 1,
            k * y
        );
    }
    assert!(out.state.modal_rad[0] < 0.0);
    for (i, a) in out.state.alpha_rad.iter().enumerate() {
        assert!(*a < 6f64.to_radians() && *a > 0.0, "strip {i}: {a}");
    }
}
