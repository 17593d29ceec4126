//! Wing node: 15 quasi-steady strips per half-wing with flat-plate stall (eq 42-53) and three
//! clamped-free torsion modes of the leading-edge beam (eq 56-66).
//!
//! Bonds: takes [`JointFlow`] and [`Odometry`] (flows), answers [`HingeEffort`] and
//! [`Wrench`] (efforts) at the same step time.
//!
//! Lock-step: [`Wing::respond`] evaluates the strips at t_k with the twist of t_k and returns
//! the efforts and the report of t_k; [`Wing::advance`] then moves the torsion modes to
//! t_k + h with the modal forcing taken linear over the step, f(t_k + τ) = f_k + ḟ_k·τ, where
//! ḟ_k = (f_k − f_{k−1})/(t_k − t_{k−1}) is the backward difference of the forcings of the two
//! last `respond` calls (held, ḟ = 0, on the first step). Each mode is propagated exactly for
//! that forcing ([`torsion`]), so the scheme is unconditionally stable in the structure and
//! its error is that of the linear extrapolation, second order in h.
//!
//! Modules: [`stall`] (eq 45-46), [`geometry`] (strips, kinematics), [`aero`] (strip loads,
//! the scalar reference path), [`lanes`] (the same strip loop vectorised, what `respond`
//! runs), [`torsion`] (modes), [`trig`] (trigonometry of the strip loop). Defaults of `wing.*`
//! are justified on [`Wing`]; those of `aero.*` on [`stall::StallCurves`].
#![warn(missing_docs)]

pub mod aero;
pub mod geometry;
pub mod lanes;
pub mod snapshot;
pub mod stall;
pub mod step;
pub mod torsion;
pub mod trig;

use ornithopter_config::{Config, ConfigError, StallSampling, TorsionMode};
use ornithopter_msgs::{
    backward_difference_per_s, HingeEffort, JointFlow, NumericalError, Odometry, Side, WingOutput,
    WingState, Wrench, STRIPS, TORSION_MODES,
};

use crate::aero::{AeroModel, LoadTotals, Separation, StripLoads, Weights};
use crate::geometry::StripTable;
use crate::lanes::{StripKernel, StripLanes};
use crate::stall::StallCurves;
pub use crate::step::{step_advice, StepAdvice, StepBasis};
use crate::torsion::ModalTorsion;

/// One half-wing.
///
/// Torsion defaults (`wing.*`) and why:
/// - GJ = 0.25 N·m²: the paper's "25 N·cm²" (= 2.5e-3 N·m²) is not usable: with ρIp = 1e-4
///   kg·m its first mode would be ω1 = (π/2b)·√(GJ/ρIp) = 15.7 rad/s (2.5 Hz) and the
///   aerodynamic torsional stiffness of the nominal wing, q·c²·a0/4 ≈ 1 N·m per m of span,
///   would be 40 times the elastic one GJ·α1² ≈ 0.025 N·m/m: the wing would twist by tens of
///   degrees. Read as 25e-2 N·m², the Table 2 range 5-100 maps to 0.05-1 N·m² and the first
///   mode is ω1 = π·50 = 157 rad/s (25 Hz, ≈ 4 f at 6 Hz), modes 2 and 3 at 75 and 125 Hz;
///   the air then adds about 40 % to the elastic stiffness of mode 1, and the nominal tip
///   twist is about 9° (`examples/nominal.rs`). Taken literally, 2.5e-3 N·m² lets the
///   nominal wing twist through several turns (the same example prints it).
/// - ρIp = 1e-4 kg·m: polar inertia per length about the leading edge of a membrane wing.
///   A skin of areal density μ over the chord c gives μ·c³/3: 1.1-1.3e-4 kg·m for a
///   40-50 g/m² ripstop or film skin at c = 0.2 m. The spar, which carries most of the section
///   masses, lies on the axis and adds little. (Spreading the whole 0.24 kg/m² of the default
///   inner section uniformly would give 6.4e-4, an upper bound.)
/// - ζ = 0.05: light structural damping of a spar-and-membrane wing (a few percent), enough
///   for a steady periodic cycle to be reached within a few cycles (e^{−ζω1·t} = e^{−1} after
///   0.13 s at ω1 = 157 rad/s).
#[derive(Debug, Clone)]
pub struct Wing {
    side: Side,
    table: StripTable,
    aero: AeroModel,
    torsion: Option<ModalTorsion>,
    lanes: StripLanes,
    kernel: StripKernel,
    /// Inputs of the last `respond` (flows and strip twists), from which
    /// [`strip_loads`](Self::strip_loads) recomputes the per-strip detail on demand.
    last_inputs: Option<(JointFlow, Odometry, [f64; STRIPS])>,
    /// Sums of the last `respond` (checked for finiteness by `advance`).
    totals: LoadTotals,
    /// Modal forcing of the last `respond` and its stamp.
    forcing_nm: [f64; TORSION_MODES],
    forcing_stamp_ns: Option<i64>,
    /// Forcing at the start of the last `advance` and its stamp (for the backward difference).
    prev_forcing_nm: [f64; TORSION_MODES],
    prev_stamp_ns: Option<i64>,
    time_ns: i64,
    /// The lagged separation (`aero.separation_lag_chords` > 0), else `None`.
    lag: Option<SeparationLag>,
    /// The step mean of the stall jump (`aero.stall_sampling: step_mean`), else `None`.
    step_mean: Option<StepMean>,
}

