//! Holding a slot fixed in the target's frame: leader-follower l-psi control
//! (Desai, Ostrowski & Kumar, "Modeling and control of formations of nonholonomic
//! mobile robots", IEEE T-RA 17(6), 2001) as a velocity field, in the manner of
//! MOOS-IvP's BHV_Trail with a relative trail angle.
//!
//! The slot lies at range `l` and angle `alpha` clockwise from the target's
//! course `chi_t` (180 degrees = dead astern):
//!
//! ```text
//! p_slot = p_t + l [cos(chi_t + alpha), sin(chi_t + alpha)]
//! ```
//!
//! With e = p_slot - p the slot error, v_t the target's velocity over ground and
//! xi the integral of e (clamped, anti-windup), the follower asks for the water
//! velocity
//!
//! ```text
//! v_cmd = v_t + k_p e + k_i xi  (+ v_avoid)
//! ```
//!
//! and steers to its direction, at its magnitude clipped to the speed limits.
//! Derivation: the follower's ground velocity is v_w + c (water velocity plus
//! current), the slot moves at about v_t, so e' = v_t - v_w - c = -k_p e - k_i xi - c;
//! with xi' = e this is a stable second-order system for k_p, k_i > 0 whose only
//! equilibrium is e = 0, xi = -c / k_i: the integral learns the current, so the
//! slot is held through turns and currents without measuring the water. The
//! heading is turned into rudder by the vehicle's own sliding-mode autopilot.
//!
//! The target's course is its velocity direction over ground, which a follower
//! can estimate from its sonar track; an FLS cannot see a heading.
//!
//! Keeping the target in view (`keep_in_view_deg` = `beta`, optional): a
//! follower that sees only through a forward-looking sonar of half-width
//! `phi` must keep its target inside the fan. The commanded heading `psi_c` is
//! clamped to within `beta < phi` of the line of sight `lambda(0)` to the
//! target and, with `keep_in_view_ahead_s` = `tau`, also of the line of sight
//! `tau` ahead, both vehicles going on at their present velocities:
//!
//! ```text
//! lambda(tau) = atan2(d + (v_t - u [cos psi, sin psi]) tau),   d = p_t - p,  u = |v_cmd| clipped
//! psi_c <- clamp(psi_c, lambda(0) +/- beta),  then  clamp(psi_c, lambda(tau) +/- beta)
//! ```
//!
//! A target close abeam sweeps across the bow faster than the vehicle turns:
//! a vehicle on the inside of a wedge's turn whose slot swings behind it (the
//! slot of the second follower on an arm is 14 m inside the turn, beyond the
//! leader's turning radius) asks for a heading away from its target, which at
//! 5 m range leaves the 120 degree fan in 2 s, before the clamp on the present
//! line of sight can turn the vehicle back. Looking `tau` ahead turns it toward
//! where the target is going in time. `tau` should be about the time the
//! vehicle takes to turn through the angle the line of sight sweeps meanwhile
//! (a REMUS turns at about 0.14 rad/s, 40 degrees in 5 s): the `wedge-5-ideal`
//! preset uses 5 s, which keeps every target in the fan; 3 s is not always
//! enough there (docs/fleets.md). `wedge-5`, whose followers' commanded
//! heading goes through a reference model to fin servos, uses 3 s
//! (docs/actuators.md).
//!
//! Smoothing the heading (`heading_reference_s` = `T`, optional): with a
//! sonar, `v_t` and the slot (which turns with the target's estimated course)
//! carry the track's noise, which jumps at each ping; the heading autopilot,
//! whose boundary layer saturates the rudder for heading errors of about two
//! degrees, turns that into full-scale rudder, and through a fin servo's rate
//! limit into a limit cycle. The commanded heading (after the keep-in-view
//! limits) then passes a critically damped second-order reference model of
//! time constant `T` ([`AngleReference`]), whose rate is the autopilot's
//! commanded yaw rate: the heading turns as the model does, and noise faster
//! than `T` is rolled off as `1 / (T s)^2` before it reaches the rudder. The
//! model restarts from the raw heading whenever the law comes back from
//! having no estimate or being lost.
//!
//! `v_avoid` (optional) is a repulsive potential-field term (Khatib, "Real-time
//! obstacle avoidance for manipulators and mobile robots", IJRR 5(1), 1986): for
//! each neighbour at distance d < d0, `k_rep (1/d - 1/d0) / d^2` along the line
//! away from it, limited in magnitude.

