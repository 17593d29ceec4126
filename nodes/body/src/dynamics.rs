//! Newton-Euler equations of the rigid body (eq 25-30) and their RK4 integration.
//!
//! State: CG position r (world ENU, m), attitude q (unit quaternion body → world), CG
//! velocity V and rate ω (body frame), and the external work W (J). With p = m·V and
//! p_J = J·ω (J diagonal, constant) eq 27-28 read
//!
//! m·V̇ = F + m·Rᵀ·(0, 0, −g) − ω × m·V,   J·ω̇ = τ − ω × J·ω,
//! ṙ = R·V,   q̇ = ½·q ⊗ (0, ω),   Ẇ = F·V + τ·ω,
//!
//! with F, τ the wing wrenches (linear in time over the step, [`WingLoad`]) plus the tail and
//! drag loads (re-evaluated at every stage), masked to the modelled degrees of freedom. Since
//! ω·(ω × J·ω) = 0 and V·(ω × V) = 0, d(½m|V|² + ½ωᵀJω + m·g·z)/dt = Ẇ: the work W, integrated
//! by the same RK4 as the state, closes the energy balance to the scheme's truncation error.

use nalgebra::Vector3;

use crate::attitude::Quat;
use crate::loads::{body_drag_n, OwnLoads, Tail};

/// The body's constants, precomputed from the config.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Model {
    /// m, kg.
    pub mass_kg: f64,
    /// 1/m, 1/kg.
    pub inv_mass: f64,
    /// diag J, kg·m².
    pub inertia_kgm2: Vector3<f64>,
    /// 1 / diag J, 1/(kg·m²).
    pub inv_inertia: Vector3<f64>,
    /// g, m/s².
    pub gravity_mps2: f64,
    /// ½ρ·CdA, kg/m.
    pub half_rho_cda_kgpm: f64,
    /// The horizontal tail.
    pub tail: Tail,
    /// 1 on the force components that act, 0 on the others.
    pub force_mask: Vector3<f64>,
    /// 1 on the moment components that act, 0 on the others.
    pub torque_mask: Vector3<f64>,
    /// Whether either mask has a 0 (otherwise multiplying by it changes no bit, and the
    /// rate skips it).
    pub masked: bool,
}

/// The integrated state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RigidState {
    /// CG position, world, m.
    pub r: Vector3<f64>,
    /// Attitude body → world.
    pub q: Quat,
    /// CG velocity, body, m/s.
    pub v: Vector3<f64>,
    /// Angular velocity, body, rad/s.
    pub w: Vector3<f64>,
    /// External work since t = 0, J.
    pub work: f64,
}

/// Time derivative of a [`RigidState`].
#[derive(Debug, Clone, Copy)]
struct Rate {
    r: Vector3<f64>,
    q: Quat,
    v: Vector3<f64>,
    w: Vector3<f64>,
    work: f64,
}

/// The wings' summed wrench over one step, linear in the time τ since the step's start:
/// F(τ) = `force_n` + `force_rate` · τ, the same for the moment (N, N/s, N·m, N·m/s, body
/// frame). The rate is the backward difference of the last two steps' wrenches
/// (`Body::advance`), as the wing's modal forcing is: the hold of the first step is the
/// rate 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WingLoad {
    pub force_n: Vector3<f64>,
    pub force_rate: Vector3<f64>,
    pub torque_nm: Vector3<f64>,
    pub torque_rate: Vector3<f64>,
}

impl WingLoad {
    /// The wrench at τ s into the step: (N, N·m).
    #[inline]
    pub fn at(&self, tau_s: f64) -> (Vector3<f64>, Vector3<f64>) {
        (
            self.force_n + self.force_rate * tau_s,
            self.torque_nm + self.torque_rate * tau_s,
        )
    }
}

impl RigidState {
    fn add_scaled(&self, k: &Rate, h: f64) -> RigidState {
        RigidState {
            r: self.r + k.r * h,
            q: self.q.add_scaled(&k.q, h),
            v: self.v + k.v * h,
            w: self.w + k.w * h,
            work: self.work + k.work * h,
        }
    }
}

impl Model {
    /// Tail and drag at velocity `v` and rate `w` (unmasked).
    #[inline]
    pub fn own_loads(&self, v: &Vector3<f64>, w: &Vector3<f64>) -> OwnLoads {
        let (tail_force_n, tail_torque_nm) = self.tail.loads(v, w);
        OwnLoads {
            tail_force_n,
            tail_torque_nm,
            drag_force_n: body_drag_n(self.half_rho_cda_kgpm, v),
        }
    }

    /// Kinetic energy ½m|V|² + ½ωᵀJω, J.
    pub fn kinetic_energy_j(&self, x: &RigidState) -> f64 {
        0.5 * self.mass_kg * x.v.norm_squared()
            + 0.5 * x.w.dot(&self.inertia_kgm2.component_mul(&x.w))
    }

    /// Potential energy m·g·z, J.
    pub fn potential_energy_j(&self, x: &RigidState) -> f64 {
        self.mass_kg * self.gravity_mps2 * x.r.z
    }

