//! The constants the paper does not print, with the bounds the literature allows
//! (docs/parameters.md, "Calibration bounds", gives each bound's source), and the numerical
//! settings a profile keeps besides.

use ornithopter_config::Config;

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

/// The optional unknowns a calibration adds to the nine of the quasi-steady model.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Extras {
    /// The separation lag of the dynamic-stall option (`--dynamic-stall`).
    pub dynamic_stall: bool,
    /// The [`MID_HINGE`] location (`--mid-hinge`).
    pub mid_hinge: bool,
    /// The mechanism's free geometry [`LINKAGE`] (`--linkage`).
    pub linkage: bool,
}

/// The unknowns a calibration varies: the nine of the quasi-steady model, then with
/// `dynamic_stall` the separation lag, with `mid_hinge` the [`MID_HINGE`] location and with
/// `linkage` the five [`LINKAGE`] lengths and angle, in that order.
pub fn active(extras: Extras) -> Vec<Unknown> {
    let n = if extras.dynamic_stall {
        UNKNOWNS.len()
    } else {
        QUASI_STEADY
    };
    let mut v = UNKNOWNS[..n].to_vec();
    if extras.mid_hinge {
        v.push(MID_HINGE);
    }
    if extras.linkage {
        v.extend(LINKAGE);
    }
    v
}

/// The mechanism's geometry that the synthesis does not choose (`calibrate --linkage`, with
/// `kinematics.mode: linkage`): the ground offsets of the root hinge from the crank, the two
/// rocker arms and the outer arm's angle (docs/model.md, "Linkage"). For any of them the
/// synthesis still fits r1, d1, r2, φp, d2 to each study's A1, A2, Ω and fold, so they move
/// only the linkage's higher harmonics (its departure from the harmonic law). The paper
/// prints no link length; "literature" is the built-in geometry, and the bounds keep the
/// mechanism inside a fuselage of about 0.1 m at the wing root.
pub const LINKAGE: [Unknown; 5] = [
    Unknown {
        key: "linkage.ground_offset_e_m",
        lo: 0.0,
        hi: 0.05,
        literature: 0.024,
        source: "not measured: the paper prints no link lengths; crank centre up to 5 cm outboard of the root hinge, inside a fuselage of ≈ 0.1 m width",
    },
    Unknown {
        key: "linkage.ground_offset_h_m",
        lo: 0.03,
        hi: 0.12,
        literature: 0.07,
        source: "not measured: root hinge 3-12 cm above the crank centre, inside a fuselage of ≈ 0.1-0.15 m depth",
    },
    Unknown {
        key: "linkage.rocker_inner_m",
        lo: 0.01,
        hi: 0.04,
        literature: 0.02,
        source: "not measured: inner coupler pin 1-4 cm out along the inner section, inside the fuselage fairing",
    },
    Unknown {
        key: "linkage.rocker_outer_m",
        lo: 0.03,
        hi: 0.15,
        literature: 0.074,
        source: "not measured: outer arm 3-15 cm from the mid hinge, up to ≈ 0.6 of the inner section's 0.25 m",
    },
    Unknown {
        key: "linkage.rocker_outer_angle_deg",
        lo: -120.0,
        hi: -20.0,
        literature: -71.075355584,
        source: "not measured: outer arm pointing below the section, 20-120° from its span line (0 is the toggle of the paper's eq 19)",
    },
];

/// The mid-hinge location (`calibrate --mid-hinge`): the inner section's length, the outer
/// section taking the rest of the half-span ([`MID_HINGE_COMPANION`]). The paper prints the
/// span (1 m) and not the split; "literature" is the built-in equal split.
pub const MID_HINGE: Unknown = Unknown {
    key: "wing.inner_length_m",
    lo: 0.2,
    hi: 0.3,
    literature: 0.25,
    source: "not measured: the paper gives the 1 m span only and names the mid-hinge location a design variable; each section 40-60 % of the half-span around the equal split",
};

/// The key the [`MID_HINGE`] unknown moves with it: L2 = b − L1 keeps the half-span b.
pub const MID_HINGE_COMPANION: &str = "wing.outer_length_m";

/// The unknowns of one calibration and the config overrides of a vector of them.
#[derive(Debug, Clone, PartialEq)]
pub struct Selection {
    /// The unknowns, in the order of the calibration vector.
    pub unknowns: Vec<Unknown>,
    /// Half-span b = L1 + L2 of the start, m, which the [`MID_HINGE`] unknown keeps.
    pub half_span_m: f64,
}

impl Selection {
    /// The unknowns of [`active`] for a start `cfg0`.
    pub fn new(extras: Extras, cfg0: &Config) -> Self {
        Self {
            unknowns: active(extras),
            half_span_m: cfg0.wing.half_span_m(),
        }
    }

    /// The `KEY=VALUE` overrides of a calibration vector `x` (each value to 4 significant
    /// digits, and the outer length that keeps the half-span with the mid-hinge unknown).
    pub fn overrides(&self, x: &[f64]) -> Vec<String> {
        let mut out = Vec::with_capacity(x.len() + 1);
        for (u, v) in self.unknowns.iter().zip(x) {
            out.extend(self.overrides_of(u, *v));
        }
        out
    }

    /// The overrides that set one unknown `u` to `v`: [`values_of`](Self::values_of) as
    /// `KEY=VALUE`.
    pub fn overrides_of(&self, u: &Unknown, v: f64) -> Vec<String> {
        self.values_of(u, v)
            .into_iter()
            .map(|(key, value)| format!("{key}={value}"))
            .collect()
    }

