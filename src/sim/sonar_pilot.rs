//! A follower that sees only through its FLS: ping, track, steer from the
//! estimate, search when it has none.
//!
//! Each step, from the start-of-step states:
//! 1. the track's prediction moves to the step time (a track coasted past
//!    `coast_s` is dropped and the search's "lost" leg starts);
//! 2. if a ping is due, every other vehicle within the sonar's reach is offered
//!    to the sonar, which returns unlabeled detections; the tracker associates
//!    one (or none);
//! 3. with a confirmed track (tracking or coasting) the follower law steers from
//!    the estimate (the thesis's law from its range and bearing, the target-frame
//!    slot law from its position and velocity); otherwise the search steers.
//!
//! The ping's detections stay in the sonar's buffers and the world shows them to
//! the observers after every vehicle's command is computed, so commands can be
//! computed on all cores.

use crate::angle::ssa;
use crate::formation::{SpeedHeading, TargetEstimate};
use crate::model::Command;
use crate::sonar::{Contact, Fls};
use crate::tracking::search::Phase;
use crate::tracking::tracker::TrackStatus;
use crate::tracking::{ContactState, Search, Tracker};

use super::observer::Telemetry;
use super::world::{FollowLaw, Snapshot, VehicleId};

/// What the last ping gave, for the observers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PingOutcome {
    /// The detection the tracker used for its target.
    pub associated: Option<usize>,
    /// Whether the target was inside the fan (true geometry).
    pub target_in_fov: bool,
}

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
    pub law: FollowLaw,
    /// Set in a step that pinged; taken by the world to show the observers.
    pub pinged: Option<PingOutcome>,
}

impl SonarFollower {
    /// How far a ping can see, m: the world's neighbour grid is at least this wide.
    pub fn reach_m(&self) -> f64 {
        let avoid = match &self.law {
            FollowLaw::Slot { law, .. } if law.avoids() => law.avoidance_radius_m(),
            _ => 0.0,
        };
        self.sonar.fan.max_range_m.max(avoid)
    }

    /// Asks for the follower's memory (itself, its tracks, its last ping)
    /// before its step reads it.
    #[inline(always)]
    pub(super) fn prefetch(&self) {
        let me = self as *const SonarFollower as *const u8;
        crate::cache::prefetch_bytes(me, std::mem::size_of::<SonarFollower>(), 32);
        self.tracker.prefetch();
        crate::cache::prefetch_slice(&self.sonar.ping.detections, 8);
        crate::cache::prefetch_slice(&self.sonar.ping.origins, 2);
    }

    /// One step of vehicle `me` (see the module docs); `ping` says whether the
    /// sonar pings now.
    pub(super) fn step(
        &mut self,
        me: usize,
        ping: bool,
        snap: &Snapshot<'_>,
    ) -> (Command, Telemetry) {
        let (t_s, states, trig) = (snap.t_s, snap.states, snap.trig[me]);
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
            snap.ping(me, &mut self.sonar);
            let (sr, sb) = self.sonar.measurement_sigmas();
            let dets = &self.sonar.ping.detections;
            let used = self.tracker.on_ping(t_s, &own, dets, sr, sb);
            if let Some(k) = used {
                meas = (dets[k].range_m, dets[k].bearing_rad);
            }
            self.pinged = Some(PingOutcome {
                associated: used,
                target_in_fov: in_fov,
            });
        }
        let est = self.tracker.estimate();
        let rel = est.map(|e| e.contact(&own));
        let status = self.tracker.status();
        let (cmd, contact) = match (status, &est) {
            (TrackStatus::Tracking | TrackStatus::Coasting, Some(e)) => {
                let cmd = match &mut self.law {
                    FollowLaw::RangeBearing(law) => {
                        // The target's heading for the speed law: its estimated
                        // course (if the law asks for it and the track moves),
                        // else own heading.
                        let v = e.vx_mps.hypot(e.vy_mps);
                        let target_trig = if law.speed_heading() == SpeedHeading::Track && v > 0.2 {
                            (e.vx_mps / v, e.vy_mps / v)
                        } else {
                            trig
                        };
                        law.command(&own, trig, target_trig, rel.as_ref())
                    }
                    FollowLaw::Slot { law, autopilot, .. } => {
                        snap.avoid(law, me);
                        let t = TargetEstimate {
                            x_m: e.x_m,
                            y_m: e.y_m,
                            vx_mps: e.vx_mps,
                            vy_mps: e.vy_mps,
                        };
                        law.command(&own, Some(&t), false, autopilot, snap.dt_s).0
                    }
                };
                let state = if status == TrackStatus::Tracking {
                    ContactState::Tracking
                } else {
                    ContactState::Coasting
                };
                (cmd, state)
            }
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
        let slot = snap.slot_truth(&self.law, me, self.target);
        let tel = Telemetry {
            rudder_rad: cmd.rudder_rad,
            speed_mps: cmd.speed_mps,
            waypoint: 0,
            range_m: truth.range_m,
            bearing_rad: truth.bearing_rad,
            contact,
            range_meas_m: meas.0,
            bearing_meas_rad: meas.1,
            range_est_m: rel.map_or(f64::NAN, |c| c.range_m),
            bearing_est_rad: rel.map_or(f64::NAN, |c| ssa(c.bearing_rad)),
            target_in_fov: in_fov,
            slot_x_m: slot.0,
            slot_y_m: slot.1,
        };
        (cmd, tel)
    }
}
