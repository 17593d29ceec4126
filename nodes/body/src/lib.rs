//! Body node: 6-DOF Newton-Euler rigid body with a unit-quaternion attitude (eq 25-37),
//! gravity, the tail (eq 54-55) and fuselage drag.
//!
//! Bonds: publishes [`Odometry`] (flow), takes both wings' [`Wrench`] (efforts).
//!
//! # Lock-step
//! At step k the engine reads [`Body::odometry`] and [`Body::state`] (time t_k), hands the
//! odometry to the wings, and calls [`Body::advance`] with their wrenches of t_k. Over the
//! step t_k → t_k+1 the wing wrench is taken linear in time, F(t_k + τ) = F_k + Ḟ_k·τ with
//! Ḟ_k = (F_k − F_{k−1})/(t_k − t_{k−1}) the backward difference of the last two steps (held
//! on the first), as the wing takes its modal forcing: the coupling is then second order in
//! h, where holding F_k over the step left a first-order error of ½h·Ḟ in every step's
//! impulse (docs/convergence.md, "The free body"). The tail, the body drag and gravity depend
//! on the body's own state and are re-evaluated at every Runge-Kutta stage.
//!
//! # Model (docs/model.md "Body", "Tail and body drag")
//! - Newton-Euler in the body frame (eq 27-30 with p = mV, p_J = Jω, J diagonal):
//!   m·V̇ = F + m·Rᵀ(0, 0, −g) − ω × mV, J·ω̇ = τ − ω × Jω, ṙ = R·V, q̇ = ½q ⊗ (0, ω);
//!   gravity (0, 0, −m·g) is in the world frame, rotated into the body frame.
//! - External work W = ∫(F·V + τ·ω)dt of every load except gravity (wings, tail, drag),
//!   integrated as a state by the same RK4, so ΔKE + ΔPE = W closes in `free` mode to the
//!   scheme's truncation error.
//! - Attitude: a unit quaternion body → world, integrated with the state and renormalised
//!   after every sub-step (no gimbal lock); reported as the paper's roll φ, pitch θ, yaw ψ
//!   with world = Ψ·Θ·Φ·body (eq 31-35). REP-103 axes: +θ and +My are nose-down.
//! - Tail: vector form of eq 54-55 at r_t = (−l_tail, 0, 0), lift only (the paper has no
//!   tail drag, none is added); see [`loads`].
//! - Body parasite drag −½ρ·CdA·|V|·V at the CG.
//! - Integrator: classical RK4 with the external work as an extra state, sub-stepped so that
//!   (fastest own rate)·(sub-step) ≤ [`MAX_RATE_TIMES_STEP`]; one sub-step at the defaults.
//!
//! # Modes (`body.mode`)
//! - `fixed`: V and ω held at their initial values (wind tunnel). The loads are computed
//!   and reported, and their work at the held V, ω is accumulated (exactly for the loads of
//!   the step's start, which this mode keeps over the step: they move nothing), but they do
//!   not move the body: the balance ΔKE + ΔPE = W does not
//!   close, the sting takes the work. The attitude is held; the position advances at the
//!   held velocity, r += R·V·h (for `/tf`).
//! - `free`: full 6-DOF.
//! - `longitudinal`: only Fx, Fz and My act; y, Vy, roll, yaw, ωx, ωz stay exactly zero.
#![warn(missing_docs)]

pub mod attitude;
mod dynamics;
pub mod loads;
pub mod snapshot;

use nalgebra::Vector3;

use ornithopter_config::{BodyMode, Config, ConfigError};
use ornithopter_msgs::{backward_difference_per_s, BodyState, NumericalError, Odometry, Wrench};

pub use attitude::Quat;
pub use loads::{body_drag_n, OwnLoads, Tail};

use dynamics::{Model, RigidState, WingLoad};

/// Node name used in errors.
pub const NODE_NAME: &str = "/body";

