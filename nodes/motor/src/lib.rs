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
//! over each coupling step by an error-controlled Dormand–Prince 5(4) scheme (module `ode`), which
//! resolves the stiff armature (L/R ≪ step) with sub-steps.
#![warn(missing_docs)]

pub mod drive;
pub mod inertia;
pub mod jet;
pub mod kinematics;
pub mod linkage;
mod ode;
pub mod synthesis;

use ornithopter_config::{Config, ConfigError, DriveMode};
use ornithopter_msgs::{HingeEffort, JointFlow, MotorState, NumericalError, Side};

use drive::{ideal_current, ideal_current_slope, ix, Controller, Dynamics, Motor};
use inertia::Inertia;
use kinematics::Mechanism;
use ode::{State, Stepper, DIM};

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

/// One wing's drivetrain: motor, gear, crank, linkage.
#[derive(Debug, Clone)]
pub struct Drivetrain {
    side: Side,
    time_ns: i64,
    mechanism: Mechanism,
    inertia: Inertia,
    motor: Motor,
    controller: Controller,
    y: State,
    /// Hinge efforts of the last step (held in `ideal` for the reported voltage), N·m.
    q_nm: [f64; 2],
    stepper: Stepper,
}

impl Drivetrain {
    /// Builds from the checked config; fails if the linkage cannot reach the targets.
    pub fn new(side: Side, cfg: &Config) -> Result<Self, ConfigError> {
        let mechanism = Mechanism::from_config(cfg)?;
        let inertia = Inertia::from_config(cfg);
        let motor = Motor::from_config(cfg);
        let controller = Controller::from_config(cfg);
        let mut y = [0.0; DIM];
        if controller.mode == DriveMode::Ideal {
            let w = controller.rate_ref_radps;
            y[ix::RATE] = w;
            y[ix::CURRENT] = ideal_current(&mechanism, &inertia, &motor, [0.0; 2], 0.0, w);
        }
        Ok(Self {
            side,
            time_ns: 0,
            mechanism,
            inertia,
            motor,
            controller,
            y,
            q_nm: [0.0; 2],
            stepper: Stepper {
                atol: ATOL,
                rtol: RTOL,
                h_max_s: H_MAX_S,
                h_next_s: H_FIRST_S,
                accepted: 0,
                rejected: 0,
            },
        })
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

    /// Effective inertia at the crank Jeff(λ) and dJeff/dλ at the current crank angle.
    pub fn effective_inertia(&self) -> (f64, f64) {
        self.inertia
            .effective(&self.mechanism.pose(self.y[ix::LAMBDA]))
    }

    /// Sub-steps (accepted, rejected) the integrator has taken so far.
    pub fn substeps(&self) -> (u64, u64) {
        (self.stepper.accepted, self.stepper.rejected)
    }

    /// Flow bond at the current time.
    pub fn flow(&self) -> JointFlow {
        let pose = self.mechanism.pose(self.y[ix::LAMBDA]);
        let w = self.y[ix::RATE];
        JointFlow {
            stamp_ns: self.time_ns,
            gamma_rad: [pose.gamma[0].v, pose.gamma[1].v],
            dgamma_radps: [pose.gamma[0].d * w, pose.gamma[1].d * w],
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
                let lambda = self.y[ix::LAMBDA];
                let slope =
                    ideal_current_slope(&self.mechanism, &self.inertia, m, self.q_nm, lambda, w);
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
        self.controller.voltage_v = volts;
    }

    /// Advances from t to t + h with the hinge effort of t held.
    pub fn advance(&mut self, effort: &HingeEffort, h_ns: i64) -> Result<(), NumericalError> {
        let q = effort.q_nm;
        NumericalError::check(
            self.time_ns,
            self.node_name(),
            [("hinge_effort.q1_nm", q[0]), ("hinge_effort.q2_nm", q[1])],
        )?;
        let h_s = h_ns as f64 * 1e-9;
        self.q_nm = q;
        if self.controller.mode == DriveMode::Ideal {
            self.advance_ideal(h_ns);
        } else {
            let dynamics = Dynamics {
                mechanism: &self.mechanism,
                inertia: &self.inertia,
                motor: &self.motor,
                controller: &self.controller,
                q_nm: q,
            };
            let mut f = |y: &State| dynamics.rate(y);
            // A failure leaves a non-finite or unchanged state; the check below names it.
            if self.stepper.integrate(&mut f, &mut self.y, h_s).is_err() {
                self.y[ix::RATE] = f64::NAN;
            }
        }
        self.time_ns += h_ns;
        let y = &self.y;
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
        let l1 = w * ((self.time_ns + h_ns) as f64 * 1e-9);
        let current =
            |lambda: f64| ideal_current(&self.mechanism, &self.inertia, &m, self.q_nm, lambda, w);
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
        let i_end = current(l1);
        let p0 = self.mechanism.pose(l0);
        let p1 = self.mechanism.pose(l1);
        let (j0, _) = self.inertia.effective(&p0);
        let (j1, _) = self.inertia.effective(&p1);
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
    }
}

/// Nodes and weights of the 3-point Gauss–Legendre rule on [−1, 1] (exact to degree 5).
fn gauss_legendre3() -> ([f64; 3], [f64; 3]) {
    let x = (0.6f64).sqrt();
    ([-x, 0.0, x], [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0])
}
