//! The drivetrain's exact state at a step boundary, for coordinated checkpoints: what
//! [`Drivetrain::save_state`] returns and [`Drivetrain::restore_state`] takes back. Only what
//! the run changes is kept (time, the integrated state, the held efforts, the commanded
//! voltage, the integrators' memory and counters); everything built from the `Config` (the
//! mechanism, its tables, the motor constants, the integrators' tolerances) is rebuilt by
//! [`Drivetrain::new`] and not saved. Restoring a saved state into a drivetrain built from the
//! same config continues bit for bit as the original would have.

use serde::{Deserialize, Serialize};

use crate::ode::DIM;
use crate::{Drivetrain, Integrator};

/// The run-dependent state of a [`Drivetrain`] (every float kept to the bit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DrivetrainState {
    /// Time of the state, ns.
    pub time_ns: i64,
    /// λ, λ̇, I, speed-loop integral and the four energy accounts (SI).
    pub y: [f64; DIM],
    /// Hinge efforts of the last step, N·m.
    pub q_nm: [f64; 2],
    /// Start of the last step, ns (absent before the first): with `q_nm`, the earlier point
    /// of the next step's backward difference.
    #[serde(default)]
    pub q_time_ns: Option<i64>,
    /// Commanded terminal voltage (`voltage` drive), V.
    pub voltage_v: f64,
    /// End of the armature transient the adaptive scheme resolves, ns.
    pub settle_until_ns: i64,
    /// Next sub-step of the adaptive scheme, s.
    pub adaptive_next_s: f64,
    /// Accepted and rejected sub-steps of the adaptive scheme.
    pub adaptive_counts: [u64; 2],
    /// Sub-steps taken by the fixed-step scheme.
    pub fixed_taken: u64,
    /// Whether [`Integrator::Adaptive`] was chosen.
    pub adaptive_only: bool,
}

impl Drivetrain {
    /// The state at the current step (see the module doc).
    pub fn save_state(&self) -> DrivetrainState {
        DrivetrainState {
            time_ns: self.time_ns,
            y: self.y,
            q_nm: self.q_nm,
            q_time_ns: self.q_time_ns,
            voltage_v: self.controller.voltage_v,
            settle_until_ns: self.settle_until_ns,
            adaptive_next_s: self.adaptive.h_next_s,
            adaptive_counts: [self.adaptive.accepted, self.adaptive.rejected],
            fixed_taken: self.exponential.taken,
            adaptive_only: self.integrator == Integrator::Adaptive,
        }
    }

    /// Puts this drivetrain (built from the run's config) back into `state`.
    pub fn restore_state(&mut self, state: &DrivetrainState) {
        self.time_ns = state.time_ns;
        self.y = state.y;
        self.q_nm = state.q_nm;
        self.q_time_ns = state.q_time_ns;
        self.controller.voltage_v = state.voltage_v;
        self.settle_until_ns = state.settle_until_ns;
        self.adaptive.h_next_s = state.adaptive_next_s;
        [self.adaptive.accepted, self.adaptive.rejected] = state.adaptive_counts;
        self.exponential.taken = state.fixed_taken;
        self.integrator = if state.adaptive_only {
            Integrator::Adaptive
        } else {
            Integrator::Default
        };
        self.sync_pose();
    }
}

#[cfg(test)]
mod tests {
    use ornithopter_config::{Config, DriveMode};
    use ornithopter_msgs::{HingeEffort, Side};

    use crate::Drivetrain;

    fn effort(k: i64) -> HingeEffort {
        // A smooth, step-dependent load so the integrators see changing inputs.
        let t = k as f64 * 1e-3;
        HingeEffort {
            stamp_ns: 0,
            q_nm: [0.002 * (9.0 * t).sin(), -0.001 * (5.0 * t).cos()],
        }
    }

    /// Run N steps, save, run M, restore into a fresh drivetrain, run the same M again: the
    /// flows and reports of the M steps are equal bit for bit (`==` on f64 after
    /// `to_bits`), in every drive mode. The voltage is changed after the save, so the
    /// restored drivetrain must also have kept the armature-transient bookkeeping. If the
    /// state missed any field the run depends on, the two continuations would differ.
    #[test]
    fn save_run_restore_rerun_is_bit_identical() {
        for mode in [DriveMode::Ideal, DriveMode::Voltage, DriveMode::Speed] {
            let mut cfg = Config::default();
            cfg.drive.mode = mode;
            let h = cfg.step_ns();
            let mut a = Drivetrain::new(Side::Left, &cfg).unwrap();
            for k in 0..40 {
                a.advance(&effort(k), h).unwrap();
            }
            let saved = a.save_state();
            let run = |d: &mut Drivetrain| {
                d.set_voltage(4.5);
                (40..70)
                    .map(|k| {
                        d.advance(&effort(k), h).unwrap();
                        let (f, s) = (d.flow(), d.state());
                        let mut bits = vec![f.lambda_rad.to_bits(), f.dlambda_radps.to_bits()];
                        bits.extend(f.gamma_rad.map(f64::to_bits));
                        bits.extend([s.current_a, s.energy_in_j, s.voltage_v].map(f64::to_bits));
                        (f.stamp_ns, bits, d.substeps())
                    })
                    .collect::<Vec<_>>()
            };
            let first = run(&mut a);
            let mut b = Drivetrain::new(Side::Left, &cfg).unwrap();
            b.restore_state(&saved);
            assert_eq!(b.save_state(), saved, "{mode:?}");
            let second = run(&mut b);
            assert_eq!(first, second, "{mode:?}");
        }
    }
}