/// Sub-stepping bound: (fastest own rate, 1/s) × (sub-step, s) ≤ this. RK4's local error
/// is about (λh)⁵/120 ≈ 3e-9 of the state at the bound; at the defaults λh ≈ 3e-3.
pub const MAX_RATE_TIMES_STEP: f64 = 0.05;

/// Cap on the sub-steps of one lock-step step.
pub const MAX_SUBSTEPS: usize = 4096;

/// Initial pose and twist of the body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialState {
    /// CG position, world ENU, m.
    pub position_m: [f64; 3],
    /// Attitude body → world [x, y, z, w] (normalised on use; must not be zero).
    pub orientation_xyzw: [f64; 4],
    /// CG velocity, body frame, m/s.
    pub velocity_mps: [f64; 3],
    /// Angular velocity, body frame, rad/s.
    pub angular_velocity_radps: [f64; 3],
}

impl InitialState {
    /// The configured start: V = (`flight.speed_mps`, 0, 0), ω = 0, level, nose along world
    /// x, at (0, 0, `body.initial_altitude_m`).
    pub fn from_config(cfg: &Config) -> Self {
        InitialState {
            position_m: [0.0, 0.0, cfg.body.initial_altitude_m],
            orientation_xyzw: [0.0, 0.0, 0.0, 1.0],
            velocity_mps: [cfg.flight.speed_mps, 0.0, 0.0],
            angular_velocity_radps: [0.0; 3],
        }
    }
}

/// The rigid body with tail.
#[derive(Debug, Clone)]
pub struct Body {
    mode: BodyMode,
    model: Model,
    time_ns: i64,
    x: RigidState,
    /// Loads at the held V, ω (used in `fixed` mode, where they are constant).
    held_loads: OwnLoads,
    /// Euler angles of the held attitude (`fixed` mode).
    held_euler_rad: [f64; 3],
    /// The wings' summed wrench at the start of the last step and that start's time: the
    /// earlier point of the backward difference that makes the next step's wrench linear.
    last_wing: Option<WingSample>,
}

/// The wings' summed force (N) and moment (N·m), body frame, at the start of a step, and its
/// time (ns).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WingSample {
    pub time_ns: i64,
    pub force_n: Vector3<f64>,
    pub torque_nm: Vector3<f64>,
}

impl WingSample {
    /// Both wings' wrenches summed, at the step start `time_ns`.
    fn of(time_ns: i64, wrenches: &[Wrench; 2]) -> Self {
        Self {
            time_ns,
            force_n: vec3(wrenches[0].force_n) + vec3(wrenches[1].force_n),
            torque_nm: vec3(wrenches[0].torque_nm) + vec3(wrenches[1].torque_nm),
        }
    }
}

fn vec3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn arr3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

impl Body {
    /// Builds from the checked config, at [`InitialState::from_config`].
    pub fn new(cfg: &Config) -> Result<Self, ConfigError> {
        Self::with_initial_state(cfg, &InitialState::from_config(cfg))
    }

