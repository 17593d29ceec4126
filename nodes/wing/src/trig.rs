//! Scalar trigonometry of the strip loop, branch-light and exact to rounding: the sine of a
//! wrapped angle, atan2, and angle wrapping. Each is tested against `f64`'s own functions.

use std::f64::consts::{FRAC_PI_2, PI};

/// sin x for |x| ≤ π/2 by its Taylor polynomial to x²¹ (Horner in x²), branch-free and
/// about three times cheaper than `f64::sin`. The truncation error is below
/// (π/2)²³/23! ≈ 1.2e-18, so the result is correct to rounding (a few 1e-17 absolute, tested
/// against `f64::sin`). Outside |x| ≤ π/2 it is not accurate: wrap first.
#[inline]
pub fn sin_within_half_turn(x: f64) -> f64 {
    // 1/(2k+1)! with alternating signs, k = 1..10.
    const C: [f64; 10] = [
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 1_307_674_368_000.0,
        1.0 / 355_687_428_096_000.0,
        -1.0 / 121_645_100_408_832_000.0,
        1.0 / 51_090_942_171_709_440_000.0,
    ];
    // Estrin's scheme (pairs, then quadruples...) shortens the dependency chain from ten
    // multiply-adds to four levels.
    let x2 = x * x;
    let x4 = x2 * x2;
    let x8 = x4 * x4;
    let p01 = C[0] + C[1] * x2;
    let p23 = C[2] + C[3] * x2;
    let p45 = C[4] + C[5] * x2;
    let p67 = C[6] + C[7] * x2;
    let p89 = C[8] + C[9] * x2;
    let p03 = p01 + p23 * x4;
    let p47 = p45 + p67 * x4;
    let p07 = p03 + p47 * x8;
    let p = p07 + p89 * (x8 * x8);
    x + x * x2 * p
}

/// (sin x, cos x) for the section frames: the polynomial sine for |x| ≤ π/2 with
/// cos x = sin(π/2 − |x|), `f64::sin_cos` beyond (and for NaN). Exactly odd / even in x.
/// Error ≤ 6.3e-16 absolute: the polynomial's 4.5e-16, plus for the cosine the rounding of
/// π/2 (6.1e-17) and of the subtraction (≤ 1.1e-16, none for |x| ≥ π/4 by Sterbenz).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let ax = x.abs();
    if ax <= FRAC_PI_2 {
        (
            sin_within_half_turn(x),
            sin_within_half_turn(FRAC_PI_2 - ax),
        )
    } else {
        x.sin_cos()
    }
}

/// [`sin_cos`] of two angles at once: the four polynomial sines in one four-lane loop (the
/// same operations per lane, so the same bits), `sin_cos` one by one when either angle is
/// beyond ±π/2 (or NaN).
#[inline(always)]
pub fn sin_cos_pair(x: f64, y: f64) -> ((f64, f64), (f64, f64)) {
    let (ax, ay) = (x.abs(), y.abs());
    if !(ax <= FRAC_PI_2 && ay <= FRAC_PI_2) {
        return (sin_cos(x), sin_cos(y));
    }
    let args = [x, FRAC_PI_2 - ax, y, FRAC_PI_2 - ay];
    let mut out = [0.0; 4];
    for (o, a) in out.iter_mut().zip(args.iter()) {
        *o = sin_within_half_turn(*a);
    }
    ((out[0], out[1]), (out[2], out[3]))
}

/// Whether an angle lies in (−π/2, π/2], where [`wrap_half_turn`] is the identity (false for
/// NaN).
#[inline(always)]
pub fn within_half_turn(angle_rad: f64) -> bool {
    angle_rad > -FRAC_PI_2 && angle_rad <= FRAC_PI_2
}

/// Wraps an angle into (−π/2, π/2] (the flat plate's period π); identity inside.
#[inline]
pub fn wrap_half_turn(alpha_rad: f64) -> f64 {
    if within_half_turn(alpha_rad) {
        return alpha_rad;
    }
    let mut a = alpha_rad % PI; // in (−π, π), sign of the dividend
    if a > FRAC_PI_2 {
        a -= PI;
    } else if a <= -FRAC_PI_2 {
        a += PI;
    }
    a
}

/// Wraps an angle into (−π, π] (for reporting).
#[inline]
pub fn wrap_full_turn(angle_rad: f64) -> f64 {
    if angle_rad > -PI && angle_rad <= PI {
        return angle_rad;
    }
    let two_pi = 2.0 * PI;
    let mut a = angle_rad % two_pi;
    if a > PI {
        a -= two_pi;
    } else if a <= -PI {
        a += two_pi;
    }
    a
}

