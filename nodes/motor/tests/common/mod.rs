//! Shared helpers of the drivetrain tests: configs from overrides, runs with a damper load.
#![allow(dead_code)]

use ornithopter_config::{Config, Overrides};
use ornithopter_motor::Drivetrain;
use ornithopter_msgs::{HingeEffort, MotorState};

/// Default lock-step step, ns (0.5 ms).
pub const H_NS: i64 = 500_000;

/// The defaults with `KEY=VALUE` overrides applied.
pub fn config(sets: &[&str]) -> Config {
    let overrides = Overrides::parse_all(sets).expect("overrides parse");
    Config::from_overrides(&overrides).expect("config valid")
}

/// Every drive mode on both mechanisms: (drive mode, mechanism, the defaults with them).
pub fn every_drive_and_mechanism() -> Vec<(&'static str, &'static str, Config)> {
    let mut out = Vec::new();
    for mode in ["ideal", "voltage", "speed"] {
        for mechanism in ["harmonic", "linkage"] {
            let sets = [
                format!("drive.mode={mode}"),
                format!("kinematics.mode={mechanism}"),
            ];
            out.push((mode, mechanism, config(&[&sets[0], &sets[1]])));
        }
    }
    out
}

/// Viscous hinge dampers Q = −c·γ̇ (N·m·s/rad), from the flow at the step time.
pub fn damper(d: &Drivetrain, c: [f64; 2]) -> HingeEffort {
    let f = d.flow();
    HingeEffort {
        stamp_ns: f.stamp_ns,
        q_nm: [-c[0] * f.dgamma_radps[0], -c[1] * f.dgamma_radps[1]],
    }
}

/// Runs `steps` lock-step steps against the dampers; returns the motor state of every step.
pub fn run_damped(d: &mut Drivetrain, c: [f64; 2], steps: usize) -> Vec<MotorState> {
    let mut out = Vec::with_capacity(steps + 1);
    for _ in 0..steps {
        out.push(d.state());
        let q = damper(d, c);
        d.advance(&q, H_NS).expect("finite");
    }
    out.push(d.state());
    out
}

/// The aggregator's balance: in − resistive − friction − Δstored − flap work, J.
pub fn residual_j(first: &MotorState, last: &MotorState) -> f64 {
    (last.energy_in_j - first.energy_in_j)
        - (last.resistive_loss_j - first.resistive_loss_j)
        - (last.friction_loss_j - first.friction_loss_j)
        - (last.stored_energy_j - first.stored_energy_j)
        - (last.flap_work_j - first.flap_work_j)
}
