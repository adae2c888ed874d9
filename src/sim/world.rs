//! The world: vehicles in an arena, addressed by index, and the fixed-step loop.
//!
//! One step (thesis Appendix A's loop body), for every vehicle from the states at
//! the start of the step:
//! 1. guidance and control compute the command (rudder, speed): first every
//!    vehicle senses and guides (line of sight, its target's range and bearing),
//!    then every controller turns that into a command. The two halves hold the
//!    long arithmetic chains (arctangents, then tanh), so taking every vehicle's
//!    first half before any second half lets them overlap in the processor;
//!    the values are the same in either order;
//! 2. observers see the start-of-step states and what was computed;
//! 3. every state advances by the integration scheme;
//! 4. missions test their waypoint with the values of step 1;
//! 5. a non-finite state stops the run with the time and the vehicle.
//!
//! The loop touches only preallocated buffers.

use rayon::prelude::*;

use crate::control::SlidingModeHeading;
use crate::formation::{AlphaBeta, RangeBearingFollower, SlotFollower};
use crate::guidance::{LosGuidance, Progress};
use crate::model::{Command, SteeringDerivative, SteeringModel, VehicleState};
use crate::ocean::CurrentField;
use crate::sonar::{Contact, Fls, Sonar};
use crate::spatial::Grid;
use crate::tracking::ContactState;

use super::integrator::{Integrator, advance};
use super::observer::{Observer, PingView, StepView, Telemetry};
use super::sonar_pilot::SonarFollower;

/// Index of a vehicle in the world's arena.
pub type VehicleId = usize;

/// What drives a vehicle.
#[derive(Debug, Clone)]
pub enum Pilot {
    /// A waypoint mission: LOS guidance and a sliding-mode heading autopilot.
    Mission {
        /// Guidance state.
        guidance: LosGuidance,
        /// Heading controller.
        autopilot: SlidingModeHeading,
        /// Forward speed, m/s.
        speed_mps: f64,
    },
    /// A follower: senses its target with its sonar and applies its law.
    Follow {
        /// The vehicle followed.
        target: VehicleId,
        /// The sensor.
        sonar: Sonar,
        /// The follower law.
        law: FollowLaw,
    },
    /// A follower with a forward-looking sonar and a tracker.
    SonarFollow(Box<SonarFollower>),
}

/// How a follower turns what it senses into a command.
// One per follower, read every step: the larger variant stays inline rather
// than behind a box.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum FollowLaw {
    /// The thesis's range/bearing law (Eqs. 45, 49): slot in the follower's frame.
    RangeBearing(RangeBearingFollower),
    /// A slot fixed in the target's frame (`formation::slot`), with the target's
    /// position and velocity estimated from the contacts and the vehicle's own
    /// sliding-mode heading autopilot turning heading into rudder.
    Slot {
        /// The slot law.
        law: SlotFollower,
        /// The heading autopilot.
        autopilot: SlidingModeHeading,
        /// The target estimator.
        estimator: AlphaBeta,
    },
}

/// One vehicle: its model and its pilot (its state lives in the world).
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// Name, unique in the world.
    pub name: String,
    /// Dynamics.
    pub model: SteeringModel,
    /// Guidance and control.
    pub pilot: Pilot,
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StopReason {
    /// Every mission vehicle reached its last waypoint.
    MissionComplete,
    /// The time limit was reached.
    TimeLimit,
}

/// A run that could not go on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A state became NaN or infinite.
    #[error(
        "simulation diverged at t = {t_s} s: vehicle '{vehicle}' has a non-finite state \
         (x = {x_m:.6e} m, y = {y_m:.6e} m, psi = {psi_rad:.6e} rad, v = {v_mps:.6e} m/s, r = {r_radps:.6e} rad/s)"
    )]
    Diverged {
        /// Time at the end of the step that blew up, s.
        t_s: f64,
        /// Vehicle name.
        vehicle: String,
        /// Its state components.
        x_m: f64,
        /// North position.
        y_m: f64,
        /// Heading.
        psi_rad: f64,
        /// Sway.
        v_mps: f64,
        /// Yaw rate.
        r_radps: f64,
    },
}

