//! The world: vehicles in an arena, addressed by index, and the step that runs
//! the stages over them.

use crate::control::Command;
use crate::model::{Breach, Dynamics, Input, Pose, State, SteeringModel};
use crate::ocean::CurrentField;
use crate::scene::{Neighbours, Scene};
use crate::sensor::Sensor;
use crate::spatial::VehicleId;

use super::error::{SimError, StopReason};
use super::integrator::Integrator;
use super::observer::{Observer, Telemetry};
use super::pilot::Pilot;
use super::schedule;
use super::stages::observe::Missions;
use super::stages::{estimate, sense};
use super::vehicle::Vehicle;

pub(super) use super::motion::{Derived, Motions};

/// The fixed-step clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Clock {
    /// The step, s.
    pub dt_s: f64,
    /// Steps taken.
    pub step: u64,
    /// The time now, `step dt`, s.
    pub t_s: f64,
    /// The step limit.
    pub max_steps: u64,
}

impl Clock {
    /// The time of step `step`, s: `step dt` (the count converted through
    /// `i64`, one instruction on x86-64; the same value below 2^63 steps).
    #[inline]
    pub fn time_at(&self, step: u64) -> f64 {
        step as i64 as f64 * self.dt_s
    }

    /// Moves to the next step.
    #[inline]
    fn tick(&mut self) {
        self.step += 1;
        self.t_s = self.time_at(self.step);
    }
}

/// How a world steps: its integrator, its water and its clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// The integration scheme.
    pub integrator: Integrator,
    /// The current.
    pub current: CurrentField,
    /// The step, s.
    pub dt_s: f64,
    /// The step limit (the time limit over the step).
    pub max_steps: u64,
}

/// Vehicles, their states, the ocean and the clock.
#[derive(Debug)]
pub struct World<D: Dynamics = SteeringModel> {
    pub(super) vehicles: Vec<Vehicle<D>>,
    pub(super) motion: Motions<D::State>,
    pub(super) inputs: Vec<Input>,
    pub(super) telemetry: Vec<Telemetry>,
    pub(super) current: CurrentField,
    pub(super) integrator: Integrator,
    pub(super) clock: Clock,
    pub(super) neighbours: Neighbours,
    pub(super) derived: Derived,
    /// The world's obstacles (what the sonars see; no pilot reads them).
    pub(super) obstacles: Option<std::sync::Arc<crate::obstacle::Obstacles>>,
    /// The current step's sense and estimate stages have run.
    pub(super) sensed: bool,
}

impl<D: Dynamics> World<D> {
    /// A world of these vehicles at these initial states.
    pub fn new(vehicles: Vec<(Vehicle<D>, D::State)>, settings: Settings) -> World<D> {
        let n = vehicles.len();
        let (vehicles, states): (Vec<_>, Vec<_>) = vehicles.into_iter().unzip();
        let poses: Vec<Pose> = states.iter().map(State::pose).collect();
        let mut world = World {
            vehicles,
            motion: Motions {
                lags: vec![D::State::default(); n],
                velocities: vec![(0.0, 0.0); n],
                start_states: states.clone(),
                start_poses: poses.clone(),
                believed: poses.clone(),
                states,
                poses,
            },
            inputs: vec![Input::default(); n],
            telemetry: vec![Telemetry::default(); n],
            current: settings.current,
            integrator: settings.integrator,
            clock: Clock {
                dt_s: settings.dt_s,
                step: 0,
                t_s: 0.0,
                max_steps: settings.max_steps,
            },
            neighbours: Neighbours::new(0.0),
            derived: Derived {
                needs_velocity: false,
                navigated: false,
                believes: false,
                physical: false,
            },
            obstacles: None,
            sensed: false,
        };
        world.derive();
        world
    }

