//! The world, whatever its vehicles' model: one type for the command line,
//! the writers and the Python binding, over an arena of one model
//! ([`Arena`]), whose loop is generic and monomorphised.

use std::sync::Arc;

use crate::control::Command;
use crate::model::{ActuatorInfo, Model, Pose};
use crate::obstacle::Obstacles;
use crate::ocean::Seabed;
use crate::scene::Scene;
use crate::spatial::VehicleId;

use super::arena::{Arena, Clock, Settings};
use super::error::{SimError, StopReason};
use super::observer::{Observer, StateRows, Telemetry};
use super::pilot::{Outside, Pilot};
use super::vehicle::Vehicle;

/// What a world has beyond its vehicles' motion, which decides what its
/// record holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Features {
    /// Some vehicle has an actuator with dynamics (a servo, propulsion): the
    /// commands are recorded beside what was applied.
    pub physical: bool,
    /// Some vehicle navigates by dead reckoning or hears a modem: where each
    /// believes it is, and the reports it received, are recorded.
    pub believes: bool,
    /// The model has a vertical plane (depth, pitch, stern planes).
    pub vertical: bool,
    /// The world has a seabed (altitudes are recorded).
    pub seabed: bool,
}

/// What the world asks of an arena, whatever its model.
trait Stepper: std::fmt::Debug + Send + Sync {
    fn step(&mut self, obs: &mut dyn Observer) -> Result<Option<StopReason>, SimError>;
    fn run(&mut self, obs: &mut dyn Observer) -> Result<StopReason, SimError>;
    fn sense(&mut self);
    fn derive(&mut self);
    fn vehicles(&self) -> &[Vehicle];
    fn vehicles_mut(&mut self) -> &mut [Vehicle];
    fn poses(&self) -> &[Pose];
    fn velocities(&self) -> &[(f64, f64)];
    fn believed_poses(&self) -> &[Pose];
    fn telemetry(&self) -> &[Telemetry];
    fn clock(&self) -> &Clock;
    fn scene(&self) -> Scene<'_>;
    fn states(&self) -> &dyn StateRows;
    fn actuators(&self, id: VehicleId) -> ActuatorInfo;
    fn speed_state(&self, id: VehicleId) -> Option<f64>;
    fn features(&self) -> Features;
    fn obstacles(&self) -> Option<&Arc<Obstacles>>;
    fn set_obstacles(&mut self, o: Option<Arc<Obstacles>>);
    fn seabed(&self) -> Option<&Arc<Seabed>>;
    fn set_seabed(&mut self, s: Option<Arc<Seabed>>);
}

impl<M: Model> Stepper for Arena<M> {
    fn step(&mut self, obs: &mut dyn Observer) -> Result<Option<StopReason>, SimError> {
        Arena::step(self, obs)
    }
    fn run(&mut self, obs: &mut dyn Observer) -> Result<StopReason, SimError> {
        Arena::run(self, obs)
    }
    fn sense(&mut self) {
        Arena::sense(self)
    }
    fn derive(&mut self) {
        Arena::derive(self)
    }
    fn vehicles(&self) -> &[Vehicle] {
        &self.vehicles
    }
    fn vehicles_mut(&mut self) -> &mut [Vehicle] {
        &mut self.vehicles
    }
    fn poses(&self) -> &[Pose] {
        &self.motion.poses
    }
    fn velocities(&self) -> &[(f64, f64)] {
        &self.motion.velocities
    }
    fn believed_poses(&self) -> &[Pose] {
        Arena::believed_poses(self)
    }
    fn telemetry(&self) -> &[Telemetry] {
        &self.telemetry
    }
    fn clock(&self) -> &Clock {
        &self.clock
    }
    fn scene(&self) -> Scene<'_> {
        Arena::scene(self)
    }
    fn states(&self) -> &dyn StateRows {
        &self.motion.states
    }
    fn actuators(&self, id: VehicleId) -> ActuatorInfo {
        self.models[id].actuators()
    }
    fn speed_state(&self, id: VehicleId) -> Option<f64> {
        self.models[id].speed_state_mps(&self.motion.states[id])
    }
    fn features(&self) -> Features {
        Features {
            physical: self.derived.physical,
            believes: self.derived.believes,
            vertical: self
                .models
                .first()
                .is_some_and(|m| m.depth_plant().is_some()),
            seabed: self.seabed.is_some(),
        }
    }
    fn obstacles(&self) -> Option<&Arc<Obstacles>> {
        self.obstacles.as_ref()
    }
    fn set_obstacles(&mut self, o: Option<Arc<Obstacles>>) {
        self.obstacles = o;
    }
    fn seabed(&self) -> Option<&Arc<Seabed>> {
        self.seabed.as_ref()
    }
    fn set_seabed(&mut self, s: Option<Arc<Seabed>>) {
        self.seabed = s;
    }
}

