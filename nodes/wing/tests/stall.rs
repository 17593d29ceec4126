//! Section coefficients of eq 45-46 (docs/model.md "Aerodynamics"): symmetry, continuity, the
//! jump at stall.
// A test crate: a failed unwrap is a failed test. Production code is held to clippy's
// `unwrap_used`/`expect_used` by the workspace lints (Cargo.toml).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::{FRAC_PI_2, PI};

use ornithopter_config::AeroParams;
use ornithopter_wing::stall::StallCurves;

fn defaults() -> StallCurves {
    StallCurves::new(&AeroParams::default())
}

/// A flat plate is symmetric about its chord line: reflecting the section maps α → −α, lift
/// → −lift and leaves drag unchanged, so cl(−α) = −cl(α) and cd(−α) = cd(α). The curves pick
/// their branch on |α| and restore the sign with copysign, so the equalities are exact (bit
/// for bit) at every angle, including the stalled branch and reversed flow (|α| > 90°).
#[test]
fn lift_is_odd_and_drag_even_everywhere() {
    let c = defaults();
    for i in 0..=4000 {
        let a = -7.0 + 14.0 * i as f64 / 4000.0 + 1.234e-4;
        let (clp, cdp) = c.coefficients(a);
        let (clm, cdm) = c.coefficients(-a);
        assert_eq!(clp, -clm, "cl not odd at {a}");
        assert_eq!(cdp, cdm, "cd not even at {a}");
    }
}

/// Below stall eq 45-46 read cl = a0·α, cd = Cdmax·(1 − cos 2α)/2 + Cd0. Checked against
/// these closed forms (1e-15) and for continuity: between two angles δ = 1e-8 rad apart
/// the change is bounded by the largest slope times δ (|cl'| = a0 = 4.5,
/// |cd'| = Cdmax·|sin 2α| ≤ Cdmax·sin 2α_s < 0.82), plus rounding. A jump anywhere on
/// (−α_s, α_s) of more than 5e-8 would fail.
#[test]
fn below_stall_closed_form_and_continuous() {
    let c = defaults();
    let s = 12f64.to_radians();
    let delta = 1e-8;
    let n = 20_000;
    for i in 0..n {
        let a = -s + 2.0 * s * (i as f64 + 0.5) / n as f64;
        let b = (a + delta).min(s * (1.0 - 1e-12));
        let (cl, cd) = c.coefficients(a);
        assert!((cl - 4.5 * a).abs() <= 1e-15, "{a}");
        assert!(
            (cd - (2.0 * (1.0 - (2.0 * a).cos()) / 2.0 + 0.02)).abs() <= 1e-15,
            "{a}"
        );
        let (cl2, cd2) = c.coefficients(b);
        assert!((cl2 - cl).abs() <= 4.5 * (b - a) + 1e-15);
        assert!((cd2 - cd).abs() <= 0.82 * (b - a) + 1e-15);
    }
}

/// At the stall angle the printed equations are not continuous. Approaching α_s from below,
/// cl → a0·α_s = 4.5·0.20944 = 0.94248 and cd → Cdmax·sin²α_s + Cd0; at α_s eq 45 gives
/// cl_stall = 0.8 and eq 46 Cdmax·(sin²α_s + Cd0 + Cd_stall). The jumps are therefore
/// Δcl = cl_stall − a0·α_s = −0.14248 and Δcd = Cdmax·(Cd0 + Cd_stall) − Cd0 = 0.12 with the
/// defaults; checked one ulp either side of α_s to 1e-14. Eq 45 is continuous only if
/// cl_stall = a0·α_s (checked below with such a choice: the gap then is one slope·ulp), eq 46
/// only if Cd_stall = Cd0·(1 − Cdmax)/Cdmax, which is negative for Cdmax > 1: as printed the
/// drag always jumps up at stall.
#[test]
fn jump_at_stall_as_printed() {
    let c = defaults();
    let s = c.stall_angle_rad;
    let below = f64::from_bits(s.to_bits() - 1);
    let (cl_b, cd_b) = c.coefficients(below);
    let (cl_a, cd_a) = c.coefficients(s);
    assert!(
        ((cl_a - cl_b) - (0.8 - 4.5 * s)).abs() < 1e-14,
        "{}",
        cl_a - cl_b
    );
    assert!(((cd_a - cd_b) - 0.12).abs() < 1e-14, "{}", cd_a - cd_b);
    assert!((cl_b - 0.942_477_796_076_938).abs() < 1e-14);

    // Continuous lift when cl_stall = a0·α_s.
    let cont = StallCurves::from_values(4.5, s, 4.5 * s, 0.02, 0.05, 2.0);
    let (l_b, _) = cont.coefficients(below);
    let (l_a, _) = cont.coefficients(s);
    assert!((l_a - l_b).abs() < 1e-15, "{l_a} vs {l_b}");
    // And both sides of −α_s by oddness.
    assert_eq!(cont.coefficients(-s).0, -l_a);
}