    /// Builds from the checked config at a given initial state.
    ///
    /// In `longitudinal` mode the state is projected onto the longitudinal plane: y, Vy,
    /// ωx, ωz are set to zero and the attitude to its twist about body y.
    pub fn with_initial_state(cfg: &Config, init: &InitialState) -> Result<Self, ConfigError> {
        let finite = init
            .position_m
            .iter()
            .chain(&init.orientation_xyzw)
            .chain(&init.velocity_mps)
            .chain(&init.angular_velocity_radps)
            .all(|v| v.is_finite());
        if !finite {
            return Err(ConfigError::invalid(
                "initial_state",
                format!("{init:?}"),
                "every component must be finite",
            ));
        }
        let mut q = Quat::from_xyzw(init.orientation_xyzw);
        if q.norm() == 0.0 {
            return Err(ConfigError::invalid(
                "initial_state.orientation_xyzw",
                format!("{:?}", init.orientation_xyzw),
                "must be a non-zero quaternion",
            ));
        }
        let (mut r, mut v, mut w) = (
            vec3(init.position_m),
            vec3(init.velocity_mps),
            vec3(init.angular_velocity_radps),
        );
        let one = Vector3::new(1.0, 1.0, 1.0);
        let (force_mask, torque_mask) = match cfg.body.mode {
            BodyMode::Longitudinal => {
                r.y = 0.0;
                v.y = 0.0;
                w.x = 0.0;
                w.z = 0.0;
                q = Quat {
                    v: Vector3::new(0.0, q.v.y, 0.0),
                    w: q.w,
                };
                if q.norm() == 0.0 {
                    q = Quat::IDENTITY;
                }
                (Vector3::new(1.0, 0.0, 1.0), Vector3::new(0.0, 1.0, 0.0))
            }
            BodyMode::Fixed | BodyMode::Free => (one, one),
        };
        let q = q.normalized();
        let inertia = Vector3::new(
            cfg.body.inertia_xx_kgm2,
            cfg.body.inertia_yy_kgm2,
            cfg.body.inertia_zz_kgm2,
        );
        let model = Model {
            mass_kg: cfg.body.mass_kg,
            inv_mass: 1.0 / cfg.body.mass_kg,
            inertia_kgm2: inertia,
            inv_inertia: inertia.map(|j| 1.0 / j),
            gravity_mps2: cfg.flight.gravity_mps2,
            half_rho_cda_kgpm: 0.5 * cfg.flight.air_density_kgpm3 * cfg.body.drag_area_m2,
            tail: Tail::new(&cfg.tail, &cfg.flight),
            force_mask,
            torque_mask,
            masked: force_mask != one || torque_mask != one,
        };
        let x = RigidState {
            r,
            q,
            v,
            w,
            work: 0.0,
        };
        Ok(Body {
            mode: cfg.body.mode,
            held_loads: model.own_loads(&v, &w),
            held_euler_rad: q.euler_rad(),
            model,
            time_ns: 0,
            x,
            last_wing: None,
        })
    }

    /// The mode this body runs in.
    pub fn mode(&self) -> BodyMode {
        self.mode
    }

    /// Current sim time, ns.
    pub fn time_ns(&self) -> i64 {
        self.time_ns
    }

    /// Flow bond at the current time t_k.
    pub fn odometry(&self) -> Odometry {
        Odometry {
            stamp_ns: self.time_ns,
            position_m: arr3(&self.x.r),
            orientation_xyzw: self.x.q.to_xyzw(),
            velocity_mps: arr3(&self.x.v),
            angular_velocity_radps: arr3(&self.x.w),
        }
    }

    /// Tail and drag loads (the acting, masked components), energies at t_k.
    pub fn state(&self) -> BodyState {
        let (loads, euler_rad) = match self.mode {
            BodyMode::Fixed => (self.held_loads, self.held_euler_rad),
            BodyMode::Free | BodyMode::Longitudinal => (
                self.model.own_loads(&self.x.v, &self.x.w),
                self.x.q.euler_rad(),
            ),
        };
        let fm = &self.model.force_mask;
        let tm = &self.model.torque_mask;
        BodyState {
            stamp_ns: self.time_ns,
            tail_force_n: arr3(&loads.tail_force_n.component_mul(fm)),
            tail_torque_nm: arr3(&loads.tail_torque_nm.component_mul(tm)),
            drag_force_n: arr3(&loads.drag_force_n.component_mul(fm)),
            euler_rad,
            kinetic_energy_j: self.model.kinetic_energy_j(&self.x),
            potential_energy_j: self.model.potential_energy_j(&self.x),
            external_work_j: self.x.work,
        }
    }

    /// Advances from t_k to t_k + h with both wings' wrenches of t_k, their sum taken linear
    /// over the step from the last step's (held on the first step; see the module doc).
    ///
    /// On error the body keeps its state at t_k; the error names the offending input or
    /// state and carries the time t_k of the failed step.
    pub fn advance(&mut self, wrenches: &[Wrench; 2], h_ns: i64) -> Result<(), NumericalError> {
        self.step::<true>(wrenches, h_ns)
    }

