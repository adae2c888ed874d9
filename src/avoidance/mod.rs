//! Avoiding obstacles from the sonar alone: each vehicle keeps its own map of
//! what its forward-looking sonar saw ([`map::EvidenceMap`]) and bends the
//! heading and speed its mission or follow law asks for away from what the
//! map holds. A vehicle never reads the world's obstacle list.
//!
//! The behaviour is an objective over headings in the manner of MOOS-IvP's
//! `BHV_AvoidObstacle` (Benjamin et al., "Nested autonomy for unmanned marine
//! vehicles with MOOS-IvP", J. Field Robotics 27(6), 2010), reduced to a
//! choice: with `psi_d` the desired heading, `u_d` the desired speed and the
//! map's occupied cells `p_k`, the free distance along heading `h` is the
//! distance the vehicle can go before a cell comes within the buffer `b` of
//! its path,
//!
//! ```text
//! free(h) = min over k with s_k > 0, c_k < b of  s_k - sqrt(b^2 - c_k^2)
//! s_k = (p_k - p) . [cos h, sin h],   c_k = |(p_k - p) x [cos h, sin h]|
//! ```
//!
//! and the heading flown is the one nearest `psi_d`, of the offsets `0, +/-3,
//! +/-6, ... +/-max_bend_deg` degrees, whose free distance is at least
//! `D = b + u_d look_ahead_s` (the side turned to last is tried first, so the
//! vehicle does not hesitate between two ways round). When none is free, the
//! freest is flown. The speed is `u_d` scaled by `free(h) / D` when that is
//! below 1, never below `min_speed_mps`. The heading goes to the vehicle's own
//! sliding-mode autopilot, whose rudder limit bounds the turn: the steering is
//! what the vehicle can do. With nothing in the way the pilot's command is
//! left as it was.

pub mod map;

use serde::{Deserialize, Serialize};

use crate::angle::{deg_to_rad, ssa};
use crate::control::{Command, SlidingModeHeading};
use crate::model::Pose;
use crate::obstacle::echo::Beams;
use crate::sensor::Measurements;
use crate::tracking::TargetEstimate;

pub use map::EvidenceMap;

/// `avoid_obstacles` in a scenario: the map and the behaviour.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AvoidParams {
    /// Switch it on (the vehicle needs an `fls` sonar).
    pub enabled: bool,
    /// Buffer: the least distance the path keeps from a mapped cell, m.
    pub buffer_m: f64,
    /// The path must be free for this long at the desired speed, s.
    pub look_ahead_s: f64,
    /// Largest bend from the desired heading, degrees.
    pub max_bend_deg: f64,
    /// Slowest speed it slows to, m/s.
    pub min_speed_mps: f64,
    /// Map cell, m.
    pub cell_m: f64,
    /// Time constant of forgetting, s.
    pub forget_s: f64,
    /// Evidence of an occupied cell (hits less half the misses, net of forgetting).
    pub occupied: f64,
    /// A cell is occupied only once it has held evidence this long, s.
    pub persist_s: f64,
    /// Detections within this of the tracked target's estimate are the
    /// target's, not an obstacle's, m.
    pub target_radius_m: f64,
}

impl Default for AvoidParams {
    fn default() -> Self {
        AvoidParams {
            enabled: false,
            buffer_m: 6.0,
            look_ahead_s: 20.0,
            max_bend_deg: 120.0,
            min_speed_mps: 0.5,
            cell_m: 1.0,
            forget_s: 60.0,
            occupied: 2.0,
            persist_s: 2.5,
            target_radius_m: 3.0,
        }
    }
}

/// Heading offsets tried, degrees apart.
const STEP_DEG: f64 = 3.0;
/// Most occupied cells near enough to matter that a step weighs.
const NEAR_CAP: usize = 1024;

/// One vehicle's map and avoidance behaviour.
#[derive(Debug, Clone)]
pub struct Avoidance {
    params: AvoidParams,
    map: EvidenceMap,
    autopilot: SlidingModeHeading,
    /// The side turned to last (+1 starboard, -1 port, 0 none).
    side: f64,
    /// Occupied cells near enough to matter this step, relative to the vehicle.
    near: Vec<(f64, f64)>,
    /// Whether the last step bent the command.
    pub bending: bool,
}

impl Avoidance {
    /// The behaviour with these settings for a sonar of these beams, turning
    /// heading into rudder with `autopilot`.
    pub fn new(params: AvoidParams, beams: Beams, autopilot: SlidingModeHeading) -> Avoidance {
        Avoidance {
            params,
            map: EvidenceMap::new(
                params.cell_m,
                params.forget_s,
                (params.occupied, params.persist_s),
                beams,
            ),
            autopilot,
            side: 0.0,
            near: Vec::with_capacity(NEAR_CAP),
            bending: false,
        }
    }

    /// The vehicle's map.
    pub fn map(&self) -> &EvidenceMap {
        &self.map
    }

    /// Feeds the map with the step's sonar delivery, if there was one: the
    /// detection the estimator used and those near its target's estimate add
    /// nothing.
    pub fn sense(&mut self, own: &Pose, m: &Measurements, est: &TargetEstimate) {
        if !m.delivered || m.detections.is_empty() && self.map.is_empty() {
            return;
        }
        let target = est.state.map(|e| (e.x_m, e.y_m));
        let r2 = self.params.target_radius_m.powi(2);
        self.map.ping(m.t_s, own, &m.detections, |i, d| {
            if est.used == Some(i) {
                return true;
            }
            target.is_some_and(|(x, y)| {
                let th = own.psi_rad + d.bearing_rad;
                let (dx, dy) = (
                    own.x_m + d.range_m * th.cos() - x,
                    own.y_m + d.range_m * th.sin() - y,
                );
                dx * dx + dy * dy < r2
            })
        });
    }

