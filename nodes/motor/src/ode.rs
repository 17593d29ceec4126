//! Adaptive Dormand–Prince 5(4) integrator over a fixed-size state.
//!
//! Used by the `speed` drive, by the `voltage` drive during the armature transient after a
//! voltage change, and as the reference of the fixed-step scheme (module `etd`).
//!
//! The drivetrain's only stiff part is the armature (L/R = 67 µs by default against a
//! 0.125-0.5 ms coupling step). An error-controlled explicit method resolves the current's transient after a
//! voltage change with small sub-steps and, once the current is slaved to the speed, runs at the
//! largest sub-step its error estimate allows (near the stability limit, about 3·L/R). The energy
//! accounts are integrated as extra states with the same stages, so the energy balance holds to
//! the integrator's tolerance.

/// State dimension: λ, λ̇, I, speed-loop integral, and the four energy accounts.
pub(crate) const DIM: usize = 8;

/// A state vector.
pub(crate) type State = [f64; DIM];

// Dormand–Prince 5(4) tableau (Hairer, Nørsett & Wanner, "Solving ODEs I", table 5.2).
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// The stage times as fractions of the step (the right-hand side depends on time through the
/// hinge efforts, linear over the coupling step).
const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
/// Fifth-order weights: the last row of A (first same as last), so the seventh stage is the
/// derivative at the new point.
const B5: [f64; 7] = [A[6][0], A[6][1], A[6][2], A[6][3], A[6][4], A[6][5], 0.0];
/// Embedded fourth-order weights.
const B4: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// The adaptive Dormand–Prince 5(4) integrator: error tolerances and the step-size memory
/// between calls.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DormandPrince {
    /// Absolute tolerance per component (state units).
    pub atol: State,
    /// Relative tolerance.
    pub rtol: f64,
    /// Largest sub-step, s.
    pub h_max_s: f64,
    /// Sub-step to try next, s.
    pub h_next_s: f64,
    /// Sub-steps taken (accepted) since construction.
    pub accepted: u64,
    /// Sub-steps rejected since construction.
    pub rejected: u64,
}

/// Why an integration could not finish.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum OdeFailure {
    /// The state or its rate became non-finite.
    NonFinite,
    /// The error control shrank the sub-step below rounding of the time.
    StepUnderflow,
}

impl DormandPrince {
    /// Integrates `y` from 0 to `span_s` under `f(t, y) -> ẏ`, t the time since the start of
    /// the span, s.
    pub(crate) fn integrate(
        &mut self,
        f: &mut impl FnMut(f64, &State) -> State,
        y: &mut State,
        span_s: f64,
    ) -> Result<(), OdeFailure> {
        let mut t = 0.0;
        let mut k1 = f(0.0, y);
        let mut h = self.h_next_s.min(self.h_max_s);
        // The step size the controller proposed after the first accepted step of this call.
        let mut h_after_first: Option<f64> = None;
        while t < span_s {
            let last = t + h >= span_s * (1.0 - 1e-12);
            let h_try = if last { span_s - t } else { h };
            if h_try <= span_s * 1e-14 {
                return Err(OdeFailure::StepUnderflow);
            }
            let (y_new, k7, err) = self.try_step(f, t, y, &k1, h_try);
            if !err.is_finite() || y_new.iter().any(|v| !v.is_finite()) {
                // A non-finite trial is retried smaller; it only fails when it persists.
                if h_try < span_s * 1e-9 {
                    return Err(OdeFailure::NonFinite);
                }
                h = 0.1 * h_try;
                self.rejected += 1;
                continue;
            }
            let factor = if err == 0.0 {
                5.0
            } else {
                (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
            };
            if err <= 1.0 {
                *y = y_new;
                k1 = k7;
                t = if last { span_s } else { t + h_try };
                self.accepted += 1;
                // The clipped last step says nothing about the natural step: keep the larger.
                let h_new = (h_try * factor).min(self.h_max_s);
                h = if last {
                    h.max(h_new).min(self.h_max_s)
                } else {
                    h_new
                };
                h_after_first.get_or_insert(h);
            } else {
                h = h_try * factor.min(1.0);
                self.rejected += 1;
            }
        }
        // The next call starts where this one started: right after a change of the held
        // inputs, whose small armature transient needs the shorter step, not at the step
        // size reached at the end of the span.
        self.h_next_s = h_after_first.unwrap_or(h);
        Ok(())
    }

    /// One trial step from time `t`: (5th-order solution, its rate for FSAL, scaled error
    /// norm).
    fn try_step(
        &self,
        f: &mut impl FnMut(f64, &State) -> State,
        t: f64,
        y: &State,
        k1: &State,
        h: f64,
    ) -> (State, State, f64) {
        let mut k = [[0.0; DIM]; 7];
        k[0] = *k1;
        for s in 1..7 {
            let mut ys = *y;
            for (j, kj) in k.iter().enumerate().take(s) {
                let a = A[s][j];
                if a != 0.0 {
                    for i in 0..DIM {
                        ys[i] += h * a * kj[i];
                    }
                }
            }
            k[s] = f(t + C[s] * h, &ys);
            if s == 6 {
                // Stage 7 is evaluated at the 5th-order solution itself (FSAL).
                let mut err = 0.0f64;
                for i in 0..DIM {
                    let mut e = 0.0;
                    for (j, kj) in k.iter().enumerate() {
                        e += (B5[j] - B4[j]) * kj[i];
                    }
                    let scale = self.atol[i] + self.rtol * y[i].abs().max(ys[i].abs());
                    err = err.max((h * e).abs() / scale);
                }
                return (ys, k[6], err);
            }
        }
        unreachable!("the stage loop returns at its last stage")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ẏ0 = −50·y0 + 50·cos t (a stiff-ish linear forcing written autonomously with y1 = t):
    /// exact solution from y0(0) = 0 is y0 = 50/(50² + 1)·(50 cos t + sin t − 50 e^{−50t}).
    /// With rtol 1e-12 the result at t = 1 must match to 1e-10.
    #[test]
    fn linear_forced_decay_matches_exact_solution() {
        let mut s = DormandPrince {
            atol: [1e-13; DIM],
            rtol: 1e-12,
            h_max_s: 0.1,
            h_next_s: 1e-4,
            accepted: 0,
            rejected: 0,
        };
        let mut y = [0.0; DIM];
        let mut f = |_t: f64, y: &State| {
            let mut d = [0.0; DIM];
            d[0] = -50.0 * y[0] + 50.0 * y[1].cos();
            d[1] = 1.0;
            d
        };
        s.integrate(&mut f, &mut y, 1.0).unwrap();
        let t: f64 = 1.0;
        let exact = 50.0 / 2501.0 * (50.0 * t.cos() + t.sin() - 50.0 * (-50.0 * t).exp());
        assert!((y[0] - exact).abs() < 1e-10, "{} vs {exact}", y[0]);
        assert!((y[1] - 1.0).abs() < 1e-14);
    }
}
