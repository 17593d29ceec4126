//! The strip loop in structure-of-arrays form, vectorised by the compiler.
//!
//! The 15 strips sit in 16 lanes (the last one padding). One branch-free loop over the lanes
//! computes U, W, φ (`trig::atan2_lane`), α, the coefficients
//! ([`StallCurves::coefficients_lane`](crate::stall::StallCurves), stall branches as
//! selects) and dT, dN; the section constants are chosen per lane by a select. The loop body
//! has no branches or calls, and no loop-carried state but an OR of flags, so LLVM's loop
//! vectoriser turns it into packed arithmetic: four lanes per instruction with AVX2 (chosen
//! at run time where the CPU has it, [`StripKernel::Lanes`]), two with the SSE2 of every
//! x86-64. (Checked in the assembly: `objdump -d target/release/profile` shows the loop of
//! `kernel_avx2` on `ymm` registers, `vdivpd`, `vsqrtpd`, `vblendvpd` for the selects.) FMA is
//! not enabled, so every lane performs exactly the operations of the scalar path
//! ([`aero::evaluate`]) in the same order, with IEEE-754 rounding of each: the results are
//! the same bits (`tests/lanes.rs` compares the two paths over random states). The running
//! sums over the strips stay in strip order; with AVX2 they are kept four to a register
//! (`std::arch` intrinsics), which the compiler does not do by itself.
//!
//! The lanes whose arguments leave the fast path (atan2 of a zero or infinite pair, α outside
//! (−π/2, π/2], NaN) are flagged and recomputed with the scalar code afterwards; then the sums
//! are formed in strip order, as the scalar path does, so the rounding of the sums is the
//! same too. The `paper` projection needs `f64::sin_cos` of α per strip and always takes the
//! scalar path.

use std::sync::atomic::{AtomicU8, Ordering};

use ornithopter_config::Projection;
use ornithopter_msgs::{JointFlow, Odometry, INNER_STRIPS, STRIPS, TORSION_MODES};

use crate::aero::{self, frame, strip_point, totals, AeroModel, Frame, LoadTotals, Sums, Weights};
use crate::geometry::StripTable;
use crate::trig::{atan2_lane, within_half_turn, wrap_full_turn};

/// Lanes of the strip loop: the strips padded to a multiple of four.
pub const LANES: usize = 16;

/// Which implementation of the strip loop a [`Wing`](crate::Wing) runs. Both give the same
/// bits; they differ only in speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StripKernel {
    /// [`aero::evaluate_totals`], strip by strip: the reference.
    Scalar,
    /// The vectorised loop of this module (AVX2 where the CPU has it, SSE2 otherwise).
    Lanes,
}

/// Process-wide default of new wings: 0 = lanes, 1 = scalar.
static DEFAULT_KERNEL: AtomicU8 = AtomicU8::new(0);

impl StripKernel {
    /// The kernel new wings start with ([`StripKernel::Lanes`] unless changed by
    /// [`set_default`](Self::set_default)).
    pub fn default_kernel() -> Self {
        match DEFAULT_KERNEL.load(Ordering::Relaxed) {
            1 => Self::Scalar,
            _ => Self::Lanes,
        }
    }

    /// Sets the kernel of wings built from now on in this process (benchmarks compare the
    /// paths through the whole engine with it; results do not change, only speed).
    pub fn set_default(kernel: Self) {
        let v = match kernel {
            Self::Lanes => 0,
            Self::Scalar => 1,
        };
        DEFAULT_KERNEL.store(v, Ordering::Relaxed);
    }
}

/// Instruction set of the lane loop, detected once per wing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Isa {
    Base,
    Avx2,
}

impl Isa {
    fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                return Self::Avx2;
            }
        }
        Self::Base
    }
}

/// Strip constants in lanes, and per strip the coefficients of the running sums.
#[derive(Debug, Clone, PartialEq)]
pub struct StripLanes {
    s: [f64; LANES],
    q: [f64; LANES],
    chord: [f64; LANES],
    width: [f64; LANES],
    /// 1 for the outer section's lanes (and the padding), 0 inner.
    outer: [u64; LANES],
    /// Mode shapes φj(sᵢ), [mode][lane].
    shape: [[f64; LANES]; TORSION_MODES],
    /// All ones for the real strips, 0 for the padding.
    valid: [u64; LANES],
    /// Per strip [1, 1, s, s]: the sums Σ dT, Σ dN, Σ s·dT, Σ s·dN of one section.
    sum_a: [[f64; 4]; STRIPS],
    /// Per strip [q, lever1, lever2, lever3]: Σ q·dN and the modal forcings.
    sum_b: [[f64; 4]; STRIPS],
    isa: Isa,
}

