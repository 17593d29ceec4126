//! Measures of sampled signals: Fourier coefficients over one period (Fig. 13's phases) and
//! Pearson's correlation (Fig. 13's pitch moment against Fz, the claims' contrasts).

use std::f64::consts::PI;

/// Harmonic k of x over one period: x ≈ mean + Σ R_k cos(k·ω·(t − t0) − φ_k).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    /// Amplitude R_k.
    pub amplitude: f64,
    /// Phase φ_k, rad, in (−π, π]: a larger φ lags.
    pub phase_rad: f64,
}

/// Harmonic `k` ≥ 1 of the samples `(t, x)` over the period [t0, t0 + period).
///
/// Samples are taken as equally spaced; each stands for the interval to the next one
/// (rectangle rule, exact for a band-limited signal sampled over a whole period).
pub fn harmonic(samples: &[(f64, f64)], t0: f64, period: f64, k: u32) -> Option<Harmonic> {
    let inside: Vec<&(f64, f64)> = samples
        .iter()
        .filter(|(t, _)| *t >= t0 && *t < t0 + period)
        .collect();
    if inside.len() < 2 * k as usize + 1 || period <= 0.0 {
        return None;
    }
    let w = 2.0 * PI * k as f64 / period;
    let n = inside.len() as f64;
    let (mut a, mut b) = (0.0, 0.0);
    for (t, x) in inside {
        a += x * (w * (t - t0)).cos();
        b += x * (w * (t - t0)).sin();
    }
    let (a, b) = (2.0 * a / n, 2.0 * b / n);
    Some(Harmonic {
        amplitude: a.hypot(b),
        phase_rad: b.atan2(a),
    })
}

/// `a − b` wrapped to (−180°, 180°], in degrees.
pub fn wrap_deg(a_rad: f64, b_rad: f64) -> f64 {
    let mut d = (a_rad - b_rad).to_degrees() % 360.0;
    if d <= -180.0 {
        d += 360.0;
    }
    if d > 180.0 {
        d -= 360.0;
    }
    d
}

/// Pearson's correlation of `a` and `b` (equal lengths, at least 3, neither constant).
pub fn pearson(a: &[f64], b: &[f64]) -> Option<f64> {
    let n = a.len() as f64;
    if a.len() < 3 || a.len() != b.len() {
        return None;
    }
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    (va > 0.0 && vb > 0.0).then(|| cov / (va * vb).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x = 0.3 + 2 cos(ωτ − 0.7) + 0.5 sin(2ωτ), sampled 200 times over one period:
    /// harmonic 1 is (2, 0.7); harmonic 2 is 0.5 sin = 0.5 cos(2ωτ − π/2): (0.5, π/2).
    #[test]
    fn recovers_amplitude_and_phase() {
        let (t0, period) = (1.25, 0.2);
        let w = 2.0 * PI / period;
        let samples: Vec<(f64, f64)> = (0..200)
            .map(|i| {
                let tau = period * i as f64 / 200.0;
                let x = 0.3 + 2.0 * (w * tau - 0.7).cos() + 0.5 * (2.0 * w * tau).sin();
                (t0 + tau, x)
            })
            .collect();
        let h1 = harmonic(&samples, t0, period, 1).unwrap();
        assert!((h1.amplitude - 2.0).abs() < 1e-9, "{h1:?}");
        assert!((h1.phase_rad - 0.7).abs() < 1e-9, "{h1:?}");
        let h2 = harmonic(&samples, t0, period, 2).unwrap();
        assert!((h2.amplitude - 0.5).abs() < 1e-9, "{h2:?}");
        assert!((h2.phase_rad - PI / 2.0).abs() < 1e-9, "{h2:?}");
        let h3 = harmonic(&samples, t0, period, 3).unwrap();
        assert!(h3.amplitude < 1e-9, "{h3:?}");
    }

    #[test]
    fn wraps() {
        assert!((wrap_deg(3.0 * PI / 2.0, 0.0) + 90.0).abs() < 1e-9);
        assert!((wrap_deg(0.1, -0.1) - 0.2f64.to_degrees()).abs() < 1e-9);
        assert!((wrap_deg(PI, 0.0) - 180.0).abs() < 1e-9);
    }
}
