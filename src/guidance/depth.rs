//! What depth a vehicle holds, and the stern planes that hold it: a mission's
//! depth per leg, a follower's offset from its target's depth or an absolute
//! depth, turned into a stern-plane angle by the sliding-mode depth autopilot
//! ([`SlidingModeDepth`]).

use crate::control::SlidingModeDepth;
use crate::model::Pose;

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
    /// The commanded depth, m, with `leg` the active waypoint (0-based, a
    /// mission's) and `target` the followed vehicle's pose (a follower's: its
    /// depth as a geometric sensor reports it).
    #[inline]
    pub fn depth_cmd_m(&self, leg: usize, target: Option<&Pose>) -> f64 {
        match &self.target {
            DepthTarget::Legs(d) => d[leg.min(d.len() - 1)],
            DepthTarget::Absolute(z) => *z,
            DepthTarget::BelowTarget(dz) => target.map_or(0.0, |t| t.z_m) + dz,
        }
    }

    /// The stern plane at `own` for the commanded depth `z_cmd_m`, rad.
    #[inline]
    pub fn stern_rad(&self, own: &Pose, z_cmd_m: f64) -> f64 {
        self.autopilot
            .stern(own.w_mps, own.q_radps, own.theta_rad, own.z_m, z_cmd_m)
    }
}
