//! Synthesises the linkage for the kinematics targets and prints its lengths and the harmonic
//! approximation's error against it, max |γ_link − γ_harm| / A over a cycle.
//!
//! `cargo run -p ornithopter_motor --example linkage_error [-- KEY=VALUE ...]`
//! (e.g. `kinematics.amplitude_outer_deg=35`).

use ornithopter_config::{Config, Overrides};
use ornithopter_motor::linkage::Linkage;
use ornithopter_motor::synthesis::Targets;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let cfg = Config::from_overrides(&Overrides::parse_all(&args)?)?;
    let t = Targets::from_config(&cfg);
    let l = Linkage::from_config(&cfg)?;
    let g = l.geometry();
    let k = &cfg.kinematics;
    println!(
        "targets: A1 = {}°, A2 = {}°, Ω = {}°, fold = {}°",
        k.amplitude_inner_deg, k.amplitude_outer_deg, k.phase_deg, k.fold_deg
    );
    println!(
        "fixed:   e = {} m, h = {} m, l1 = {} m, l2 = {} m, β = {}°, L1 = {} m",
        g.ground_e_m,
        g.ground_h_m,
        g.rocker_m[0],
        g.rocker_m[1],
        g.outer_arm_angle_rad.to_degrees(),
        g.inner_length_m
    );
    println!(
        "chosen:  r1 = {:.9} m, d1 = {:.9} m, r2 = {:.9} m, φp = {:.6}°, d2 = {:.9} m, datum λ0 = {:.4}°",
        g.crank_radius_m[0],
        g.coupler_m[0],
        g.crank_radius_m[1],
        g.pin_phase_rad.to_degrees(),
        g.coupler_m[1],
        l.datum_rad().to_degrees()
    );
    let e = l.harmonic_error(&t);
    println!(
        "harmonic approximation error max|γ_link − γ_harm|/A: γ1 {:.2} %, γ2 {:.2} %",
        100.0 * e[0],
        100.0 * e[1]
    );
    Ok(())
}
