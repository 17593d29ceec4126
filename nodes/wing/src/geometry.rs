//! Strip layout of one half-wing and its flapping kinematics (eq 38-41, docs/model.md "Wing geometry").
//!
//! Body frame at the CG (x forward, y left, z up). The leading edge (elastic axis) lies at
//! x = d ahead of the CG; the root hinge at H = (d, side·y0, 0). With
//! ê(θ) = (0, side·cos θ, sin θ) (spanwise outboard, rotated up by θ on either side) and
//! n̂(θ) = dê/dθ = (0, −side·sin θ, cos θ) (the section's upper-surface normal):
//! - inner strip at s: r = H + s·ê(γ1) − (c/4)·x̂,
//! - outer strip at s: r = H + L1·ê(γ1) + s·ê(γ1 + γ2) − (c/4)·x̂,
//!
//! so ∂r/∂γ1 = s·n̂(γ1) (inner) or L1·n̂(γ1) + s·n̂(γ1 + γ2) (outer), ∂r/∂γ2 = s·n̂(γ1 + γ2)
//! (outer only) and v_flap = ∂r/∂γ1·γ̇1 + ∂r/∂γ2·γ̇2.
//!
//! Strip reference point: mid-span of the strip on the quarter-chord line (the aerodynamic
//! centre of a thin section, where c_m = 0).

use nalgebra::Vector3;
use ornithopter_config::WingParams;
use ornithopter_msgs::{Side, INNER_STRIPS, STRIPS, TORSION_MODES};

use crate::trig::sin_cos_pair;

/// Which wing section a strip belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Section {
    /// Inner section (γ1 only).
    Inner,
    /// Outer section (γ1 and γ2).
    Outer,
}

/// Constants of one strip, precomputed at construction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Strip {
    /// Section of the strip.
    pub section: Section,
    /// Mid-span position along its own section from that section's root, m.
    pub s_m: f64,
    /// Mid-span position along the whole half-span from the wing root, m (inner: s, outer: L1 + s).
    pub span_m: f64,
    /// Chord c, m.
    pub chord_m: f64,
    /// Span width ds, m.
    pub width_m: f64,
    /// Torsion mode shapes φj(span_m) = sin((2j − 1)π·span/(2b)), j = 1..3.
    pub mode_shape: [f64; TORSION_MODES],
    /// −(c/4)·φj: the modal force of a unit normal force dN acting c/4 behind the leading
    /// edge (its torque −(c/4)·dN about it, projected on mode j), m.
    pub modal_lever_m: [f64; TORSION_MODES],
    /// Arm along ê(γ1): s (inner) or L1 (outer), m.
    pub inner_arm_m: f64,
    /// Arm along ê(γ1 + γ2): 0 (inner) or s (outer), m.
    pub outer_arm_m: f64,
    /// H − (c/4)·x̂: the strip's point at zero arm, from the CG, m.
    pub base_m: Vector3<f64>,
}

/// Body-frame directions of both sections at the current joint angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionFrames {
    /// ê(γ1): inner spanwise unit vector.
    pub e_inner: Vector3<f64>,
    /// n̂(γ1): inner upper-surface normal.
    pub n_inner: Vector3<f64>,
    /// ê(γ1 + γ2): outer spanwise unit vector.
    pub e_outer: Vector3<f64>,
    /// n̂(γ1 + γ2): outer upper-surface normal.
    pub n_outer: Vector3<f64>,
}

/// Position and partial derivatives of one strip's reference point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripKinematics {
    /// r from the CG, body frame, m.
    pub position_m: Vector3<f64>,
    /// ∂r/∂γ1, m/rad.
    pub dr_dgamma1_m: Vector3<f64>,
    /// ∂r/∂γ2, m/rad (zero on the inner section).
    pub dr_dgamma2_m: Vector3<f64>,
    /// Upper-surface normal n̂ of the strip's section.
    pub normal: Vector3<f64>,
}

/// The 15 strips of one half-wing and its hinge geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct StripTable {
    /// +1 left, −1 right.
    pub side_sign: f64,
    /// Root hinge position H from the CG, m.
    pub hinge_m: Vector3<f64>,
    /// Inner section length L1, m.
    pub inner_length_m: f64,
    /// Half-span b = L1 + L2, m.
    pub half_span_m: f64,
    /// The strips, root to tip (5 inner, then 10 outer).
    pub strips: [Strip; STRIPS],
}