/// Vehicles, their states, the ocean and the clock.
#[derive(Debug, Clone)]
pub struct World {
    vehicles: Vec<Vehicle>,
    states: Vec<VehicleState>,
    lag: Vec<SteeringDerivative>,
    trig: Vec<(f64, f64)>,
    ground_vel: Vec<(f64, f64)>,
    commands: Vec<Command>,
    sensed: Vec<Sensed>,
    telemetry: Vec<Telemetry>,
    current: CurrentField,
    integrator: Integrator,
    dt_s: f64,
    max_steps: u64,
    step: u64,
    missions_left: usize,
    grid: Grid,
    neighbour_radius_m: f64,
    /// Some follower holds a target-frame slot (needs ground velocities).
    target_frame: bool,
    /// Some follower carries an FLS (its pings go to the observers).
    has_sonar: bool,
}

/// Fleets at least this large compute their commands on all cores.
const PARALLEL_FROM: usize = 128;
/// The grid's cell is the widest neighbourhood over this while the fleet fills
/// its dense layout: a query then reads one range of cells per row, and fine
/// cells keep the box's rows close to the box (by area, a ping's fan box then
/// reads about 33 vehicles in fleet-1000, against 53 on cells half the reach).
const DENSE_CELLS_PER_REACH: f64 = 8.0;
/// The cell over the widest neighbourhood for a fleet spread too thinly for
/// the dense layout: a hashed query looks up each cell, so a ping's fan box
/// should touch about a dozen.
const HASHED_CELLS_PER_REACH: f64 = 2.0;
/// Up to this many vehicles, neighbour queries scan them all instead of a grid.
pub const SMALL_WORLD: usize = 16;

impl World {
    /// A world with these vehicles at these initial states.
    ///
    /// `max_steps` bounds the run (the time limit over `dt_s`).
    pub fn new(
        vehicles: Vec<Vehicle>,
        initial: Vec<VehicleState>,
        current: CurrentField,
        integrator: Integrator,
        dt_s: f64,
        max_steps: u64,
    ) -> World {
        assert_eq!(
            vehicles.len(),
            initial.len(),
            "one initial state per vehicle"
        );
        let n = vehicles.len();
        let mut vehicles = vehicles;
        for v in &mut vehicles {
            if let Pilot::SonarFollow(f) = &mut v.pilot {
                f.sonar.expect_targets(n.saturating_sub(1));
            }
        }
        // The widest neighbourhood any pilot asks about: collision avoidance, and
        // the sonar's reach (a ping looks only at the vehicles within it).
        let neighbour_radius_m = vehicles
            .iter()
            .filter_map(|v| match &v.pilot {
                Pilot::Follow {
                    law: FollowLaw::Slot { law, .. },
                    ..
                } if law.avoids() => Some(law.avoidance_radius_m()),
                Pilot::SonarFollow(f) => Some(f.reach_m()),
                _ => None,
            })
            .fold(0.0, f64::max);
        let target_frame = vehicles.iter().any(|v| match &v.pilot {
            Pilot::Follow { law, .. } => matches!(law, FollowLaw::Slot { .. }),
            Pilot::SonarFollow(f) => matches!(f.law, FollowLaw::Slot { .. }),
            Pilot::Mission { .. } => false,
        });
        let has_sonar = vehicles
            .iter()
            .any(|v| matches!(v.pilot, Pilot::SonarFollow(_)));
        let missions_left = vehicles
            .iter()
            .filter(|v| matches!(v.pilot, Pilot::Mission { .. }))
            .count();
        let mut world = World {
            vehicles,
            states: initial,
            lag: vec![SteeringDerivative::default(); n],
            trig: vec![(1.0, 0.0); n],
            ground_vel: vec![(0.0, 0.0); n],
            commands: vec![Command::default(); n],
            sensed: vec![Sensed::default(); n],
            telemetry: vec![Telemetry::default(); n],
            current,
            integrator,
            dt_s,
            max_steps,
            step: 0,
            missions_left,
            grid: Grid::with_cells(
                (neighbour_radius_m / DENSE_CELLS_PER_REACH).max(0.5),
                (neighbour_radius_m / HASHED_CELLS_PER_REACH).max(1.0),
            ),
            neighbour_radius_m,
            target_frame,
            has_sonar,
        };
        let (current, commands, target_frame) = (world.current, &world.commands, target_frame);
        for (i, s) in world.states.iter().enumerate() {
            (world.trig[i], world.ground_vel[i]) =
                derived(&current, target_frame, s, commands[i], 0.0);
        }
        world
    }