/// Vehicles, their models and states, the ocean and the clock.
#[derive(Debug)]
pub struct World {
    arena: Box<dyn Stepper>,
}

impl World {
    /// A world of these vehicles, each with its model at its initial state.
    pub fn new<M: Model>(vehicles: Vec<(Vehicle, M, M::State)>, settings: Settings) -> World {
        World {
            arena: Box::new(Arena::new(vehicles, settings)),
        }
    }

    /// The same world with these obstacles in it (what the sonars see; no
    /// pilot reads them).
    pub fn with_obstacles(mut self, obstacles: Obstacles) -> World {
        let o = (!obstacles.is_empty()).then(|| Arc::new(obstacles));
        self.arena.set_obstacles(o);
        self
    }

    /// The same world over this seabed (altitudes are measured from it).
    pub fn with_seabed(mut self, seabed: Option<Seabed>) -> World {
        self.arena.set_seabed(seabed.map(Arc::new));
        self
    }

    /// The world's obstacles, if it has any.
    pub fn obstacles(&self) -> Option<&Obstacles> {
        self.arena.obstacles().map(|o| &**o)
    }

    /// A shared handle on them (for an observer that measures clearances).
    pub fn obstacles_shared(&self) -> Option<Arc<Obstacles>> {
        self.arena.obstacles().cloned()
    }

    /// The seabed, if the world has one.
    pub fn seabed(&self) -> Option<&Seabed> {
        self.arena.seabed().map(|s| &**s)
    }

    /// The vehicles, in arena order.
    pub fn vehicles(&self) -> &[Vehicle] {
        self.arena.vehicles()
    }