impl StripLanes {
    /// From the strip table (the padding lane has zero area).
    pub fn new(table: &StripTable) -> Self {
        let mut l = Self {
            s: [0.0; LANES],
            q: [0.0; LANES],
            chord: [0.0; LANES],
            width: [0.0; LANES],
            outer: [1; LANES],
            shape: [[0.0; LANES]; TORSION_MODES],
            valid: [0; LANES],
            sum_a: [[0.0; 4]; STRIPS],
            sum_b: [[0.0; 4]; STRIPS],
            isa: Isa::detect(),
        };
        for (i, st) in table.strips.iter().enumerate() {
            let q = 0.25 * st.chord_m;
            l.s[i] = st.s_m;
            l.q[i] = q;
            l.chord[i] = st.chord_m;
            l.width[i] = st.width_m;
            l.outer[i] = u64::from(i >= INNER_STRIPS);
            l.valid[i] = u64::MAX;
            for (m, phi) in st.mode_shape.iter().enumerate() {
                l.shape[m][i] = *phi;
            }
            l.sum_a[i] = [1.0, 1.0, st.s_m, st.s_m];
            let [m0, m1, m2] = st.modal_lever_m;
            l.sum_b[i] = [q, m0, m1, m2];
        }
        l
    }

    /// The same on the baseline instruction set only (SSE2 on x86-64), whatever the CPU has:
    /// tests compare both instruction sets with the scalar path.
    pub fn baseline(table: &StripTable) -> Self {
        Self {
            isa: Isa::Base,
            ..Self::new(table)
        }
    }

    /// [`StripTable::twist`] on the lanes (the same operations per strip, the same bits).
    #[inline]
    pub fn twist(&self, modal_rad: &[f64; TORSION_MODES]) -> [f64; STRIPS] {
        let mut t = [0.0; LANES];
        for (l, tl) in t.iter_mut().enumerate() {
            *tl = self.shape[0][l] * modal_rad[0]
                + self.shape[1][l] * modal_rad[1]
                + self.shape[2][l] * modal_rad[2];
        }
        let mut out = [0.0; STRIPS];
        out.copy_from_slice(&t[..STRIPS]);
        out
    }

    /// Instruction set the loop runs on: `avx2` or `sse2` (`base` off x86-64).
    pub fn isa(&self) -> &'static str {
        match self.isa {
            Isa::Avx2 => "avx2",
            Isa::Base if cfg!(target_arch = "x86_64") => "sse2",
            Isa::Base => "base",
        }
    }
}

/// Per-lane results of the loop.
struct LaneOut {
    dt: [f64; LANES],
    dn: [f64; LANES],
    alpha: [f64; LANES],
    flag: [u64; LANES],
    /// Static attached fraction x0 and |w| (lagged separation only; x0 is θ with the step
    /// mean).
    x0: [f64; LANES],
    speed: [f64; LANES],
}

/// Section constants of the loop (inner, outer) for the per-lane select.
#[derive(Clone, Copy)]
struct Coeffs {
    u0: [f64; 2],
    u1: [f64; 2],
    w0: [f64; 2],
    w1: [f64; 2],
    w2: [f64; 2],
}

