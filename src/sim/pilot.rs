//! What commands a vehicle: a waypoint mission, a follow law fed by the
//! vehicle's estimate of its target, or a caller outside the world.

use crate::control::{Command, SlidingModeHeading};
use crate::formation::{Phase, RangeBearingFollower, Search, SlotFollower, SpeedHeading};
use crate::guidance::{DepthPilot, LosGuidance};
use crate::model::Pose;
use crate::scene::Scene;
use crate::sensor::ContactState;
use crate::spatial::VehicleId;
use crate::tracking::TargetEstimate;

use super::work::Work;

/// A vehicle's pilot.
// One per vehicle, read every step: the larger variant stays inline rather
// than behind a box.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum Pilot {
    /// A waypoint mission.
    Mission(Mission),
    /// A follower's law (and search).
    Follow(Follow),
    /// A command set by the caller ([`World::set_command`](super::World::set_command)),
    /// held until changed.
    Outside(Command),
}

/// A waypoint mission: LOS guidance and a sliding-mode heading autopilot.
#[derive(Debug, Clone)]
pub struct Mission {
    /// Guidance state.
    pub guidance: LosGuidance,
    /// Heading controller.
    pub autopilot: SlidingModeHeading,
    /// Forward speed, m/s.
    pub speed_mps: f64,
    /// The depth it holds (None: no vertical plane).
    pub depth: Option<DepthPilot>,
}

/// A follower: its law, fed by its estimate, and the search it flies when
/// it has no track (an FLS follower).
#[derive(Debug, Clone)]
pub struct Follow {
    /// The vehicle followed (the appendix's speed law reads its true heading).
    pub target: VehicleId,
    /// The law.
    pub law: FollowLaw,
    /// The search with no track (None: the law's own behaviour without a contact).
    pub search: Option<Search>,
    /// The depth it holds (None: no vertical plane).
    pub depth: Option<DepthPilot>,
    /// The target's depth as last estimated, m (None before any estimate):
    /// what a depth relative to the target is held against while the
    /// estimator has none (an FLS measures no elevation).
    pub target_depth_m: Option<f64>,
}

/// How a follower turns its estimate into a command.
#[derive(Debug, Clone)]
pub enum FollowLaw {
    /// The thesis's range/bearing law (Eqs. 45, 49): slot in the follower's frame.
    RangeBearing(RangeBearingFollower),
    /// A slot fixed in the target's frame (`formation::slot`), held with the
    /// vehicle's own sliding-mode heading autopilot turning heading into rudder.
    Slot {
        /// The slot law.
        law: SlotFollower,
        /// The heading autopilot.
        autopilot: SlidingModeHeading,
    },
}

impl Pilot {
    /// The command of vehicle `me`, at `own`, from the start-of-step `scene`
    /// and its estimate `est`, with the contact it reports (and a mission's
    /// waypoint and progress) into `out`.
    #[inline]
    pub(super) fn command(
        &mut self,
        me: VehicleId,
        own: &Pose,
        est: &TargetEstimate,
        scene: &Scene<'_>,
        out: &mut Work,
    ) {
        out.contact = est.contact;
        match self {
            Pilot::Mission(m) => m.command(own, out),
            Pilot::Follow(f) => f.command(me, own, est, scene, out),
            Pilot::Outside(c) => out.command = *c,
        }
    }

    /// The radius within which the pilot asks about neighbours, m (collision
    /// avoidance; 0 when it does not).
    pub fn reach_m(&self) -> f64 {
        match self {
            Pilot::Follow(Follow {
                law: FollowLaw::Slot { law, .. },
                ..
            }) if law.avoids() => law.avoidance_radius_m(),
            _ => 0.0,
        }
    }
}

