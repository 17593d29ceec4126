//! The flapping angles as functions of the crank angle λ (MODEL.md "Kinematics").
//!
//! Every mode gives γ1(λ), γ2(λ) as [`Jet`]s, i.e. with the transformer moduli ∂γi/∂λ and
//! their rates ∂²γi/∂λ², and, for the linkage, the coupler end points (for their inertia).

use ornithopter_config::{Config, ConfigError, KinematicsMode};

use crate::jet::{Jet, Jet2};
use crate::linkage::Linkage;

/// The mechanism's configuration at one crank angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// [γ1, γ2] with their λ-derivatives, rad, rad/rad, rad/rad².
    pub gamma: [Jet; 2],
    /// Coupler end points [[A1, B1], [A2, B2]] in the flapping plane (spanwise, up), m, with
    /// their λ-derivatives; `None` for the harmonic mode, which has no links.
    pub couplers: Option<[[Jet2; 2]; 2]>,
}

/// γ1 = A1 sin λ, γ2 = γ_fold + A2 sin(λ − Ω).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    /// A1, rad.
    pub amplitude_inner_rad: f64,
    /// A2, rad.
    pub amplitude_outer_rad: f64,
    /// Ω, rad.
    pub phase_rad: f64,
    /// γ_fold, rad.
    pub fold_rad: f64,
}

impl Harmonic {
    /// The kinematics targets of the config.
    pub fn from_config(cfg: &Config) -> Self {
        let k = &cfg.kinematics;
        Self {
            amplitude_inner_rad: k.amplitude_inner_deg.to_radians(),
            amplitude_outer_rad: k.amplitude_outer_deg.to_radians(),
            phase_rad: k.phase_deg.to_radians(),
            fold_rad: k.fold_deg.to_radians(),
        }
    }

    /// The pose at crank angle `lambda_rad`.
    pub fn pose(&self, lambda_rad: f64) -> Pose {
        let l = Jet::variable(lambda_rad);
        let (s1, _) = l.sin_cos();
        let (s2, _) = l.offset(-self.phase_rad).sin_cos();
        Pose {
            gamma: [
                s1.scale(self.amplitude_inner_rad),
                s2.scale(self.amplitude_outer_rad).offset(self.fold_rad),
            ],
            couplers: None,
        }
    }
}

/// The mechanism of one wing: the harmonic approximation or the exact linkage.
#[derive(Debug, Clone, PartialEq)]
pub enum Mechanism {
    /// Prescribed harmonic flapping.
    Harmonic(Harmonic),
    /// 4-bar (inner) and 5-bar (outer) linkage with exact loop closure.
    Linkage(Linkage),
}

impl Mechanism {
    /// The mechanism `kinematics.mode` asks for (the linkage synthesised or checked).
    pub fn from_config(cfg: &Config) -> Result<Self, ConfigError> {
        Ok(match cfg.kinematics.mode {
            KinematicsMode::Harmonic => Mechanism::Harmonic(Harmonic::from_config(cfg)),
            KinematicsMode::Linkage => Mechanism::Linkage(Linkage::from_config(cfg)?),
        })
    }

    /// The pose at crank angle `lambda_rad`.
    pub fn pose(&self, lambda_rad: f64) -> Pose {
        match self {
            Mechanism::Harmonic(h) => h.pose(lambda_rad),
            Mechanism::Linkage(l) => l.pose(lambda_rad),
        }
    }
}