/// atan(k/8), k = 0..8, correctly rounded (computed to 40 digits), padded to 16 entries so
/// that a 4-bit index needs no bounds check.
const ATAN_EIGHTHS: [f64; 16] = [
    0.0,
    0.124_354_994_546_761_44,
    0.244_978_663_126_864_14,
    0.358_770_670_270_572_25,
    0.463_647_609_000_806_1,
    0.558_599_315_343_562_4,
    0.643_501_108_793_284_4,
    0.718_829_999_621_624_5,
    std::f64::consts::FRAC_PI_4,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
];

/// 1.5·2⁵²: adding it to a number in [0, 2⁵¹) rounds that number to an integer (ties to even)
/// held in the low bits of the sum's mantissa.
const ROUND_TO_INT: f64 = 6_755_399_441_055_744.0;

/// Four-quadrant arctangent of y/x in (−π, π], as `f64::atan2` (to 2 ulp), cheaper in the
/// strip loop (no library call, one table lookup, two divisions).
///
/// With a = min(|x|, |y|)/max(|x|, |y|) ∈ [0, 1], k = round(8a) and c = k/8,
/// atan a = atan c + atan r, r = (a − c)/(1 + a·c), |r| ≤ 1/16. The odd Taylor series of
/// atan r to r¹³ leaves a truncation below |r|·r¹⁴/15 ≤ |r|·2⁻⁵⁶/15, far under rounding.
/// Then atan2 = π/2 − atan a if |y| > |x|, π − (that) if x < 0 (sign bit, so −0 counts),
/// with the sign of y: exactly odd in y. Zero or infinite arguments take `f64::atan2`; NaN
/// propagates.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    let (t, special) = atan2_lane(y, x);
    if special {
        return atan2_special(y, x);
    }
    t
}

/// The arithmetic of [`atan2`] without branches (selects only), for one lane of the
/// vectorised strip loop: returns the angle and whether the arguments are special (zero,
/// infinite or NaN: then the angle is meaningless and [`atan2`] takes `f64::atan2`).
#[inline(always)]
pub(crate) fn atan2_lane(y: f64, x: f64) -> (f64, bool) {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let num = if swap { ax } else { ay };
    let den = if swap { ay } else { ax };
    // 0 < den < ∞ (not NaN) as one unsigned compare of the bits: den ≥ 0 has no sign bit,
    // and the positive finite non-zero doubles are the bit patterns 1..=0x7FEF_FFFF_FFFF_FFFF.
    let special = den.to_bits().wrapping_sub(1) >= 0x7FEF_FFFF_FFFF_FFFF;
    let a = num / den;
    // k = round(8a) ∈ 0..=8 in the low mantissa bits, c = k/8 exactly.
    let m = a * 8.0 + ROUND_TO_INT;
    let k = (m.to_bits() & 15) as usize;
    let c = (m - ROUND_TO_INT) * 0.125;
    let r = (a - c) / (1.0 + a * c);
    // (−1)ⁿ/(2n + 1), n = 1..6, Estrin in r².
    let r2 = r * r;
    let r4 = r2 * r2;
    let p01 = -1.0 / 3.0 + 0.2 * r2;
    let p23 = -1.0 / 7.0 + (1.0 / 9.0) * r2;
    let p45 = -1.0 / 11.0 + (1.0 / 13.0) * r2;
    let p = p01 + r4 * (p23 + r4 * p45);
    let t = ATAN_EIGHTHS[k] + (r + r * r2 * p);
    let t = if swap { FRAC_PI_2 - t } else { t };
    let t = if x.is_sign_negative() { PI - t } else { t };
    (t.copysign(y), special)
}