use serde::{Deserialize, Serialize};

use super::SlotGeometry;
use crate::angle::{deg_to_rad, ssa};
use crate::control::{AngleReference, Command, SlidingModeHeading};
use crate::model::Pose;
use crate::scene::Scene;
use crate::spatial::VehicleId;
use crate::tracking::Estimate;

/// How a follower's slot is stated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SlotFrame {
    /// The thesis's: range and bearing of the target relative to the follower's
    /// own heading (Eqs. 45, 49).
    #[default]
    Follower,
    /// Range and angle off the target's course: a slot fixed in the target's frame.
    Target,
}

/// Gains of the target-frame slot law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SlotLawParams {
    /// Proportional gain k_p on the slot error, 1/s.
    pub kp_per_s: f64,
    /// Integral gain k_i, 1/s^2.
    pub ki_per_s2: f64,
    /// Limit of the integral term's contribution |k_i xi|, m/s.
    pub integral_limit_mps: f64,
    /// The integral only runs while the slot error is below this, m
    /// (conditional integration: a turn's transient does not wind it up).
    pub integrate_within_m: f64,
    /// Keep the target in view: the commanded heading stays within this angle
    /// of the line of sight to the target, degrees (0 = no limit). With a
    /// 120 degree sonar, 50 keeps the target 10 degrees inside the fan's edge.
    pub keep_in_view_deg: f64,
    /// Look-ahead of the keep-in-view limit, s (0 = the line of sight now): the
    /// heading is also kept within `keep_in_view_deg` of the line of sight this
    /// far ahead, both vehicles moving on at their present velocities, so a
    /// target that is about to sweep across the bow is turned toward in time.
    pub keep_in_view_ahead_s: f64,
    /// Time constant of the second-order reference model the commanded
    /// heading passes through, s (0 = none).
    #[serde(skip_serializing_if = "is_zero")]
    pub heading_reference_s: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

impl Default for SlotLawParams {
    fn default() -> Self {
        // k_p^2 / k_i = 9: an overdamped pair of error poles (-0.02, -0.13 1/s).
        SlotLawParams {
            kp_per_s: 0.15,
            ki_per_s2: 0.0025,
            integral_limit_mps: 0.5,
            integrate_within_m: 2.0,
            keep_in_view_deg: 0.0,
            keep_in_view_ahead_s: 0.0,
            heading_reference_s: 0.0,
        }
    }
}

/// The optional collision-avoidance term.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AvoidanceParams {
    /// Switch it on.
    pub enabled: bool,
    /// Influence distance d0, m.
    pub radius_m: f64,
    /// Gain k_rep, m^2/s.
    pub gain: f64,
    /// Largest avoidance velocity, m/s.
    pub max_mps: f64,
}

impl Default for AvoidanceParams {
    fn default() -> Self {
        AvoidanceParams {
            enabled: false,
            radius_m: 6.0,
            gain: 8.0,
            max_mps: 1.5,
        }
    }
}

/// The built target-frame slot law.
#[derive(Debug, Clone, PartialEq)]
pub struct SlotFollower {
    slot: SlotGeometry,
    gains: SlotLawParams,
    avoidance: AvoidanceParams,
    min_speed_mps: f64,
    max_speed_mps: f64,
    xi: (f64, f64),
    avoid: (f64, f64),
    last_heading_rad: Option<f64>,
    /// The neighbours found this step (index, distance), put in arena order.
    near: Vec<(u32, f64)>,
    /// The heading's reference model, with the step it was made for, s.
    reference: Option<(f64, AngleReference)>,
}