    /// The free distance along heading `h`, m (see the module docs), over the
    /// cells in `near` (relative north, east).
    #[inline]
    fn free(&self, h: f64) -> f64 {
        let (s, c) = h.sin_cos();
        let b = self.params.buffer_m;
        let mut free = f64::INFINITY;
        for &(dx, dy) in &self.near {
            let along = dx * c + dy * s;
            let across = (-dx * s + dy * c).abs();
            if along > 0.0 && across < b {
                free = free.min((along - (b * b - across * across).sqrt()).max(0.0));
            }
        }
        free
    }

    /// Bends `command`, the pilot's, whose desired heading was `psi_d_rad`
    /// (NaN: none, the vehicle's heading is taken), from the map; returns the
    /// heading flown, rad.
    pub fn steer(&mut self, own: &Pose, psi_d_rad: f64, command: &mut Command) -> f64 {
        let p = self.params;
        let psi_d = if psi_d_rad.is_finite() {
            psi_d_rad
        } else {
            own.psi_rad
        };
        let need = p.buffer_m + command.speed_mps.max(p.min_speed_mps) * p.look_ahead_s;
        let reach2 = (need + p.buffer_m).powi(2);
        self.near.clear();
        for &(x, y) in self.map.occupied() {
            let (dx, dy) = (x - own.x_m, y - own.y_m);
            if dx * dx + dy * dy < reach2 && self.near.len() < NEAR_CAP {
                self.near.push((dx, dy));
            }
        }
        if self.near.is_empty() || self.free(psi_d) >= need {
            self.bending = false;
            self.side = 0.0;
            return psi_d;
        }
        let steps = (p.max_bend_deg / STEP_DEG).floor() as i32;
        let first = if self.side != 0.0 { self.side } else { 1.0 };
        let mut best = (psi_d, self.free(psi_d), 0.0);
        let mut chosen = None;
        'search: for k in 1..=steps {
            for side in [first, -first] {
                let h = psi_d + side * deg_to_rad(STEP_DEG * k as f64);
                let f = self.free(h);
                if f >= need {
                    chosen = Some((h, f, side));
                    break 'search;
                }
                if f > best.1 {
                    best = (h, f, side);
                }
            }
        }
        let (h, f, side) = chosen.unwrap_or(best);
        self.side = side;
        self.bending = true;
        if f < need {
            command.speed_mps = (command.speed_mps * f / need).max(p.min_speed_mps);
        }
        command.rudder_rad = self.autopilot.rudder(own.r_radps, ssa(h - own.psi_rad));
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::SlidingModeParams;
    use crate::model::{SteeringModel, SteeringParams};

    fn avoidance() -> Avoidance {
        let m = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        let ap = SlidingModeHeading::design(&m.a, &m.b, &SlidingModeParams::default()).unwrap();
        let beams = Beams {
            half_fov_rad: 60f64.to_radians(),
            beam_width_rad: 1f64.to_radians(),
            beams: 120,
            min_range_m: 1.0,
            max_range_m: 110.0,
            cell_m: 0.025,
        };
        Avoidance::new(
            AvoidParams {
                enabled: true,
                ..AvoidParams::default()
            },
            beams,
            ap,
        )
    }

    #[test]
    fn free_distance_is_the_hand_figure() {
        let mut a = avoidance();
        // One cell 20 m ahead, 3.6 m to starboard; buffer 6 m: a path north
        // meets its buffer at 20 - sqrt(36 - 12.96) = 15.2 m.
        a.near.push((20.0, 3.6));
        assert!((a.free(0.0) - (20.0 - (36.0f64 - 12.96).sqrt())).abs() < 1e-12);
        // Heading 30 degrees to port: across = |-20 sin(-30) + 3.6 cos(-30)| = 13.1 > 6.
        assert_eq!(a.free(deg_to_rad(-30.0)), f64::INFINITY);
        // Behind: nothing.
        assert_eq!(a.free(std::f64::consts::PI), f64::INFINITY);
    }

    #[test]
    fn a_blocked_course_bends_to_the_nearest_free_heading_within_the_rudder() {
        let mut a = avoidance();
        // A wall of cells 30 m ahead from 10 m to port to 4 m to starboard.
        let wall: Vec<_> = (-10..=4).map(|k| (30.5, k as f64 + 0.5)).collect();
        a.map.set_occupied(&wall);
        let own = Pose::default();
        let mut cmd = Command {
            rudder_rad: 0.0,
            speed_mps: 1.5,
            stern_rad: 0.0,
        };
        let h = a.steer(&own, 0.0, &mut cmd);
        // Needed: 6 + 1.5 * 20 = 36 m. To starboard, a path clears the wall's
        // end (30.5, 4.5) by 6 m when 4.5 cos h - 30.5 sin h <= -6, h >= 19.6
        // degrees: 21 is the first offset; to port it would take 30.
        assert!((h - deg_to_rad(21.0)).abs() < 1e-12, "{}", h.to_degrees());
        assert!(a.bending);
        // The rudder is the autopilot's, within its limit, turning to starboard
        // (REMUS: a negative rudder).
        assert!(cmd.rudder_rad < 0.0 && cmd.rudder_rad.abs() <= deg_to_rad(9.0) + 1e-12);
        // Nothing in the way: the command is left alone.
        let mut b = avoidance();
        let mut c2 = cmd;
        assert_eq!(b.steer(&own, 0.3, &mut c2), 0.3);
        assert_eq!(c2, cmd);
    }
}
