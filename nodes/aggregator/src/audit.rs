//! The energy audit of the drivetrains (docs/model.md "Performance").
//!
//! Per drivetrain: electrical energy in = resistive loss + friction loss + change of stored
//! energy (magnetic + kinetic) + work done on the air through the hinges. The motor node
//! integrates these accounts alongside its state; the audit checks that they close.

use ornithopter_msgs::{MotorState, StepFrame};

/// Residual of one drivetrain's balance, J: in − losses − Δstored − flap work.
pub fn drivetrain_residual(initial: &MotorState, now: &MotorState) -> f64 {
    (now.energy_in_j - initial.energy_in_j)
        - (now.resistive_loss_j - initial.resistive_loss_j)
        - (now.friction_loss_j - initial.friction_loss_j)
        - (now.stored_energy_j - initial.stored_energy_j)
        - (now.flap_work_j - initial.flap_work_j)
}

/// Running audit since the first frame (run-dependent throughout: part of the aggregator's
/// checkpoint).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EnergyAudit {
    initial: Option<[MotorState; 2]>,
    latest: [MotorState; 2],
    /// Wing-side flap energy ∫P_flap dt (trapezoid over the frames), J, [left, right].
    wing_flap_energy_j: [f64; 2],
    last_flap_w: [f64; 2],
    last_t_s: f64,
    /// Hinge-bond work as the wings saw it, J, [left, right] (`docs/coupling.md`, "Energy"):
    /// −Σ Q_k·(γ̃_{k+1} − γ̃_k) with the efforts held over each step, or, where the
    /// mechanism takes them linear over the step (`linear_efforts`), that plus the work of
    /// the ramp, −Σ Q̇_k·∫τ·γ̃̇ dτ.
    seen_flap_work_j: [f64; 2],
    /// Efforts and seen flows of the previous frame.
    last_seen: Option<[([f64; 2], [f64; 2]); 2]>,
    /// Whether the mechanisms take the hinge efforts linear over each step (the `voltage`
    /// and `speed` drives; the `ideal` drive holds them in its accounts).
    #[serde(default)]
    linear_efforts: bool,
    /// The seen flap rates γ̃̇ of the previous frame, rad/s, [left, right].
    #[serde(default)]
    last_seen_rates: [[f64; 2]; 2],
    /// The efforts of the frame before the previous one and the time between the two, s
    /// (the backward difference Q̇ of the previous step), [left, right].
    #[serde(default)]
    earlier_efforts: Option<([[f64; 2]; 2], f64)>,
}

impl EnergyAudit {
    /// An audit of mechanisms that take the hinge efforts linear over each step
    /// (`linear_efforts`) or hold them.
    pub fn new(linear_efforts: bool) -> Self {
        Self {
            linear_efforts,
            ..Self::default()
        }
    }

    pub(crate) fn ingest(&mut self, frame: &StepFrame) {
        let t = frame.stamp_ns as f64 * 1e-9;
        if self.initial.is_none() {
            self.initial = Some(frame.motors);
        } else {
            let dt = t - self.last_t_s;
            for i in 0..2 {
                self.wing_flap_energy_j[i] +=
                    0.5 * dt * (self.last_flap_w[i] + frame.wings[i].state.flap_power_w);
            }
        }
        for i in 0..2 {
            self.last_flap_w[i] = frame.wings[i].state.flap_power_w;
        }
        if let Some(prev) = &self.last_seen {
            let h = t - self.last_t_s;
            for (i, (q, g)) in prev.iter().enumerate() {
                let now = frame.seen_joints[i].gamma_rad;
                self.seen_flap_work_j[i] -= q[0] * (now[0] - g[0]) + q[1] * (now[1] - g[1]);
                // The ramp Q̇·τ of the step: ∫₀ʰ τ·γ̇ dτ = h·Δγ/2 + h²·(γ̇(h) − γ̇(0))/12 for
                // γ the cubic through both ends' values and rates (exact to O(h⁵)).
                if let (true, Some((before, dt))) = (self.linear_efforts, &self.earlier_efforts) {
                    let rates = frame.seen_joints[i].dgamma_radps;
                    let r0 = self.last_seen_rates[i];
                    for j in 0..2 {
                        let q_rate = (q[j] - before[i][j]) / dt;
                        let ramp = 0.5 * h * (now[j] - g[j]) + h * h * (rates[j] - r0[j]) / 12.0;
                        self.seen_flap_work_j[i] -= q_rate * ramp;
                    }
                }
            }
            let efforts = [prev[0].0, prev[1].0];
            self.earlier_efforts = (h > 0.0).then_some((efforts, h));
        }
        self.last_seen =
            Some([0, 1].map(|i| (frame.wings[i].hinge.q_nm, frame.seen_joints[i].gamma_rad)));
        self.last_seen_rates = [0, 1].map(|i| frame.seen_joints[i].dgamma_radps);
        self.last_t_s = t;
        self.latest = frame.motors;
    }

    /// Energy into both drivetrains since the first frame, J.
    pub fn energy_in_j(&self) -> f64 {
        match &self.initial {
            Some(init) => (0..2)
                .map(|i| self.latest[i].energy_in_j - init[i].energy_in_j)
                .sum(),
            None => 0.0,
        }
    }

    /// Sum of both drivetrains' residuals, J.
    pub fn residual_j(&self) -> f64 {
        match &self.initial {
            Some(init) => (0..2)
                .map(|i| drivetrain_residual(&init[i], &self.latest[i]))
                .sum(),
            None => 0.0,
        }
    }

    /// |residual| / |energy in| (0 before any energy has flowed).
    pub fn residual(&self) -> f64 {
        let e_in = self.energy_in_j().abs();
        if e_in == 0.0 {
            0.0
        } else {
            self.residual_j().abs() / e_in
        }
    }

    /// Work on the air as the mechanisms integrated it, J (both wings).
    pub fn mechanism_flap_work_j(&self) -> f64 {
        match &self.initial {
            Some(init) => (0..2)
                .map(|i| self.latest[i].flap_work_j - init[i].flap_work_j)
                .sum(),
            None => 0.0,
        }
    }

    /// Work on the air as the wings reported it (trapezoid of P_flap over frames), J.
    pub fn wing_flap_work_j(&self) -> f64 {
        self.wing_flap_energy_j.iter().sum()
    }

    /// Hinge-bond work the wings' efforts did along the flows the wings were given, J (both).
    pub fn seen_flap_work_j(&self) -> f64 {
        self.seen_flap_work_j.iter().sum()
    }

    /// Energy the exchange-step coupling created on the hinge bonds, J: the work the air
    /// received as the wings saw the bond, less the work the mechanisms did. 0 to rounding
    /// with the per-step exchange and wherever the predicted flows are exact.
    pub fn coupling_energy_j(&self) -> f64 {
        self.seen_flap_work_j() - self.mechanism_flap_work_j()
    }

    /// Relative mismatch of the hinge bond's two ends: the coupling error of the lock-step.
    pub fn hinge_bond_mismatch(&self) -> f64 {
        let mech = self.mechanism_flap_work_j();
        if mech == 0.0 {
            0.0
        } else {
            (mech - self.wing_flap_work_j()).abs() / mech.abs()
        }
    }
}
