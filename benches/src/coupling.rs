//! Accuracy of the exchange-step coupling against the per-step exchange (`docs/coupling.md`).
//!
//! A case runs at one integration step h twice: with the per-step exchange (H = h, the
//! reference) and with an exchange step H = M·h under a scheme. Cycles are cut by the
//! aggregator as in `ornithopter run`; the same cycles (by index, after the start-up
//! transient) are compared. Each quantity's error is the largest deviation of its cycle mean
//! over the compared cycles, relative to the rms of the quantity's instantaneous signal over
//! those cycles in the reference run (for η, a cycle quantity with no instantaneous signal:
//! relative to |η| of the reference).

use ornithopter_aggregator::{Aggregator, NetLoads};
use ornithopter_config::{Config, Coupling, Overrides};
use ornithopter_lockstep::{run_embedded, Control};
use ornithopter_msgs::CycleMetrics;

/// Quantities compared, in the order of [`CaseRun::means`].
pub const QUANTITIES: [&str; 6] = ["Fx", "Fz", "My", "P_flap", "P_elec", "eta"];
/// Run length of a case, s (15 cycles at 6 Hz).
pub const DURATION_S: f64 = 2.5;
/// First compared cycle (after the torsion and drive start-up).
pub const FIRST_CYCLE: usize = 7;
/// Compared cycles.
pub const CYCLES: usize = 6;

/// The cases of the accuracy requirement, and the full model of the speed target (both
/// wings' loads on the free body through the modal wing, the voltage drive and the linkage):
/// (name, overrides).
pub fn cases() -> Vec<(&'static str, Vec<&'static str>)> {
    vec![
        ("nominal", vec![]),
        (
            "voltage+linkage+modal",
            vec![
                "drive.mode=voltage",
                "kinematics.mode=linkage",
                "wing.torsion=modal",
            ],
        ),
        ("free body", vec!["body.mode=free"]),
        (
            "full model",
            vec![
                "drive.mode=voltage",
                "kinematics.mode=linkage",
                "wing.torsion=modal",
                "body.mode=free",
            ],
        ),
    ]
}

/// What one run gives the comparison.
#[derive(Debug, Clone)]
pub struct CaseRun {
    /// Cycle means of the compared cycles: Fx, Fz, My, P_flap, P_elec, η.
    pub means: Vec<[f64; 6]>,
    /// Rms of Fx, Fz, My, P_flap, P_elec over the compared cycles.
    pub rms: [f64; 5],
    /// Energy audit residual of the drivetrains at the end (relative to the energy in).
    pub audit_residual: f64,
    /// Energy the coupling created on the hinge bonds at the end, relative to the energy in.
    pub coupling_energy: f64,
}

fn means_of(c: &CycleMetrics) -> [f64; 6] {
    [
        c.mean_fx_n,
        c.mean_fz_n,
        c.mean_my_nm,
        c.p_flap_w,
        c.p_elec_w,
        c.efficiency,
    ]
}

/// The case's config at step `h_s` with exchange step `m`·h under `coupling`, `order`.
pub fn config(
    sets: &[&str],
    h_s: f64,
    m: u64,
    coupling: Coupling,
    order: u8,
) -> Result<Config, String> {
    let mut cfg = Config::from_overrides(&Overrides::parse_all(sets).map_err(|e| e.to_string())?)
        .map_err(|e| e.to_string())?;
    cfg.sim.step_s = h_s;
    cfg.sim.duration_s = DURATION_S;
    cfg.sim.exchange_step_s = (m as i64 * cfg.sim.step_ns()) as f64 * 1e-9;
    cfg.sim.coupling = coupling;
    cfg.sim.coupling_order = order;
    cfg.validate().map_err(|e| e.to_string())?;
    Ok(cfg)
}

/// Runs `cfg` embedded and collects what the comparison needs.
pub fn run(cfg: &Config) -> Result<CaseRun, String> {
    let mut agg = Aggregator::new(cfg);
    // Instantaneous signals with the cycle index they fall in (cycles closed so far).
    let mut samples: Vec<(usize, [f64; 5])> = Vec::new();
    run_embedded(cfg, &mut |f| {
        let cycle = agg.cycles().len();
        let loads = NetLoads::of(f);
        let p_flap = f.wings[0].state.flap_power_w + f.wings[1].state.flap_power_w;
        let p_elec = f.motors[0].electrical_power_w + f.motors[1].electrical_power_w;
        samples.push((
            cycle,
            [
                loads.force_n[0],
                loads.force_n[2],
                loads.torque_nm[1],
                p_flap,
                p_elec,
            ],
        ));
        agg.ingest(f);
        Control::Continue
    })
    .map_err(|e| e.to_string())?;
    let means: Vec<[f64; 6]> = agg
        .cycles()
        .iter()
        .skip(FIRST_CYCLE)
        .take(CYCLES)
        .map(means_of)
        .collect();
    if means.len() < CYCLES {
        return Err(format!(
            "only {} cycles closed, {} needed",
            agg.cycles().len(),
            FIRST_CYCLE + CYCLES
        ));
    }
    // While cycle i runs, i cycles have closed (i ≥ 1; before cycle 0 the start-up part
    // also counts 0): the compared cycles are those seen with FIRST_CYCLE.. closed.
    let span = FIRST_CYCLE..FIRST_CYCLE + CYCLES;
    let mut sum = [0.0; 5];
    let mut count = 0usize;
    for (c, s) in &samples {
        if span.contains(c) {
            for (acc, v) in sum.iter_mut().zip(s) {
                *acc += v * v;
            }
            count += 1;
        }
    }
    let rms = sum.map(|s| (s / count.max(1) as f64).sqrt());
    let audit = agg.audit();
    let e_in = audit.energy_in_j().abs();
    Ok(CaseRun {
        means,
        rms,
        audit_residual: audit.residual(),
        coupling_energy: if e_in > 0.0 {
            audit.coupling_energy_j() / e_in
        } else {
            0.0
        },
    })
}

/// Errors of `run` against `reference`: per quantity, the largest deviation of a compared
/// cycle mean relative to the reference's rms (|η| for η).
pub fn errors(reference: &CaseRun, run: &CaseRun) -> [f64; 6] {
    let mut out = [0.0f64; 6];
    for (r, c) in reference.means.iter().zip(&run.means) {
        for q in 0..6 {
            let scale = if q < 5 { reference.rms[q] } else { r[5].abs() };
            let e = if scale > 0.0 {
                (c[q] - r[q]).abs() / scale
            } else {
                (c[q] - r[q]).abs()
            };
            out[q] = out[q].max(e);
        }
    }
    out
}
