//! Co-simulation across the bonds: the nodes exchange their bonds every exchange step
//! H = M·h and integrate at h in between (`docs/coupling.md`).
//!
//! The bonds are causal in one direction within a step: the mechanisms' and the body's flows
//! at t_k depend only on their states, the wings' efforts at t_k on those flows. An exchange
//! step n covers the steps k ∈ [nM, min((n+1)M, N+1)):
//! 1. each flow-side node (mechanism, body) *predicts* its flows over the exchange step,
//!    integrating against an extrapolation of its partners' efforts ([`Extrapolator`]);
//! 2. each wing answers every step of the window with its efforts at those flows and
//!    advances (exactly the per-step calls of the wing);
//! 3. each flow-side node *completes* the exchange step: with [`Coupling::Correct`] it goes
//!    back to the start of the step and integrates again with the efforts the wings computed;
//!    with [`Coupling::Extrapolate`] it keeps its prediction.
//!
//! With M = 1, `Correct` is the per-step exchange, bit for bit (`Extrapolate` is not: it
//! uses a step's efforts only from the next step on). With `Correct`, a node
//! whose flows do not depend on the efforts (the `ideal` drive, the fixed body) predicts
//! exactly, so the whole run is bit for bit the per-step exchange for every M.
//!
//! The same calls run in the embedded [`Engine`](crate::Engine) and in the DDS nodes, so
//! both transports compute the same numbers.

use ornithopter_body::Body;
use ornithopter_config::{Config, Coupling};
use ornithopter_motor::Drivetrain;
use ornithopter_msgs::{
    BodyState, HingeEffort, JointFlow, MotorState, NumericalError, Odometry, Side, WingOutput,
    Wrench,
};
use ornithopter_wing::Wing;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// The exchange schedule and scheme, from the checked config.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Schedule {
    /// Integration step h, ns.
    pub h_ns: i64,
    /// Steps per exchange M ≥ 1.
    pub m: u64,
    /// Index N of the last step of the run.
    pub last_step: u64,
    /// The scheme.
    pub coupling: Coupling,
    /// Extrapolation order of the efforts (0, 1, 2).
    pub order: u8,
}

impl Schedule {
    /// The schedule of `cfg`.
    pub fn of(cfg: &Config) -> Self {
        Self {
            h_ns: cfg.step_ns(),
            m: cfg.sim.steps_per_exchange(),
            last_step: cfg.sim.last_step_index(),
            coupling: cfg.sim.coupling,
            order: cfg.sim.coupling_order,
        }
    }

    /// Exchange step H = M·h, ns.
    pub fn exchange_ns(&self) -> i64 {
        self.m as i64 * self.h_ns
    }

    /// Index n of the exchange step that holds step `k`.
    pub fn exchange_of(&self, k: u64) -> u64 {
        k / self.m
    }

    /// First step of exchange step `n`.
    pub fn first_step(&self, n: u64) -> u64 {
        n * self.m
    }

    /// Steps in exchange step `n` (M, fewer for the last, 0 past the end).
    pub fn len(&self, n: u64) -> usize {
        let first = self.first_step(n);
        if first > self.last_step {
            0
        } else {
            (self.last_step + 1 - first).min(self.m) as usize
        }
    }

    /// Number of exchange steps of the run.
    pub fn exchanges(&self) -> u64 {
        self.last_step / self.m + 1
    }

    /// Whether a node advances after step `k` (every step but the run's last).
    pub fn advances_after(&self, k: u64) -> bool {
        k < self.last_step
    }
}

/// Extrapolation of a D-component effort over the next exchange step from its samples at
/// the last step of the previous exchange steps (spacing M steps).
///
/// With the samples y0 (the latest), y1, y2 at s = 0, −1, −2 (units of M steps), the
/// Lagrange polynomial of order p at s = (j + 1)/M, step j of the next exchange step, is
/// y0 (p = 0), y0 + s·(y0 − y1) (p = 1), plus s(s + 1)/2·(y0 − 2y1 + y2) (p = 2). The order
/// drops to what the history allows; with none the prediction is 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Extrapolator<const D: usize> {
    ends: [[f64; D]; 3],
    count: usize,
    order: u8,
}