    /// Recomputes what the world derives from its vehicles: the reach of its
    /// neighbour queries, whether slots need velocities over ground (computed
    /// now if so), and the sensors' buffer sizes.
    fn derive(&mut self) {
        let n = self.vehicles.len();
        let reach = self
            .vehicles
            .iter()
            .map(|v| {
                let sensor = v.sensor.as_ref().map_or(0.0, Sensor::reach_m);
                sensor.max(v.pilot.reach_m())
            })
            .fold(0.0, f64::max);
        if reach != self.neighbours.reach_m() {
            self.neighbours = Neighbours::new(reach);
            self.neighbours.rebuild(&self.motion.poses);
        }
        for v in &mut self.vehicles {
            if let Some(s) = &mut v.sensor {
                s.prepare(n.saturating_sub(1), &mut v.work.measurements);
            }
        }
        let needs_velocity = self
            .vehicles
            .iter()
            .any(|v| v.role.is_some_and(|r| r.slot.needs_velocity()));
        if needs_velocity && !self.derived.needs_velocity {
            let t_s = self.time_s();
            let m = &mut self.motion;
            for (i, v) in self.vehicles.iter().enumerate() {
                let p = &m.poses[i];
                let c = self.current.at(p.x_m, p.y_m, t_s);
                let mut input = self.inputs[i];
                if let Some(u) = v.speed_mps() {
                    input.speed_mps = u;
                }
                m.velocities[i] = v.dynamics.velocity_over_ground(&m.states[i], p, &input, c);
            }
        }
        let (navigated, believes) = self.derive_beliefs();
        let physical = self.vehicles.iter().any(Vehicle::is_physical);
        self.derived = Derived {
            needs_velocity,
            navigated,
            believes,
            physical,
        };
    }

    /// The vehicles and their states, taking the world apart (to build
    /// another from them).
    pub fn into_vehicles(self) -> Vec<(Vehicle<D>, D::State)> {
        self.vehicles.into_iter().zip(self.motion.states).collect()
    }

    /// The vehicles, in arena order.
    pub fn vehicles(&self) -> &[Vehicle<D>] {
        &self.vehicles
    }