    /// The keys one unknown `u` at `v` sets and their values (to 4 significant digits): its
    /// own key, and for the mid-hinge the outer length that keeps the half-span.
    pub fn values_of(&self, u: &Unknown, v: f64) -> Vec<(&'static str, f64)> {
        let mut out = vec![(u.key, round4(v))];
        if u.key == MID_HINGE.key {
            out.push((MID_HINGE_COMPANION, self.companion(v)));
        }
        out
    }

    /// The outer length L2 = b − L1 that goes with an inner length `inner_m`, to 4
    /// significant digits.
    pub fn companion(&self, inner_m: f64) -> f64 {
        round4(self.half_span_m - round4(inner_m))
    }

    /// `name=value` of each unknown, for the search's log.
    pub fn describe(&self, x: &[f64]) -> String {
        self.unknowns
            .iter()
            .zip(x)
            .map(|(u, v)| {
                format!(
                    "{}={}",
                    u.key.rsplit('.').next().unwrap_or(u.key),
                    round4(*v)
                )
            })
            .collect::<Vec<_>>()
            .join(" ")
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

/// A setting a profile keeps besides the unknowns: (section, name, value).
pub(crate) type Numeric = (&'static str, &'static str, String);

/// The settings of `cfg` that differ from the defaults and that a profile keeps, since its
/// scorecard was made at them: the numerical ones (`sim.step_s`, `aero.stall_sampling`) and
/// the kinematics law (`kinematics.mode`, for a profile of the mechanism's own kinematics, and
/// `linkage.crank_direction`, the mechanism's sense of rotation).
pub(crate) fn numerics(cfg: &Config) -> Vec<Numeric> {
    let d = Config::default();
    let mut v = Vec::new();
    if cfg.sim.step_s != d.sim.step_s {
        v.push(("sim", "step_s", format!("{}", cfg.sim.step_s)));
    }
    if cfg.aero.stall_sampling != d.aero.stall_sampling {
        v.push((
            "aero",
            "stall_sampling",
            yaml_name(&cfg.aero.stall_sampling),
        ));
    }
    if cfg.kinematics.mode != d.kinematics.mode {
        v.push(("kinematics", "mode", yaml_name(&cfg.kinematics.mode)));
    }
    if cfg.linkage.crank_direction != d.linkage.crank_direction {
        v.push((
            "linkage",
            "crank_direction",
            yaml_name(&cfg.linkage.crank_direction),
        ));
    }
    v
}

/// A setting's name as the parameter file spells it: the config schema's own serde name.
fn yaml_name<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_value(value)
        .ok()
        .and_then(|j| j.as_str().map(str::to_string))
        .unwrap_or_default()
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
        for u in UNKNOWNS.iter().chain([&MID_HINGE]).chain(&LINKAGE) {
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
    /// constant (and the mechanism's geometry) inside its literature bounds, and differs from
    /// the built-in defaults in those keys and the settings its search ran with only (all
    /// else stays the literature set).
    #[test]
    fn shipped_profile_is_in_bounds_and_changes_only_the_unknowns() {
        for text in [
            include_str!("../../../../config/paper.yaml"),
            include_str!("../../../../config/paper_dynamic_stall.yaml"),
            include_str!("../../../../config/paper_linkage.yaml"),
            include_str!("../../../../config/paper_linkage_reverse.yaml"),
            include_str!("../../../../config/paper_linkage_best.yaml"),
        ] {
            check_profile(text);
        }
    }

    fn check_profile(text: &str) {
        let overrides = ornithopter_config::Overrides::new();
        let cfg = ornithopter_config::Config::from_yaml_str(text, None, &overrides).unwrap();
        let mut expect = Vec::new();
        for u in UNKNOWNS.iter().chain(&LINKAGE) {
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

    /// The mid-hinge unknown comes after the quasi-steady nine and the lag, the mechanism's
    /// five after it, and the mid-hinge moves the outer length with it: L1 = 0.24321 → 0.2432
    /// (4 digits) and L2 = b − L1 = 0.2568, so the config keeps the half-span b = 0.5 m to
    /// rounding; without it no length moves.
    #[test]
    fn mid_hinge_keeps_the_half_span() {
        let cfg0 = ornithopter_config::Config::default();
        let ex = |dynamic_stall, mid_hinge, linkage| Extras {
            dynamic_stall,
            mid_hinge,
            linkage,
        };
        assert_eq!(active(Extras::default()).len(), QUASI_STEADY);
        assert_eq!(active(ex(true, false, false)).len(), UNKNOWNS.len());
        for dynamic in [false, true] {
            let v = active(ex(dynamic, true, false));
            assert_eq!(v.last(), Some(&MID_HINGE));
            assert_eq!(v.len(), active(ex(dynamic, false, false)).len() + 1);
            let w = active(ex(dynamic, true, true));
            assert_eq!(w[..v.len()], v[..]);
            assert_eq!(w[v.len()..], LINKAGE[..]);
        }
        let sel = Selection::new(ex(false, true, false), &cfg0);
        assert_eq!(sel.half_span_m, 0.5);
        let mut x: Vec<f64> = sel.unknowns.iter().map(|u| u.literature).collect();
        *x.last_mut().unwrap() = 0.24321;
        let set = sel.overrides(&x);
        assert_eq!(
            set[set.len() - 2..],
            ["wing.inner_length_m=0.2432", "wing.outer_length_m=0.2568"]
        );
        let cfg = ornithopter_config::Config::from_overrides(
            &ornithopter_config::Overrides::parse_all(&set).unwrap(),
        )
        .unwrap();
        assert!((cfg.wing.inner_length_m + cfg.wing.outer_length_m - 0.5).abs() < 1e-15);
        let plain = Selection::new(Extras::default(), &cfg0);
        assert!(plain.overrides(&x[..QUASI_STEADY]).iter().all(|o| !o
            .starts_with("wing.inner_length_m")
            && !o.starts_with("wing.outer_length_m")));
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