    #[inline]
    fn rate(&self, x: &RigidState, wing_f: &Vector3<f64>, wing_t: &Vector3<f64>) -> Rate {
        let own = self.own_loads(&x.v, &x.w);
        let mut f = wing_f + own.tail_force_n + own.drag_force_n;
        let mut t = wing_t + own.tail_torque_nm;
        if self.masked {
            f.component_mul_assign(&self.force_mask);
            t.component_mul_assign(&self.torque_mask);
        }
        let g_body = x.q.world_z_in_body() * -self.gravity_mps2;
        let jw = self.inertia_kgm2.component_mul(&x.w);
        Rate {
            r: x.q.rotate(&x.v),
            q: x.q.derivative(&x.w),
            v: f * self.inv_mass + g_body - x.w.cross(&x.v),
            w: (t - x.w.cross(&jw)).component_mul(&self.inv_inertia),
            work: f.dot(&x.v) + t.dot(&x.w),
        }
    }

    /// One classical RK4 step of length `h` s from τ = `tau0` s into the lock-step step, the
    /// wing wrench taken at each stage's time, then the quaternion renormalised (a
    /// projection back onto the unit sphere, O(h⁵) per step).
    #[inline]
    pub fn rk4(&self, x: &RigidState, wing: &WingLoad, tau0: f64, h: f64) -> RigidState {
        let (f0, t0) = wing.at(tau0);
        let (fm, tm) = wing.at(tau0 + 0.5 * h);
        let (f1, t1) = wing.at(tau0 + h);
        let k1 = self.rate(x, &f0, &t0);
        let k2 = self.rate(&x.add_scaled(&k1, 0.5 * h), &fm, &tm);
        let k3 = self.rate(&x.add_scaled(&k2, 0.5 * h), &fm, &tm);
        let k4 = self.rate(&x.add_scaled(&k3, h), &f1, &t1);
        let sixth = h / 6.0;
        let mut out = RigidState {
            r: x.r + (k1.r + (k2.r + k3.r) * 2.0 + k4.r) * sixth,
            q: Quat {
                v: x.q.v + (k1.q.v + (k2.q.v + k3.q.v) * 2.0 + k4.q.v) * sixth,
                w: x.q.w + (k1.q.w + 2.0 * (k2.q.w + k3.q.w) + k4.q.w) * sixth,
            },
            v: x.v + (k1.v + (k2.v + k3.v) * 2.0 + k4.v) * sixth,
            w: x.w + (k1.w + (k2.w + k3.w) * 2.0 + k4.w) * sixth,
            work: x.work + (k1.work + 2.0 * (k2.work + k3.work) + k4.work) * sixth,
        };
        out.q = out.q.normalized();
        out
    }

    /// One step of Heun's method (explicit trapezoid, second order) of length `h` s from
    /// τ = `tau0` s into the lock-step step, the wing wrench at each stage's time, then the
    /// quaternion renormalised: two rate evaluations instead of RK4's four, for a state whose
    /// flows are read and then thrown away (the exchange step's prediction,
    /// `docs/coupling.md`: its error there is that of the extrapolated wrench).
    #[inline]
    pub fn heun(&self, x: &RigidState, wing: &WingLoad, tau0: f64, h: f64) -> RigidState {
        let (f0, t0) = wing.at(tau0);
        let (f1, t1) = wing.at(tau0 + h);
        let k1 = self.rate(x, &f0, &t0);
        let k2 = self.rate(&x.add_scaled(&k1, h), &f1, &t1);
        let half = 0.5 * h;
        let mut out = RigidState {
            r: x.r + (k1.r + k2.r) * half,
            q: Quat {
                v: x.q.v + (k1.q.v + k2.q.v) * half,
                w: x.q.w + (k1.q.w + k2.q.w) * half,
            },
            v: x.v + (k1.v + k2.v) * half,
            w: x.w + (k1.w + k2.w) * half,
            work: x.work + (k1.work + k2.work) * half,
        };
        out.q = out.q.normalized();
        out
    }

    /// An upper bound, 1/s, on the fastest rate of the body's own dynamics at `x`: the
    /// rotation |ω|, the tail's heave and pitch damping ρ·c_lmax·S·|v|·(1/m + l²/Jy), the
    /// drag's ρ·CdA·|V|/m, and the tail's short-period frequency √(ρ·c_lmax·S·|v|²·l/Jy),
    /// with |v| ≤ |V| + l·|ω| the tail's air speed.
    pub fn fastest_rate_per_s(&self, x: &RigidState) -> f64 {
        let w = x.w.norm();
        let v = x.v.norm();
        let mut rate = w + 2.0 * self.half_rho_cda_kgpm * v * self.inv_mass;
        if self.tail.enabled() {
            let l = self.tail.arm_m();
            let vt = v + l * w;
            let rho_cl_s = 2.0 * self.tail.half_rho_cl_s_kgpm();
            rate += rho_cl_s * vt * (self.inv_mass + l * l * self.inv_inertia.y)
                + (rho_cl_s * vt * vt * l * self.inv_inertia.y).sqrt();
        }
        rate
    }
}
