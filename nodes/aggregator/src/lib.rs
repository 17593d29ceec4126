//! Aggregator node: cuts flapping cycles on the crank angle, computes the cycle means and
//! efficiencies of eq 67-70 (docs/model.md "Performance"), the power on every bond, and
//! the energy audit of the drivetrains.
//!
//! Input: one [`StepFrame`] per lock-step step, in step order (the same frames in the
//! embedded engine and on DDS). Output: a [`CycleMetrics`] each time a cycle closes, and a
//! [`PowerFlow`] per step.
#![warn(missing_docs)]

mod audit;
mod cycle;
pub mod record;

pub use audit::{drivetrain_residual, EnergyAudit};
pub use cycle::{CycleCutter, SIGNALS};

use ornithopter_config::Config;
use ornithopter_msgs::{CycleMetrics, PowerFlow, StepFrame};

/// Signal indices of the per-step values averaged over a cycle.
mod sig {
    pub const FX: usize = 0;
    pub const FZ: usize = 1;
    pub const MY: usize = 2;
    pub const P_FLAP: usize = 3;
    pub const P_USEFUL: usize = 4;
    pub const P_ELEC: usize = 5;
}

/// Net loads on the body at one step (wings + tail + fuselage drag), body frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NetLoads {
    /// Wings only: force, N.
    pub wings_force_n: [f64; 3],
    /// Wings only: moment about the CG, N·m.
    pub wings_torque_nm: [f64; 3],
    /// Wings + tail + drag: force, N.
    pub force_n: [f64; 3],
    /// Wings + tail: moment about the CG, N·m.
    pub torque_nm: [f64; 3],
}

impl NetLoads {
    /// Sums the loads of a frame.
    pub fn of(frame: &StepFrame) -> Self {
        let mut out = NetLoads::default();
        for w in &frame.wings {
            for i in 0..3 {
                out.wings_force_n[i] += w.wrench.force_n[i];
                out.wings_torque_nm[i] += w.wrench.torque_nm[i];
            }
        }
        for i in 0..3 {
            out.force_n[i] =
                out.wings_force_n[i] + frame.body.tail_force_n[i] + frame.body.drag_force_n[i];
            out.torque_nm[i] = out.wings_torque_nm[i] + frame.body.tail_torque_nm[i];
        }
        out
    }
}

/// The aggregator's state.
#[derive(Debug, Clone)]
pub struct Aggregator {
    cutter: CycleCutter,
    audit: EnergyAudit,
    resistance_ohm: f64,
    friction_nms_per_rad: f64,
    steady_tolerance: f64,
    previous: Option<(CycleMetrics, [f64; SIGNALS])>,
    /// Cycles closed so far (the index of the next).
    closed: u32,
    /// The cycles closed since construction or the last [`Aggregator::restore_state`]
    /// (none kept by a [`Aggregator::streaming`] one).
    cycles: Vec<CycleMetrics>,
    /// Whether closed cycles are kept in `cycles`.
    keeps_cycles: bool,
    last_flow: PowerFlow,
}

/// The aggregator's run-dependent state at a step boundary (a coordinated checkpoint):
/// the cycle cutter, the energy audit, the previous cycle (for the steady test), the number
/// of cycles closed and the last power flow. The list of closed cycles is not part of it
/// (it grows with the run; the DDS node publishes each cycle as it closes), nor are the
/// constants from the `Config`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AggregatorState {
    cutter: CycleCutter,
    audit: EnergyAudit,
    previous: Option<(CycleMetrics, [f64; SIGNALS])>,
    closed: u32,
    last_flow: PowerFlow,
}

impl Aggregator {
    /// A fresh aggregator for a run with this config.
    pub fn new(cfg: &Config) -> Self {
        Self {
            cutter: CycleCutter::new(),
            audit: EnergyAudit::new(cfg.drive.mode != ornithopter_config::DriveMode::Ideal),
            resistance_ohm: cfg.motor.resistance_ohm,
            friction_nms_per_rad: cfg.motor.friction_nms_per_rad,
            steady_tolerance: cfg.sim.steady_tolerance,
            previous: None,
            closed: 0,
            cycles: Vec::new(),
            keeps_cycles: true,
            last_flow: PowerFlow::default(),
        }
    }

    /// An aggregator that hands each cycle to its caller as it closes and keeps none: its
    /// memory does not grow with the run (the aggregator node, which runs for as long as
    /// it is asked and publishes every cycle). [`Aggregator::cycles`] stays empty and
    /// [`Aggregator::last_cycle`] `None`; the metrics are those of [`Aggregator::new`].
    pub fn streaming(cfg: &Config) -> Self {
        Self {
            keeps_cycles: false,
            ..Self::new(cfg)
        }
    }

    /// Takes the next frame; returns the cycle it closes, if any.
    pub fn ingest(&mut self, frame: &StepFrame) -> Option<CycleMetrics> {
        let loads = NetLoads::of(frame);
        let vx = frame.odometry.velocity_mps[0];
        let mut values = [0.0; SIGNALS];
        values[sig::FX] = loads.force_n[0];
        values[sig::FZ] = loads.force_n[2];
        values[sig::MY] = loads.torque_nm[1];
        values[sig::P_FLAP] = frame.wings[0].state.flap_power_w + frame.wings[1].state.flap_power_w;
        values[sig::P_USEFUL] = loads.force_n[0] * vx;
        values[sig::P_ELEC] =
            frame.motors[0].electrical_power_w + frame.motors[1].electrical_power_w;
        self.audit.ingest(frame);
        self.last_flow = self.power_flow_of(frame, &loads);
        let t_s = frame.stamp_ns as f64 * 1e-9;
        let closed = self.cutter.push(t_s, frame.joints[0].lambda_rad, &values)?;
        Some(self.close_cycle(closed))
    }