impl<const D: usize> Extrapolator<D> {
    /// An empty history, extrapolating with polynomials of `order` (clamped to 2).
    pub fn new(order: u8) -> Self {
        Self {
            ends: [[0.0; D]; 3],
            count: 0,
            order: order.min(2),
        }
    }

    /// The history (the checkpoint state): the last three samples, latest first, and how
    /// many are valid.
    pub fn save_state(&self) -> ExtrapolatorState {
        ExtrapolatorState {
            ends: self.ends.iter().map(|e| e.to_vec()).collect(),
            count: self.count as u8,
        }
    }

    /// Puts back a history of [`Extrapolator::save_state`]; fails (and changes nothing) when
    /// it has not three samples of `D` components, or claims more than three.
    pub fn restore_state(&mut self, state: &ExtrapolatorState) -> Result<(), StateError> {
        let shape_ok = state.ends.len() == 3 && state.ends.iter().all(|e| e.len() == D);
        if !shape_ok || state.count > 3 {
            return Err(StateError {
                what: format!(
                    "effort history of {} samples of {:?} components (count {}), 3 of {D} expected",
                    state.ends.len(),
                    state.ends.iter().map(Vec::len).collect::<Vec<_>>(),
                    state.count
                ),
            });
        }
        for (dst, src) in self.ends.iter_mut().zip(&state.ends) {
            dst.copy_from_slice(src);
        }
        self.count = usize::from(state.count);
        Ok(())
    }

    /// Records the effort at the last step of an exchange step.
    pub fn push(&mut self, last: [f64; D]) {
        self.ends[2] = self.ends[1];
        self.ends[1] = self.ends[0];
        self.ends[0] = last;
        self.count = (self.count + 1).min(3);
    }

    /// The prediction at step `j` (0-based) of an exchange step of `m` steps.
    pub fn predict(&self, j: usize, m: u64) -> [f64; D] {
        let p = (self.order as usize).min(self.count.saturating_sub(1));
        if self.count == 0 {
            return [0.0; D];
        }
        let s = (j + 1) as f64 / m as f64;
        let [y0, y1, y2] = &self.ends;
        let mut out = *y0;
        if p >= 1 {
            for (o, (a, b)) in out.iter_mut().zip(y0.iter().zip(y1.iter())) {
                *o += s * (a - b);
            }
        }
        if p >= 2 {
            let c = 0.5 * s * (s + 1.0);
            for (i, o) in out.iter_mut().enumerate() {
                *o += c * (y0[i] - 2.0 * y1[i] + y2[i]);
            }
        }
        out
    }
}

/// The history of an [`Extrapolator`] (part of a flow-side node's checkpoint).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExtrapolatorState {
    /// The last three efforts at exchange ends, latest first.
    pub ends: Vec<Vec<f64>>,
    /// How many of them are valid (0..=3).
    pub count: u8,
}

/// A saved state that does not fit the node it is restored into.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("state does not fit: {what}")]
pub struct StateError {
    /// What does not fit.
    pub what: String,
}