/// The branch-free lane loop; `BLEND` is the stall transition switch, `LAG` the lagged
/// separation (at the attached fractions `attached`) and `MEAN` the step mean (from the α of
/// one step earlier, in `attached`), all uniform over the lanes, so they are type parameters
/// rather than selects.
// One index over the structure-of-arrays is what the loop vectoriser needs.
#[allow(clippy::needless_range_loop, clippy::too_many_arguments)]
#[inline(always)]
fn lane_loop<const BLEND: bool, const LAG: bool, const MEAN: bool>(
    lanes: &StripLanes,
    model: &AeroModel,
    c: &Coeffs,
    half_rho: f64,
    twist: &[f64; LANES],
    attached: &[f64; LANES],
    (prev, history): (&[f64; LANES], f64),
    out: &mut LaneOut,
) -> u64 {
    let curves = &model.curves;
    let mut any = 0u64;
    for l in 0..LANES {
        let o = lanes.outer[l] != 0;
        let pick = |v: [f64; 2]| if o { v[1] } else { v[0] };
        let (s, q) = (lanes.s[l], lanes.q[l]);
        // As `aero::strip_point`, operation for operation.
        let u = pick(c.u0) + s * pick(c.u1);
        let wn = pick(c.w0) + s * pick(c.w1) + q * pick(c.w2);
        let w2 = u * u + wn * wn;
        let speed = w2.sqrt();
        let (phi, special) = atan2_lane(wn, u);
        let alpha = model.incidence_rad + twist[l] + phi;
        // `wrap_half_turn` is the identity here; other lanes are redone by the scalar path.
        let mut outside = !within_half_turn(alpha);
        let (cl, cd) = if LAG {
            // The change over the step from the earlier α (`history` 1), or 0 without one
            // (`history` 0, `prev` 0); as with the step mean, a lane whose earlier α or
            // change lies beyond ±π/2 is redone by the scalar path, which wraps both.
            let p = prev[l];
            let d = (alpha - p) * history;
            outside |= !within_half_turn(p);
            outside |= !within_half_turn(d);
            let (cl, cd, x0) = curves.coefficients_lagged_lane::<BLEND>(alpha, d, attached[l]);
            out.x0[l] = x0;
            out.speed[l] = speed;
            (cl, cd)
        } else if MEAN {
            // The earlier α is kept as reported, in (−π, π]: where it and the change lie in
            // (−π/2, π/2] their `wrap_half_turn` is the identity, as in the scalar path; any
            // other lane is redone by the scalar path, which wraps both.
            let (prev, d) = (attached[l], alpha - attached[l]);
            outside |= !within_half_turn(prev);
            outside |= !within_half_turn(d);
            let (cl, cd, theta) = curves.coefficients_step_mean_lane(alpha, d);
            out.x0[l] = theta;
            (cl, cd)
        } else {
            curves.coefficients_lane::<BLEND>(alpha)
        };
        let half_rho_area = half_rho * lanes.chord[l] * lanes.width[l];
        let kq = half_rho_area * speed;
        out.dt[l] = kq * (cl * wn - cd * u);
        out.dn[l] = kq * (cl * u + cd * wn);
        out.alpha[l] = alpha;
        let flag = u64::from(special | outside) & lanes.valid[l];
        out.flag[l] = flag;
        any |= flag;
    }
    any
}

/// Adds strip `i` to the running sums `a` = [Σ dT, Σ dN, Σ s·dT, Σ s·dN] and
/// `b` = [Σ q·dN, f1, f2, f3] (each sum gets the same product as in [`aero::evaluate`]:
/// 1·dT = dT exactly, and the products commute).
#[inline(always)]
fn accumulate(lanes: &StripLanes, i: usize, dt: f64, dn: f64, a: &mut [f64; 4], b: &mut [f64; 4]) {
    let x = [dt, dn, dt, dn];
    for k in 0..4 {
        a[k] += lanes.sum_a[i][k] * x[k];
        b[k] += lanes.sum_b[i][k] * dn;
    }
}

/// [`accumulate`] over the strips `range` with AVX: the four running sums of `a` and of `b`
/// each in one register, the same products and additions per sum in the same (strip) order.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn accumulate_avx2(
    lanes: &StripLanes,
    out: &LaneOut,
    range: std::ops::Range<usize>,
    a: &mut [f64; 4],
    b: &mut [f64; 4],
) {
    use std::arch::x86_64::{
        _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_setr_pd,
        _mm256_storeu_pd,
    };
    // SAFETY: every pointer is that of a `[f64; 4]`, read or written whole (unaligned
    // loads and stores); AVX is enabled on this function.
    unsafe {
        let (mut va, mut vb) = (_mm256_loadu_pd(a.as_ptr()), _mm256_loadu_pd(b.as_ptr()));
        for i in range {
            let (dt, dn) = (out.dt[i], out.dn[i]);
            let x = _mm256_setr_pd(dt, dn, dt, dn);
            let ca = _mm256_loadu_pd(lanes.sum_a[i].as_ptr());
            let cb = _mm256_loadu_pd(lanes.sum_b[i].as_ptr());
            va = _mm256_add_pd(va, _mm256_mul_pd(ca, x));
            vb = _mm256_add_pd(vb, _mm256_mul_pd(cb, _mm256_set1_pd(dn)));
        }
        _mm256_storeu_pd(a.as_mut_ptr(), va);
        _mm256_storeu_pd(b.as_mut_ptr(), vb);
    }
}

/// The running sums over the strips `range`, with AVX if `AVX`.
#[inline(always)]
fn accumulate_range<const AVX: bool>(
    lanes: &StripLanes,
    out: &LaneOut,
    range: std::ops::Range<usize>,
    a: &mut [f64; 4],
    b: &mut [f64; 4],
) {
    #[cfg(target_arch = "x86_64")]
    if AVX {
        // SAFETY: `AVX` is true only in `kernel_avx2`, which runs after AVX2 was detected.
        unsafe { accumulate_avx2(lanes, out, range, a, b) };
        return;
    }
    for i in range {
        accumulate(lanes, i, out.dt[i], out.dn[i], a, b);
    }
}