    /// One vehicle, to change its parts between steps; what the world derives
    /// from its vehicles is recomputed when the guard is dropped.
    pub fn vehicle_mut(&mut self, id: VehicleId) -> VehicleMut<'_> {
        VehicleMut { world: self, id }
    }

    /// Flies vehicle `id` from outside from now on: its controller becomes
    /// [`Outside`] with this command, held until the next call. Its sensor
    /// and estimator go on, for the caller to read. A vehicle already flown
    /// from outside only takes the new command (nothing is re-derived).
    pub fn set_command(&mut self, id: VehicleId, command: Command) {
        if let Some(c) = self.arena.vehicles_mut()[id].pilot.held_mut() {
            *c = command;
            return;
        }
        self.set_controller(id, Box::new(Outside(command)));
    }

    /// Flies vehicle `id` with `controller` from now on (its sensor and
    /// estimator go on, feeding it).
    pub fn set_controller(&mut self, id: VehicleId, controller: Pilot) {
        self.vehicle_mut(id).pilot = controller;
    }

    /// The vehicles' states, as their model declares them.
    pub fn states(&self) -> &dyn StateRows {
        self.arena.states()
    }

    /// Current poses, in arena order.
    pub fn poses(&self) -> &[Pose] {
        self.arena.poses()
    }

    /// The poses the vehicles believe they are at now (the true ones for
    /// vehicles that do not navigate).
    pub fn believed_poses(&self) -> &[Pose] {
        self.arena.believed_poses()
    }

    /// Vehicle `id`'s distance from its slot now, m (NaN for a vehicle that
    /// holds none): the slot of its follow law ([`SlotGeometry::of`] its
    /// target's pose and velocity over ground), the one the record's
    /// `slot_x_m`, `slot_y_m` and the summary's slot error are of, at the
    /// current state rather than at the last step's start.
    ///
    /// [`SlotGeometry::of`]: crate::formation::SlotGeometry::of
    pub fn slot_error_m(&self, id: VehicleId) -> f64 {
        let Some(role) = self.vehicles()[id].role else {
            return f64::NAN;
        };
        let poses = self.poses();
        let (own, target) = (&poses[id], &poses[role.target]);
        let (x, y) = role
            .slot
            .of(own, target, self.arena.velocities()[role.target]);
        let t = Telemetry {
            slot_x_m: x,
            slot_y_m: y,
            ..Telemetry::default()
        };
        t.slot_error_m(own.x_m, own.y_m)
    }

    /// Vehicle `id`'s distance to the nearest other vehicle now, m (infinite
    /// when alone), measured as the separation statistics measure it ([`Pose::distance_m`]).
    pub fn nearest_other_m(&self, id: VehicleId) -> f64 {
        let poses = self.poses();
        poses
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != id)
            .map(|(_, p)| poses[id].distance_m(p))
            .fold(f64::INFINITY, f64::min)
    }

    /// What each vehicle computed in the last step.
    pub fn telemetry(&self) -> &[Telemetry] {
        self.arena.telemetry()
    }

    /// Vehicle `id`'s actuators, as the statistics describe them.
    pub fn actuators(&self, id: VehicleId) -> ActuatorInfo {
        self.arena.actuators(id)
    }

    /// Vehicle `id`'s forward speed through the water, when it is a state
    /// (propulsion), m/s.
    pub fn speed_state_mps(&self, id: VehicleId) -> Option<f64> {
        self.arena.speed_state(id)
    }

    /// What the world has beyond its vehicles' motion.
    pub fn features(&self) -> Features {
        self.arena.features()
    }

    /// Steps taken so far.
    pub fn steps(&self) -> u64 {
        self.arena.clock().step
    }

    /// Simulated time now, s.
    #[inline]
    pub fn time_s(&self) -> f64 {
        self.arena.clock().t_s
    }

    /// The step length, s.
    pub fn dt_s(&self) -> f64 {
        self.arena.clock().dt_s
    }

    /// The step limit.
    pub fn max_steps(&self) -> u64 {
        self.arena.clock().max_steps
    }

    /// Index of the vehicle with this name.
    pub fn id(&self, name: &str) -> Option<VehicleId> {
        self.vehicles().iter().position(|v| v.name == name)
    }

    /// Runs until every mission is complete or the time limit.
    pub fn run(&mut self, obs: &mut dyn Observer) -> Result<StopReason, SimError> {
        self.arena.run(obs)
    }

    /// Stages 1 and 2 of the current step (sense, estimate), unless they have
    /// run: a caller that flies a vehicle reads its measurements and estimate
    /// ([`Vehicle::measurements`], [`Vehicle::estimate`]) after this, then sets
    /// its command and calls [`World::step`].
    pub fn sense(&mut self) {
        self.arena.sense()
    }

    /// Takes one step; returns why the run stops, if it does after this step.
    pub fn step(&mut self, obs: &mut dyn Observer) -> Result<Option<StopReason>, SimError> {
        self.arena.step(obs)
    }

    /// The scene at the current step's start.
    pub fn scene(&self) -> Scene<'_> {
        self.arena.scene()
    }
}

/// A vehicle borrowed from its world for a change; the world re-derives what
/// depends on its vehicles when this is dropped.
pub struct VehicleMut<'a> {
    world: &'a mut World,
    id: VehicleId,
}

impl std::ops::Deref for VehicleMut<'_> {
    type Target = Vehicle;
    fn deref(&self) -> &Vehicle {
        &self.world.vehicles()[self.id]
    }
}

impl std::ops::DerefMut for VehicleMut<'_> {
    fn deref_mut(&mut self) -> &mut Vehicle {
        &mut self.world.arena.vehicles_mut()[self.id]
    }
}

impl Drop for VehicleMut<'_> {
    fn drop(&mut self) {
        self.world.arena.derive();
    }
}