/// Neighbours an avoidance query keeps to sort; a crowd larger than this is
/// taken in arena order one query at a time.
const KEEP_NEAR: usize = 32;

impl SlotFollower {
    /// A law holding range `range_m` at `angle_deg` clockwise from the target's course.
    pub fn new(
        range_m: f64,
        angle_deg: f64,
        gains: SlotLawParams,
        avoidance: AvoidanceParams,
        speed_limits_mps: (f64, f64),
    ) -> Self {
        SlotFollower {
            slot: SlotGeometry::TargetFrame {
                range_m,
                angle_rad: deg_to_rad(angle_deg),
            },
            gains,
            avoidance,
            min_speed_mps: speed_limits_mps.0,
            max_speed_mps: speed_limits_mps.1,
            xi: (0.0, 0.0),
            avoid: (0.0, 0.0),
            last_heading_rad: None,
            near: Vec::with_capacity(KEEP_NEAR),
            reference: None,
        }
    }

    /// Whether the avoidance term is on.
    pub fn avoids(&self) -> bool {
        self.avoidance.enabled
    }

    /// Influence radius of the avoidance term, m.
    pub fn avoidance_radius_m(&self) -> f64 {
        self.avoidance.radius_m
    }

    /// The heading the last command steered for, rad.
    pub fn last_heading_rad(&self) -> Option<f64> {
        self.last_heading_rad
    }

    /// Where the slot is ([`SlotGeometry::TargetFrame`]).
    pub fn slot_geometry(&self) -> SlotGeometry {
        self.slot
    }

    /// The slot's world position for a target estimate (course from its velocity;
    /// `fallback_course_rad` when the target is not moving).
    #[inline]
    pub fn slot(&self, t: &Estimate, fallback_course_rad: f64) -> (f64, f64) {
        self.slot.position(
            (1.0, 0.0),
            (t.x_m, t.y_m),
            (t.vx_mps, t.vy_mps),
            fallback_course_rad,
        )
    }

    /// Feeds the avoidance term with the neighbours of vehicle `me` in the
    /// scene, in arena order (as a scan of a small world finds them), so that
    /// the sum does not depend on how the grid bins the fleet. Nothing when
    /// avoidance is off.
    pub fn feel_neighbours(&mut self, me: VehicleId, scene: &Scene<'_>) {
        if !self.avoids() {
            return;
        }
        self.begin_avoidance();
        let own = &scene.poses[me];
        let r = self.avoidance_radius_m();
        let mut near = std::mem::take(&mut self.near);
        near.clear();
        let mut crowd = 0;
        scene.near(own.x_m, own.y_m, r, |j, d| {
            if j != me {
                if near.len() < KEEP_NEAR {
                    near.push((j as u32, d));
                }
                crowd += 1;
            }
        });
        if crowd <= KEEP_NEAR {
            near.sort_unstable_by_key(|p| p.0);
            for &(j, d) in &near {
                let o = &scene.poses[j as usize];
                self.add_neighbour(o.x_m - own.x_m, o.y_m - own.y_m, d);
            }
        } else {
            self.feel_crowd(me, scene);
        }
        self.near = near;
    }

    /// [`feel_neighbours`](Self::feel_neighbours) with more neighbours than it
    /// keeps: takes them in arena order one query at a time.
    #[cold]
    #[inline(never)]
    fn feel_crowd(&mut self, me: VehicleId, scene: &Scene<'_>) {
        let own = &scene.poses[me];
        let r = self.avoidance_radius_m();
        let mut last = None;
        loop {
            let mut next: Option<(usize, f64)> = None;
            scene.near(own.x_m, own.y_m, r, |j, d| {
                if j != me && last.is_none_or(|l| j > l) && next.is_none_or(|(k, _)| j < k) {
                    next = Some((j, d));
                }
            });
            let Some((j, d)) = next else { break };
            let o = &scene.poses[j];
            self.add_neighbour(o.x_m - own.x_m, o.y_m - own.y_m, d);
            last = Some(j);
        }
    }

