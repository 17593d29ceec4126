//! Time-history records: one CSV row per lock-step frame.
//!
//! Floats are written in Rust's shortest round-trip form, so a CSV read back gives the exact
//! f64 values and two runs can be compared bit for bit through their CSV files.

use std::fmt::Write;

use ornithopter_msgs::StepFrame;

use crate::NetLoads;

/// Column names of the CSV, in order (the contract columns of docs/architecture.md
/// "Command-line contract" first).
pub const COLUMNS: &[&str] = &[
    "t_s",
    "gamma1_l_rad",
    "gamma2_l_rad",
    "dgamma1_l_radps",
    "dgamma2_l_radps",
    "fx_wings_n",
    "fz_wings_n",
    "fx_n",
    "fz_n",
    "my_nm",
    "q1_l_nm",
    "q2_l_nm",
    "p_flap_w",
    "alpha_tip_l_rad",
    "twist_tip_l_rad",
    "voltage_l_v",
    "current_l_a",
    "lambda_l_rad",
    "p_useful_w",
    "p_elec_w",
    "fy_n",
    "mx_nm",
    "mz_nm",
    "gamma1_r_rad",
    "gamma2_r_rad",
    "q1_r_nm",
    "q2_r_nm",
    "alpha_tip_r_rad",
    "twist_tip_r_rad",
    "voltage_r_v",
    "current_r_a",
    "lambda_r_rad",
    "dlambda_l_radps",
    "vx_mps",
    "vz_mps",
    "wy_radps",
    "x_m",
    "z_m",
    "pitch_rad",
    "attached_tip_l",
];

/// The header line (no newline).
pub fn header() -> String {
    COLUMNS.join(",")
}

/// Values of one row in [`COLUMNS`] order.
pub fn row_values(frame: &StepFrame) -> [f64; 40] {
    let loads = NetLoads::of(frame);
    let [jl, jr] = &frame.joints;
    let [ml, mr] = &frame.motors;
    let [wl, wr] = &frame.wings;
    let v = frame.odometry.velocity_mps;
    [
        frame.stamp_ns as f64 * 1e-9,
        jl.gamma_rad[0],
        jl.gamma_rad[1],
        jl.dgamma_radps[0],
        jl.dgamma_radps[1],
        loads.wings_force_n[0],
        loads.wings_force_n[2],
        loads.force_n[0],
        loads.force_n[2],
        loads.torque_nm[1],
        wl.hinge.q_nm[0],
        wl.hinge.q_nm[1],
        wl.state.flap_power_w + wr.state.flap_power_w,
        wl.state.alpha_tip_rad,
        wl.state.twist_tip_rad,
        ml.voltage_v,
        ml.current_a,
        jl.lambda_rad,
        loads.force_n[0] * v[0],
        ml.electrical_power_w + mr.electrical_power_w,
        loads.force_n[1],
        loads.torque_nm[0],
        loads.torque_nm[2],
        jr.gamma_rad[0],
        jr.gamma_rad[1],
        wr.hinge.q_nm[0],
        wr.hinge.q_nm[1],
        wr.state.alpha_tip_rad,
        wr.state.twist_tip_rad,
        mr.voltage_v,
        mr.current_a,
        jr.lambda_rad,
        jl.dlambda_radps,
        v[0],
        v[2],
        frame.odometry.angular_velocity_radps[1],
        frame.odometry.position_m[0],
        frame.odometry.position_m[2],
        frame.body.euler_rad[1],
        wl.state.attached_tip,
    ]
}

/// Appends one CSV row (with newline) to `out`.
pub fn write_row(out: &mut String, frame: &StepFrame) {
    let values = row_values(frame);
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        // Writing to a String cannot fail.
        let _ = write!(out, "{v}");
    }
    out.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_match_values_and_contract() {
        assert_eq!(COLUMNS.len(), row_values(&StepFrame::default()).len());
        let contract = "t_s,gamma1_l_rad,gamma2_l_rad,dgamma1_l_radps,dgamma2_l_radps,fx_wings_n,fz_wings_n,fx_n,fz_n,my_nm,q1_l_nm,q2_l_nm,p_flap_w,alpha_tip_l_rad,twist_tip_l_rad,voltage_l_v,current_l_a,lambda_l_rad";
        assert!(header().starts_with(contract));
    }

    /// Shortest round-trip formatting: parsing the text gives the same bits.
    #[test]
    fn rows_round_trip_exactly() {
        let mut frame = StepFrame::default();
        frame.joints[0].gamma_rad[0] = 0.1 + 0.2;
        frame.motors[0].current_a = 1.0 / 3.0;
        let mut s = String::new();
        write_row(&mut s, &frame);
        let parsed: Vec<f64> = s.trim().split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(parsed[1].to_bits(), (0.1f64 + 0.2).to_bits());
        assert_eq!(parsed[16].to_bits(), (1.0f64 / 3.0).to_bits());
    }
}