    /// The vehicles, in arena order.
    pub fn vehicles(&self) -> &[Vehicle] {
        &self.vehicles
    }

    /// One vehicle, to change its model or pilot before (or during) a run.
    pub fn vehicle_mut(&mut self, id: VehicleId) -> &mut Vehicle {
        &mut self.vehicles[id]
    }

    /// Current states, in arena order.
    pub fn states(&self) -> &[VehicleState] {
        &self.states
    }

    /// Steps taken so far.
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// Simulated time now, s.
    pub fn time_s(&self) -> f64 {
        step_time_s(self.step, self.dt_s)
    }

    /// The step length, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// The step limit.
    pub fn max_steps(&self) -> u64 {
        self.max_steps
    }

    /// Index of the vehicle with this name.
    pub fn id(&self, name: &str) -> Option<VehicleId> {
        self.vehicles.iter().position(|v| v.name == name)
    }

    /// Runs until every mission is complete or the time limit.
    pub fn run<O: Observer + ?Sized>(&mut self, obs: &mut O) -> Result<StopReason, SimError> {
        loop {
            if let Some(reason) = self.step(obs)? {
                return Ok(reason);
            }
        }
    }

    /// Takes one step; returns why the run stops, if it does after this step.
    #[inline]
    pub fn step<O: Observer + ?Sized>(
        &mut self,
        obs: &mut O,
    ) -> Result<Option<StopReason>, SimError> {
        if self.step >= self.max_steps {
            return Ok(Some(StopReason::TimeLimit));
        }
        let t_s = self.time_s();
        // (Each heading's cosine and sine, and each velocity over ground, were
        // computed with the states, by `World::new` or the last step.)
        if self.neighbour_radius_m > 0.0 && self.states.len() > SMALL_WORLD {
            self.grid
                .rebuild(self.states.iter().map(|s| (s.x_m, s.y_m)));
        }
        // Telemetry is computed only for observers that read it (a run with
        // none steps the vehicles alone).
        let telemetry = obs.wants_telemetry();
        if telemetry {
            self.command_all::<true>(t_s);
        } else {
            self.command_all::<false>(t_s);
        }
        // Pings are shown to the observers after the commands, in arena order.
        if self.has_sonar {
            self.show_pings(obs, t_s);
        }
        obs.on_step(&StepView {
            step: self.step,
            t_s,
            states: &self.states,
            telemetry: if telemetry { &self.telemetry } else { &[] },
        });
        let finite = self.advance_all(t_s);
        for (i, v) in self.vehicles.iter_mut().enumerate() {
            if let Pilot::Mission { guidance, .. } = &mut v.pilot {
                if guidance.is_finished() {
                    continue;
                }
                match guidance.advance() {
                    Progress::EnRoute => {}
                    Progress::Reached(w) => obs.on_waypoint(i, w, t_s),
                    Progress::Finished(w) => {
                        obs.on_waypoint(i, w, t_s);
                        self.missions_left -= 1;
                    }
                }
            }
        }
        self.step += 1;
        if !finite {
            let i = self.states.iter().position(|s| !s.is_finite()).unwrap_or(0);
            let s = self.states[i];
            return Err(SimError::Diverged {
                t_s: self.time_s(),
                vehicle: self.vehicles[i].name.clone(),
                x_m: s.x_m,
                y_m: s.y_m,
                psi_rad: s.psi_rad,
                v_mps: s.v_mps,
                r_radps: s.r_radps,
            });
        }
        if self.missions_left == 0
            && self
                .vehicles
                .iter()
                .any(|v| matches!(v.pilot, Pilot::Mission { .. }))
        {
            return Ok(Some(StopReason::MissionComplete));
        }
        if self.step >= self.max_steps {
            return Ok(Some(StopReason::TimeLimit));
        }
        Ok(None)
    }

