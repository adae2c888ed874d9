//! What depth a vehicle holds, and the stern planes that hold it: a mission's
//! depth per leg, a follower's offset from its target's depth or an absolute
//! depth, or an altitude over the seabed, turned into a stern-plane angle by the sliding-mode depth autopilot
//! ([`SlidingModeDepth`]).

use crate::control::SlidingModeDepth;
use crate::model::Pose;
use crate::ocean::Seabed;

/// The depth a vehicle is commanded to.
#[derive(Debug, Clone, PartialEq)]
pub enum DepthTarget {
    /// A mission's depth for each leg, m: while waypoint `k` (0-based) is
    /// active the vehicle holds `legs_m[k]`; after the last, the last.
    Legs(Vec<f64>),
    /// A fixed depth, m.
    Absolute(f64),
    /// This much deeper than the followed vehicle, m (negative: above it).
    BelowTarget(f64),
    /// This high over the seabed under the vehicle, m: the commanded depth is
    /// `d(x, y) - altitude`.
    Altitude {
        /// Altitude, m.
        altitude_m: f64,
        /// The seabed.
        seabed: Seabed,
    },
}

/// A vehicle's depth pilot.
#[derive(Debug, Clone, PartialEq)]
pub struct DepthPilot {
    /// The depth commanded.
    pub target: DepthTarget,
    /// The autopilot.
    pub autopilot: SlidingModeDepth,
}

impl DepthPilot {
    /// The commanded depth, m, at `own`, with `leg` the active waypoint
    /// (0-based, a mission's) and `target_z_m` the followed vehicle's depth
    /// as the follower last estimated it (a depth relative to the target
    /// with none yet holds the follower's own depth).
    #[inline]
    pub fn depth_cmd_m(&self, leg: usize, own: &Pose, target_z_m: Option<f64>) -> f64 {
        match &self.target {
            DepthTarget::Altitude { altitude_m, seabed } => {
                seabed.depth_at(own.x_m, own.y_m) - altitude_m
            }
            DepthTarget::Legs(d) => d[leg.min(d.len() - 1)],
            DepthTarget::Absolute(z) => *z,
            DepthTarget::BelowTarget(dz) => target_z_m.map_or(own.z_m, |z| z + dz),
        }
    }

    /// The stern plane at `own` for the commanded depth `z_cmd_m`, rad.
    #[inline]
    pub fn stern_rad(&self, own: &Pose, z_cmd_m: f64) -> f64 {
        self.autopilot
            .stern(own.w_mps, own.q_radps, own.theta_rad, own.z_m, z_cmd_m)
    }
}