    /// [`Body::advance`] (`FULL`), or with the `free` and `longitudinal` motion integrated by
    /// Heun's method instead of RK4 ([`Body::advance_flows`]).
    #[inline(always)]
    fn step<const FULL: bool>(
        &mut self,
        wrenches: &[Wrench; 2],
        h_ns: i64,
    ) -> Result<(), NumericalError> {
        let fail = |state: &str, value: f64| NumericalError {
            time_s: self.time_ns as f64 * 1e-9,
            node: NODE_NAME.to_string(),
            state: state.to_string(),
            value,
        };
        if h_ns < 0 {
            return Err(fail("step_ns", h_ns as f64));
        }
        let w_sum: f64 = wrenches
            .iter()
            .flat_map(|w| w.force_n.iter().chain(&w.torque_nm))
            .sum();
        // A sum of finite values is finite unless it overflows: then the named scan below
        // runs and finds nothing. NaN and ±inf always reach the scan.
        if !w_sum.is_finite() {
            NumericalError::check(
                self.time_ns,
                NODE_NAME,
                [
                    ("wrench_left.force_n.x", wrenches[0].force_n[0]),
                    ("wrench_left.force_n.y", wrenches[0].force_n[1]),
                    ("wrench_left.force_n.z", wrenches[0].force_n[2]),
                    ("wrench_left.torque_nm.x", wrenches[0].torque_nm[0]),
                    ("wrench_left.torque_nm.y", wrenches[0].torque_nm[1]),
                    ("wrench_left.torque_nm.z", wrenches[0].torque_nm[2]),
                    ("wrench_right.force_n.x", wrenches[1].force_n[0]),
                    ("wrench_right.force_n.y", wrenches[1].force_n[1]),
                    ("wrench_right.force_n.z", wrenches[1].force_n[2]),
                    ("wrench_right.torque_nm.x", wrenches[1].torque_nm[0]),
                    ("wrench_right.torque_nm.y", wrenches[1].torque_nm[1]),
                    ("wrench_right.torque_nm.z", wrenches[1].torque_nm[2]),
                ],
            )?;
        }
        let now = WingSample::of(self.time_ns, wrenches);
        let wing = self.wing_load(&now);
        let h = h_ns as f64 * 1e-9;
        let next = match self.mode {
            BodyMode::Fixed => self.step_fixed(&wing, h),
            BodyMode::Free | BodyMode::Longitudinal => self.step_dynamic::<FULL>(&wing, h),
        };
        let x = &next;
        let x_sum = x.r.sum() + x.q.v.sum() + x.q.w + x.v.sum() + x.w.sum() + x.work;
        if !x_sum.is_finite() {
            NumericalError::check(
                self.time_ns,
                NODE_NAME,
                [
                    ("position_m.x", x.r.x),
                    ("position_m.y", x.r.y),
                    ("position_m.z", x.r.z),
                    ("orientation.x", x.q.v.x),
                    ("orientation.y", x.q.v.y),
                    ("orientation.z", x.q.v.z),
                    ("orientation.w", x.q.w),
                    ("velocity_mps.x", x.v.x),
                    ("velocity_mps.y", x.v.y),
                    ("velocity_mps.z", x.v.z),
                    ("angular_velocity_radps.x", x.w.x),
                    ("angular_velocity_radps.y", x.w.y),
                    ("angular_velocity_radps.z", x.w.z),
                    ("external_work_j", x.work),
                ],
            )?;
        }
        self.x = next;
        self.time_ns += h_ns;
        self.last_wing = Some(now);
        Ok(())
    }

