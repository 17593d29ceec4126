//! Motor + mechanism node: the DC motor (eq 1), the gear and crank, and the 4-bar (inner
//! section) / 5-bar (outer section) linkage or its harmonic approximation. It owns every rigid
//! inertia of the drivetrain, including the flapping inertia of both wing sections.
//!
//! Bonds: publishes [`JointFlow`] (flow), takes [`HingeEffort`] (effort) and a voltage.
//!
//! Drive modes (`drive.mode`):
//! - `ideal`: λ = 2πf·t exactly (a flow source). The motor is run backwards: the current holds
//!   the crank equation with λ̈ = 0, the voltage follows from the electrical equation, so the
//!   electrical power and the energy accounts are those of a motor that tracks λ perfectly.
//! - `voltage`: terminal voltage from `drive.voltage_v` and [`Drivetrain::set_voltage`];
//!   starts at rest.
//! - `speed`: PI loop on the crank rate (see [`drive::Controller::voltage`]); starts at rest.
//!
//! In `voltage` and `speed` the state (λ, λ̇, I, loop integral, energy accounts) is integrated
//! over each coupling step with sub-steps that resolve the stiff armature (La/ra = 67 µs by
//! default, against a coupling step of 0.125-0.5 ms):
//! - `voltage`: a fixed-step exponential Runge–Kutta scheme (modules `etd`, `voltage`; Krogstad's
//!   fourth-order method, the armature decay exact, ⌈h / `ETD_SUBSTEP_S`⌉ sub-steps: one at the
//!   default 0.5 ms), except for 30·La/ra after the start and after each change of the
//!   voltage, where the current's own transient is resolved by the adaptive scheme below;
//! - `speed` (the PI law and its saturation switch the voltage within a step), and any drive
//!   after `set_integrator(Integrator::Adaptive)`: an error-controlled
//!   Dormand–Prince 5(4) scheme (module `ode`).
//!
//! In both the hinge efforts are taken linear over the step, Q(t_k + τ) = Q_k + Q̇_k·τ with
//! Q̇_k the backward difference of the last two steps (held on the first), which makes the
//! coupling second order in h. The `ideal` drive's motion does not depend on Q: it keeps Q_k
//! over the step in its energy accounts, exact for the bond as sampled.
//!
//! All modes evaluate γ(λ) and Jeff(λ) from quintic Hermite tables of the exact mechanism
//! (module `table`, error < 1e-14 rad); [`Drivetrain::mechanism`] keeps the exact closure.
#![warn(missing_docs)]

pub mod drive;
mod etd;
mod harmonic;
pub mod inertia;
pub mod jet;
pub mod kinematics;
pub mod linkage;
mod ode;
mod pose;
pub mod snapshot;
pub mod synthesis;
pub mod table;
mod voltage;

use ornithopter_config::{Config, ConfigError, DriveMode};
use ornithopter_msgs::{
    backward_difference_per_s, HingeEffort, JointFlow, MotorState, NumericalError, Side,
};

use drive::{gradients, ideal_current, ideal_current_slope, ix, Controller, Dynamics, Motor};
use etd::Exponential;
use inertia::Inertia;
use kinematics::Mechanism;
use ode::{DormandPrince, State, DIM};
use table::{Sample, Table};

/// Error tolerances of the sub-step integrator: λ, λ̇, I, loop integral, four energy accounts.
const ATOL: State = [1e-10, 1e-8, 1e-7, 1e-10, 1e-11, 1e-11, 1e-11, 1e-11];
/// Relative tolerance of the sub-step integrator.
const RTOL: f64 = 1e-10;
/// Largest sub-step, s (a small fraction of any flapping period of interest).
const H_MAX_S: f64 = 2e-4;
/// First sub-step tried, s (the armature transient at start-up).
const H_FIRST_S: f64 = 1e-6;
/// Crank angle per quadrature sub-interval of the `ideal` drive's loss integral, rad.
const IDEAL_QUAD_RAD: f64 = 0.02;

