//! The coupling step the accuracy allows, per case (docs/convergence.md).
//!
//! The cycle means converge at first order in h when the loads jump at stall
//! (`aero.stall_blend_deg` = 0, eq 45-46 as printed) and each strip is loaded at the step's
//! instant (`aero.stall_sampling: point`), and at second order with a smooth transition
//! (> 0) or with the jump averaged over the step (`step_mean`). The rule below gives the step
//! that kept every compared cycle mean within 0.1 % of its h → 0 limit in the measured cases
//! (`benches/src/bin/convergence.rs`, `blend` and `mean` ladders), written as steps per
//! flapping cycle because the coupling error follows the rate of change of the loads, which
//! scales with the flapping frequency.

use ornithopter_config::{BodyMode, Config, StallSampling};

/// Steps per flapping cycle with the stall jumps: 0.125 ms at 6 Hz.
pub const STEPS_PER_CYCLE_JUMP: f64 = 1333.0;
/// Steps per flapping cycle with a smooth stall transition or the step mean of the jump:
/// 0.5 ms at 6 Hz.
pub const STEPS_PER_CYCLE_SMOOTH: f64 = 333.0;
/// Steps per flapping cycle at least, with a `free` or `longitudinal` body: 0.25 ms at 6 Hz.
/// The body's coupling is second order too, but with a larger error constant (a flight
/// whose speed changes over the cycles compared: 1.2e-3 and 1.9e-3 at 0.5 ms, 3.1e-4 and
/// 4.7e-4 at 0.25 ms, ideal drive and the full model; docs/convergence.md "The free body").
pub const STEPS_PER_CYCLE_FREE_BODY: f64 = 666.0;

/// The recommended `sim.step_s` of a case and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepAdvice {
    /// Largest step expected to keep every cycle mean within 0.1 % of its h → 0 limit, s.
    pub step_s: f64,
    /// Order of convergence of the cycle means in h (1 with the stall jumps sampled at the
    /// instant, 2 with a transition, the step mean or the lagged separation).
    pub order: u32,
    /// Why: the stall model and its sampling.
    pub basis: StepBasis,
    /// Whether the body moves (`free`, `longitudinal`), which asks at least
    /// [`STEPS_PER_CYCLE_FREE_BODY`].
    pub free_body: bool,
}

/// What sets the order of a case.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepBasis {
    /// The jumps of eq 45-46 at the step's instant (`aero.stall_sampling: point`).
    JumpAtInstant,
    /// The jumps averaged over the step (`aero.stall_sampling: step_mean`).
    JumpStepMean,
    /// A smooth transition (`aero.stall_blend_deg` > 0).
    Smooth,
    /// The lagged separation (`aero.separation_lag_chords` > 0): second order whatever the
    /// sampling, with the step of the jumps at the instant, which its most separated measured
    /// case needs (docs/convergence.md).
    Lagged,
}

/// The step of `cfg`'s case: the flapping period over [`STEPS_PER_CYCLE_JUMP`] or
/// [`STEPS_PER_CYCLE_SMOOTH`], rounded down to a whole microsecond.
pub fn step_advice(cfg: &Config) -> StepAdvice {
    let period_s = 1.0 / cfg.kinematics.frequency_hz;
    let basis = if cfg.aero.separation_lag_chords > 0.0 {
        StepBasis::Lagged
    } else if cfg.aero.stall_blend_deg > 0.0 {
        StepBasis::Smooth
    } else if cfg.aero.stall_sampling == StallSampling::StepMean {
        StepBasis::JumpStepMean
    } else {
        StepBasis::JumpAtInstant
    };
    let (per_cycle, order) = match basis {
        StepBasis::JumpAtInstant => (STEPS_PER_CYCLE_JUMP, 1),
        StepBasis::Lagged => (STEPS_PER_CYCLE_JUMP, 2),
        StepBasis::JumpStepMean | StepBasis::Smooth => (STEPS_PER_CYCLE_SMOOTH, 2),
    };
    let free_body = cfg.body.mode != BodyMode::Fixed;
    let per_cycle = match free_body {
        true => per_cycle.max(STEPS_PER_CYCLE_FREE_BODY),
        false => per_cycle,
    };
    StepAdvice {
        step_s: per_step(period_s, per_cycle),
        order,
        basis,
        free_body,
    }
}

/// `period_s / per_cycle` rounded down to a whole microsecond.
fn per_step(period_s: f64, per_cycle: f64) -> f64 {
    (period_s / per_cycle * 1e6).floor() * 1e-6
}

