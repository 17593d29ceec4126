//! The metric column names of `sweep.csv`, on their own so that the sweep tests read the
//! same list the table writes.

/// The metric columns after `status` and `reason`, in order: the fields of the steady
/// `CycleMetrics`, named as in `run --json`.
pub const METRICS: [&str; 13] = [
    "cycle",
    "t_start_s",
    "t_end_s",
    "frequency_hz",
    "mean_fx_n",
    "mean_fz_n",
    "mean_my_nm",
    "p_flap_w",
    "p_useful_w",
    "efficiency",
    "p_elec_w",
    "drivetrain_efficiency",
    "energy_audit_residual",
];