/// The whole evaluation on the lanes: frame, lane loop, scalar redo of the flagged lanes,
/// sums in strip order, totals. Inlined into one function per instruction set.
#[inline(always)]
fn kernel<const BLEND: bool, const LAG: bool, const MEAN: bool, const AVX: bool>(
    lanes: &StripLanes,
    table: &StripTable,
    model: &AeroModel,
    (joint, odom): (&JointFlow, &Odometry),
    twist_rad: &[f64; STRIPS],
    weights: Weights<'_>,
    alpha_out: &mut [f64; STRIPS],
) -> LoadTotals {
    let fr: Frame = frame(table, model, joint, odom);
    let [si, so] = &fr.sections;
    let c = Coeffs {
        u0: [si.u0, so.u0],
        u1: [si.u1, so.u1],
        w0: [si.w0, so.w0],
        w1: [si.w1, so.w1],
        w2: [si.w2, so.w2],
    };
    let mut twist = [0.0; LANES];
    twist[..STRIPS].copy_from_slice(twist_rad);
    let mut out = LaneOut {
        dt: [0.0; LANES],
        dn: [0.0; LANES],
        alpha: [0.0; LANES],
        flag: [0; LANES],
        x0: [1.0; LANES],
        speed: [0.0; LANES],
    };
    let mut attached = [1.0; LANES];
    let (mut prev, mut history) = ([0.0; LANES], 0.0);
    match &weights {
        Weights::Static => {}
        Weights::Lagged(s) => {
            attached[..STRIPS].copy_from_slice(&s.attached);
            if let Some(p) = &s.prev_alpha_rad {
                prev[..STRIPS].copy_from_slice(p);
                history = 1.0;
            }
        }
        Weights::StepMean(prev) => attached[..STRIPS].copy_from_slice(&prev[..]),
    }
    let hist = (&prev, history);
    let any = lane_loop::<BLEND, LAG, MEAN>(
        lanes,
        model,
        &c,
        fr.half_rho,
        &twist,
        &attached,
        hist,
        &mut out,
    );
    alpha_out.copy_from_slice(&out.alpha[..STRIPS]);
    if any != 0 {
        redo_flagged(table, model, &fr, twist_rad, &weights, &mut out, alpha_out);
    }
    if let Weights::Lagged(s) = weights {
        s.attached_static.copy_from_slice(&out.x0[..STRIPS]);
        s.speed_mps.copy_from_slice(&out.speed[..STRIPS]);
    }
    let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
    accumulate_range::<AVX>(lanes, &out, 0..INNER_STRIPS, &mut a, &mut b);
    let inner = Sums {
        dt: a[0],
        dn: a[1],
        s_dt: a[2],
        s_dn: a[3],
        q_dn: b[0],
    };
    a = [0.0; 4];
    b[0] = 0.0;
    accumulate_range::<AVX>(lanes, &out, INNER_STRIPS..STRIPS, &mut a, &mut b);
    let outer = Sums {
        dt: a[0],
        dn: a[1],
        s_dt: a[2],
        s_dn: a[3],
        q_dn: b[0],
    };
    let modal: [f64; TORSION_MODES] = [b[1], b[2], b[3]];
    totals(table, &fr, &[inner, outer], modal)
}

/// The flagged lanes by the scalar code (rare: zero or infinite relative wind, |α| > π/2).
#[cold]
#[inline(never)]
fn redo_flagged(
    table: &StripTable,
    model: &AeroModel,
    fr: &Frame,
    twist_rad: &[f64; STRIPS],
    weights: &Weights<'_>,
    out: &mut LaneOut,
    alpha_out: &mut [f64; STRIPS],
) {
    for (i, st) in table.strips.iter().enumerate() {
        if out.flag[i] != 0 {
            let p = strip_point(
                model,
                false,
                &fr.sections[usize::from(i >= INNER_STRIPS)],
                fr.half_rho,
                (st.s_m, 0.25 * st.chord_m, st.chord_m, st.width_m),
                twist_rad[i],
                weights.of(i),
            );
            out.dt[i] = p.dt;
            out.dn[i] = p.dn;
            out.x0[i] = p.attached_static;
            out.speed[i] = p.speed;
            alpha_out[i] = wrap_full_turn(p.alpha);
        }
    }
}