impl StripTable {
    /// Lays out the strips of `side` from the `wing.*` section.
    pub fn new(side: Side, wing: &WingParams) -> Self {
        let l1 = wing.inner_length_m;
        let l2 = wing.outer_length_m;
        let b = l1 + l2;
        let outer_strips = STRIPS - INNER_STRIPS;
        let mut strips = [Strip {
            section: Section::Inner,
            s_m: 0.0,
            span_m: 0.0,
            chord_m: 0.0,
            width_m: 0.0,
            mode_shape: [0.0; TORSION_MODES],
            modal_lever_m: [0.0; TORSION_MODES],
            inner_arm_m: 0.0,
            outer_arm_m: 0.0,
            base_m: Vector3::zeros(),
        }; STRIPS];
        let side_sign = side.sign();
        let hinge_m = Vector3::new(
            wing.leading_edge_ahead_of_cg_m,
            side_sign * wing.root_offset_m,
            0.0,
        );
        for (i, strip) in strips.iter_mut().enumerate() {
            let (section, s, span, chord, width) = if i < INNER_STRIPS {
                let ds = l1 / INNER_STRIPS as f64;
                let s = (i as f64 + 0.5) * ds;
                (Section::Inner, s, s, wing.inner_chord_m, ds)
            } else {
                let j = i - INNER_STRIPS;
                let ds = l2 / outer_strips as f64;
                let s = (j as f64 + 0.5) * ds;
                (Section::Outer, s, l1 + s, wing.outer_chords_m[j / 2], ds)
            };
            let mut mode_shape = [0.0; TORSION_MODES];
            for (m, phi) in mode_shape.iter_mut().enumerate() {
                *phi = (modal_wavenumber_per_m(m, b) * span).sin();
            }
            let (inner_arm_m, outer_arm_m) = match section {
                Section::Inner => (s, 0.0),
                Section::Outer => (l1, s),
            };
            *strip = Strip {
                section,
                s_m: s,
                span_m: span,
                chord_m: chord,
                width_m: width,
                mode_shape,
                modal_lever_m: mode_shape.map(|phi| -0.25 * chord * phi),
                inner_arm_m,
                outer_arm_m,
                base_m: hinge_m - Vector3::new(0.25 * chord, 0.0, 0.0),
            };
        }
        Self {
            side_sign,
            hinge_m,
            inner_length_m: l1,
            half_span_m: b,
            strips,
        }
    }

    /// Section directions at joint angles [γ1, γ2] (two [`sin_cos`](crate::trig::sin_cos),
    /// the polynomial form within ±π/2, evaluated as a pair).
    #[inline(always)]
    pub fn frames(&self, gamma_rad: [f64; 2]) -> SectionFrames {
        let ((s1, c1), (s12, c12)) = sin_cos_pair(gamma_rad[0], gamma_rad[0] + gamma_rad[1]);
        let y = self.side_sign;
        SectionFrames {
            e_inner: Vector3::new(0.0, y * c1, s1),
            n_inner: Vector3::new(0.0, -y * s1, c1),
            e_outer: Vector3::new(0.0, y * c12, s12),
            n_outer: Vector3::new(0.0, -y * s12, c12),
        }
    }

    /// Position, partials and normal of strip `i` in the given section frames.
    ///
    /// Branch-free form r = (H − c/4·x̂) + a1·ê(γ1) + a2·ê(γ1 + γ2), ∂r/∂γ1 = a1·n̂(γ1) +
    /// a2·n̂(γ1 + γ2), ∂r/∂γ2 = a2·n̂(γ1 + γ2), with (a1, a2) = (s, 0) inner, (L1, s) outer.
    #[inline]
    pub fn kinematics(&self, i: usize, f: &SectionFrames) -> StripKinematics {
        let st = &self.strips[i];
        let d2 = f.n_outer * st.outer_arm_m;
        StripKinematics {
            position_m: st.base_m + f.e_inner * st.inner_arm_m + f.e_outer * st.outer_arm_m,
            dr_dgamma1_m: f.n_inner * st.inner_arm_m + d2,
            dr_dgamma2_m: d2,
            normal: match st.section {
                Section::Inner => f.n_inner,
                Section::Outer => f.n_outer,
            },
        }
    }

    /// Twist of every strip, θt(sᵢ) = Σj Yj·φj(sᵢ), rad.
    #[inline]
    pub fn twist(&self, modal_rad: &[f64; TORSION_MODES]) -> [f64; STRIPS] {
        let mut out = [0.0; STRIPS];
        for (t, st) in out.iter_mut().zip(self.strips.iter()) {
            *t = st.mode_shape[0] * modal_rad[0]
                + st.mode_shape[1] * modal_rad[1]
                + st.mode_shape[2] * modal_rad[2];
        }
        out
    }
}