/// Above stall eq 45 falls linearly to zero at 90°: cl = (π/2 − α)·cl_stall/(π/2 − α_s);
/// eq 46 gives cd = Cdmax·(sin²α + Cd0 + Cd_stall), 2·1.07 = 2.14 at 90°. The curves are
/// π-periodic (a flat plate in reversed flow: the force reverses with the wind), and
/// continuous across ±90°, where both stalled branches meet: cl → 0 from both sides, cd →
/// 2.14. Checked at 1e-7 rad either side of ±90° and 270°.
#[test]
fn post_stall_and_reversed_flow() {
    let c = defaults();
    let s = 12f64.to_radians();
    for deg in [15.0, 30.0, 45.0, 60.0, 80.0] {
        let a = f64::to_radians(deg);
        let (cl, cd) = c.coefficients(a);
        assert!(
            (cl - (FRAC_PI_2 - a) * 0.8 / (FRAC_PI_2 - s)).abs() < 1e-15,
            "{deg}"
        );
        assert!((cd - 2.0 * (a.sin().powi(2) + 0.07)).abs() < 1e-15, "{deg}");
    }
    for centre in [FRAC_PI_2, -FRAC_PI_2, 1.5 * PI] {
        let (l0, d0) = c.coefficients(centre - 1e-7);
        let (l1, d1) = c.coefficients(centre + 1e-7);
        assert!(l0.abs() < 1e-7 && l1.abs() < 1e-7, "{centre}: {l0} {l1}");
        assert!(
            (d0 - 2.14).abs() < 1e-12 && (d1 - 2.14).abs() < 1e-12,
            "{centre}"
        );
    }
    for i in 0..100 {
        let a = -1.4 + 0.028 * i as f64;
        let (l, d) = c.coefficients(a);
        let (lp, dp) = c.coefficients(a + PI);
        assert!((lp - l).abs() < 1e-14 && (dp - d).abs() < 1e-14, "{a}");
    }
}

/// The optional transition `aero.stall_blend_deg` = w joins the branches with the smoothstep
/// b(s) = 3s² − 2s³, s = (|α| − α_s + w/2)/w: b(0) = 0, b(1) = 1 and b′ = 0 at both ends, so
/// the curves equal the attached branch up to α_s − w/2 and the stalled one from α_s + w/2
/// (exactly: same expressions), and are continuous with a bounded slope in between. The
/// largest slope inside is at most the branch slopes plus max|b′|·|jump|/w = 1.5·|jump|/w,
/// so no step Δα of the scan (1e-7 rad through the transition) may change cl or cd by more
/// than (a0 + 1.5·0.15/w + 1)·Δα. Width 0 gives the as-printed curves bit for bit. The blend
/// keeps cl odd and cd even.
#[test]
fn stall_blend_is_continuous_and_matches_the_branches_outside() {
    let w_deg = 4.0;
    let printed = defaults();
    let blended = StallCurves::new(&AeroParams {
        stall_blend_deg: w_deg,
        ..AeroParams::default()
    });
    let zero = StallCurves::new(&AeroParams {
        stall_blend_deg: 0.0,
        ..AeroParams::default()
    });
    let s = 12f64.to_radians();
    let w = w_deg.to_radians();
    let delta = 1e-7;
    let slope_bound = 4.5 + 1.5 * 0.15 / w + 1.0;
    let bound = slope_bound * delta;
    let (mut a_prev, mut prev) = (0.0, blended.coefficients(0.0));
    let mut a = delta;
    while a < FRAC_PI_2 {
        let now = blended.coefficients(a);
        let step_bound = slope_bound * (a - a_prev) + 1e-15;
        assert!(
            (now.0 - prev.0).abs() <= step_bound && (now.1 - prev.1).abs() <= step_bound,
            "jump at {a}: {prev:?} -> {now:?}"
        );
        if a < s - 0.5 * w || a > s + 0.5 * w {
            assert_eq!(now, printed.coefficients(a), "differs from eq 45-46 at {a}");
        }
        let (clm, cdm) = blended.coefficients(-a);
        assert_eq!((now.0, now.1), (-clm, cdm), "symmetry at {a}");
        assert_eq!(zero.coefficients(a), printed.coefficients(a));
        (a_prev, prev) = (a, now);
        // Fine steps δ through the transition, coarse ones elsewhere.
        a += if (a - s).abs() < w { delta } else { 1e-4 };
    }
    // The printed curves do jump (the scan's bound would catch it).
    let (below, above) = (
        printed.coefficients(s - 1e-9),
        printed.coefficients(s + 1e-9),
    );
    assert!((above.0 - below.0).abs() > 100.0 * bound);
}

/// The transition must fit in (0°, 90°): a width reaching past 0° or 90° is refused at load
/// with the key named.
#[test]
fn stall_blend_too_wide_is_a_named_error() {
    let overrides =
        ornithopter_config::Overrides::parse_all(&["aero.stall_blend_deg=30"]).expect("parse");
    let err = ornithopter_config::Config::from_overrides(&overrides).expect_err("must fail");
    assert!(err.to_string().contains("aero.stall_blend_deg"), "{err}");
}