impl StepAdvice {
    /// A one-line note for a run at `step_s`, if it is more than 1 % larger than the
    /// recommended step (cycle means may leave 0.1 %) or at most half of it (the same
    /// accuracy for fewer steps); `None` near the recommendation.
    pub fn note(&self, step_s: f64) -> Option<String> {
        // The measured alternative to this rule (crates/cli/src/step_cmd.rs).
        const MEASURE: &str = "`ornithopter step` measures this case's own step, \
                               `ornithopter run --auto-step` runs at it";
        let why = match self.basis {
            StepBasis::JumpAtInstant => {
                "stall jumps sampled at the step's instant, aero.stall_sampling = point: \
                 first order in h"
            }
            StepBasis::JumpStepMean => {
                "stall jumps averaged over the step, aero.stall_sampling = step_mean: second \
                 order in h"
            }
            StepBasis::Smooth => "smooth stall transition: second order in h",
            StepBasis::Lagged => {
                "lagged separation: second order in h, but its error constant is large where \
                 the wing is mostly separated (the literature defaults with a lag of 1.9 \
                 chords need this step)"
            }
        };
        let body = match self.free_body {
            true => "; a moving body, at least the flapping period / 666",
            false => "",
        };
        let rec = self.step_s;
        // With the jumps at the instant, the same model at second order allows a step
        // STEPS_PER_CYCLE_JUMP / STEPS_PER_CYCLE_SMOOTH times larger.
        let alternative = if self.basis == StepBasis::JumpAtInstant {
            let mean = per_step(rec * STEPS_PER_CYCLE_JUMP, STEPS_PER_CYCLE_SMOOTH);
            format!("; with aero.stall_sampling=step_mean, the same model, {mean} s")
        } else {
            String::new()
        };
        if step_s > 1.01 * rec {
            Some(format!(
                "note: sim.step_s = {step_s} s is larger than {rec} s, the step that keeps \
                 cycle means within 0.1 % in this case ({why}{body}; docs/convergence.md)\
                 {alternative}; {MEASURE}"
            ))
        } else if step_s <= 0.5 * rec {
            Some(format!(
                "note: sim.step_s = {step_s} s is {:.1}x smaller than needed: {rec} s keeps \
                 cycle means within 0.1 % in this case ({why}{body}; docs/convergence.md); {MEASURE}",
                rec / step_s
            ))
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rule reproduces the measured steps at the nominal 6 Hz: 0.5 ms with the step mean
    /// of the jumps (the defaults: `sim.step_s` is that step, so a default run prints no
    /// note) and with a transition, 0.125 ms with the jumps at the instant and with a lagged
    /// separation (second order, but the literature defaults with a lag need it); it halves
    /// when the frequency doubles; and the note speaks only away from it, naming the step
    /// mean's step to a `point` run.
    #[test]
    fn rule_and_note() {
        let mut cfg = Config::default();
        let mean = step_advice(&cfg);
        assert_eq!((mean.step_s, mean.order), (500e-6, 2));
        assert_eq!(mean.step_s, cfg.sim.step_s);
        assert!(mean.note(cfg.sim.step_s).is_none());
        assert!(mean
            .note(1e-3)
            .is_some_and(|n| n.contains("averaged over the step")));
        cfg.aero.stall_sampling = StallSampling::Point;
        let jump = step_advice(&cfg);
        assert_eq!((jump.step_s, jump.order), (125e-6, 1));
        assert!(jump.note(125e-6).is_none());
        assert!(jump
            .note(1e-3)
            .is_some_and(|n| n.contains("larger") && n.contains("step_mean, the same model")));
        cfg.aero.separation_lag_chords = 1.9;
        let lagged = step_advice(&cfg);
        assert_eq!((lagged.step_s, lagged.order), (125e-6, 2));
        assert!(lagged.note(5e-4).is_some_and(|n| n.contains("lagged")));
        cfg.aero.separation_lag_chords = 0.0;
        cfg.aero.stall_blend_deg = 4.0;
        let smooth = step_advice(&cfg);
        assert_eq!((smooth.step_s, smooth.order), (500e-6, 2));
        assert!(smooth
            .note(125e-6)
            .is_some_and(|n| n.contains("4.0x smaller")));
        assert!(smooth.note(400e-6).is_none());
        cfg.kinematics.frequency_hz = 12.0;
        assert_eq!(step_advice(&cfg).step_s, 250e-6);
        // A moving body halves the smooth cases' step, and leaves the jumps' smaller one.
        cfg.kinematics.frequency_hz = 6.0;
        cfg.body.mode = ornithopter_config::BodyMode::Free;
        let free = step_advice(&cfg);
        assert_eq!((free.step_s, free.free_body), (250e-6, true));
        assert!(free.note(5e-4).is_some_and(|n| n.contains("moving body")));
        cfg.aero.stall_blend_deg = 0.0;
        cfg.aero.stall_sampling = StallSampling::Point;
        assert_eq!(step_advice(&cfg).step_s, 125e-6);
    }
}
