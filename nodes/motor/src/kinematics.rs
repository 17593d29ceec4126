//! The flapping angles as functions of the crank angle λ (docs/model.md "Flapping kinematics").
//!
//! Every mode gives γ1(λ), γ2(λ) as [`Jet`](crate::jet::Jet)s, i.e. with the transformer
//! moduli ∂γi/∂λ and their rates ∂²γi/∂λ², and, for the linkage, the coupler end points (for
//! their inertia).

use ornithopter_config::{Config, ConfigError, KinematicsMode};

pub use crate::harmonic::Harmonic;
use crate::linkage::Linkage;
pub use crate::pose::Pose;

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