    /// Clears the avoidance accumulator (call before [`add_neighbour`](Self::add_neighbour)s).
    #[inline]
    pub fn begin_avoidance(&mut self) {
        self.avoid = (0.0, 0.0);
    }

    /// Adds the repulsion of a neighbour at (dx, dy) = neighbour - own, distance `d_m`.
    #[inline]
    pub fn add_neighbour(&mut self, dx_m: f64, dy_m: f64, d_m: f64) {
        let d0 = self.avoidance.radius_m;
        if !self.avoidance.enabled || d_m >= d0 || d_m <= 1e-6 {
            return;
        }
        let m = self.avoidance.gain * (1.0 / d_m - 1.0 / d0) / (d_m * d_m);
        self.avoid.0 -= m * dx_m / d_m;
        self.avoid.1 -= m * dy_m / d_m;
    }

    /// The command for this step, with `estimate` of the target (None: never
    /// seen) and whether it is `lost` (not seen for a while).
    ///
    /// Never seen: keep the heading at the minimum speed. Lost: search, heading
    /// for the target's last predicted position at full speed until it is seen
    /// again; the integral is frozen meanwhile.
    pub fn command(
        &mut self,
        own: &Pose,
        estimate: Option<&Estimate>,
        lost: bool,
        autopilot: &SlidingModeHeading,
        dt: f64,
    ) -> (Command, Option<(f64, f64)>) {
        let Some(t) = estimate else {
            self.reset_reference();
            let psi_err = self.last_heading_rad.map_or(0.0, |h| ssa(h - own.psi_rad));
            let rudder = autopilot.rudder(own.r_radps, psi_err);
            return (
                Command {
                    rudder_rad: rudder,
                    speed_mps: self.min_speed_mps,
                    stern_rad: 0.0,
                },
                None,
            );
        };
        if lost {
            self.reset_reference();
            let heading = (t.y_m - own.y_m).atan2(t.x_m - own.x_m);
            self.last_heading_rad = Some(heading);
            let rudder = autopilot.rudder(own.r_radps, ssa(heading - own.psi_rad));
            return (
                Command {
                    rudder_rad: rudder,
                    speed_mps: self.max_speed_mps,
                    stern_rad: 0.0,
                },
                None,
            );
        }
        let g = self.gains;
        let slot = self.slot(t, own.psi_rad);
        let e = (slot.0 - own.x_m, slot.1 - own.y_m);
        if g.ki_per_s2 > 0.0 && e.0 * e.0 + e.1 * e.1 < g.integrate_within_m * g.integrate_within_m
        {
            let lim = g.integral_limit_mps / g.ki_per_s2;
            self.xi.0 = (self.xi.0 + e.0 * dt).clamp(-lim, lim);
            self.xi.1 = (self.xi.1 + e.1 * dt).clamp(-lim, lim);
        }
        let (mut ax, mut ay) = self.avoid;
        let am = (ax * ax + ay * ay).sqrt();
        if am > self.avoidance.max_mps {
            ax *= self.avoidance.max_mps / am;
            ay *= self.avoidance.max_mps / am;
        }
        let vx = t.vx_mps + g.kp_per_s * e.0 + g.ki_per_s2 * self.xi.0 + ax;
        let vy = t.vy_mps + g.kp_per_s * e.1 + g.ki_per_s2 * self.xi.1 + ay;
        let speed = (vx * vx + vy * vy).sqrt();
        let mut heading = if speed > 1e-6 {
            vy.atan2(vx)
        } else {
            self.last_heading_rad.unwrap_or(own.psi_rad)
        };
        if g.keep_in_view_deg > 0.0 {
            let limit = deg_to_rad(g.keep_in_view_deg);
            let (dx, dy) = (t.x_m - own.x_m, t.y_m - own.y_m);
            let los = dy.atan2(dx);
            heading = clamp_about(heading, los, limit);
            if g.keep_in_view_ahead_s > 0.0 {
                // The line of sight `ahead` from now, own velocity the speed asked
                // for along the present heading.
                let tau = g.keep_in_view_ahead_s;
                let u = speed.clamp(self.min_speed_mps, self.max_speed_mps);
                let (s, c) = own.psi_rad.sin_cos();
                let ax = dx + (t.vx_mps - u * c) * tau;
                let ay = dy + (t.vy_mps - u * s) * tau;
                let ahead = ay.atan2(ax);
                heading = clamp_about(heading, ahead, limit);
            }
        }
        let speed = speed.clamp(self.min_speed_mps, self.max_speed_mps);
        let rudder = if g.heading_reference_s > 0.0 {
            let (h, rate) = self.reference(g.heading_reference_s, dt).step(heading);
            self.last_heading_rad = Some(h);
            autopilot.rudder_tracking(own.r_radps, rate, ssa(h - own.psi_rad))
        } else {
            self.last_heading_rad = Some(heading);
            autopilot.rudder(own.r_radps, ssa(heading - own.psi_rad))
        };
        (
            Command {
                rudder_rad: rudder,
                speed_mps: speed,
                stern_rad: 0.0,
            },
            Some(slot),
        )
    }
}