    fn close_cycle(&mut self, c: cycle::ClosedCycle) -> CycleMetrics {
        let m = c.means;
        let mut metrics = CycleMetrics {
            cycle: self.closed,
            t_start_s: c.t_start_s,
            t_end_s: c.t_end_s,
            frequency_hz: 1.0 / (c.t_end_s - c.t_start_s),
            mean_fx_n: m[sig::FX],
            mean_fz_n: m[sig::FZ],
            mean_my_nm: m[sig::MY],
            p_flap_w: m[sig::P_FLAP],
            p_useful_w: m[sig::P_USEFUL],
            efficiency: ratio(m[sig::P_USEFUL], m[sig::P_FLAP]),
            p_elec_w: m[sig::P_ELEC],
            drivetrain_efficiency: ratio(m[sig::P_FLAP], m[sig::P_ELEC]),
            energy_audit_residual: self.audit.residual(),
            steady: false,
        };
        if let Some((prev, _)) = &self.previous {
            metrics.steady = is_steady(prev, &metrics, &c.mean_abs, self.steady_tolerance);
        }
        self.previous = Some((metrics, c.mean_abs));
        self.closed += 1;
        if self.keeps_cycles {
            self.cycles.push(metrics);
        }
        metrics
    }

    fn power_flow_of(&self, frame: &StepFrame, loads: &NetLoads) -> PowerFlow {
        let v = frame.odometry.velocity_mps;
        let w = frame.odometry.angular_velocity_radps;
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let mut flow = PowerFlow {
            stamp_ns: frame.stamp_ns,
            tail_w: dot(frame.body.tail_force_n, v) + dot(frame.body.tail_torque_nm, w),
            drag_w: dot(frame.body.drag_force_n, v),
            useful_w: loads.force_n[0] * v[0],
            energy_audit_residual: self.audit.residual(),
            coupling_energy_j: self.audit.coupling_energy_j(),
            ..PowerFlow::default()
        };
        for i in 0..2 {
            let m = &frame.motors[i];
            flow.electrical_in_w[i] = m.electrical_power_w;
            flow.resistive_loss_w[i] = self.resistance_ohm * m.current_a * m.current_a;
            flow.friction_loss_w[i] =
                self.friction_nms_per_rad * m.motor_speed_radps * m.motor_speed_radps;
            flow.drive_w[i] = m.drive_power_w;
            flow.hinge_w[i] = frame.wings[i].state.flap_power_w;
            flow.wrench_w[i] =
                dot(frame.wings[i].wrench.force_n, v) + dot(frame.wings[i].wrench.torque_nm, w);
        }
        flow
    }

    /// Power on every bond at the last frame.
    pub fn power_flow(&self) -> &PowerFlow {
        &self.last_flow
    }

    /// The state at the current frame (see [`AggregatorState`]).
    pub fn save_state(&self) -> AggregatorState {
        AggregatorState {
            cutter: self.cutter.clone(),
            audit: self.audit.clone(),
            previous: self.previous,
            closed: self.closed,
            last_flow: self.last_flow,
        }
    }

    /// Puts this aggregator (built from the run's config) back into `state`: the next frame
    /// is the one after the frame the state was saved at. Of the closed cycles it lists,
    /// those before the state's are kept (all of them for an aggregator that ran through
    /// them, none for a fresh one).
    pub fn restore_state(&mut self, state: &AggregatorState) {
        self.cutter = state.cutter.clone();
        self.audit = state.audit.clone();
        self.previous = state.previous;
        self.closed = state.closed;
        self.last_flow = state.last_flow;
        self.cycles.retain(|c| c.cycle < state.closed);
    }

    /// Every cycle closed since construction (or since the state was restored: then the
    /// cycles closed after the restored state).
    pub fn cycles(&self) -> &[CycleMetrics] {
        &self.cycles
    }

    /// The last closed cycle (the run's steady metrics if its `steady` flag is set).
    pub fn last_cycle(&self) -> Option<&CycleMetrics> {
        self.cycles.last()
    }

    /// The energy audit so far.
    pub fn audit(&self) -> &EnergyAudit {
        &self.audit
    }
}

/// a / b, or 0 where b is 0 (no flapping power: no efficiency).
fn ratio(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        0.0
    } else {
        a / b
    }
}

/// Every mean moved less than `tol` times its signal's mean magnitude since the previous cycle.
///
/// The mean magnitude (mean of |x| over the cycle) is the natural scale: it is never smaller
/// than |mean| and stays finite for signals whose mean is zero (Fz at α0 = 0).
fn is_steady(prev: &CycleMetrics, cur: &CycleMetrics, mean_abs: &[f64; SIGNALS], tol: f64) -> bool {
    let pairs = [
        (prev.mean_fx_n, cur.mean_fx_n, mean_abs[sig::FX]),
        (prev.mean_fz_n, cur.mean_fz_n, mean_abs[sig::FZ]),
        (prev.mean_my_nm, cur.mean_my_nm, mean_abs[sig::MY]),
        (prev.p_flap_w, cur.p_flap_w, mean_abs[sig::P_FLAP]),
        (prev.p_useful_w, cur.p_useful_w, mean_abs[sig::P_USEFUL]),
        (prev.p_elec_w, cur.p_elec_w, mean_abs[sig::P_ELEC]),
        (prev.frequency_hz, cur.frequency_hz, cur.frequency_hz.abs()),
    ];
    pairs
        .iter()
        .all(|&(a, b, scale)| (a - b).abs() <= tol * scale)
}