    /// Shows this step's pings to the observers, in arena order. This is the
    /// serial part of a fleet's step, and each ping's data was written by
    /// whichever core computed its follower: the follower a few places ahead
    /// is looked at early, and its origins are prefetched, so that the
    /// memory accesses overlap.
    #[inline(never)]
    fn show_pings<O: Observer + ?Sized>(&mut self, obs: &mut O, t_s: f64) {
        // Two stages: the follower's own fields far ahead, then (once they
        // are in) the origins they point to.
        const AHEAD: usize = 6;
        const FAR_AHEAD: usize = 16;
        let n = self.vehicles.len();
        for i in 0..n {
            if let Some(Pilot::SonarFollow(f)) = self.vehicles.get(i + FAR_AHEAD).map(|v| &v.pilot)
            {
                crate::cache::prefetch(&f.pinged);
                crate::cache::prefetch(&f.sonar.ping);
            }
            if let Some(Pilot::SonarFollow(f)) = self.vehicles.get(i + AHEAD).map(|v| &v.pilot)
                && f.pinged.is_some()
            {
                crate::cache::prefetch(f.sonar.ping.origins.as_ptr());
            }
            if let Pilot::SonarFollow(f) = &mut self.vehicles[i].pilot
                && let Some(p) = f.pinged.take()
            {
                obs.on_ping(&PingView {
                    vehicle: i,
                    target: f.target,
                    t_s,
                    step: self.step,
                    detections: &f.sonar.ping.detections,
                    origins: &f.sonar.ping.origins,
                    associated: p.associated,
                    target_in_fov: p.target_in_fov,
                });
            }
        }
    }

    /// Step 3 of the loop: every state advances, and its heading's (cos, sin)
    /// and velocity over ground for the next step follow; on all cores for
    /// large fleets (each vehicle touches only its own entries). Returns whether
    /// every new state is finite.
    fn advance_all(&mut self, t_s: f64) -> bool {
        let t_next = step_time_s(self.step + 1, self.dt_s);
        let n = self.states.len();
        if n >= PARALLEL_FROM {
            let (scheme, current, dt, target_frame) =
                (self.integrator, self.current, self.dt_s, self.target_frame);
            let (vehicles, commands) = (&self.vehicles, &self.commands);
            self.states
                .par_iter_mut()
                .zip(self.lag.par_iter_mut())
                .zip(self.trig.par_iter_mut())
                .zip(self.ground_vel.par_iter_mut())
                .enumerate()
                .with_min_len(min_len(n))
                .for_each(|(i, (((s, lag), trig), gv))| {
                    let cmd = commands[i];
                    advance(
                        scheme,
                        &vehicles[i].model,
                        &current,
                        t_s,
                        dt,
                        s,
                        *trig,
                        cmd,
                        lag,
                    );
                    (*trig, *gv) = derived(&current, target_frame, s, cmd, t_next);
                });
            self.states.iter().all(VehicleState::is_finite)
        } else {
            // A plain loop for small worlds (the thesis's two vehicles), one
            // copy per scheme so that the scheme is decided once per step.
            match self.integrator {
                Integrator::LaggedEuler => {
                    self.advance_serial(Integrator::LaggedEuler, t_s, t_next)
                }
                Integrator::Euler => self.advance_serial(Integrator::Euler, t_s, t_next),
                Integrator::Rk4 => self.advance_serial(Integrator::Rk4, t_s, t_next),
            }
        }
    }

    /// [`advance_all`](Self::advance_all) on one core with the scheme given.
    #[inline(always)]
    fn advance_serial(&mut self, scheme: Integrator, t_s: f64, t_next: f64) -> bool {
        let (current, dt, target_frame) = (self.current, self.dt_s, self.target_frame);
        let vehicles = self
            .vehicles
            .iter()
            .zip(&self.commands)
            .zip(&mut self.states)
            .zip(&mut self.lag)
            .zip(&mut self.trig)
            .zip(&mut self.ground_vel);
        let mut finite = true;
        for (((((v, &cmd), s), lag), trig), gv) in vehicles {
            advance(scheme, &v.model, &current, t_s, dt, s, *trig, cmd, lag);
            (*trig, *gv) = derived(&current, target_frame, s, cmd, t_next);
            finite &= s.is_finite();
        }
        finite
    }