/// The state of the step mean of the stall jump (`aero.stall_sampling: step_mean`,
/// [`stall::StallCurves::coefficients_step_mean`]): every strip's α, wrapped into
/// (−π/2, π/2], one step before the next `respond`. `advance` moves the last `respond`'s α
/// into it; before the first `advance` there is none and the strips are loaded at their α
/// alone (the same numbers as `point`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepMean {
    /// α one step before the next `respond`, rad (`None` before the first `advance`), as that
    /// `respond` reported it, in (−π, π]: every use wraps it with the plate's period π.
    pub prev_rad: Option<[f64; STRIPS]>,
    /// What the last `respond` used as `prev_rad` (for [`Wing::strip_loads`]).
    pub used_rad: Option<[f64; STRIPS]>,
    /// α of the last `respond`, rad.
    pub last_rad: [f64; STRIPS],
}

/// The state of the lagged separation (dynamic stall, docs/model.md): per strip,
/// τ·ẋ = x0(α) − x with τ = lag·c/|w|. `advance` moves x exactly for x0 and |w| constant
/// over the step, x ← x0 + (x − x0)·e^{−h·|w|/(lag·c)}, with the values that make the step
/// second order ([`relaxation`]): x0 the mean of the static fraction over the coming step and
/// |w| its value at the step's middle, both from the last two `respond`s (α and |w| taken
/// linear through them); on the first step, before there are two, the values of the last
/// `respond` (first order for that one step).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SeparationLag {
    /// Time constant in chord transit times c/|w|.
    pub lag_chords: f64,
    /// The fractions now, and x0 and |w| of the last `respond`.
    pub state: Separation,
    /// The fractions the last `respond` used (for [`Wing::strip_loads`]).
    pub used: [f64; STRIPS],
    /// The α one step earlier the last `respond` used (`state.prev_alpha_rad` then; for
    /// [`Wing::strip_loads`]).
    #[serde(default)]
    pub used_prev_alpha_rad: Option<[f64; STRIPS]>,
    /// α of the last `respond`, rad, as it reported it.
    #[serde(default)]
    pub alpha_rad: [f64; STRIPS],
    /// |w| of the `respond` one step before the last, m/s (`None` before the first
    /// `advance`; its α is `state.prev_alpha_rad`).
    #[serde(default)]
    pub prev_speed_mps: Option<[f64; STRIPS]>,
}

/// The constant x0 and |w| (m/s) over the coming step of one strip whose last two `respond`s
/// found α `alpha_rad`, |w| `speed_mps` and, a step earlier, `prev`: taking α and |w| linear
/// in time through them, x0 is the mean of the static attached fraction over the step
/// ([`StallCurves::attached_static_ahead`]) and |w| its value at the middle, 1.5·|w| − 0.5·|w|
/// of a step earlier (not below 0). For these, the exact step of τ·ẋ = x0 − x differs from
/// that of the varying x0(α(t)) and τ(t) by O(h³) where x0 is smooth and by O(h²) in a step
/// where α crosses the stall angle (a few per cycle): second order over a cycle, where holding
/// the values of the step's start is first order (test
/// `lagged_relaxation_is_second_order` in nodes/wing/tests/separation.rs).
#[inline]
pub fn relaxation(
    curves: &StallCurves,
    alpha_rad: f64,
    speed_mps: f64,
    prev: (f64, f64),
) -> (f64, f64) {
    let (prev_alpha_rad, prev_speed_mps) = prev;
    (
        curves.attached_static_ahead(alpha_rad, prev_alpha_rad),
        (1.5 * speed_mps - 0.5 * prev_speed_mps).max(0.0),
    )
}