impl SlotFollower {
    /// The heading's reference model of time constant `t_s`, for steps of `dt`.
    #[inline]
    fn reference(&mut self, t_s: f64, dt: f64) -> &mut AngleReference {
        if self.reference.is_none_or(|(h, _)| h != dt) {
            self.reference = Some((dt, AngleReference::new(t_s, dt)));
        }
        &mut self.reference.as_mut().expect("made above").1
    }

    /// Restarts the heading's reference model at the next command.
    #[inline]
    fn reset_reference(&mut self) {
        if let Some((_, r)) = &mut self.reference {
            r.reset();
        }
    }
}

/// `heading` moved to within `limit` of `centre` (angles in rad).
#[inline]
fn clamp_about(heading: f64, centre: f64, limit: f64) -> f64 {
    let off = ssa(heading - centre);
    if off.abs() > limit {
        centre + limit * off.signum()
    } else {
        heading
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slot_geometry_astern_and_on_the_quarters() {
        let law = SlotFollower::new(
            10.0,
            180.0,
            SlotLawParams::default(),
            AvoidanceParams::default(),
            (0.5, 2.0),
        );
        // Target heading east at 1.5 m/s: astern is 10 m west.
        let t = Estimate {
            vy_mps: 1.5,
            ..Estimate::default()
        };
        let (x, y) = law.slot(&t, 0.0);
        assert!(x.abs() < 1e-12 && (y + 10.0).abs() < 1e-12);
        // 135 degrees clockwise from an east course is south-west: the starboard quarter.
        let q = SlotFollower::new(
            10.0,
            135.0,
            SlotLawParams::default(),
            AvoidanceParams::default(),
            (0.5, 2.0),
        );
        let (x, y) = q.slot(&t, 0.0);
        let h = 10.0 / 2f64.sqrt();
        assert!((x + h).abs() < 1e-12 && (y + h).abs() < 1e-12);
    }

    #[test]
    fn avoidance_pushes_away_and_vanishes_at_the_radius() {
        let mut law = SlotFollower::new(
            10.0,
            180.0,
            SlotLawParams::default(),
            AvoidanceParams {
                enabled: true,
                ..Default::default()
            },
            (0.5, 2.0),
        );
        law.begin_avoidance();
        law.add_neighbour(2.0, 0.0, 2.0);
        assert!(law.avoid.0 < 0.0 && law.avoid.1 == 0.0);
        law.begin_avoidance();
        law.add_neighbour(6.0, 0.0, 6.0);
        assert_eq!(law.avoid, (0.0, 0.0));
    }
}