    /// Step 1 of the loop: every vehicle's command from the start-of-step states,
    /// on all cores for large fleets (each vehicle reads only the shared snapshot
    /// and writes only its own pilot, command and telemetry, so the result does not
    /// depend on the thread count). `TELEMETRY`: whether to fill in the
    /// telemetry too.
    fn command_all<const TELEMETRY: bool>(&mut self, t_s: f64) {
        let ctx = Snapshot {
            states: &self.states,
            trig: &self.trig,
            ground_vel: &self.ground_vel,
            grid: (self.neighbour_radius_m > 0.0 && self.states.len() > SMALL_WORLD)
                .then_some(&self.grid),
            dt_s: self.dt_s,
            t_s,
        };
        if self.states.len() >= PARALLEL_FROM {
            self.vehicles
                .par_iter_mut()
                .zip(self.sensed.par_iter_mut())
                .zip(self.commands.par_iter_mut())
                .zip(self.telemetry.par_iter_mut())
                .enumerate()
                .with_min_len(min_len(self.states.len()))
                .for_each(|(i, (((v, s), c), t))| {
                    ctx.sense(i, &mut v.pilot, s);
                    ctx.control::<TELEMETRY>(i, &mut v.pilot, s, c, t);
                });
        } else {
            for (i, (v, s)) in self.vehicles.iter_mut().zip(&mut self.sensed).enumerate() {
                ctx.sense(i, &mut v.pilot, s);
            }
            let work = self
                .vehicles
                .iter_mut()
                .zip(&self.sensed)
                .zip(self.commands.iter_mut())
                .zip(self.telemetry.iter_mut());
            for (i, (((v, s), c), t)) in work.enumerate() {
                ctx.control::<TELEMETRY>(i, &mut v.pilot, s, c, t);
            }
        }
    }
}

/// The time of step `step`, s: `step dt`. The count goes through `i64`, whose
/// conversion is one instruction on x86-64 (`u64`'s takes several); the value
/// is the same for any count below 2^63.
#[inline(always)]
fn step_time_s(step: u64, dt_s: f64) -> f64 {
    (step as i64) as f64 * dt_s
}

/// Parallel loops over `n` vehicles hand out pieces of at least this many (two
/// per thread).
fn min_len(n: usize) -> usize {
    (n / (2 * rayon::current_num_threads())).max(64)
}

/// The heading's (cos, sin) of state `s`, and its velocity over ground at `t_s`
/// with the speed of `cmd` (what the true slot of a target-frame follower is
/// measured against; zero unless some follower needs it).
#[inline(always)]
fn derived(
    current: &CurrentField,
    target_frame: bool,
    s: &VehicleState,
    cmd: Command,
    t_s: f64,
) -> ((f64, f64), (f64, f64)) {
    let (cos, sin) = crate::angle::cos_sin(s.psi_rad);
    let gv = if target_frame {
        let c = current.at(s.x_m, s.y_m, t_s);
        crate::model::kinematics(c, cmd.speed_mps, s.v_mps, cos, sin)
    } else {
        (0.0, 0.0)
    };
    ((cos, sin), gv)
}

/// What a gate-sensor follower sensed at the start of a step, for its law.
#[derive(Debug, Clone, Copy, Default)]
struct Sensed {
    /// The true geometry to its target.
    truth: Contact,
    /// Whether its sonar sees the target.
    seen: bool,
}

/// The start-of-step view every vehicle computes its command from.
pub(super) struct Snapshot<'a> {
    pub(super) states: &'a [VehicleState],
    pub(super) trig: &'a [(f64, f64)],
    pub(super) ground_vel: &'a [(f64, f64)],
    pub(super) grid: Option<&'a Grid>,
    pub(super) dt_s: f64,
    pub(super) t_s: f64,
}

