//! A follower that sees only through its FLS: ping, track, steer from the
//! estimate, search when it has none.
//!
//! Each step, from the start-of-step states:
//! 1. the track's prediction moves to the step time (a track coasted past
//!    `coast_s` is dropped and the search's "lost" leg starts);
//! 2. if a ping is due, every other vehicle near enough is offered to the sonar,
//!    which returns unlabeled detections; the tracker associates one (or none);
//! 3. with a confirmed track (tracking or coasting) the follower law steers from
//!    the estimate's range and bearing; otherwise the search manoeuvre steers.

use crate::angle::ssa;
use crate::formation::{RangeBearingFollower, SpeedHeading};
use crate::model::{Command, VehicleState};
use crate::sonar::{Contact, Fls};
use crate::tracking::search::Phase;
use crate::tracking::tracker::TrackStatus;
use crate::tracking::{ContactState, Search, Tracker};

use super::grid::Grid;
use super::observer::{Observer, PingView, Telemetry};
use super::world::VehicleId;

/// Up to this many vehicles, a ping tests them all rather than the grid.
pub const SMALL_WORLD: usize = 16;

/// The parts of an FLS follower.
#[derive(Debug, Clone)]
pub struct SonarFollower {
    /// The vehicle followed (for the truth columns and statistics only).
    pub target: VehicleId,
    /// The sensor.
    pub sonar: Fls,
    /// The track.
    pub tracker: Tracker,
    /// The search manoeuvre.
    pub search: Search,
    /// The follower law, fed by the estimate.
    pub law: RangeBearingFollower,
}

impl SonarFollower {
    /// One step of vehicle `me` (see the module docs); `ping` says whether the
    /// sonar pings now and `grid` holds this step's positions when it does.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        me: usize,
        t_s: f64,
        ping: bool,
        states: &[VehicleState],
        trig: (f64, f64),
        grid: &Grid,
        obs: &mut dyn Observer,
    ) -> (Command, Telemetry) {
        let own = states[me];
        let truth = Contact::between(&own, &states[self.target]);
        let fan = &self.sonar.fan;
        let in_fov = truth.range_m >= fan.min_range_m
            && truth.range_m <= fan.max_range_m
            && truth.dx_m * trig.0 + truth.dy_m * trig.1 >= fan.cos_half_fov * truth.range_m;
        if self.tracker.predict(t_s) {
            self.search.start_lost(t_s);
        }
        let mut meas = (f64::NAN, f64::NAN);
        if ping {
            self.sonar.begin();
            let sonar = &mut self.sonar;
            let offer = |j: usize| {
                if j != me {
                    let s = &states[j];
                    sonar.offer(j, s.x_m - own.x_m, s.y_m - own.y_m, trig);
                }
            };
            // A few vehicles are cheaper to test directly than through the grid;
            // the sonar sorts what it is offered, so the result is the same.
            if states.len() <= SMALL_WORLD {
                (0..states.len()).for_each(offer);
            } else {
                grid.for_each_near(own.x_m, own.y_m, offer);
            }
            self.sonar.fire();
            let (sr, sb) = self.sonar.measurement_sigmas();
            let dets = &self.sonar.ping.detections;
            let used = self.tracker.on_ping(t_s, &own, dets, sr, sb);
            if let Some(k) = used {
                meas = (dets[k].range_m, dets[k].bearing_rad);
            }
            obs.on_ping(&PingView {
                vehicle: me,
                target: self.target,
                t_s,
                detections: dets,
                origins: &self.sonar.ping.origins,
                associated: used,
                target_in_fov: in_fov,
            });
        }
        let estimate = self.tracker.estimate();
        let est = estimate.map(|e| e.contact(&own));
        // The target's heading for the speed law: its estimated course (if the
        // law asks for it and the track moves), else own heading.
        let target_trig = match (self.law.speed_heading(), &estimate) {
            (SpeedHeading::Track, Some(e)) => {
                let v = e.vx_mps.hypot(e.vy_mps);
                if v > 0.2 {
                    (e.vx_mps / v, e.vy_mps / v)
                } else {
                    trig
                }
            }
            _ => trig,
        };
        let status = self.tracker.status();
        let (cmd, contact) = match (status, &est) {
            (TrackStatus::Tracking | TrackStatus::Coasting, Some(c)) => (
                self.law.command(&own, trig, target_trig, Some(c)),
                if status == TrackStatus::Tracking {
                    ContactState::Tracking
                } else {
                    ContactState::Coasting
                },
            ),
            _ => {
                let cmd = self.search.command(t_s, &own, self.tracker.last_known());
                let state = match (status, self.search.phase) {
                    (TrackStatus::Tentative, _) => ContactState::Tentative,
                    (_, Phase::Lost { .. }) => ContactState::Lost,
                    (_, Phase::Sweep { .. }) => ContactState::Searching,
                };
                (cmd, state)
            }
        };
        let tel = Telemetry {
            rudder_rad: cmd.rudder_rad,
            speed_mps: cmd.speed_mps,
            waypoint: 0,
            range_m: truth.range_m,
            bearing_rad: truth.bearing_rad,
            contact,
            range_meas_m: meas.0,
            bearing_meas_rad: meas.1,
            range_est_m: est.map_or(f64::NAN, |c| c.range_m),
            bearing_est_rad: est.map_or(f64::NAN, |c| ssa(c.bearing_rad)),
            target_in_fov: in_fov,
        };
        (cmd, tel)
    }
}