/// αj = (2j − 1)π/(2b) for the zero-based mode index `m` (j = m + 1), 1/m (eq 63).
pub fn modal_wavenumber_per_m(m: usize, half_span_m: f64) -> f64 {
    (2 * m + 1) as f64 * std::f64::consts::PI / (2.0 * half_span_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(side: Side) -> StripTable {
        StripTable::new(side, &WingParams::default())
    }

    /// Layout: strip widths add up to L1 and L2, the area is 0.05 + 0.05·(0.2 + 0.25 + 0.2 +
    /// 0.15 + 0.1) = 0.095 m² per half-wing, midpoints are at (i + ½)·ds, the tip strip sits at
    /// b − ds/2 with chord 0.1, and the mode shapes at the root strip are sin(αj·s0).
    #[test]
    fn layout_of_the_default_wing() {
        let t = table(Side::Left);
        let inner: f64 = t.strips[..INNER_STRIPS].iter().map(|s| s.width_m).sum();
        let outer: f64 = t.strips[INNER_STRIPS..].iter().map(|s| s.width_m).sum();
        assert!((inner - 0.25).abs() < 1e-15 && (outer - 0.25).abs() < 1e-15);
        let area: f64 = t.strips.iter().map(|s| s.width_m * s.chord_m).sum();
        assert!((area - 0.095).abs() < 1e-15, "{area}");
        let tip = t.strips[STRIPS - 1];
        assert!((tip.span_m - (0.5 - 0.0125)).abs() < 1e-15);
        assert_eq!(tip.chord_m, 0.1);
        assert_eq!(t.strips[5].chord_m, 0.2);
        assert_eq!(t.strips[7].chord_m, 0.25);
        let s0 = t.strips[0].span_m;
        assert!((s0 - 0.025).abs() < 1e-15);
        for m in 0..TORSION_MODES {
            let expect = ((2 * m + 1) as f64 * std::f64::consts::PI * s0 / 1.0).sin();
            assert!((t.strips[0].mode_shape[m] - expect).abs() < 1e-15);
        }
    }

    /// v_flap against finite differences of r: along γ(τ) = γ + γ̇·τ the central difference
    /// [r(γ + γ̇δ) − r(γ − γ̇δ)]/(2δ) equals ∂r/∂γ1·γ̇1 + ∂r/∂γ2·γ̇2 up to the truncation
    /// δ²/6·|d³r/dτ³| ≤ δ²/6·b·|γ̇|³ and rounding ~1e-16·|r|/δ. With δ = 1e-5, |γ̇| ≤ 3 rad/s
    /// these are < 2e-10 and 1e-11 m/s, so 1e-9 m/s is a safe bound. Both sides, several poses.
    #[test]
    fn flap_velocity_matches_finite_differences() {
        for side in Side::BOTH {
            let t = table(side);
            for (g, dg) in [
                ([0.3, -0.4], [2.0, -3.0]),
                ([-0.5, 0.5], [-1.0, 2.5]),
                ([1.2, 0.9], [0.7, 0.1]),
            ] {
                let f = t.frames(g);
                let d = 1e-5;
                let fp = t.frames([g[0] + dg[0] * d, g[1] + dg[1] * d]);
                let fm = t.frames([g[0] - dg[0] * d, g[1] - dg[1] * d]);
                for i in 0..STRIPS {
                    let k = t.kinematics(i, &f);
                    let v = k.dr_dgamma1_m * dg[0] + k.dr_dgamma2_m * dg[1];
                    let fd = (t.kinematics(i, &fp).position_m - t.kinematics(i, &fm).position_m)
                        / (2.0 * d);
                    assert!((v - fd).norm() < 1e-9, "{side:?} strip {i}: {v} vs {fd}");
                }
            }
        }
    }

    /// Geometry facts: |ê| = |n̂| = 1 and ê ⟂ n̂; ∂r/∂γ has no x part (flapping is a rotation
    /// about body x); the distance of an inner strip from the hinge line is its s; the right
    /// wing is the left mirrored in y.
    #[test]
    fn frames_are_orthonormal_and_wings_mirror() {
        let (l, r) = (table(Side::Left), table(Side::Right));
        let g = [0.4, -0.7];
        let (fl, fr) = (l.frames(g), r.frames(g));
        for (e, n) in [(fl.e_inner, fl.n_inner), (fl.e_outer, fl.n_outer)] {
            assert!((e.norm() - 1.0).abs() < 1e-15 && (n.norm() - 1.0).abs() < 1e-15);
            assert!(e.dot(&n).abs() < 1e-16);
        }
        for i in 0..STRIPS {
            let (kl, kr) = (l.kinematics(i, &fl), r.kinematics(i, &fr));
            assert_eq!(kl.dr_dgamma1_m.x, 0.0);
            let m = Vector3::new(1.0, -1.0, 1.0);
            assert!((kl.position_m.component_mul(&m) - kr.position_m).norm() < 1e-16);
            assert!((kl.dr_dgamma1_m.component_mul(&m) - kr.dr_dgamma1_m).norm() < 1e-16);
            if i < INNER_STRIPS {
                let rel = kl.position_m - l.hinge_m;
                let radial = Vector3::new(0.0, rel.y, rel.z).norm();
                assert!((radial - l.strips[i].s_m).abs() < 1e-15);
            }
        }
    }
}