/// [`kernel`] compiled for AVX2 (no FMA: the same roundings as the scalar path).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn kernel_avx2<const BLEND: bool, const LAG: bool, const MEAN: bool>(
    lanes: &StripLanes,
    table: &StripTable,
    model: &AeroModel,
    flows: (&JointFlow, &Odometry),
    twist_rad: &[f64; STRIPS],
    weights: Weights<'_>,
    alpha_out: &mut [f64; STRIPS],
) -> LoadTotals {
    kernel::<BLEND, LAG, MEAN, true>(lanes, table, model, flows, twist_rad, weights, alpha_out)
}

/// [`kernel`] for the baseline instruction set.
#[inline(never)]
fn kernel_base<const BLEND: bool, const LAG: bool, const MEAN: bool>(
    lanes: &StripLanes,
    table: &StripTable,
    model: &AeroModel,
    flows: (&JointFlow, &Odometry),
    twist_rad: &[f64; STRIPS],
    weights: Weights<'_>,
    alpha_out: &mut [f64; STRIPS],
) -> LoadTotals {
    kernel::<BLEND, LAG, MEAN, false>(lanes, table, model, flows, twist_rad, weights, alpha_out)
}

/// The kernel for `LAG` and `MEAN`, the model's blend and the detected instruction set (the
/// step mean comes without a blend: the config refuses both).
#[inline(always)]
fn dispatch<const LAG: bool, const MEAN: bool>(
    lanes: &StripLanes,
    table: &StripTable,
    model: &AeroModel,
    flows: (&JointFlow, &Odometry),
    twist_rad: &[f64; STRIPS],
    weights: Weights<'_>,
    alpha_out: &mut [f64; STRIPS],
) -> LoadTotals {
    let blend = model.curves.is_blended() && !MEAN;
    let (w, a) = (weights, alpha_out);
    #[cfg(target_arch = "x86_64")]
    if lanes.isa == Isa::Avx2 {
        // SAFETY: `Isa::Avx2` is only set after `is_x86_feature_detected!("avx2")`.
        return unsafe {
            if blend {
                kernel_avx2::<true, LAG, MEAN>(lanes, table, model, flows, twist_rad, w, a)
            } else {
                kernel_avx2::<false, LAG, MEAN>(lanes, table, model, flows, twist_rad, w, a)
            }
        };
    }
    if blend {
        kernel_base::<true, LAG, MEAN>(lanes, table, model, flows, twist_rad, w, a)
    } else {
        kernel_base::<false, LAG, MEAN>(lanes, table, model, flows, twist_rad, w, a)
    }
}

/// [`aero::evaluate`] without the per-strip detail, on the lanes: the same totals to the last
/// bit, and α of every strip wrapped into (−π, π] (for the wing's state report). The `paper`
/// projection runs the scalar path. Never inlined, so that instruction counts can be taken
/// on this function alone (`benches/benches/realtime.rs`).
#[inline(never)]
pub fn evaluate(
    lanes: &StripLanes,
    table: &StripTable,
    model: &AeroModel,
    joint: &JointFlow,
    odom: &Odometry,
    twist_rad: &[f64; STRIPS],
    alpha_out: &mut [f64; STRIPS],
) -> LoadTotals {
    if model.projection == Projection::Paper {
        return aero::evaluate_totals(table, model, joint, odom, twist_rad, alpha_out);
    }
    let flows = (joint, odom);
    dispatch::<false, false>(
        lanes,
        table,
        model,
        flows,
        twist_rad,
        Weights::Static,
        alpha_out,
    )
}

/// [`aero::evaluate_totals_weighted`] on the lanes: the same bits.
#[inline]
pub fn evaluate_weighted(
    lanes: &StripLanes,
    table: &StripTable,
    model: &AeroModel,
    flows: (&JointFlow, &Odometry),
    twist_rad: &[f64; STRIPS],
    weights: Weights<'_>,
    alpha_out: &mut [f64; STRIPS],
) -> LoadTotals {
    if model.projection == Projection::Paper {
        return aero::evaluate_totals_weighted(table, model, flows, twist_rad, weights, alpha_out);
    }
    let (w, a) = (weights, alpha_out);
    match w {
        Weights::Static => dispatch::<false, false>(lanes, table, model, flows, twist_rad, w, a),
        Weights::Lagged(_) => dispatch::<true, false>(lanes, table, model, flows, twist_rad, w, a),
        Weights::StepMean(_) => {
            dispatch::<false, true>(lanes, table, model, flows, twist_rad, w, a)
        }
    }
}