/// A flow-side node of the bonds (a mechanism, the body): its flows are functions of its
/// state, it advances over a step with its partners' efforts of that step (which it may take
/// linear over the step from the step before's, as the body and the voltage and speed drives
/// do). `D` is the number of effort components the extrapolation carries.
pub trait FlowNode<const D: usize>: Clone + std::fmt::Debug {
    /// The flow bond it sends (stamped with its step time).
    type Flow: Copy + std::fmt::Debug;
    /// Its own report at a step.
    type Report: Copy + std::fmt::Debug;
    /// The efforts it receives for one step.
    type Effort;
    /// Flow at the current step.
    fn flow(&self) -> Self::Flow;
    /// Report at the current step.
    fn report(&self) -> Self::Report;
    /// Advances over `h_ns` with `effort`, the efforts of the step's start.
    fn advance_with(&mut self, effort: &Self::Effort, h_ns: i64) -> Result<(), NumericalError>;
    /// Advances what [`FlowNode::flow`] reads, to the same bits as
    /// [`FlowNode::advance_with`], and may leave the rest of the state behind: for a state that
    /// is discarded once its flows are read. Default: the full advance.
    fn advance_flows(&mut self, effort: &Self::Effort, h_ns: i64) -> Result<(), NumericalError> {
        self.advance_with(effort, h_ns)
    }
    /// The effort components of `effort`.
    fn components(effort: &Self::Effort) -> [f64; D];
    /// An effort from its components, stamped at the step of `flow`.
    fn effort(components: [f64; D], flow: &Self::Flow) -> Self::Effort;
    /// Its run-dependent state at a step boundary (a checkpoint).
    type State: Clone + std::fmt::Debug + PartialEq + Serialize + DeserializeOwned;
    /// The state at the current step.
    fn save_state(&self) -> Self::State;
    /// Puts a node built from the run's config back into `state`.
    fn restore_state(&mut self, state: &Self::State);
}

impl FlowNode<2> for Drivetrain {
    type Flow = JointFlow;
    type Report = MotorState;
    type Effort = HingeEffort;
    fn flow(&self) -> JointFlow {
        Drivetrain::flow(self)
    }
    fn report(&self) -> MotorState {
        self.state()
    }
    fn advance_with(&mut self, effort: &HingeEffort, h_ns: i64) -> Result<(), NumericalError> {
        self.advance(effort, h_ns)
    }
    fn advance_flows(&mut self, effort: &HingeEffort, h_ns: i64) -> Result<(), NumericalError> {
        Drivetrain::advance_flows(self, effort, h_ns)
    }
    fn components(effort: &HingeEffort) -> [f64; 2] {
        effort.q_nm
    }
    fn effort(q_nm: [f64; 2], flow: &JointFlow) -> HingeEffort {
        HingeEffort {
            stamp_ns: flow.stamp_ns,
            q_nm,
        }
    }
    type State = ornithopter_motor::snapshot::DrivetrainState;
    fn save_state(&self) -> Self::State {
        Drivetrain::save_state(self)
    }
    fn restore_state(&mut self, state: &Self::State) {
        Drivetrain::restore_state(self, state);
    }
}

impl FlowNode<12> for Body {
    type Flow = Odometry;
    type Report = BodyState;
    type Effort = [Wrench; 2];
    fn flow(&self) -> Odometry {
        self.odometry()
    }
    fn report(&self) -> BodyState {
        self.state()
    }
    fn advance_with(&mut self, wrenches: &[Wrench; 2], h_ns: i64) -> Result<(), NumericalError> {
        self.advance(wrenches, h_ns)
    }
    fn advance_flows(&mut self, wrenches: &[Wrench; 2], h_ns: i64) -> Result<(), NumericalError> {
        Body::advance_flows(self, wrenches, h_ns)
    }
    fn components(w: &[Wrench; 2]) -> [f64; 12] {
        let mut out = [0.0; 12];
        for (i, wr) in w.iter().enumerate() {
            out[6 * i..6 * i + 3].copy_from_slice(&wr.force_n);
            out[6 * i + 3..6 * i + 6].copy_from_slice(&wr.torque_nm);
        }
        out
    }
    fn effort(v: [f64; 12], flow: &Odometry) -> [Wrench; 2] {
        let one = |i: usize| Wrench {
            stamp_ns: flow.stamp_ns,
            force_n: [v[6 * i], v[6 * i + 1], v[6 * i + 2]],
            torque_nm: [v[6 * i + 3], v[6 * i + 4], v[6 * i + 5]],
        };
        [one(0), one(1)]
    }
    type State = ornithopter_body::snapshot::BodySnapshot;
    fn save_state(&self) -> Self::State {
        Body::save_state(self)
    }
    fn restore_state(&mut self, state: &Self::State) {
        Body::restore_state(self, state);
    }
}

