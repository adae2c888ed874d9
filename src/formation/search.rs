//! The search manoeuvre of a follower with no track.
//!
//! 1. **Lost** (after a track is dropped): steer for the target's last known
//!    position dead-reckoned with its last velocity (at most `extrapolate_s`
//!    ahead), weaving the aim by `weave_deg * sin(2 pi t / weave_period_s)` so the
//!    fan sweeps a wider sector, at `speed_mps`. This lasts until the follower is
//!    within `arrive_m` of that point or for `lost_s`, whichever comes first.
//! 2. **Searching** (then, or from the start with nothing known): a steady turn at
//!    `rudder_deg` toward the side of the last known bearing (starboard if none):
//!    the fan sweeps the whole horizon once a circle, and the follower stays
//!    within a turning circle of where it began.
//!
//! Steering toward a point uses the follower law's form, `delta = -k_b b + k_r r`,
//! saturated at `rudder_deg` (negative rudder turns to starboard in the REMUS model).

use serde::{Deserialize, Serialize};

use crate::angle::{deg_to_rad, ssa};
use crate::control::Command;
use crate::model::{Pose, THESIS_SPEED_MPS};
use crate::tracking::Estimate;

/// Search settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SearchParams {
    /// Speed while searching, m/s (1.543, the thesis's nominal speed).
    pub speed_mps: f64,
    /// Rudder limit and the sweep's steady rudder, degrees (9).
    pub rudder_deg: f64,
    /// Bearing gain k_b toward the aim point (5, the thesis follower's).
    pub bearing_gain: f64,
    /// Yaw-rate gain k_r (10, the thesis follower's).
    pub yaw_rate_gain: f64,
    /// Longest dead reckoning of the last known position, s (30).
    pub extrapolate_s: f64,
    /// Longest time heading for it before sweeping, s (40).
    pub lost_s: f64,
    /// Distance at which it counts as reached, m (5).
    pub arrive_m: f64,
    /// Weave amplitude about the aim, degrees (30).
    pub weave_deg: f64,
    /// Weave period, s (20).
    pub weave_period_s: f64,
}

impl Default for SearchParams {
    fn default() -> Self {
        SearchParams {
            speed_mps: THESIS_SPEED_MPS,
            rudder_deg: 9.0,
            bearing_gain: 5.0,
            yaw_rate_gain: 10.0,
            extrapolate_s: 30.0,
            lost_s: 40.0,
            arrive_m: 5.0,
            weave_deg: 30.0,
            weave_period_s: 20.0,
        }
    }
}

/// Which leg of the search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Phase {
    /// Heading for the last known position since this time.
    Lost {
        /// When the track was lost, s.
        since_s: f64,
    },
    /// Turning circles (+1 starboard, -1 port).
    Sweep {
        /// Turn direction.
        turn: f64,
    },
}

/// The search state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Search {
    p: SearchParams,
    rudder_limit_rad: f64,
    /// The current leg.
    pub phase: Phase,
}

impl Search {
    /// A follower that starts knowing nothing: sweeping to starboard.
    pub fn new(p: &SearchParams) -> Search {
        Search {
            p: *p,
            rudder_limit_rad: deg_to_rad(p.rudder_deg),
            phase: Phase::Sweep { turn: 1.0 },
        }
    }

    /// The track was lost at `t_s`: head for its last known position.
    pub fn start_lost(&mut self, t_s: f64) {
        self.phase = Phase::Lost { since_s: t_s };
    }

    /// The command for this step, from the last known estimate if any.
    pub fn command(&mut self, t_s: f64, own: &Pose, last: Option<&Estimate>) -> Command {
        if let (Phase::Lost { since_s }, Some(e)) = (self.phase, last) {
            let (ax, ay) = e.extrapolated(t_s, self.p.extrapolate_s);
            let (dx, dy) = (ax - own.x_m, ay - own.y_m);
            let rel = ssa(dy.atan2(dx) - own.psi_rad);
            if (dx * dx + dy * dy).sqrt() < self.p.arrive_m || t_s - since_s > self.p.lost_s {
                self.phase = Phase::Sweep {
                    turn: if rel < 0.0 { -1.0 } else { 1.0 },
                };
            } else {
                let weave = deg_to_rad(self.p.weave_deg)
                    * (std::f64::consts::TAU * (t_s - since_s) / self.p.weave_period_s).sin();
                let b = ssa(rel + weave);
                let d = -self.p.bearing_gain * b + self.p.yaw_rate_gain * own.r_radps;
                return Command {
                    rudder_rad: d.clamp(-self.rudder_limit_rad, self.rudder_limit_rad),
                    speed_mps: self.p.speed_mps,
                    stern_rad: 0.0,
                };
            }
        }
        let turn = match self.phase {
            Phase::Sweep { turn } => turn,
            Phase::Lost { .. } => 1.0,
        };
        Command {
            rudder_rad: -turn * self.rudder_limit_rad,
            speed_mps: self.p.speed_mps,
            stern_rad: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lost_heads_for_the_point_then_sweeps() {
        let mut s = Search::new(&SearchParams {
            weave_deg: 0.0,
            ..SearchParams::default()
        });
        let own = Pose::default();
        // Nothing known: starboard turn (negative rudder), full limit.
        assert_eq!(s.command(0.0, &own, None).rudder_rad, -deg_to_rad(9.0));
        // Last seen 50 m to port (west), at rest: turn to port (positive rudder).
        let e = Estimate {
            t_s: 0.0,
            x_m: 0.0,
            y_m: -50.0,
            vx_mps: 0.0,
            vy_mps: 0.0,
        };
        s.start_lost(0.0);
        assert_eq!(s.command(1.0, &own, Some(&e)).rudder_rad, deg_to_rad(9.0));
        assert!(matches!(s.phase, Phase::Lost { .. }));
        // After lost_s it sweeps, to port, the side it last saw the target.
        assert_eq!(s.command(41.0, &own, Some(&e)).rudder_rad, deg_to_rad(9.0));
        assert_eq!(s.phase, Phase::Sweep { turn: -1.0 });
    }
}
