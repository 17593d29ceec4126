//! The mechanism's pose at one crank angle: the shared output type of every kinematics mode
//! (a leaf module: the harmonic law, the linkage and the inertia all build on it).

use crate::jet::{Jet, Jet2};

/// The mechanism's configuration at one crank angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// [γ1, γ2] with their λ-derivatives, rad, rad/rad, rad/rad².
    pub gamma: [Jet; 2],
    /// Coupler end points [[A1, B1], [A2, B2]] in the flapping plane (spanwise, up), m, with
    /// their λ-derivatives; `None` for the harmonic mode, which has no links.
    pub couplers: Option<[[Jet2; 2]; 2]>,
}