/// A flow-side node's record of one step: its flow and its report.
pub type Record<N, const D: usize> = (<N as FlowNode<D>>::Flow, <N as FlowNode<D>>::Report);

/// A flow-side node's end of its bonds over exchange steps: predicts its flows, completes
/// each window with its partners' efforts (module doc).
#[derive(Debug, Clone)]
pub struct Port<N: FlowNode<D>, const D: usize> {
    node: N,
    efforts: Extrapolator<D>,
    start: Option<N>,
    record: Vec<Record<N, D>>,
}

/// A mechanism's end of its bonds (flows out, hinge efforts in).
pub type MechanismPort = Port<Drivetrain, 2>;
/// The body's end of its bonds (odometry out, both wing wrenches in).
pub type BodyPort = Port<Body, 12>;

impl<N: FlowNode<D>, const D: usize> Port<N, D> {
    /// Wraps `node` for `schedule`.
    pub fn new(node: N, schedule: &Schedule) -> Self {
        Self {
            node,
            efforts: Extrapolator::new(schedule.order),
            start: None,
            record: Vec::with_capacity(schedule.m as usize),
        }
    }

    /// The node (its state at the current step).
    pub fn node(&self) -> &N {
        &self.node
    }

    /// Predicts the flows of exchange step `n`, appending one per step to `flows`.
    pub fn predict(
        &mut self,
        schedule: &Schedule,
        n: u64,
        flows: &mut Vec<N::Flow>,
    ) -> Result<(), NumericalError> {
        let len = schedule.len(n);
        let first = schedule.first_step(n);
        self.record.clear();
        let keep = schedule.coupling == Coupling::Extrapolate;
        // With `Correct`, a window of one step needs no snapshot: its flow is the state's.
        self.start = (!keep && len > 1).then(|| self.node.clone());
        for j in 0..len {
            let k = first + j as u64;
            let flow = self.node.flow();
            flows.push(flow);
            if keep {
                self.record.push((flow, self.node.report()));
            }
            let last = j + 1 == len;
            if (keep || !last) && schedule.advances_after(k) {
                let effort = N::effort(self.efforts.predict(j, schedule.m), &flow);
                if keep {
                    self.node.advance_with(&effort, schedule.h_ns)?;
                } else {
                    // `complete` starts again from `start`: only the flows of this pass count.
                    self.node.advance_flows(&effort, schedule.h_ns)?;
                }
            }
        }
        Ok(())
    }

    /// Completes exchange step `n` with the partners' efforts (one per step of the window);
    /// returns the node's record of the window: its flows and report at each step.
    pub fn complete(
        &mut self,
        schedule: &Schedule,
        n: u64,
        efforts: &[N::Effort],
    ) -> Result<&[Record<N, D>], NumericalError> {
        let first = schedule.first_step(n);
        if schedule.coupling == Coupling::Correct {
            if let Some(start) = self.start.take() {
                self.node = start;
            }
            self.record.clear();
            for (j, effort) in efforts.iter().enumerate() {
                let k = first + j as u64;
                self.record.push((self.node.flow(), self.node.report()));
                if schedule.advances_after(k) {
                    self.node.advance_with(effort, schedule.h_ns)?;
                }
            }
        }
        if let Some(last) = efforts.last() {
            self.efforts.push(N::components(last));
        }
        Ok(&self.record)
    }
}

/// A flow-side port's state between exchange steps: its node's and the effort history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PortState<S> {
    /// The node's state.
    pub node: S,
    /// The extrapolator's history.
    pub efforts: ExtrapolatorState,
}

