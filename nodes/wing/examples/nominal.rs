//! One half-wing at the paper's nominal case (Table 2: V = 6 m/s, f = 6 Hz, A1 = A2 = 30°,
//! Ω = 180°, α0 = 0, harmonic kinematics, body held fixed), for the default modal wing, the
//! rigid wing, the paper's projection, a straight wing and two softer wings: cycle means,
//! harmonics, tip angle of attack and tip twist with its phase against the flapping angle.
//!
//! `cargo run --release -p ornithopter_wing --example nominal`
//!
//! The first second (6 cycles) is discarded as start-up; the statistics cover the next 4 s
//! (24 cycles, an integer number of coupling steps at h = 0.5 ms).

use std::f64::consts::PI;

use ornithopter_config::{Config, Projection, TorsionMode};
use ornithopter_msgs::{JointFlow, Odometry, Side};
use ornithopter_wing::Wing;

fn flow(cfg: &Config, t_ns: i64) -> JointFlow {
    let k = &cfg.kinematics;
    let w = 2.0 * PI * k.frequency_hz;
    let (a1, a2) = (
        k.amplitude_inner_deg.to_radians(),
        k.amplitude_outer_deg.to_radians(),
    );
    let om = k.phase_deg.to_radians();
    let l = w * t_ns as f64 * 1e-9;
    JointFlow {
        stamp_ns: t_ns,
        gamma_rad: [a1 * l.sin(), k.fold_deg.to_radians() + a2 * (l - om).sin()],
        dgamma_radps: [a1 * w * l.cos(), a2 * w * (l - om).cos()],
        lambda_rad: l,
        dlambda_radps: w,
    }
}

/// Complex Fourier coefficient of harmonic `n` of samples over whole periods of λ.
fn harmonic(samples: &[(f64, f64)], n: f64) -> (f64, f64) {
    let (mut re, mut im) = (0.0, 0.0);
    for (l, v) in samples {
        re += v * (n * l).cos();
        im += v * (n * l).sin();
    }
    let s = 2.0 / samples.len() as f64;
    (re * s, im * s)
}

/// Statistics of one run over whole cycles.
struct Stats {
    mean_fx_n: f64,
    mean_fz_n: f64,
    mean_my_nm: f64,
    fx_1f_n: f64,
    fx_2f_n: f64,
    alpha_tip_range_deg: (f64, f64),
    twist_tip_peak_deg: f64,
    twist_tip_1f_deg: f64,
    /// Phase lag of θt's first harmonic behind γ1's, deg in (−180, 180].
    twist_lag_deg: f64,
    p_flap_w: f64,
    efficiency: f64,
}

fn measure(cfg: &Config) -> Result<Stats, String> {
    let h_ns = cfg.step_ns();
    let mut wing = Wing::new(Side::Left, cfg).map_err(|e| e.to_string())?;
    let odom = Odometry {
        orientation_xyzw: [0.0, 0.0, 0.0, 1.0],
        velocity_mps: [cfg.flight.speed_mps, 0.0, 0.0],
        ..Odometry::default()
    };
    let warm = 1_000_000_000 / h_ns;
    let steps = 4_000_000_000 / h_ns;
    let (mut fx, mut fz, mut my, mut flap) = (Vec::new(), 0.0, 0.0, 0.0);
    let (mut twist, mut gamma) = (Vec::new(), Vec::new());
    let (mut a_max, mut a_min, mut tw_max) = (f64::MIN, f64::MAX, 0.0f64);
    for k in 0..warm + steps {
        let t_ns = k * h_ns;
        let j = flow(cfg, t_ns);
        let out = wing.respond(&j, &odom);
        if k >= warm {
            let l = j.lambda_rad;
            fx.push((l, out.wrench.force_n[0]));
            fz += out.wrench.force_n[2];
            my += out.wrench.torque_nm[1];
            flap += out.state.flap_power_w;
            twist.push((l, out.state.twist_tip_rad));
            gamma.push((l, j.gamma_rad[0]));
            a_max = a_max.max(out.state.alpha_tip_rad);
            a_min = a_min.min(out.state.alpha_tip_rad);
            tw_max = tw_max.max(out.state.twist_tip_rad.abs());
        }
        wing.advance(h_ns).map_err(|e| e.to_string())?;
    }
    let n = steps as f64;
    let mean_fx = fx.iter().map(|p| p.1).sum::<f64>() / n;
    let (c1, s1) = harmonic(&fx, 1.0);
    let (c2, s2) = harmonic(&fx, 2.0);
    let (tc, ts) = harmonic(&twist, 1.0);
    let (gc, gs) = harmonic(&gamma, 1.0);
    // Phase of a·cos λ + b·sin λ is atan2(a, b) relative to sin λ; lag = phase(γ1) − phase(θ).
    let lag = ((gc.atan2(gs) - tc.atan2(ts)).to_degrees() + 540.0) % 360.0 - 180.0;
    let p_flap = flap / n;
    Ok(Stats {
        mean_fx_n: mean_fx,
        mean_fz_n: fz / n,
        mean_my_nm: my / n,
        fx_1f_n: c1.hypot(s1),
        fx_2f_n: c2.hypot(s2),
        alpha_tip_range_deg: (a_min.to_degrees(), a_max.to_degrees()),
        twist_tip_peak_deg: tw_max.to_degrees(),
        twist_tip_1f_deg: tc.hypot(ts).to_degrees(),
        twist_lag_deg: lag,
        p_flap_w: p_flap,
        efficiency: mean_fx * cfg.flight.speed_mps / p_flap,
    })
}

