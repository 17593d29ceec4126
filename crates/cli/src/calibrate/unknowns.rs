//! The constants the paper does not print, with the bounds the literature allows
//! (docs/parameters.md, "Calibration bounds", gives each bound's source), and the numerical
//! settings a profile keeps besides.

use ornithopter_config::{Config, StallSampling};

/// One unknown constant and its bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unknown {
    /// Config key.
    pub key: &'static str,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
    /// The literature default (config/ornithopter.yaml).
    pub literature: f64,
    /// Short form of the bound's source (the full one in docs/parameters.md).
    pub source: &'static str,
}

/// Unknowns of the paper's quasi-steady model: the first nine of [`UNKNOWNS`].
pub const QUASI_STEADY: usize = 9;

/// The unknowns a calibration varies: the nine of the quasi-steady model, and with
/// `dynamic_stall` the separation lag of the dynamic-stall option too (the last).
pub fn active(dynamic_stall: bool) -> &'static [Unknown] {
    if dynamic_stall {
        &UNKNOWNS
    } else {
        &UNKNOWNS[..QUASI_STEADY]
    }
}

/// The unknowns, in the order of the calibration vector (the dynamic-stall lag last, so
/// that a quasi-steady vector is a prefix).
// The lift slope's upper bound is 2π to the 5 digits the bound table prints (config/paper.yaml
// was produced with it).
#[allow(clippy::approx_constant)]
pub const UNKNOWNS: [Unknown; 10] = [
    Unknown {
        key: "aero.stall_angle_deg",
        lo: 8.0,
        hi: 25.0,
        literature: 12.0,
        source: "thin flat plates, AR 2-6, Re 1e4-1e5: static stall 8-15°; plunging/pitching delays stall by up to ~10° (dynamic stall)",
    },
    Unknown {
        key: "aero.cl_stall",
        lo: 0.5,
        hi: 1.2,
        literature: 0.8,
        source: "flat-plate post-stall lift: normal-force model sin 2α ≈ 0.5-0.8 at 15-25°, leading-edge-vortex lift up to ≈ 1.2",
    },
    Unknown {
        key: "aero.cd0",
        lo: 0.008,
        hi: 0.05,
        literature: 0.02,
        source: "laminar skin friction of both faces 2·1.328/√Re = 0.008 at Re 1e5 to thin plates' measured 0.02-0.05 at Re 2e4-1e5",
    },
    Unknown {
        key: "aero.cd_stall",
        lo: 0.0,
        hi: 0.15,
        literature: 0.05,
        source: "separation drag increment of thin plates at stall: 0-0.15",
    },
    Unknown {
        key: "aero.cd_max",
        lo: 1.2,
        hi: 2.0,
        literature: 2.0,
        source: "flat plate normal to the flow: 1.98 in 2-D, ≈ 1.2 at aspect ratio 5",
    },
    Unknown {
        key: "aero.lift_slope_per_rad",
        lo: 3.5,
        hi: 6.2832,
        literature: 4.5,
        source: "measured AR 3-6 thin plates at low Re (≈ 3.5-4.5 /rad) to the 2-D thin-airfoil 2π of a strip",
    },
    Unknown {
        key: "wing.torsional_inertia_kgm",
        lo: 2.0e-5,
        hi: 6.0e-4,
        literature: 1.0e-4,
        source: "20 g half-wing over 0.5 m: uniform plate about its leading edge m'c²/3 = 5.3e-4 kg·m; mass at the spar ~ 1/20 of that",
    },
    Unknown {
        key: "wing.torsion_damping_ratio",
        lo: 0.01,
        hi: 0.15,
        literature: 0.05,
        source: "structural damping of composite and membrane wings: 1-15 % of critical",
    },
    Unknown {
        key: "body.drag_area_m2",
        lo: 1.0e-3,
        hi: 6.0e-3,
        literature: 3.0e-3,
        source: "fuselage Cd 0.3-1 on 30-60 cm² frontal area",
    },
    Unknown {
        key: "aero.separation_lag_chords",
        lo: 0.0,
        hi: 4.0,
        literature: 0.0,
        source: "0: the paper's quasi-steady stall; separation-point lag of dynamic stall models 1.5 chord transit times (Leishman-Beddoes T_f = 3 semichords), up to 4",
    },
];