impl<N: FlowNode<D>, const D: usize> Port<N, D> {
    /// The state between two exchange steps (after [`Port::complete`]; what a window in
    /// progress holds besides is not part of it).
    pub fn save_state(&self) -> PortState<N::State> {
        PortState {
            node: self.node.save_state(),
            efforts: self.efforts.save_state(),
        }
    }

    /// Puts this port (built from the run's config) back into `state`, between exchange
    /// steps.
    pub fn restore_state(&mut self, state: &PortState<N::State>) -> Result<(), StateError> {
        self.efforts.restore_state(&state.efforts)?;
        self.node.restore_state(&state.node);
        self.start = None;
        self.record.clear();
        Ok(())
    }
}

impl MechanismPort {
    /// Sets the terminal voltage from the current step on (at an exchange boundary).
    pub fn set_voltage(&mut self, volts: f64) {
        self.node.set_voltage(volts);
    }

    /// This port for the other side's mechanism, in the same state with the same effort
    /// history ([`Drivetrain::for_side`]; between exchange steps).
    pub fn for_side(&self, side: Side) -> Self {
        Self {
            node: self.node.for_side(side),
            ..self.clone()
        }
    }
}

/// A wing's answer to an exchange step: its efforts at each step of the window, advancing
/// after each (the per-step calls of [`Wing`]); appends one output per step to `out`.
pub fn respond_window(
    wing: &mut Wing,
    schedule: &Schedule,
    n: u64,
    flows: &[JointFlow],
    odometry: &[Odometry],
    out: &mut Vec<WingOutput>,
) -> Result<(), NumericalError> {
    let first = schedule.first_step(n);
    for (j, (flow, odom)) in flows.iter().zip(odometry).enumerate() {
        out.push(wing.respond(flow, odom));
        if schedule.advances_after(first + j as u64) {
            wing.advance(schedule.h_ns)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The extrapolator reproduces polynomials of its order exactly: samples of
    /// y(s) = 3 − 2s + 0.5s² at s = −2, −1, 0 (units of M steps) predict y((j+1)/M) to
    /// rounding with order 2; order 1 is exact for the line 3 − 2s; order 0 holds y0.
    #[test]
    fn extrapolator_is_exact_on_polynomials_of_its_order() {
        let quad = |s: f64| 3.0 - 2.0 * s + 0.5 * s * s;
        let line = |s: f64| 3.0 - 2.0 * s;
        let m = 8;
        let mut e2 = Extrapolator::<1>::new(2);
        let mut e1 = Extrapolator::<1>::new(1);
        let mut e0 = Extrapolator::<1>::new(0);
        for s in [-2.0, -1.0, 0.0] {
            e2.push([quad(s)]);
            e1.push([line(s)]);
            e0.push([line(s)]);
        }
        for j in 0..m {
            let s = (j + 1) as f64 / m as f64;
            assert!((e2.predict(j, m as u64)[0] - quad(s)).abs() < 1e-14);
            assert!((e1.predict(j, m as u64)[0] - line(s)).abs() < 1e-14);
            assert_eq!(e0.predict(j, m as u64)[0], line(0.0));
        }
        // With one sample only, every order holds it; with none, 0.
        let mut short = Extrapolator::<1>::new(2);
        assert_eq!(short.predict(3, 8), [0.0]);
        short.push([5.0]);
        assert_eq!(short.predict(3, 8), [5.0]);
    }

    /// The schedule tiles steps 0..=N with windows of M (the last shorter) and no overlap.
    #[test]
    fn schedule_tiles_the_run() {
        let s = Schedule {
            h_ns: 125_000,
            m: 16,
            last_step: 100,
            coupling: Coupling::Correct,
            order: 1,
        };
        let total: usize = (0..s.exchanges()).map(|n| s.len(n)).sum();
        assert_eq!(total, 101);
        assert_eq!(s.len(6), 5);
        assert_eq!(s.len(7), 0);
        assert_eq!(s.exchanges(), 7);
        assert!(!s.advances_after(100));
    }
}
