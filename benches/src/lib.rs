//! Shared helpers of the benchmarks and studies.
#![warn(missing_docs)]

pub mod coupling;
pub mod machine;

use ornithopter_config::{Config, Overrides};
use ornithopter_msgs::{HingeEffort, JointFlow, Odometry};

/// The full model of the speed target: two wings with modal torsion, voltage drive, linkage
/// kinematics, free body.
pub fn full_model(extra: &[&str]) -> Result<Config, ornithopter_config::ConfigError> {
    let mut items = vec![
        "drive.mode=voltage",
        "kinematics.mode=linkage",
        "wing.torsion=modal",
        "body.mode=free",
    ];
    items.extend_from_slice(extra);
    Config::from_overrides(&Overrides::parse_all(&items)?)
}

/// The paper's nominal wind-tunnel case (the defaults) with extra overrides.
pub fn nominal(extra: &[&str]) -> Result<Config, ornithopter_config::ConfigError> {
    Config::from_overrides(&Overrides::parse_all(extra)?)
}

/// CPU time this thread has run, s: `clock_gettime(CLOCK_THREAD_CPUTIME_ID)` (ns
/// resolution; `/proc/thread-self/schedstat`, read before, advances only at scheduler ticks,
/// 4 ms here, which quantised the CPU time of the short runs). On a loaded machine the wall
/// clock also counts the time other processes held the core, so the benches report both.
/// `None` where the clock is refused.
pub fn thread_cpu_s() -> Option<f64> {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, exclusively borrowed timespec for the call's duration.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    (rc == 0).then_some(ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9)
}

/// The load of the drivetrain benches: hinge dampers Q = −c·dγ/dt with c = 0.005 N·m·s/rad
/// (inner) and 0.002 N·m·s/rad (outer), at the flow's stamp.
#[inline]
pub fn damper_load(f: &JointFlow) -> HingeEffort {
    HingeEffort {
        stamp_ns: f.stamp_ns,
        q_nm: [-0.005 * f.dgamma_radps[0], -0.002 * f.dgamma_radps[1]],
    }
}

/// The wind-tunnel odometry of the wing benches: level, moving at `flight.speed_mps` along x.
pub fn tunnel_odometry(cfg: &Config) -> Odometry {
    Odometry {
        orientation_xyzw: [0.0, 0.0, 0.0, 1.0],
        velocity_mps: [cfg.flight.speed_mps, 0.0, 0.0],
        ..Odometry::default()
    }
}

/// Harmonic flapping driving the wing benches: γ1 = A1·sin ωt, γ2 = −A1·sin ωt (the nominal
/// A2 = A1, Ω = 180°), λ = ωt, with ω = 2π·`kinematics.frequency_hz` and
/// A1 = `kinematics.amplitude_inner_deg`.
#[derive(Debug, Clone, Copy)]
pub struct HarmonicFlap {
    /// ω, rad/s.
    pub omega_radps: f64,
    /// A1, rad.
    pub amplitude_rad: f64,
}

impl HarmonicFlap {
    /// The flapping of the config's frequency and inner amplitude.
    pub fn new(cfg: &Config) -> Self {
        Self {
            omega_radps: std::f64::consts::TAU * cfg.kinematics.frequency_hz,
            amplitude_rad: cfg.kinematics.amplitude_inner_deg.to_radians(),
        }
    }

    /// The joint flows of steps 0..`steps` of `h_ns` ns, made before a timed loop so that it
    /// times the wing alone, not this input's `sin_cos` (about 140 instructions a step).
    pub fn flows(&self, steps: u64, h_ns: i64) -> Vec<JointFlow> {
        (0..steps as i64).map(|k| self.flow(k * h_ns)).collect()
    }

    /// The joint flow at `stamp_ns`.
    #[inline]
    pub fn flow(&self, stamp_ns: i64) -> JointFlow {
        let (omega, a1) = (self.omega_radps, self.amplitude_rad);
        let t = stamp_ns as f64 * 1e-9;
        let (s, c) = (omega * t).sin_cos();
        JointFlow {
            stamp_ns,
            gamma_rad: [a1 * s, -a1 * s],
            dgamma_radps: [a1 * omega * c, -a1 * omega * c],
            lambda_rad: omega * t,
            dlambda_radps: omega,
        }
    }
}