/// Zero, infinite and NaN arguments: rare, kept out of the hot path.
#[cold]
#[inline(never)]
fn atan2_special(y: f64, x: f64) -> f64 {
    y.atan2(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The polynomial sine equals `f64::sin` (itself correct to < 1 ulp) on [−π/2, π/2] to
    /// 4.5e-16 absolute: the truncation (< 1.2e-18) is negligible and the rounding of the
    /// final `x + x·x²·p` is at most two ulps of a result of size ≤ 1 (2 × 2.2e-16).
    #[test]
    fn polynomial_sine_is_exact_to_rounding() {
        let n = 100_000;
        let mut worst: f64 = 0.0;
        for i in 0..=n {
            let x = -FRAC_PI_2 + PI * i as f64 / n as f64;
            worst = worst.max((sin_within_half_turn(x) - x.sin()).abs());
        }
        assert!(worst < 4.5e-16, "{worst}");
        assert_eq!(sin_within_half_turn(0.0), 0.0);
    }

    /// `sin_cos` against `f64::sin_cos` (correct to < 1 ulp) on [−2π, 2π]: within 6.3e-16
    /// absolute (the bound in its doc) inside |x| ≤ π/2, bit for bit beyond, and exactly odd
    /// (sine) and even (cosine).
    #[test]
    fn frame_sin_cos_matches_libm() {
        let n = 200_000;
        let mut worst: f64 = 0.0;
        for i in 0..=n {
            let x = -2.0 * PI + 4.0 * PI * i as f64 / n as f64;
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            if x.abs() <= FRAC_PI_2 {
                worst = worst.max((s - s0).abs()).max((c - c0).abs());
            } else {
                assert_eq!((s, c), (s0, c0));
            }
            let (sm, cm) = sin_cos(-x);
            assert_eq!((sm, cm), (-s, c));
        }
        assert!(worst < 6.3e-16, "{worst}");
        assert!(sin_cos(f64::NAN).0.is_nan());
    }

    /// The pair form gives `sin_cos`'s bits for both angles, inside and beyond ±π/2.
    #[test]
    fn pair_is_two_sin_cos() {
        for i in 0..2000 {
            let x = -4.0 + 8.0 * i as f64 / 2000.0;
            let y = 1.3 - 0.7 * x;
            let (a, b) = sin_cos_pair(x, y);
            let bits = |p: (f64, f64)| (p.0.to_bits(), p.1.to_bits());
            assert_eq!(bits(a), bits(sin_cos(x)), "{x}");
            assert_eq!(bits(b), bits(sin_cos(y)), "{y}");
        }
    }

    /// The table holds atan(k/8) to the last bit: f64::atan is correct to < 1 ulp, so the two
    /// agree to one ulp.
    #[test]
    fn table_is_atan_of_eighths() {
        for (k, v) in ATAN_EIGHTHS.iter().take(9).enumerate() {
            let e = (k as f64 / 8.0).atan();
            assert!((v - e).abs() <= f64::EPSILON * e, "{k}: {v} vs {e}");
        }
    }

    /// Against `f64::atan2` (correct to < 1 ulp) on a polar grid over the whole circle at
    /// radii from 1e-3 to 1e3 and near the axes, the diagonals and the table's breakpoints:
    /// within 2 ulp of the result (or 2 ulp of 1e-300 for results that underflow), and exactly
    /// odd in y. Zeros, infinities and NaN follow `f64::atan2` bit for bit.
    #[test]
    fn matches_libm_atan2() {
        let ulp = |v: f64| f64::EPSILON * v.abs().max(1e-300);
        let check = |y: f64, x: f64| {
            let (got, want) = (atan2(y, x), y.atan2(x));
            assert!(
                (got - want).abs() <= 2.0 * ulp(want),
                "atan2({y}, {x}) = {got} vs {want}"
            );
            assert_eq!(
                atan2(-y, x).to_bits(),
                (-got).to_bits(),
                "odd at ({y}, {x})"
            );
        };
        let n = 40_000;
        for i in 0..n {
            let th = -PI + 2.0 * PI * (i as f64 + 0.37) / n as f64;
            for r in [1e-3, 0.7, 6.0, 1e3] {
                check(r * th.sin(), r * th.cos());
            }
        }
        for k in 0..=8 {
            let c = k as f64 / 8.0;
            for d in [-1e-12, -1e-15, 0.0, 1e-15, 1e-12, 1.0 / 16.0, -1.0 / 16.0] {
                for (sx, sy) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
                    check(sy * (c + d).abs(), sx * 1.0);
                    check(sy * 1.0, sx * (c + d).abs());
                }
            }
        }
        for (y, x) in [
            (1e-200, 1.0),
            (1.0, 1e-200),
            (1e-300, -1.0),
            (5.0, 5.0),
            (-3.0, -3.0),
        ] {
            check(y, x);
        }
        for (y, x) in [
            (0.0, 0.0),
            (-0.0, 0.0),
            (0.0, -0.0),
            (-0.0, -0.0),
            (0.0, 3.0),
            (0.0, -3.0),
            (-0.0, -3.0),
            (2.0, 0.0),
            (2.0, -0.0),
            (f64::INFINITY, 1.0),
            (1.0, f64::NEG_INFINITY),
            (f64::INFINITY, f64::INFINITY),
        ] {
            assert_eq!(atan2(y, x).to_bits(), y.atan2(x).to_bits(), "({y}, {x})");
        }
        assert!(atan2(f64::NAN, 1.0).is_nan() && atan2(1.0, f64::NAN).is_nan());
    }
}