fn print(label: &str, s: &Stats) {
    println!("{label}:");
    println!(
        "  mean Fx {:+.4} N, mean Fz {:+.4} N, mean My {:+.5} N·m (one half-wing)",
        s.mean_fx_n, s.mean_fz_n, s.mean_my_nm
    );
    println!(
        "  Fx harmonics: 1f {:.4} N, 2f {:.4} N",
        s.fx_1f_n, s.fx_2f_n
    );
    println!(
        "  tip α range {:+.1}° .. {:+.1}°, tip twist peak {:.2}°, 1st harmonic {:.2}°",
        s.alpha_tip_range_deg.0, s.alpha_tip_range_deg.1, s.twist_tip_peak_deg, s.twist_tip_1f_deg
    );
    // The paper's twist ε = −θt is half a turn from θt.
    let lag_eps = (s.twist_lag_deg + 360.0) % 360.0 - 180.0;
    println!(
        "  first harmonics: θt lags γ1 by {:+.0}°, the paper's ε = −θt lags γ1 by {lag_eps:+.0}°",
        s.twist_lag_deg
    );
    println!(
        "  P_flap {:.3} W, η = mean Fx·V / P_flap = {:.3}",
        s.p_flap_w, s.efficiency
    );
}

fn main() {
    let base = Config::default();
    let mut rigid = base.clone();
    rigid.wing.torsion = TorsionMode::Rigid;
    let mut paper = base.clone();
    paper.aero.projection = Projection::Paper;
    let mut straight = base.clone();
    straight.kinematics.amplitude_outer_deg = 0.0;
    let mut literal = base.clone();
    literal.wing.torsional_stiffness_nm2 = 2.5e-3;
    let cases = [
        ("modal (default, GJ = 0.25 N·m²)", base),
        ("rigid", rigid),
        ("modal, paper projection", paper),
        (
            "modal, straight wing (A2 = 0: both sections at γ1)",
            straight,
        ),
        (
            "modal, GJ = 2.5e-3 N·m² (25 N·cm² taken literally)",
            literal,
        ),
    ];
    for (label, cfg) in cases {
        match measure(&cfg) {
            Ok(s) => print(label, &s),
            Err(e) => {
                eprintln!("{label}: {e}");
                std::process::exit(1);
            }
        }
    }
    println!("\nGJ sweep (modal, otherwise nominal), one half-wing:");
    println!("  GJ N·m²   mean Fx N   tip α max °   tip twist max °   θt lag °      η");
    for gj in [0.02, 0.05, 0.1, 0.15, 0.25, 0.5, 1.0] {
        let mut cfg = Config::default();
        cfg.wing.torsional_stiffness_nm2 = gj;
        match measure(&cfg) {
            Ok(s) => println!(
                "  {gj:<8} {:>+10.4} {:>13.1} {:>17.1} {:>10.0} {:>7.3}",
                s.mean_fx_n,
                s.alpha_tip_range_deg.1,
                s.twist_tip_peak_deg,
                s.twist_lag_deg,
                s.efficiency
            ),
            Err(e) => eprintln!("GJ {gj}: {e}"),
        }
    }
}