/// Largest sub-step of the exponential integrator, s: 1 sub-step per 0.5 ms coupling step
/// (the default), 2 per 1 ms. The scheme's error is fourth order in the sub-step: against the
/// adaptive reference the drivetrain's means agree to ≤ 2.7e-8 and its energy audit closes to
/// 1.4e-8 with one sub-step of 0.5 ms (3.9e-9 and 1.6e-10 with four of 0.125 ms;
/// `tests/drive.rs`), against the 1e-6 the audit promises and the 1e-3 wanted of cycle means
/// (old values of this constant: 0.17 ms, 0.1 ms, 0.125 ms).
const ETD_SUBSTEP_S: f64 = 5e-4;
/// Armature time constants La/ra after a change of the terminal voltage (and after the start
/// from rest) during which the adaptive scheme resolves the current's transient: e^{−30} ≈ 1e-13
/// of its amplitude is left when the fixed-step scheme takes over.
const SETTLE_TIME_CONSTANTS: f64 = 30.0;

/// How the `voltage` and `speed` drives integrate the drivetrain over a coupling step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// The default: `voltage` by fixed-step exponential RK4 (module `etd`), `speed` by the
    /// adaptive Dormand–Prince 5(4) scheme.
    Default,
    /// Adaptive Dormand–Prince 5(4) in both (the reference the fixed-step scheme is tested on).
    Adaptive,
}

/// One wing's drivetrain: motor, gear, crank, linkage.
#[derive(Debug, Clone)]
pub struct Drivetrain {
    side: Side,
    time_ns: i64,
    mechanism: Mechanism,
    /// γ(λ) and Jeff(λ) tabulated from `mechanism` and the inertia (module `table`); shared,
    /// so a snapshot of the drivetrain (a clone, as the exchange-step coupling takes one per
    /// exchange) copies only the state.
    table: std::sync::Arc<Table>,
    motor: Motor,
    controller: Controller,
    y: State,
    /// `table.sample(y[LAMBDA])`, kept with every change of λ ([`Drivetrain::sync_pose`]): the
    /// flow, the report and the `ideal` drive's next step read it instead of sampling again
    /// (the same function of the same λ, so the same bits).
    here: Sample,
    /// Hinge efforts of the last step (held in `ideal` for the reported voltage), N·m.
    q_nm: [f64; 2],
    /// Start of the last step, whose efforts `q_nm` are: the earlier point of the backward
    /// difference that makes the next step's efforts linear, ns.
    q_time_ns: Option<i64>,
    adaptive: DormandPrince,
    exponential: Exponential,
    integrator: Integrator,
    /// Until this time the `voltage` drive integrates adaptively (armature transient), ns.
    settle_until_ns: i64,
}

impl Drivetrain {
    /// Builds from the checked config; fails if the linkage cannot reach the targets.
    pub fn new(side: Side, cfg: &Config) -> Result<Self, ConfigError> {
        let mechanism = Mechanism::from_config(cfg)?;
        let inertia = Inertia::from_config(cfg);
        let motor = Motor::from_config(cfg);
        let controller = Controller::from_config(cfg);
        let table = std::sync::Arc::new(Table::new(&mechanism, &inertia));
        let mut y = [0.0; DIM];
        let here = table.sample(0.0);
        if controller.mode == DriveMode::Ideal {
            let w = controller.rate_ref_radps;
            y[ix::RATE] = w;
            y[ix::CURRENT] = ideal_current(gradients(&here), &motor, [0.0; 2], w);
        }
        let exponential = voltage::integrator(&motor, ETD_SUBSTEP_S);
        Ok(Self {
            side,
            time_ns: 0,
            mechanism,
            table,
            motor,
            controller,
            y,
            here,
            q_nm: [0.0; 2],
            q_time_ns: None,
            adaptive: DormandPrince {
                atol: ATOL,
                rtol: RTOL,
                h_max_s: H_MAX_S,
                h_next_s: H_FIRST_S,
                accepted: 0,
                rejected: 0,
            },
            exponential,
            integrator: Integrator::Default,
            settle_until_ns: 0,
        }
        .settling_from(0))
    }

    /// The same drivetrain, in the same state, for the other wing: nothing it computes
    /// depends on the side (the mechanism, its table and the motor come from the config
    /// alone). On a new drivetrain this is [`Drivetrain::new`] for `side` without building the
    /// mechanism and its table again (the linkage synthesis is most of a short run's cost); on
    /// a running one, the other side's drivetrain of a symmetric run.
    pub fn for_side(&self, side: Side) -> Self {
        Self {
            side,
            ..self.clone()
        }
    }