/// `v` to 4 significant digits (the calibration evaluates exactly what the profile prints).
pub fn round4(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let e = v.abs().log10().floor() as i32;
    let f = 10f64.powi(3 - e);
    (v * f).round() / f
}

/// The `KEY=VALUE` overrides of a calibration vector.
pub fn overrides(x: &[f64]) -> Vec<String> {
    UNKNOWNS
        .iter()
        .zip(x)
        .map(|(u, v)| format!("{}={}", u.key, round4(*v)))
        .collect()
}

/// A numerical setting a profile keeps: (section, name, value).
pub(crate) type Numeric = (&'static str, &'static str, String);

/// The numerical settings of `cfg` that differ from the defaults (`sim.step_s`,
/// `aero.stall_sampling`): a profile keeps those its search ran with, since its scorecard
/// was made at them.
pub(crate) fn numerics(cfg: &Config) -> Vec<Numeric> {
    let d = Config::default();
    let mut v = Vec::new();
    if cfg.sim.step_s != d.sim.step_s {
        v.push(("sim", "step_s", format!("{}", cfg.sim.step_s)));
    }
    if cfg.aero.stall_sampling != d.aero.stall_sampling {
        let name = match cfg.aero.stall_sampling {
            StallSampling::Point => "point",
            StallSampling::StepMean => "step_mean",
        };
        v.push(("aero", "stall_sampling", name.to_string()));
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every literature default lies inside its bounds and equals the built-in default (so
    /// the calibration starts from the defaults of docs/parameters.md); no stall angle above
    /// 25° (thin plate, Re ≈ 1e5).
    #[test]
    fn bounds_hold_the_defaults() {
        let cfg = ornithopter_config::Config::default();
        for u in UNKNOWNS {
            assert!(
                u.lo < u.hi && u.lo <= u.literature && u.literature <= u.hi,
                "{u:?}"
            );
            let now = crate::study::claims::exec::key_value(&cfg, u.key).unwrap();
            assert_eq!(now, u.literature, "{}", u.key);
        }
        assert!(UNKNOWNS[0].hi <= 25.0);
    }

    /// Each shipped calibrated profile reads as a parameter file, keeps every calibrated
    /// constant inside its literature bounds, and differs from the built-in defaults in
    /// those keys and the numerical settings its search ran with only (all else stays the
    /// literature set).
    #[test]
    fn shipped_profile_is_in_bounds_and_changes_only_the_unknowns() {
        for text in [
            include_str!("../../../../config/paper.yaml"),
            include_str!("../../../../config/paper_dynamic_stall.yaml"),
        ] {
            check_profile(text);
        }
    }

    fn check_profile(text: &str) {
        let overrides = ornithopter_config::Overrides::new();
        let cfg = ornithopter_config::Config::from_yaml_str(text, None, &overrides).unwrap();
        let mut expect = Vec::new();
        for u in UNKNOWNS {
            let v = crate::study::claims::exec::key_value(&cfg, u.key).unwrap();
            assert!(
                v >= u.lo && v <= u.hi,
                "{} = {v} outside [{}, {}]",
                u.key,
                u.lo,
                u.hi
            );
            expect.push(format!("{}={v}", u.key));
        }
        for (sec, name, value) in super::numerics(&cfg) {
            expect.push(format!("{sec}.{name}={value}"));
        }
        let rebuilt = ornithopter_config::Config::from_overrides(
            &ornithopter_config::Overrides::parse_all(&expect).unwrap(),
        )
        .unwrap();
        assert_eq!(cfg, rebuilt);
    }

    /// 4 significant digits: 0.0123456 → 0.01235, 21.349 → 21.35, 4.56789 → 4.568.
    #[test]
    fn rounds_to_four_digits() {
        assert_eq!(round4(0.0123456), 0.01235);
        assert_eq!(round4(21.349), 21.35);
        assert_eq!(round4(4.56789), 4.568);
        assert_eq!(round4(0.0), 0.0);
    }
}