    /// The wing wrench over the coming step: `now` and the backward difference from the last
    /// step's start (rate 0 without one, or when no time has passed since it).
    fn wing_load(&self, now: &WingSample) -> WingLoad {
        let zero = Vector3::zeros();
        let before = self.last_wing.as_ref();
        let (force_rate, torque_rate) =
            match backward_difference_per_s(before.map(|b| b.time_ns), now.time_ns) {
                Some(inv_dt) => before.map_or((zero, zero), |b| {
                    (
                        (now.force_n - b.force_n) * inv_dt,
                        (now.torque_nm - b.torque_nm) * inv_dt,
                    )
                }),
                None => (zero, zero),
            };
        WingLoad {
            force_n: now.force_n,
            force_rate,
            torque_nm: now.torque_nm,
            torque_rate,
        }
    }

    /// Advances what [`Body::odometry`] reads, for a state that is thrown away once its flows
    /// are read (the exchange step's prediction, `docs/coupling.md`). The `fixed` body's
    /// motion is held whatever the loads, so this moves the position and the time and leaves
    /// the loads' work behind (the report is stale afterwards); its odometry is that of
    /// `advance`, bit for bit. The other modes' motion depends on the loads, which the
    /// prediction only extrapolates: their sub-steps are Heun's method instead of RK4 (half
    /// the rate evaluations; the prediction's error is the wrench extrapolation's, see the
    /// coupling table in `docs/coupling.md`), with the same checks as `advance`.
    pub fn advance_flows(
        &mut self,
        wrenches: &[Wrench; 2],
        h_ns: i64,
    ) -> Result<(), NumericalError> {
        if self.mode != BodyMode::Fixed || h_ns < 0 {
            return self.step::<false>(wrenches, h_ns);
        }
        self.last_wing = Some(WingSample::of(self.time_ns, wrenches));
        self.x.r = self.fixed_position(h_ns as f64 * 1e-9);
        self.time_ns += h_ns;
        Ok(())
    }

    /// `fixed`: the position after `h` s at the held velocity, R·V·h (exact).
    fn fixed_position(&self, h: f64) -> Vector3<f64> {
        let x = &self.x;
        x.r + x.q.rotate(&x.v) * h
    }

    /// `fixed`: V, ω, attitude held. The motion does not depend on the loads, so the work
    /// account keeps the step's wrench as sampled (as the `ideal` drive keeps its hinge
    /// efforts): (F·V + τ·ω)·h and the displacement R·V·h are exact for it.
    fn step_fixed(&self, wing: &WingLoad, h: f64) -> RigidState {
        let x = &self.x;
        let own = &self.held_loads;
        let (wing_f, wing_t) = (wing.force_n, wing.torque_nm);
        let f = wing_f + own.tail_force_n + own.drag_force_n;
        let t = wing_t + own.tail_torque_nm;
        RigidState {
            r: self.fixed_position(h),
            work: x.work + (f.dot(&x.v) + t.dot(&x.w)) * h,
            ..*x
        }
    }

    /// `free` / `longitudinal`: RK4 sub-steps (`FULL`), Heun sub-steps otherwise.
    fn step_dynamic<const FULL: bool>(&self, wing: &WingLoad, h: f64) -> RigidState {
        let n = self.substeps(h);
        let hs = h / n as f64;
        let mut x = self.x;
        for j in 0..n {
            let tau0 = j as f64 * hs;
            x = match FULL {
                true => self.model.rk4(&x, wing, tau0, hs),
                false => self.model.heun(&x, wing, tau0, hs),
            };
        }
        x
    }

    /// Sub-steps for a step of `h` s from the current state: ⌈λ·h / 0.05⌉ within
    /// [1, [`MAX_SUBSTEPS`]], λ the fastest own rate at t_k.
    pub fn substeps(&self, h: f64) -> usize {
        let n = (self.model.fastest_rate_per_s(&self.x) * h / MAX_RATE_TIMES_STEP).ceil();
        if n.is_nan() || n < 1.0 {
            1
        } else if n >= MAX_SUBSTEPS as f64 {
            MAX_SUBSTEPS
        } else {
            n as usize
        }
    }
}
