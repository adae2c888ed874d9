//! What commands a vehicle: a [`Controller`], which maps what the vehicle
//! knows (its own pose as it believes it, its estimate of its target, the
//! time) to its command. The built-in ones: a waypoint [`Mission`] (LOS
//! guidance and the sliding-mode heading autopilot), a [`Follow`]er flying
//! a law fed by its estimate (the thesis's range/bearing law or a slot in
//! the target's frame, [`FollowLaw`]), and a command held from outside
//! ([`Outside`], [`World::set_command`](super::World::set_command)); the
//! Python binding adds a controller written in Python.

use std::any::Any;
use std::fmt::Debug;

use crate::control::{Command, SlidingModeHeading};
use crate::formation::{Phase, RangeBearingFollower, Search, SlotFollower, SpeedHeading};
use crate::guidance::{DepthPilot, LosGuidance, Progress};
use crate::model::Pose;
use crate::scene::Scene;
use crate::sensor::ContactState;
use crate::spatial::VehicleId;
use crate::tracking::TargetEstimate;

/// What a vehicle knows when its controller decides the step's command.
#[derive(Clone, Copy)]
pub struct Situation<'a> {
    /// The vehicle.
    pub me: VehicleId,
    /// Where it believes it is (its navigation's estimate; the truth when it
    /// does not navigate).
    pub own: &'a Pose,
    /// Its estimator's estimate of its target this step.
    pub estimate: &'a TargetEstimate,
    /// The start-of-step scene: the time, the step, the neighbours (for
    /// collision avoidance) and the true poses (the appendix's speed law reads
    /// its target's true heading; a sonar cannot measure it).
    pub scene: &'a Scene<'a>,
}

/// What a controller decided for a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision {
    /// The command to the actuators.
    pub command: Command,
    /// The heading steered for, rad (NaN for none): what obstacle avoidance
    /// bends.
    pub heading_cmd_rad: f64,
    /// The contact state it reports (the estimate's, or a search's phase).
    pub contact: ContactState,
    /// A mission's active waypoint this step (1-based), else 0.
    pub waypoint: u32,
    /// A mission's waypoint test this step.
    pub progress: Option<Progress>,
    /// The depth commanded, m (0 without a vertical plane).
    pub depth_cmd_m: f64,
}

impl Default for Decision {
    fn default() -> Self {
        Decision {
            command: Command::default(),
            heading_cmd_rad: f64::NAN,
            contact: ContactState::None,
            waypoint: 0,
            progress: None,
            depth_cmd_m: 0.0,
        }
    }
}

/// Why a controller could not decide (a controller of the caller's that
/// failed): the run stops with it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct Fault(pub String);

/// What decides a vehicle's command each step (thesis Ch. IV's controllers
/// are implementations; so is a command held from outside).
pub trait Controller: Debug + Send + Sync {
    /// Decides the step's command from what the vehicle knows, into `out`
    /// (which holds the last step's decision, its heading command reset to
    /// NaN and its contact set to the estimate's). The built-in controllers
    /// never fail.
    fn decide(&mut self, s: &Situation<'_>, out: &mut Decision) -> Result<(), Fault>;

    /// The radius within which it asks about neighbours, m (collision
    /// avoidance; 0 when it does not).
    fn reach_m(&self) -> f64 {
        0.0
    }

    /// For a mission: whether its last waypoint is reached (None for a
    /// controller without a mission).
    fn mission_finished(&self) -> Option<bool> {
        None
    }

    /// The command held, for a controller flown from outside.
    fn held(&self) -> Option<Command> {
        None
    }

    /// The command held, to change, for a controller flown from outside.
    fn held_mut(&mut self) -> Option<&mut Command> {
        None
    }

    /// Itself, to reach its parts (a test turning an autopilot's surface).
    fn as_any_mut(&mut self) -> &mut dyn Any;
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

impl Controller for Mission {
    /// LOS guidance to the active waypoint and the autopilot's rudder, then
    /// the waypoint test with this step's guidance (the appendix tests it after
    /// the state update, with the values of the step's start: the same test);
    /// after the last waypoint the vehicle damps its turn and holds course.
    #[inline]
    fn decide(&mut self, s: &Situation<'_>, out: &mut Decision) -> Result<(), Fault> {
        let own = s.own;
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
        Ok(())
    }

    fn mission_finished(&self) -> Option<bool> {
        Some(self.guidance.is_finished())
    }

    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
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

impl Controller for Follow {
    /// The law's command from the estimate, or the search's with no track;
    /// then the depth.
    #[inline]
    fn decide(&mut self, s: &Situation<'_>, out: &mut Decision) -> Result<(), Fault> {
        self.horizontal(s, out);
        if let Some(d) = &self.depth {
            if s.estimate.z_m.is_some() {
                self.target_depth_m = s.estimate.z_m;
            }
            let z_cmd = d.depth_cmd_m(0, s.own, self.target_depth_m);
            out.command.stern_rad = d.stern_rad(s.own, z_cmd);
            out.depth_cmd_m = z_cmd;
        }
        Ok(())
    }

    fn reach_m(&self) -> f64 {
        match &self.law {
            FollowLaw::Slot { law, .. } if law.avoids() => law.avoidance_radius_m(),
            _ => 0.0,
        }
    }

    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

impl Follow {
    /// The law's rudder and speed from the estimate, or the search's.
    #[inline]
    fn horizontal(&mut self, s: &Situation<'_>, out: &mut Decision) {
        let (own, est, scene) = (s.own, s.estimate, s.scene);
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
                law.feel_neighbours(s.me, scene);
                let c = law.command(own, est.state.as_ref(), est.lost, autopilot, scene.dt_s);
                out.heading_cmd_rad = law.last_heading_rad().unwrap_or(f64::NAN);
                c.0
            }
        };
    }
}

/// A command set from outside ([`World::set_command`](super::World::set_command)),
/// held until changed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Outside(pub Command);

impl Controller for Outside {
    #[inline]
    fn decide(&mut self, _s: &Situation<'_>, out: &mut Decision) -> Result<(), Fault> {
        out.command = self.0;
        Ok(())
    }

    fn held(&self) -> Option<Command> {
        Some(self.0)
    }

    fn held_mut(&mut self) -> Option<&mut Command> {
        Some(&mut self.0)
    }

    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

/// A vehicle's controller.
pub type Pilot = Box<dyn Controller>;
