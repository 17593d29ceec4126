//! The wing's exact state at a step boundary, for coordinated checkpoints
//! ([`Wing::save_state`], [`Wing::restore_state`]): the torsion modes and their energy
//! accounts, the forcing history the linear extrapolation of the next `advance` uses, the
//! sums and inputs of the last `respond`, and the time. The strip table, the lanes, the
//! aerodynamic model and the propagators follow from the `Config` and are not saved.

use ornithopter_msgs::{reflected_load, JointFlow, Odometry, STRIPS, TORSION_MODES};
use serde::{Deserialize, Serialize};

use crate::aero::LoadTotals;
use crate::torsion::TorsionState;
use crate::{SeparationLag, StepMean, Wing};

/// The run-dependent state of a [`Wing`] (every float kept to the bit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WingSnapshot {
    /// Time of the torsion state, ns.
    pub time_ns: i64,
    /// Modes (absent for a rigid wing).
    pub torsion: Option<TorsionState>,
    /// Inputs of the last `respond`: flows, odometry and strip twists (rad).
    pub last_inputs: Option<(JointFlow, Odometry, [f64; STRIPS])>,
    /// Sums of the last `respond`: force (N), torque (N·m), hinge efforts (N·m), modal
    /// forcing (N·m).
    pub totals: ([f64; 3], [f64; 3], [f64; 2], [f64; TORSION_MODES]),
    /// Modal forcing of the last `respond` (N·m) and its stamp (ns).
    pub forcing: ([f64; TORSION_MODES], Option<i64>),
    /// Forcing at the start of the last `advance` (N·m) and its stamp (ns).
    pub prev_forcing: ([f64; TORSION_MODES], Option<i64>),
    /// The lagged separation (absent for the quasi-steady model).
    #[serde(default)]
    pub separation: Option<SeparationLag>,
    /// The step mean's α history (absent with `aero.stall_sampling: point`).
    #[serde(default)]
    pub step_mean: Option<StepMean>,
}

impl WingSnapshot {
    /// The other half-wing's state in symmetric flight (the reflection y → −y, as
    /// `WingOutput::mirrored`): the same numbers but for the load sums, whose force changes
    /// sign in y and whose moment in x and z.
    pub fn mirrored(&self) -> Self {
        let (force, torque, q, modal) = self.totals;
        let (force, torque) = reflected_load(force, torque);
        Self {
            totals: (force, torque, q, modal),
            ..self.clone()
        }
    }
}

impl Wing {
    /// The state at the current step (see the module doc).
    pub fn save_state(&self) -> WingSnapshot {
        let t = &self.totals;
        WingSnapshot {
            time_ns: self.time_ns,
            torsion: self.torsion.as_ref().map(|m| m.accounts()),
            last_inputs: self.last_inputs,
            totals: (
                [t.force_n.x, t.force_n.y, t.force_n.z],
                [t.torque_nm.x, t.torque_nm.y, t.torque_nm.z],
                t.hinge_nm,
                t.modal_force_nm,
            ),
            forcing: (self.forcing_nm, self.forcing_stamp_ns),
            prev_forcing: (self.prev_forcing_nm, self.prev_stamp_ns),
            separation: self.lag,
            step_mean: self.step_mean,
        }
    }

    /// Puts this wing (built from the run's config) back into `state`. A saved torsion
    /// state is ignored by a rigid wing, and a modal wing given none keeps its own.
    pub fn restore_state(&mut self, state: &WingSnapshot) {
        self.time_ns = state.time_ns;
        if let (Some(m), Some(s)) = (self.torsion.as_mut(), &state.torsion) {
            m.restore_accounts(s);
        }
        self.last_inputs = state.last_inputs;
        let (f, m, q, modal) = state.totals;
        self.totals = LoadTotals {
            force_n: f.into(),
            torque_nm: m.into(),
            hinge_nm: q,
            modal_force_nm: modal,
        };
        (self.forcing_nm, self.forcing_stamp_ns) = state.forcing;
        (self.prev_forcing_nm, self.prev_stamp_ns) = state.prev_forcing;
        if let (Some(lag), Some(saved)) = (self.lag.as_mut(), &state.separation) {
            lag.state = saved.state;
            lag.used = saved.used;
            lag.used_prev_alpha_rad = saved.used_prev_alpha_rad;
            lag.alpha_rad = saved.alpha_rad;
            lag.prev_speed_mps = saved.prev_speed_mps;
        }
        if let (Some(m), Some(saved)) = (self.step_mean.as_mut(), &state.step_mean) {
            *m = *saved;
        }
    }
}

#[cfg(test)]
mod tests {
    use ornithopter_config::{Config, StallSampling, TorsionMode};
    use ornithopter_msgs::{JointFlow, Odometry, Side};

    use crate::Wing;

    fn flow(k: i64, h: i64) -> JointFlow {
        let t = k as f64 * h as f64 * 1e-9;
        let w = std::f64::consts::TAU * 6.0;
        JointFlow {
            stamp_ns: k * h,
            gamma_rad: [0.5 * (w * t).sin(), 0.6 * (w * t - 0.3).sin()],
            dgamma_radps: [0.5 * w * (w * t).cos(), 0.6 * w * (w * t - 0.3).cos()],
            lambda_rad: w * t,
            dlambda_radps: w,
        }
    }

    fn odom(k: i64, h: i64) -> Odometry {
        Odometry {
            stamp_ns: k * h,
            orientation_xyzw: [0.0, 0.0, 0.0, 1.0],
            velocity_mps: [3.0, 0.0, 0.1],
            ..Odometry::default()
        }
    }

    /// Run N steps, save, run M, restore into a fresh wing, run the same M again: every
    /// output of the M steps (efforts, wrench, tip angles, flap power) is equal bit for bit,
    /// modal and rigid, with the stall sampled at the instant and with the step mean. The
    /// modes, their energy accounts, the forcing history of the linear extrapolation and the
    /// step mean's α history all feed the next steps, so a field missing from the state
    /// changes the second run.
    #[test]
    fn save_run_restore_rerun_is_bit_identical() {
        let samplings = [StallSampling::Point, StallSampling::StepMean];
        for (torsion, sampling) in [TorsionMode::Modal, TorsionMode::Rigid]
            .into_iter()
            .flat_map(|t| samplings.map(|s| (t, s)))
        {
            let mut cfg = Config::default();
            cfg.wing.torsion = torsion;
            cfg.aero.stall_sampling = sampling;
            let h = cfg.step_ns();
            let mut a = Wing::new(Side::Right, &cfg).unwrap();
            for k in 0..50 {
                a.respond(&flow(k, h), &odom(k, h));
                a.advance(h).unwrap();
            }
            let saved = a.save_state();
            let run = |w: &mut Wing| {
                (50..90)
                    .map(|k| {
                        let out = w.respond(&flow(k, h), &odom(k, h));
                        w.advance(h).unwrap();
                        let energy = w.torsion().map_or(0.0, |t| t.energy_j() + t.aero_work_j());
                        format!("{out:?} {:016x}", energy.to_bits())
                    })
                    .collect::<Vec<_>>()
            };
            let first = run(&mut a);
            let mut b = Wing::new(Side::Right, &cfg).unwrap();
            b.restore_state(&saved);
            assert_eq!(b.save_state(), saved);
            assert_eq!(first, run(&mut b), "{torsion:?} {sampling:?}");
        }
    }
}
