//! The metrics table and the JSON report.

use std::path::Path;

use anyhow::Context;
use ornithopter_aggregator::Aggregator;
use ornithopter_msgs::CycleMetrics;
use serde::Serialize;

use crate::error::CliError;

/// Prints one line per cycle and the audit.
pub fn print_table(agg: &Aggregator) {
    println!(
        "{:>5} {:>8} {:>7} {:>9} {:>9} {:>9} {:>8} {:>8} {:>7} {:>8} {:>6}",
        "cycle",
        "t_end_s",
        "f_hz",
        "Fx_N",
        "Fz_N",
        "My_Nm",
        "Pflap_W",
        "Puse_W",
        "eta",
        "Pelec_W",
        "steady"
    );
    for c in agg.cycles() {
        println!(
            "{:>5} {:>8.4} {:>7.3} {:>9.4} {:>9.4} {:>9.5} {:>8.3} {:>8.3} {:>7.4} {:>8.3} {:>6}",
            c.cycle,
            c.t_end_s,
            c.frequency_hz,
            c.mean_fx_n,
            c.mean_fz_n,
            c.mean_my_nm,
            c.p_flap_w,
            c.p_useful_w,
            c.efficiency,
            c.p_elec_w,
            if c.steady { "yes" } else { "no" }
        );
    }
    let audit = agg.audit();
    println!(
        "energy audit: in {:.6} J, residual {:.3e} (relative); hinge bond mismatch {:.3e}",
        audit.energy_in_j(),
        audit.residual(),
        audit.hinge_bond_mismatch()
    );
    match agg.last_cycle() {
        Some(c) => println!(
            "last cycle: mean Fx {:.4} N, mean Fz {:.4} N, P_flap {:.3} W, P_useful {:.3} W, efficiency {:.4}, drivetrain efficiency {:.4}{}",
            c.mean_fx_n,
            c.mean_fz_n,
            c.p_flap_w,
            c.p_useful_w,
            c.efficiency,
            c.drivetrain_efficiency,
            if c.steady { " (steady)" } else { " (not steady yet)" }
        ),
        None => println!("no complete flapping cycle in this run"),
    }
}

#[derive(Serialize)]
struct Report<'a> {
    cycles: &'a [CycleMetrics],
    steady: Option<&'a CycleMetrics>,
    energy_audit_residual: f64,
    energy_in_j: f64,
    hinge_bond_mismatch: f64,
}

/// Writes `{"cycles": [...], "steady": {...}, "energy_audit_residual": ...}`.
pub fn write_json(path: &Path, agg: &Aggregator) -> Result<(), CliError> {
    let audit = agg.audit();
    let report = Report {
        cycles: agg.cycles(),
        steady: agg.last_cycle(),
        energy_audit_residual: audit.residual(),
        energy_in_j: audit.energy_in_j(),
        hinge_bond_mismatch: audit.hinge_bond_mismatch(),
    };
    let text = serde_json::to_string_pretty(&report).map_err(CliError::failed)?;
    create_parent_dir(path)?;
    std::fs::write(path, text)
        .with_context(|| format!("cannot write {}", path.display()))
        .map_err(CliError::bad)
}

/// Creates the directory an output file goes into, so `--json out/a.json` works in a fresh tree.
pub fn create_parent_dir(path: &std::path::Path) -> Result<(), CliError> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create {}", dir.display()))
            .map_err(CliError::bad),
        _ => Ok(()),
    }
}