impl Mission {
    /// LOS guidance to the active waypoint and the autopilot's rudder, then
    /// the waypoint test with this step's guidance (the appendix tests it after
    /// the state update, with the values of the step's start: the same test);
    /// after the last waypoint the vehicle damps its turn and holds course.
    #[inline]
    fn command(&mut self, own: &Pose, out: &mut Work) {
        out.waypoint = self.guidance.active_waypoint() as u32;
        let rudder = if self.guidance.is_finished() {
            out.progress = None;
            self.autopilot.rudder(own.r_radps, 0.0)
        } else {
            let los = self.guidance.guide(own.x_m, own.y_m, own.psi_rad);
            out.heading_cmd_rad = own.psi_rad + los.psi_err_rad;
            let rudder = self.autopilot.rudder(own.r_radps, los.psi_err_rad);
            out.progress = Some(self.guidance.advance());
            rudder
        };
        out.command = Command {
            rudder_rad: rudder,
            speed_mps: self.speed_mps,
            stern_rad: 0.0,
        };
        if let Some(d) = &self.depth {
            let leg = (out.waypoint as usize).saturating_sub(1);
            let z_cmd = d.depth_cmd_m(leg, own, None);
            out.command.stern_rad = d.stern_rad(own, z_cmd);
            out.depth_cmd_m = z_cmd;
        }
    }
}

impl Follow {
    /// The law's command from the estimate, or the search's with no track.
    #[inline]
    fn command(
        &mut self,
        me: VehicleId,
        own: &Pose,
        est: &TargetEstimate,
        scene: &Scene<'_>,
        out: &mut Work,
    ) {
        self.horizontal(me, own, est, scene, out);
        if let Some(d) = &self.depth {
            if est.z_m.is_some() {
                self.target_depth_m = est.z_m;
            }
            let z_cmd = d.depth_cmd_m(0, own, self.target_depth_m);
            out.command.stern_rad = d.stern_rad(own, z_cmd);
            out.depth_cmd_m = z_cmd;
        }
    }

    /// The law's rudder and speed from the estimate, or the search's.
    #[inline]
    fn horizontal(
        &mut self,
        me: VehicleId,
        own: &Pose,
        est: &TargetEstimate,
        scene: &Scene<'_>,
        out: &mut Work,
    ) {
        let t_s = scene.t_s;
        if let Some(search) = &mut self.search {
            if est.dropped {
                search.start_lost(t_s);
            }
            // A fused follower on its modem's reports flies its law too.
            if !matches!(
                est.contact,
                ContactState::Tracking
                    | ContactState::Coasting
                    | ContactState::Reported
                    | ContactState::Reckoned
            ) {
                out.command = search.command(t_s, own, est.last_known.as_ref());
                out.contact = match (est.contact, search.phase) {
                    (ContactState::Tentative, _) => ContactState::Tentative,
                    (_, Phase::Lost { .. }) => ContactState::Lost,
                    (_, Phase::Sweep { .. }) => ContactState::Searching,
                };
                return;
            }
        }
        out.command = match &mut self.law {
            FollowLaw::RangeBearing(law) => {
                let target_trig = match law.speed_heading() {
                    // The appendix reads the leader's true heading (an FLS
                    // cannot measure it: validation keeps it to geometric sensors).
                    SpeedHeading::Target => scene.poses[self.target].trig(),
                    // The estimated course, while the track moves.
                    SpeedHeading::Track => est
                        .state
                        .and_then(|e| {
                            let v = e.vx_mps.hypot(e.vy_mps);
                            (v > 0.2).then(|| (e.vx_mps / v, e.vy_mps / v))
                        })
                        .unwrap_or(own.trig()),
                    SpeedHeading::Own => own.trig(),
                };
                law.command(own, own.trig(), target_trig, est.relative.as_ref())
            }
            FollowLaw::Slot { law, autopilot } => {
                law.feel_neighbours(me, scene);
                let c = law.command(own, est.state.as_ref(), est.lost, autopilot, scene.dt_s);
                out.heading_cmd_rad = law.last_heading_rad().unwrap_or(f64::NAN);
                c.0
            }
        };
    }
}