impl Wing {
    /// Builds from the checked config.
    pub fn new(side: Side, cfg: &Config) -> Result<Self, ConfigError> {
        let table = StripTable::new(side, &cfg.wing);
        let step_ns = cfg.step_ns();
        if step_ns <= 0 {
            return Err(ConfigError::invalid(
                "sim.step_s",
                cfg.sim.step_s,
                "must be at least 1 ns",
            ));
        }
        let torsion = match cfg.wing.torsion {
            TorsionMode::Rigid => None,
            TorsionMode::Modal => Some(ModalTorsion::new(&cfg.wing, step_ns)),
        };
        Ok(Self {
            side,
            lanes: StripLanes::new(&table),
            table,
            aero: AeroModel::new(cfg),
            torsion,
            kernel: StripKernel::default_kernel(),
            last_inputs: None,
            totals: LoadTotals::default(),
            forcing_nm: [0.0; TORSION_MODES],
            forcing_stamp_ns: None,
            prev_forcing_nm: [0.0; TORSION_MODES],
            prev_stamp_ns: None,
            time_ns: 0,
            lag: (cfg.aero.separation_lag_chords > 0.0).then(|| SeparationLag {
                lag_chords: cfg.aero.separation_lag_chords,
                state: Separation::default(),
                used: [1.0; STRIPS],
                used_prev_alpha_rad: None,
                alpha_rad: [0.0; STRIPS],
                prev_speed_mps: None,
            }),
            // A smooth transition has no jump to average: it is sampled at the instant. A
            // lagged separation averages its own jumps from its own α history.
            step_mean: (cfg.aero.stall_sampling == StallSampling::StepMean
                && cfg.aero.stall_blend_deg == 0.0
                && cfg.aero.separation_lag_chords == 0.0)
                .then_some(StepMean {
                    prev_rad: None,
                    used_rad: None,
                    last_rad: [0.0; STRIPS],
                }),
        })
    }

    /// The lagged separation's state (`None` for the quasi-steady model).
    pub fn separation(&self) -> Option<&SeparationLag> {
        self.lag.as_ref()
    }

    /// The side of this wing.
    pub fn side(&self) -> Side {
        self.side
    }

