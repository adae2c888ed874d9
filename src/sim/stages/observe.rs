//! Stage 6, observe: the record of what each vehicle computed (its
//! [`Telemetry`], taken before the states move), and the step's events for the
//! observers: every sensor's delivery, the step itself (the start-of-step
//! states with what was computed from them), and the waypoints reached.

use crate::angle::ssa;
use crate::guidance::Progress;
use crate::model::{Model, Pose};
use crate::scene::Scene;

use super::super::Arena;
use super::super::observer::{MeasurementView, Observer, StepView, Telemetry};
use super::super::vehicle::Vehicle;

/// The record of vehicle `me`'s step: what it decided, and the truth of its
/// situation (its target's true range and bearing, whether the target was in
/// its sensor's view, where its slot was). What its actuators applied is
/// recorded by the advance.
#[inline]
pub(in crate::sim) fn record(
    own: &Pose,
    v: &Vehicle,
    scene: &Scene<'_>,
    velocities: &[(f64, f64)],
    tel: &mut Telemetry,
) {
    let w = &v.work;
    let d = &w.decision;
    tel.depth_cmd_m = d.depth_cmd_m;
    tel.waypoint = d.waypoint;
    tel.contact = d.contact;
    if let (Some(role), Some(truth)) = (&v.role, &w.truth) {
        tel.range_m = truth.contact.range_m;
        tel.bearing_rad = truth.contact.bearing_rad;
        tel.target_in_fov = truth.in_view;
        let target = &scene.poses[role.target];
        (tel.slot_x_m, tel.slot_y_m) = role.slot.of(own, target, velocities[role.target]);
    }
    let est = v.estimate();
    let used = est.used.map(|k| w.measurements.detections[k]);
    tel.range_meas_m = used.map_or(f64::NAN, |d| d.range_m);
    tel.bearing_meas_rad = used.map_or(f64::NAN, |d| d.bearing_rad);
    let est = est.estimated;
    tel.range_est_m = est.map_or(f64::NAN, |c| c.range_m);
    tel.bearing_est_rad = est.map_or(f64::NAN, |c| ssa(c.bearing_rad));
}

/// The record of what vehicle `me` commanded, in a world with physical
/// actuators: the pilot's rudder and speed before the actuators.
#[inline]
pub(in crate::sim) fn record_commands(v: &Vehicle, tel: &mut Telemetry) {
    let c = &v.work.decision.command;
    tel.rudder_cmd_rad = c.rudder_rad;
    tel.speed_cmd_mps = c.speed_mps;
}

/// The record of what vehicle `v` believes of itself at `belief`, and the
/// reports it received (in a world that keeps beliefs).
#[inline]
pub(in crate::sim) fn record_belief(belief: &Pose, v: &Vehicle, tel: &mut Telemetry) {
    tel.x_est_m = belief.x_m;
    tel.y_est_m = belief.y_m;
    tel.reports = v.work.measurements.reports.len() as u32;
}

/// Where the world's missions stand after a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(in crate::sim) enum Missions {
    /// No vehicle flies a mission.
    None,
    /// Some mission has waypoints left.
    Flying,
    /// Every mission reached its last waypoint.
    Complete,
}

impl<M: Model> Arena<M> {
    /// The step's events, in order: each vehicle's delivery and waypoint
    /// reached (arena order), then the step. `t_s` is the step's start.
    pub(in crate::sim) fn observe(&self, obs: &mut dyn Observer, t_s: f64) -> Missions {
        let step = self.clock.step;
        let mut missions = Missions::None;
        for (i, v) in self.vehicles.iter().enumerate() {
            let m = &v.work.measurements;
            if m.delivered {
                obs.on_measurement(&MeasurementView {
                    vehicle: i,
                    target: v.role.map(|r| r.target),
                    t_s,
                    step,
                    measurements: m,
                    used: v.estimate().used,
                    target_in_fov: self.telemetry[i].target_in_fov,
                });
            }
            if let Some(finished) = v.pilot.mission_finished() {
                if let Some(Progress::Reached(w) | Progress::Finished(w)) = v.work.decision.progress
                {
                    obs.on_waypoint(i, w, t_s);
                }
                missions = match (missions, finished) {
                    (Missions::Flying, _) | (_, false) => Missions::Flying,
                    _ => Missions::Complete,
                };
            }
        }
        obs.on_step(&StepView {
            step,
            t_s,
            states: &self.motion.start_states,
            poses: &self.motion.start_poses,
            telemetry: &self.telemetry,
        });
        missions
    }
}
