//! Cutting the time history into flapping cycles and averaging over each.
//!
//! A cycle ends where the crank angle λ crosses a multiple of 2π upwards. The crossing time and
//! the signals there are interpolated linearly between the two samples around it, and the
//! means are trapezoidal integrals over the pieces divided by the cycle's duration.

use std::f64::consts::TAU;

/// Number of averaged signals.
pub const SIGNALS: usize = 6;

/// A cycle just closed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedCycle {
    /// Start, s.
    pub t_start_s: f64,
    /// End, s.
    pub t_end_s: f64,
    /// Time means of the signals.
    pub means: [f64; SIGNALS],
    /// Time means of the signals' magnitudes.
    pub mean_abs: [f64; SIGNALS],
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
struct Sample {
    t_s: f64,
    lambda_rad: f64,
    values: [f64; SIGNALS],
}

/// Streaming cycle cutter (its whole state is run-dependent: it serialises as the
/// aggregator's checkpoint part).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CycleCutter {
    previous: Option<Sample>,
    /// Start time of the cycle being integrated; `None` before the first crossing.
    start_s: Option<f64>,
    integral: [f64; SIGNALS],
    integral_abs: [f64; SIGNALS],
}

impl CycleCutter {
    /// A cutter that has seen no sample.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the sample at `t_s`; returns the cycle it closes, if any.
    pub fn push(
        &mut self,
        t_s: f64,
        lambda_rad: f64,
        values: &[f64; SIGNALS],
    ) -> Option<ClosedCycle> {
        let cur = Sample {
            t_s,
            lambda_rad,
            values: *values,
        };
        let Some(prev) = self.previous.replace(cur) else {
            // A run that starts exactly on a crossing starts a cycle there.
            if lambda_rad.rem_euclid(TAU) == 0.0 {
                self.start_s = Some(t_s);
            }
            return None;
        };
        let n_prev = (prev.lambda_rad / TAU).floor();
        let n_cur = (cur.lambda_rad / TAU).floor();
        if n_cur <= n_prev {
            self.accumulate(&prev, &cur);
            return None;
        }
        // One crossing per step at most (the step is at most a tenth of the period).
        let lambda_c = (n_prev + 1.0) * TAU;
        let theta = (lambda_c - prev.lambda_rad) / (cur.lambda_rad - prev.lambda_rad);
        let mut mid = Sample {
            t_s: prev.t_s + theta * (cur.t_s - prev.t_s),
            lambda_rad: lambda_c,
            values: [0.0; SIGNALS],
        };
        for i in 0..SIGNALS {
            mid.values[i] = prev.values[i] + theta * (cur.values[i] - prev.values[i]);
        }
        self.accumulate(&prev, &mid);
        let closed = self.start_s.map(|start| {
            let duration = mid.t_s - start;
            let mut means = [0.0; SIGNALS];
            let mut mean_abs = [0.0; SIGNALS];
            for i in 0..SIGNALS {
                means[i] = self.integral[i] / duration;
                mean_abs[i] = self.integral_abs[i] / duration;
            }
            ClosedCycle {
                t_start_s: start,
                t_end_s: mid.t_s,
                means,
                mean_abs,
            }
        });
        self.start_s = Some(mid.t_s);
        self.integral = [0.0; SIGNALS];
        self.integral_abs = [0.0; SIGNALS];
        self.accumulate(&mid, &cur);
        closed
    }

    fn accumulate(&mut self, a: &Sample, b: &Sample) {
        if self.start_s.is_none() {
            return;
        }
        let dt = b.t_s - a.t_s;
        for i in 0..SIGNALS {
            self.integral[i] += 0.5 * dt * (a.values[i] + b.values[i]);
            self.integral_abs[i] += abs_trapezoid(a.values[i], b.values[i]) * dt;
        }
    }
}

/// Mean of |x| over a segment where x is linear from a to b.
fn abs_trapezoid(a: f64, b: f64) -> f64 {
    if a * b >= 0.0 {
        0.5 * (a.abs() + b.abs())
    } else {
        // x changes sign inside: two triangles.
        0.5 * (a * a + b * b) / (a.abs() + b.abs())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// λ = ωt with x = c + a·sin(ωt): each cycle's mean is c (the sine integrates to zero
    /// over a period; the trapezoid error of a pure sine over a whole period vanishes by
    /// symmetry up to the interpolated ends), and the cycle length is 2π/ω even when the
    /// crossings fall between samples.
    #[test]
    fn means_and_periods_of_a_shifted_sine() {
        let omega = 2.0 * std::f64::consts::PI * 6.0;
        let h = 0.37e-3;
        let mut cutter = CycleCutter::new();
        let mut closed = Vec::new();
        for k in 0..3000 {
            let t = k as f64 * h;
            let v = [2.0 + (omega * t).sin(), -1.0, 0.0, 0.0, 0.0, 0.0];
            if let Some(c) = cutter.push(t, omega * t + 0.1, &v) {
                closed.push(c);
            }
        }
        assert!(closed.len() >= 5);
        for c in &closed {
            let period = c.t_end_s - c.t_start_s;
            assert!((period - 1.0 / 6.0).abs() < 1e-12, "{period}");
            assert!((c.means[0] - 2.0).abs() < 1e-4, "{}", c.means[0]);
            assert!((c.means[1] + 1.0).abs() < 1e-12);
            assert!((c.mean_abs[1] - 1.0).abs() < 1e-12);
        }
    }

    /// Mean |x| of a sign-changing linear piece: from −1 to 1 the mean magnitude is ½.
    #[test]
    fn abs_of_sign_change() {
        assert!((abs_trapezoid(-1.0, 1.0) - 0.5).abs() < 1e-15);
        assert!((abs_trapezoid(1.0, 3.0) - 2.0).abs() < 1e-15);
    }
}
