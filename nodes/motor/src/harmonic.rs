//! The harmonic approximation of the mechanism (`kinematics.mode: harmonic`): prescribed
//! sinusoidal flapping of both sections, see docs/model.md "Flapping kinematics".

use ornithopter_config::Config;

use crate::jet::Jet;
use crate::pose::Pose;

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