    /// Marks an armature transient starting at `time_ns` (see `SETTLE_TIME_CONSTANTS`).
    fn settling_from(mut self, time_ns: i64) -> Self {
        self.mark_transient(time_ns);
        self
    }

    fn mark_transient(&mut self, time_ns: i64) {
        let tau_s = self.motor.inductance_h / self.motor.resistance_ohm;
        self.settle_until_ns = time_ns + (SETTLE_TIME_CONSTANTS * tau_s * 1e9).ceil() as i64;
    }

    /// Chooses the integrator of the `voltage` and `speed` drives from now on.
    pub fn set_integrator(&mut self, integrator: Integrator) {
        self.integrator = integrator;
    }

    /// γ(λ) and Jeff(λ) as the dynamics sees them (quintic Hermite tables of the mechanism).
    pub fn table(&self) -> &Table {
        &self.table
    }

    /// `/left/motor` or `/right/motor`.
    pub fn node_name(&self) -> &'static str {
        match self.side {
            Side::Left => "/left/motor",
            Side::Right => "/right/motor",
        }
    }

    /// The mechanism (harmonic or linkage) this drivetrain runs.
    pub fn mechanism(&self) -> &Mechanism {
        &self.mechanism
    }

    /// Effective inertia at the crank Jeff(λ) and dJeff/dλ at the current crank angle (from
    /// the table the dynamics uses).
    pub fn effective_inertia(&self) -> (f64, f64) {
        (self.here.inertia.v, self.here.inertia.d)
    }

    /// Re-samples the table at the current λ (after anything that changed it).
    fn sync_pose(&mut self) {
        self.here = self.table.sample(self.y[ix::LAMBDA]);
    }

    /// Sub-steps (accepted, rejected) the integrators have taken so far (the fixed-step one
    /// rejects none).
    pub fn substeps(&self) -> (u64, u64) {
        (
            self.adaptive.accepted + self.exponential.taken,
            self.adaptive.rejected,
        )
    }

    /// Flow bond at the current time.
    pub fn flow(&self) -> JointFlow {
        let [g1, g2] = self.here.gamma;
        let w = self.y[ix::RATE];
        JointFlow {
            stamp_ns: self.time_ns,
            gamma_rad: [g1.v, g2.v],
            dgamma_radps: [g1.d * w, g2.d * w],
            lambda_rad: self.y[ix::LAMBDA],
            dlambda_radps: w,
        }
    }

    /// Terminal voltage at the current time, V.
    fn terminal_voltage(&self) -> f64 {
        let m = &self.motor;
        let (w, i) = (self.y[ix::RATE], self.y[ix::CURRENT]);
        match self.controller.mode {
            DriveMode::Ideal => {
                let slope = ideal_current_slope(&self.here, m, self.q_nm, w);
                m.resistance_ohm * i + m.inductance_h * slope * w + m.back_emf * m.gear_ratio * w
            }
            DriveMode::Voltage | DriveMode::Speed => self.controller.voltage(&self.y).0,
        }
    }

    /// Motor report at the current time.
    pub fn state(&self) -> MotorState {
        let m = &self.motor;
        let (w, i) = (self.y[ix::RATE], self.y[ix::CURRENT]);
        let wm = m.gear_ratio * w;
        let v = self.terminal_voltage();
        let (j, _) = self.effective_inertia();
        MotorState {
            stamp_ns: self.time_ns,
            voltage_v: v,
            current_a: i,
            motor_speed_radps: wm,
            motor_torque_nm: m.torque_constant * i,
            electrical_power_w: v * i,
            drive_power_w: (m.torque_constant * i - m.friction * wm) * wm,
            crank_angle_rad: self.y[ix::LAMBDA],
            crank_rate_radps: w,
            energy_in_j: self.y[ix::E_IN],
            resistive_loss_j: self.y[ix::E_RES],
            friction_loss_j: self.y[ix::E_FRIC],
            stored_energy_j: 0.5 * m.inductance_h * i * i + 0.5 * j * w * w,
            flap_work_j: self.y[ix::W_FLAP],
        }
    }

    /// Sets the terminal voltage used from now on (`voltage` drive). The caller has checked it.
    pub fn set_voltage(&mut self, volts: f64) {
        if volts != self.controller.voltage_v {
            self.mark_transient(self.time_ns);
        }
        self.controller.voltage_v = volts;
    }

    /// Advances from t to t + h with the hinge effort of t, linear over the step from the one
    /// of the step before (`voltage`, `speed`) or held (`ideal`).
    pub fn advance(&mut self, effort: &HingeEffort, h_ns: i64) -> Result<(), NumericalError> {
        self.step::<true>(effort, h_ns)
    }

    /// [`Drivetrain::advance`] (`FULL`), or with the `voltage` drive's fixed-step scheme
    /// replaced by its second-order predictor ([`Drivetrain::advance_flows`]).
    #[inline(always)]
    fn step<const FULL: bool>(
        &mut self,
        effort: &HingeEffort,
        h_ns: i64,
    ) -> Result<(), NumericalError> {
        let q = effort.q_nm;
        // The named scan only where it finds something (it builds its list of names).
        if !(q[0].is_finite() && q[1].is_finite()) {
            NumericalError::check(
                self.time_ns,
                self.node_name(),
                [("hinge_effort.q1_nm", q[0]), ("hinge_effort.q2_nm", q[1])],
            )?;
        }
        let h_s = h_ns as f64 * 1e-9;
        // Q linear over the step from the backward difference of the last two steps (held on
        // the first), as the wing takes its modal forcing and the body the wing wrench:
        // second order in h where the hold was first (docs/convergence.md, "The free body").
        let q_rate_nmps = match backward_difference_per_s(self.q_time_ns, self.time_ns) {
            Some(inv_dt) => [
                (q[0] - self.q_nm[0]) * inv_dt,
                (q[1] - self.q_nm[1]) * inv_dt,
            ],
            None => [0.0; 2],
        };
        self.q_time_ns = Some(self.time_ns);
        self.q_nm = q;
        if self.controller.mode == DriveMode::Ideal {
            self.advance_ideal(h_ns);
        } else {
            // The integrators move λ; `here` follows below.
            let dynamics = Dynamics {
                table: &self.table,
                motor: &self.motor,
                controller: &self.controller,
                q_nm: q,
                q_rate_nmps,
            };
            let mut f = |t: f64, y: &State| dynamics.rate(t, y);
            let fixed = self.integrator == Integrator::Default
                && self.controller.mode == DriveMode::Voltage
                && self.time_ns >= self.settle_until_ns;
            let result = if fixed && FULL {
                voltage::advance(&mut self.exponential, &dynamics, &mut self.y, h_s)
            } else if fixed {
                voltage::predict(&mut self.exponential, &dynamics, &mut self.y, h_s)
            } else {
                self.adaptive.integrate(&mut f, &mut self.y, h_s)
            };
            // A failure leaves a non-finite or unchanged state; the check below names it.
            if result.is_err() {
                self.y[ix::RATE] = f64::NAN;
            }
        }
        self.time_ns += h_ns;
        let y = &self.y;
        if y.iter().all(|v| v.is_finite()) {
            if self.controller.mode != DriveMode::Ideal {
                self.sync_pose();
            }
            return Ok(());
        }
        NumericalError::check(
            self.time_ns,
            self.node_name(),
            [
                ("crank_angle_rad", y[ix::LAMBDA]),
                ("crank_rate_radps", y[ix::RATE]),
                ("current_a", y[ix::CURRENT]),
                ("speed_integral_rad", y[ix::INTEGRAL]),
                ("energy_in_j", y[ix::E_IN]),
                ("resistive_loss_j", y[ix::E_RES]),
                ("friction_loss_j", y[ix::E_FRIC]),
                ("flap_work_j", y[ix::W_FLAP]),
            ],
        )
    }

    /// Advances only what [`Drivetrain::flow`] reads, where that is less than
    /// [`Drivetrain::advance`]: in the `ideal` drive the crank follows the clock whatever the
    /// efforts, so this moves λ and the time and leaves the current and the energy accounts
    /// behind (the drivetrain's report is stale afterwards). The other drives' flows depend on
    /// the efforts: the full advance. For a state that is thrown away once its flows are read
    /// (the exchange step's prediction, `docs/coupling.md`); the flows are those of `advance`,
    /// bit for bit.
    pub fn advance_flows(&mut self, effort: &HingeEffort, h_ns: i64) -> Result<(), NumericalError> {
        if self.controller.mode != DriveMode::Ideal {
            return self.step::<false>(effort, h_ns);
        }
        let l1 = self.crank_angle_at(self.time_ns + h_ns);
        self.time_ns += h_ns;
        self.y[ix::LAMBDA] = l1;
        self.sync_pose();
        Ok(())
    }

    /// λ = 2πf·t of the `ideal` drive at `time_ns`, rad.
    fn crank_angle_at(&self, time_ns: i64) -> f64 {
        self.controller.rate_ref_radps * (time_ns as f64 * 1e-9)
    }

    /// `ideal` drive over one step: λ = 2πf·t from the integer clock, the inverse-model
    /// current, and the energy accounts.
    ///
    /// With λ̇ = w constant, the crank equation integrates exactly: the converted work
    /// ∫Kt·ωm·I dt = ½w²·ΔJeff + B·N²·w²·h − Q·Δγ. The armature's ∫ra·I² dt is a 3-point
    /// Gauss–Legendre sum over sub-intervals of `IDEAL_QUAD_RAD`, and ∫La·İ·I dt = ½La·Δ(I²),
    /// including the jump of I where the held efforts change at the step boundary (the
    /// voltage impulse that supplies it).
    fn advance_ideal(&mut self, h_ns: i64) {
        let m = self.motor;
        let w = self.controller.rate_ref_radps;
        let h_s = h_ns as f64 * 1e-9;
        let l0 = self.y[ix::LAMBDA];
        let l1 = self.crank_angle_at(self.time_ns + h_ns);
        let current = |lambda: f64| ideal_current(self.table.gradients(lambda), &m, self.q_nm, w);
        let i_before = self.y[ix::CURRENT];
        let n = ((l1 - l0).abs() / IDEAL_QUAD_RAD).ceil().max(1.0) as usize;
        let (nodes, weights) = gauss_legendre3();
        let mut resistive = 0.0;
        for k in 0..n {
            let a = l0 + (l1 - l0) * k as f64 / n as f64;
            let b = l0 + (l1 - l0) * (k + 1) as f64 / n as f64;
            for (x, wt) in nodes.iter().zip(weights) {
                let i = current(0.5 * (a + b) + 0.5 * (b - a) * x);
                resistive += 0.5 * wt * m.resistance_ohm * i * i;
            }
        }
        resistive *= h_s / n as f64;
        let p0 = self.here;
        let p1 = self.table.sample(l1);
        let i_end = ideal_current(gradients(&p1), &m, self.q_nm, w);
        let (j0, j1) = (p0.inertia.v, p1.inertia.v);
        let wm = m.gear_ratio * w;
        let friction = m.friction * wm * wm * h_s;
        let flap = -(self.q_nm[0] * (p1.gamma[0].v - p0.gamma[0].v)
            + self.q_nm[1] * (p1.gamma[1].v - p0.gamma[1].v));
        let converted = 0.5 * w * w * (j1 - j0) + friction + flap;
        let magnetic = 0.5 * m.inductance_h * (i_end * i_end - i_before * i_before);
        self.y[ix::E_IN] += resistive + magnetic + m.back_emf / m.torque_constant * converted;
        self.y[ix::E_RES] += resistive;
        self.y[ix::E_FRIC] += friction;
        self.y[ix::W_FLAP] += flap;
        self.y[ix::LAMBDA] = l1;
        self.y[ix::CURRENT] = i_end;
        self.here = p1;
    }
}

/// Nodes and weights of the 3-point Gauss–Legendre rule on [−1, 1] (exact to degree 5).
fn gauss_legendre3() -> ([f64; 3], [f64; 3]) {
    let x = (0.6f64).sqrt();
    ([-x, 0.0, x], [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0])
}