    /// One vehicle, to change its parts between steps; what the world derives
    /// from its vehicles is recomputed when the guard is dropped.
    pub fn vehicle_mut(&mut self, id: VehicleId) -> VehicleMut<'_, D> {
        VehicleMut { world: self, id }
    }

    /// Flies vehicle `id` from outside from now on: its pilot becomes
    /// [`Pilot::Outside`] with this command, held until the next call. Its
    /// sensor and estimator go on, for the caller to read.
    pub fn set_command(&mut self, id: VehicleId, command: Command) {
        self.vehicle_mut(id).pilot = Pilot::Outside(command);
    }

    /// Current states, in arena order.
    pub fn states(&self) -> &[D::State] {
        &self.motion.states
    }

    /// Current poses, in arena order.
    pub fn poses(&self) -> &[Pose] {
        &self.motion.poses
    }

    /// What each vehicle computed in the last step.
    pub fn telemetry(&self) -> &[Telemetry] {
        &self.telemetry
    }

    /// Steps taken so far.
    pub fn steps(&self) -> u64 {
        self.clock.step
    }

    /// Simulated time now, s.
    #[inline]
    pub fn time_s(&self) -> f64 {
        self.clock.t_s
    }

    /// The step length, s.
    pub fn dt_s(&self) -> f64 {
        self.clock.dt_s
    }

    /// The step limit.
    pub fn max_steps(&self) -> u64 {
        self.clock.max_steps
    }

    /// Index of the vehicle with this name.
    pub fn id(&self, name: &str) -> Option<VehicleId> {
        self.vehicles.iter().position(|v| v.name == name)
    }

    /// Runs until every mission is complete or the time limit.
    pub fn run<O: Observer<D::State> + ?Sized>(
        &mut self,
        obs: &mut O,
    ) -> Result<StopReason, SimError> {
        loop {
            if let Some(reason) = self.step(obs)? {
                return Ok(reason);
            }
        }
    }

    /// Stages 1 and 2 of the current step (sense, estimate), unless they have
    /// run: a caller that flies a vehicle reads its measurements and estimate
    /// ([`Vehicle::measurements`], [`Vehicle::estimate`]) after this, then sets
    /// its command and calls [`World::step`].
    pub fn sense(&mut self) {
        if self.sensed {
            return;
        }
        self.neighbours.rebuild(&self.motion.poses);
        let scene = self
            .neighbours
            .scene(&self.motion.poses, self.clock.t_s, self.clock.dt_s)
            .with_obstacles(self.obstacles.as_deref())
            .believing(self.motion.believed(self.derived.navigated));
        schedule::each(&mut self.vehicles, |first, vehicles| {
            let poses = &scene.poses[first..first + vehicles.len()];
            for (k, (v, own)) in vehicles.iter_mut().zip(poses).enumerate() {
                sense::run(first + k, own, v, &scene);
                estimate::run(&scene.believed[first + k], v, &scene);
            }
        });
        self.sensed = true;
    }

    /// Takes one step; returns why the run stops, if it does after this step.
    pub fn step<O: Observer<D::State> + ?Sized>(
        &mut self,
        obs: &mut O,
    ) -> Result<Option<StopReason>, SimError> {
        if self.clock.step >= self.clock.max_steps {
            return Ok(Some(StopReason::TimeLimit));
        }
        let t_s = self.time_s();
        if self.derived.physical {
            self.run_stages::<true>(t_s);
        } else {
            self.run_stages::<false>(t_s);
        }
        // The states now become the step's start (what observers see); the
        // advance writes the new ones.
        let m = &mut self.motion;
        std::mem::swap(&mut m.states, &mut m.start_states);
        std::mem::swap(&mut m.poses, &mut m.start_poses);
        let finite = self.advance(t_s);
        self.navigate();
        self.sensed = false;
        let missions = self.observe(obs, t_s);
        self.clock.tick();
        if !finite {
            return Err(self.divergence());
        }
        if missions == Missions::Complete {
            return Ok(Some(StopReason::MissionComplete));
        }
        if self.clock.step >= self.clock.max_steps {
            return Ok(Some(StopReason::TimeLimit));
        }
        Ok(None)
    }

    /// The error for the first vehicle whose state it does not admit.
    fn divergence(&self) -> SimError {
        let (v, s) = self
            .vehicles
            .iter()
            .zip(&self.motion.states)
            .find(|(v, s)| !v.admits(s))
            .expect("some state is not admitted");
        let speed = v.speed_mps().filter(|u| !u.is_finite());
        let breach = v
            .dynamics
            .breach(s)
            .or(speed.map(|value| Breach::NonFinite {
                quantity: "u_mps",
                value,
            }));
        let mut state = s.components();
        if let Some(u) = v.speed_mps() {
            state.push(("u_mps", u));
        }
        SimError::Diverged {
            t_s: self.time_s(),
            vehicle: v.name.clone(),
            breach: breach.unwrap_or(Breach::NonFinite {
                quantity: "state",
                value: f64::NAN,
            }),
            state,
        }
    }

    /// The scene at the current step's start.
    pub fn scene(&self) -> Scene<'_> {
        self.neighbours
            .scene(&self.motion.poses, self.time_s(), self.clock.dt_s)
            .with_obstacles(self.obstacles.as_deref())
            .believing(self.believed_poses())
    }
}

/// A vehicle borrowed from its world for a change; the world re-derives what
/// depends on its vehicles when this is dropped.
pub struct VehicleMut<'a, D: Dynamics> {
    world: &'a mut World<D>,
    id: VehicleId,
}

impl<D: Dynamics> std::ops::Deref for VehicleMut<'_, D> {
    type Target = Vehicle<D>;
    fn deref(&self) -> &Vehicle<D> {
        &self.world.vehicles[self.id]
    }
}

impl<D: Dynamics> std::ops::DerefMut for VehicleMut<'_, D> {
    fn deref_mut(&mut self) -> &mut Vehicle<D> {
        &mut self.world.vehicles[self.id]
    }
}

impl<D: Dynamics> Drop for VehicleMut<'_, D> {
    fn drop(&mut self) {
        self.world.derive();
    }
}