impl Snapshot<'_> {
    /// Step 1a: a mission's line of sight (kept by its guidance), or a
    /// follower's true contact and whether its sonar sees it. FLS followers do
    /// all their work in [`Snapshot::control`].
    #[inline(always)]
    fn sense(&self, i: usize, pilot: &mut Pilot, out: &mut Sensed) {
        let own = &self.states[i];
        match pilot {
            Pilot::Mission { guidance, .. } => {
                if !guidance.is_finished() {
                    guidance.guide(own.x_m, own.y_m, own.psi_rad);
                }
            }
            Pilot::Follow { target, sonar, .. } => {
                let truth = Contact::between(own, &self.states[*target]);
                let seen = sonar.sense(&truth, self.trig[i]).is_some();
                *out = Sensed { truth, seen };
            }
            Pilot::SonarFollow(_) => {}
        }
    }

    /// Step 1b: the command from what [`Snapshot::sense`] found, and with
    /// `TELEMETRY` what the observers are shown of it.
    #[inline(always)]
    fn control<const TELEMETRY: bool>(
        &self,
        i: usize,
        pilot: &mut Pilot,
        sensed: &Sensed,
        cmd_out: &mut Command,
        tel_out: &mut Telemetry,
    ) {
        let own = &self.states[i];
        match pilot {
            Pilot::Mission {
                guidance,
                autopilot,
                speed_mps,
            } => {
                let rudder = if guidance.is_finished() {
                    // After its last waypoint a vehicle damps its turn and holds course.
                    autopilot.rudder(own.r_radps, 0.0)
                } else {
                    autopilot.rudder(own.r_radps, guidance.last().psi_err_rad)
                };
                *cmd_out = Command {
                    rudder_rad: rudder,
                    speed_mps: *speed_mps,
                };
                if !TELEMETRY {
                    return;
                }
                // The other fields keep the defaults `World::new` gave them.
                tel_out.rudder_rad = rudder;
                tel_out.speed_mps = *speed_mps;
                tel_out.waypoint = guidance.active_waypoint() as u32;
            }
            Pilot::Follow { target, law, .. } => {
                let truth = sensed.truth;
                let seen = sensed.seen.then_some(truth);
                let cmd = match law {
                    FollowLaw::RangeBearing(law) => {
                        law.command(own, self.trig[i], self.trig[*target], seen.as_ref())
                    }
                    FollowLaw::Slot {
                        law,
                        autopilot,
                        estimator,
                    } => {
                        let measured = seen.map(|c| (own.x_m + c.dx_m, own.y_m + c.dy_m));
                        let est = estimator.update(self.dt_s, measured);
                        self.avoid(law, i);
                        let lost = estimator.is_lost();
                        law.command(own, est.as_ref(), lost, autopilot, self.dt_s).0
                    }
                };
                *cmd_out = cmd;
                if !TELEMETRY {
                    return;
                }
                let slot = self.slot_truth(law, i, *target);
                // The measured and estimated fields keep the defaults (NaN)
                // `World::new` gave them: this sensor reports the truth.
                tel_out.rudder_rad = cmd.rudder_rad;
                tel_out.speed_mps = cmd.speed_mps;
                tel_out.range_m = truth.range_m;
                tel_out.bearing_rad = truth.bearing_rad;
                tel_out.contact = if seen.is_some() {
                    ContactState::Direct
                } else {
                    ContactState::Unseen
                };
                tel_out.target_in_fov = seen.is_some();
                (tel_out.slot_x_m, tel_out.slot_y_m) = slot;
            }
            Pilot::SonarFollow(f) => (*cmd_out, *tel_out) = self.sonar_follow(f, i),
        }
    }

    /// An FLS follower's step, kept out of line so that the other pilots'
    /// code stays small.
    #[inline(never)]
    fn sonar_follow(&self, f: &mut SonarFollower, i: usize) -> (Command, Telemetry) {
        // (A small world's followers stay in the cache anyway.)
        if self.states.len() >= PARALLEL_FROM {
            f.prefetch();
        }
        let ping = f.sonar.due(self.t_s);
        f.step(i, ping, self)
    }

    /// Every vehicle within `r_m` of (x, y) with its distance: through the grid,
    /// or for a small world by looking at them all.
    #[inline]
    pub(super) fn near(&self, x: f64, y: f64, r_m: f64, mut f: impl FnMut(usize, f64)) {
        match self.grid {
            Some(grid) => grid.for_each_within(x, y, r_m, f),
            None => {
                for (j, s) in self.states.iter().enumerate() {
                    let (dx, dy) = (s.x_m - x, s.y_m - y);
                    let d2 = dx * dx + dy * dy;
                    if d2 <= r_m * r_m {
                        f(j, d2.sqrt());
                    }
                }
            }
        }
    }

    /// Pings vehicle `me`'s sonar at every other vehicle that may be in its fan:
    /// those in the cells the fan's bounding box touches (or all, in a small
    /// world). The sonar keeps those inside the fan and sorts them, so the order
    /// does not matter.
    #[inline]
    pub(super) fn ping(&self, me: usize, sonar: &mut Fls) {
        let own = &self.states[me];
        let trig = self.trig[me];
        let (lo, hi) = sonar.fan.bounding_box(trig);
        sonar.ping_targets(|offers| match self.grid {
            Some(grid) => {
                let (x, y) = (own.x_m, own.y_m);
                grid.for_each_in_box((x + lo.0, y + lo.1), (x + hi.0, y + hi.1), |j, px, py| {
                    if j != me {
                        offers.offer(j, px - x, py - y, trig);
                    }
                });
            }
            None => {
                for (j, s) in self.states.iter().enumerate() {
                    if j != me {
                        offers.offer(j, s.x_m - own.x_m, s.y_m - own.y_m, trig);
                    }
                }
            }
        });
    }

    /// Feeds the slot law's avoidance term with vehicle `i`'s neighbours, in
    /// arena order (as the scan of a small world finds them), so that the sum
    /// does not depend on how the grid bins the fleet.
    #[inline(never)]
    pub(super) fn avoid(&self, law: &mut SlotFollower, i: usize) {
        if !law.avoids() {
            return;
        }
        law.begin_avoidance();
        let own = &self.states[i];
        let r = law.avoidance_radius_m();
        const KEEP: usize = 32;
        // Left uninitialised: a vehicle rarely has a neighbour this close, and
        // zeroing the buffer every step cost more than the query.
        let mut near = [std::mem::MaybeUninit::<(u32, f64)>::uninit(); KEEP];
        let mut n = 0;
        self.near(own.x_m, own.y_m, r, |j, d| {
            if j != i {
                if n < KEEP {
                    near[n].write((j as u32, d));
                }
                n += 1;
            }
        });
        let mut add = |j: usize, d: f64| {
            let o = &self.states[j];
            law.add_neighbour(o.x_m - own.x_m, o.y_m - own.y_m, d);
        };
        if n <= KEEP {
            // SAFETY: the first n entries were written above.
            let near = unsafe { &mut *(&mut near[..n] as *mut [_] as *mut [(u32, f64)]) };
            near.sort_unstable_by_key(|p| p.0);
            for &(j, d) in near.iter() {
                add(j as usize, d);
            }
        } else {
            self.avoid_pile_up(law, i);
        }
    }

    /// [`avoid`](Self::avoid) with more neighbours than it keeps: takes them
    /// in arena order one query at a time.
    #[cold]
    #[inline(never)]
    fn avoid_pile_up(&self, law: &mut SlotFollower, i: usize) {
        let own = &self.states[i];
        let r = law.avoidance_radius_m();
        let mut last = None;
        loop {
            let mut next: Option<(usize, f64)> = None;
            self.near(own.x_m, own.y_m, r, |j, d| {
                if j != i && last.is_none_or(|l| j > l) && next.is_none_or(|(k, _)| j < k) {
                    next = Some((j, d));
                }
            });
            let Some((j, d)) = next else { break };
            let o = &self.states[j];
            law.add_neighbour(o.x_m - own.x_m, o.y_m - own.y_m, d);
            last = Some(j);
        }
    }

    /// Where follower `i` should be, from the true positions: the thesis's slot
    /// (target at the commanded range and bearing from the follower's heading), or
    /// the target-frame slot off the target's true course over ground.
    #[inline(always)]
    pub(super) fn slot_truth(&self, law: &FollowLaw, i: usize, target: usize) -> (f64, f64) {
        let t = &self.states[target];
        match law {
            FollowLaw::RangeBearing(law) => law.slot(self.trig[i], t),
            FollowLaw::Slot { law, .. } => {
                let (vx, vy) = self.ground_vel[target];
                let truth = crate::formation::TargetEstimate {
                    x_m: t.x_m,
                    y_m: t.y_m,
                    vx_mps: vx,
                    vy_mps: vy,
                };
                law.slot(&truth, t.psi_rad)
            }
        }
    }
}