    /// Node name used in errors: `/left/wing` or `/right/wing`.
    pub fn node_name(&self) -> &'static str {
        match self.side {
            Side::Left => "/left/wing",
            Side::Right => "/right/wing",
        }
    }

    /// Strip layout and geometry.
    pub fn strip_table(&self) -> &StripTable {
        &self.table
    }

    /// Air model (coefficients, projection, density, incidence).
    pub fn aero_model(&self) -> &AeroModel {
        &self.aero
    }

    /// Torsion modes (`None` for `wing.torsion: rigid`).
    pub fn torsion(&self) -> Option<&ModalTorsion> {
        self.torsion.as_ref()
    }

    /// Per-strip detail of the last `respond` (all zero before the first), recomputed by the
    /// scalar path [`aero::evaluate`] from the same inputs: `respond` itself forms only the
    /// sums, and the two paths give the same bits.
    pub fn strip_loads(&self) -> StripLoads {
        let mut loads = StripLoads::default();
        if let Some((joint, odom, twist)) = &self.last_inputs {
            // The fractions and the α history this `respond` used.
            let mut sep = self.lag.as_ref().map(|lag| Separation {
                attached: lag.used,
                prev_alpha_rad: lag.used_prev_alpha_rad,
                ..lag.state
            });
            let prev = self.step_mean.as_ref().and_then(|m| m.used_rad.as_ref());
            let weights = Weights::new(sep.as_mut(), prev);
            let flows = (joint, odom);
            aero::evaluate_weighted(&self.table, &self.aero, flows, twist, weights, &mut loads);
        }
        loads
    }

    /// The strip loop `respond` runs.
    pub fn strip_kernel(&self) -> StripKernel {
        self.kernel
    }

    /// Chooses the strip loop (results are the same bits; benchmarks and tests compare them).
    pub fn set_strip_kernel(&mut self, kernel: StripKernel) {
        self.kernel = kernel;
    }

    /// Sim time of the torsion state, ns.
    pub fn time_ns(&self) -> i64 {
        self.time_ns
    }

    /// Sets the modal state (initial conditions, tests); ignored for a rigid wing.
    pub fn set_torsion_state(
        &mut self,
        modal_rad: [f64; TORSION_MODES],
        rate_radps: [f64; TORSION_MODES],
    ) {
        if let Some(t) = self.torsion.as_mut() {
            t.set_state(modal_rad, rate_radps);
        }
    }

    /// Efforts and report for the flows of the current step.
    pub fn respond(&mut self, joint: &JointFlow, odom: &Odometry) -> WingOutput {
        let (modal, rates) = match &self.torsion {
            Some(t) => (*t.modal_rad(), *t.modal_rate_radps()),
            None => ([0.0; TORSION_MODES], [0.0; TORSION_MODES]),
        };
        let mut alpha_rad = [0.0; STRIPS];
        if let Some(lag) = self.lag.as_mut() {
            lag.used = lag.state.attached;
            lag.used_prev_alpha_rad = lag.state.prev_alpha_rad;
        }
        // Borrowed, not copied: the α history is three strip arrays.
        let prev = self.step_mean.as_ref().and_then(|m| m.prev_rad.as_ref());
        let weights = Weights::new(self.lag.as_mut().map(|lag| &mut lag.state), prev);
        let (table, aero, flows) = (&self.table, &self.aero, (joint, odom));
        // One branch on the kernel for the twists and the loads.
        let (twist, totals) = match self.kernel {
            StripKernel::Lanes => {
                let twist = self.lanes.twist(&modal);
                let a = &mut alpha_rad;
                let t =
                    lanes::evaluate_weighted(&self.lanes, table, aero, flows, &twist, weights, a);
                (twist, t)
            }
            StripKernel::Scalar => {
                let twist = table.twist(&modal);
                let a = &mut alpha_rad;
                let t = aero::evaluate_totals_weighted(table, aero, flows, &twist, weights, a);
                (twist, t)
            }
        };
        self.last_inputs = Some((*joint, *odom, twist));
        if let Some(lag) = self.lag.as_mut() {
            lag.alpha_rad = alpha_rad;
        }
        if let Some(m) = self.step_mean.as_mut() {
            m.used_rad = m.prev_rad;
            m.last_rad = alpha_rad;
        }
        self.totals = totals;
        self.forcing_nm = totals.modal_force_nm;
        self.forcing_stamp_ns = Some(joint.stamp_ns);

        let stamp = joint.stamp_ns;
        let q = totals.hinge_nm;
        let flap_power_w = -(q[0] * joint.dgamma_radps[0] + q[1] * joint.dgamma_radps[1]);
        // θt(b) = Σ Yj·sin((2j − 1)π/2) = Y1 − Y2 + Y3.
        let twist_tip_rad = modal[0] - modal[1] + modal[2];
        let (energy, loss, work) = match &self.torsion {
            Some(t) => (t.energy_j(), t.damping_loss_j(), t.aero_work_j()),
            None => (0.0, 0.0, 0.0),
        };
        WingOutput {
            hinge: HingeEffort {
                stamp_ns: stamp,
                q_nm: q,
            },
            wrench: Wrench {
                stamp_ns: stamp,
                force_n: totals.force_n.into(),
                torque_nm: totals.torque_nm.into(),
            },
            state: WingState {
                stamp_ns: stamp,
                alpha_rad,
                twist_rad: twist,
                alpha_tip_rad: alpha_rad[STRIPS - 1],
                twist_tip_rad,
                flap_power_w,
                modal_rad: modal,
                modal_rate_radps: rates,
                torsion_energy_j: energy,
                torsion_damping_loss_j: loss,
                torsion_aero_work_j: work,
                attached_tip: self.attached_tip(alpha_rad[STRIPS - 1]),
            },
        }
    }

    /// The tip's attached fraction as the last `respond` loaded it, at its α `alpha_tip_rad`:
    /// the lagged fraction, the step mean's weight, or the static 1 or 0.
    fn attached_tip(&self, alpha_tip_rad: f64) -> f64 {
        let curves = &self.aero.curves;
        match (
            &self.lag,
            self.step_mean.as_ref().and_then(|m| m.used_rad.as_ref()),
        ) {
            (Some(lag), _) => lag.used[STRIPS - 1],
            (None, Some(prev)) => curves.step_mean_weight(alpha_tip_rad, prev[STRIPS - 1]),
            (None, None) => curves.attached_static(alpha_tip_rad),
        }
    }

    /// The step mean's state (`None` with `aero.stall_sampling: point`, a transition or a
    /// lagged separation).
    pub fn step_mean(&self) -> Option<&StepMean> {
        self.step_mean.as_ref()
    }

    /// Advances the torsion modes from t to t + h.
    ///
    /// Uses the modal forcing of the last [`respond`](Self::respond), extrapolated linearly
    /// with its backward difference over the previous step. Fails if `h_ns` < 0 or the modal
    /// state stops being finite.
    pub fn advance(&mut self, h_ns: i64) -> Result<(), NumericalError> {
        if h_ns < 0 {
            return Err(NumericalError {
                time_s: self.time_ns as f64 * 1e-9,
                node: self.node_name().to_string(),
                state: "step_ns".to_string(),
                value: h_ns as f64,
            });
        }
        if h_ns == 0 {
            return Ok(());
        }
        let node = self.node_name();
        let (f, m, q) = (
            self.totals.force_n,
            self.totals.torque_nm,
            self.totals.hinge_nm,
        );
        let loads_finite = all_finite(&[f.x, f.y, f.z, m.x, m.y, m.z, q[0], q[1]]);
        if !loads_finite {
            NumericalError::check(
                self.time_ns,
                node,
                [
                    ("force_n.x", f.x),
                    ("force_n.y", f.y),
                    ("force_n.z", f.z),
                    ("torque_nm.x", m.x),
                    ("torque_nm.y", m.y),
                    ("torque_nm.z", m.z),
                    ("hinge_nm[0]", q[0]),
                    ("hinge_nm[1]", q[1]),
                ],
            )?;
        }
        if let Some(t) = self.torsion.as_mut() {
            let mut rate = [0.0; TORSION_MODES];
            let inv_dt = self
                .forcing_stamp_ns
                .and_then(|now| backward_difference_per_s(self.prev_stamp_ns, now));
            if let Some(inv_dt) = inv_dt {
                for ((r, f), f_prev) in rate
                    .iter_mut()
                    .zip(self.forcing_nm.iter())
                    .zip(self.prev_forcing_nm.iter())
                {
                    *r = (f - f_prev) * inv_dt;
                }
            }
            if !all_finite(&self.forcing_nm) {
                NumericalError::check(
                    self.time_ns,
                    node,
                    [
                        ("modal_force_nm[0]", self.forcing_nm[0]),
                        ("modal_force_nm[1]", self.forcing_nm[1]),
                        ("modal_force_nm[2]", self.forcing_nm[2]),
                    ],
                )?;
            }
            t.step(&self.forcing_nm, &rate, h_ns);
            let (y, v) = (t.modal_rad(), t.modal_rate_radps());
            let state_finite = all_finite(&[y[0], y[1], y[2], v[0], v[1], v[2]]);
            if !state_finite {
                NumericalError::check(
                    self.time_ns,
                    node,
                    [
                        ("modal_rad[0]", y[0]),
                        ("modal_rad[1]", y[1]),
                        ("modal_rad[2]", y[2]),
                        ("modal_rate_radps[0]", v[0]),
                        ("modal_rate_radps[1]", v[1]),
                        ("modal_rate_radps[2]", v[2]),
                    ],
                )?;
            }
            self.prev_forcing_nm = self.forcing_nm;
            self.prev_stamp_ns = self.forcing_stamp_ns;
        }
        if let Some(m) = self.step_mean.as_mut() {
            m.prev_rad = Some(m.last_rad);
        }
        if let Some(lag) = self.lag.as_mut() {
            let h_s = h_ns as f64 * 1e-9;
            let curves = &self.aero.curves;
            let sep = &mut lag.state;
            for (i, st) in self.table.strips.iter().enumerate() {
                let (x0, speed) = match (&sep.prev_alpha_rad, &lag.prev_speed_mps) {
                    (Some(alpha), Some(speed)) => relaxation(
                        curves,
                        lag.alpha_rad[i],
                        sep.speed_mps[i],
                        (alpha[i], speed[i]),
                    ),
                    _ => (sep.attached_static[i], sep.speed_mps[i]),
                };
                let rate = speed / (lag.lag_chords * st.chord_m);
                sep.attached[i] = x0 + (sep.attached[i] - x0) * (-rate * h_s).exp();
            }
            sep.prev_alpha_rad = Some(lag.alpha_rad);
            lag.prev_speed_mps = Some(sep.speed_mps);
        }
        self.time_ns += h_ns;
        Ok(())
    }
}

/// Whether every value is finite, without branches: x·0 is ±0 for finite x and NaN for an
/// infinite or NaN one, so the sum is zero exactly when all are finite. The named check of
/// [`NumericalError::check`] runs only when this fails.
#[inline]
fn all_finite(values: &[f64]) -> bool {
    values.iter().fold(0.0, |acc, v| acc + v * 0.0) == 0.0
}
