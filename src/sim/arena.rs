//! The world of one model: vehicles in an arena, addressed by index, their
//! models, states and inputs, and the step that runs the stages over them.
//! [`World`](super::World) holds one behind its model-free face; below it the
//! loop is generic and monomorphised, so a model's step pays nothing for the
//! erasure.

use std::sync::Arc;

use crate::model::{Breach, Model, Pose, State, Vector};
use crate::obstacle::Obstacles;
use crate::ocean::{CurrentField, Seabed};
use crate::scene::{Neighbours, Scene};
use crate::sensor::Sensor;

use super::error::{SimError, StopReason};
use super::integrator::Integrator;
use super::observer::{Observer, Telemetry};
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

/// Vehicles of model `M`, their states, the ocean and the clock.
#[derive(Debug)]
pub(super) struct Arena<M: Model> {
    pub vehicles: Vec<Vehicle>,
    pub models: Vec<M>,
    pub motion: Motions<M::State>,
    pub inputs: Vec<M::Input>,
    pub telemetry: Vec<Telemetry>,
    pub current: CurrentField,
    pub integrator: Integrator,
    pub clock: Clock,
    pub neighbours: Neighbours,
    pub derived: Derived,
    /// The world's obstacles (what the sonars see; no pilot reads them).
    pub obstacles: Option<Arc<Obstacles>>,
    /// The seabed (what altitudes are measured from).
    pub seabed: Option<Arc<Seabed>>,
    /// The current step's sense and estimate stages have run.
    pub sensed: bool,
}

impl<M: Model> Arena<M> {
    /// An arena of these vehicles with their models at their initial states.
    pub fn new(vehicles: Vec<(Vehicle, M, M::State)>, settings: Settings) -> Arena<M> {
        let n = vehicles.len();
        let mut list = Vec::with_capacity(n);
        let mut models = Vec::with_capacity(n);
        let mut states = Vec::with_capacity(n);
        for (v, m, s) in vehicles {
            list.push(v);
            models.push(m);
            states.push(s);
        }
        let poses: Vec<Pose> = states.iter().map(State::pose).collect();
        let mut arena = Arena {
            vehicles: list,
            models,
            motion: Motions {
                lags: vec![M::State::default(); n],
                velocities: vec![(0.0, 0.0); n],
                start_states: states.clone(),
                start_poses: poses.clone(),
                believed: poses.clone(),
                states,
                poses,
            },
            inputs: vec![M::Input::default(); n],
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
            seabed: None,
            sensed: false,
        };
        arena.derive();
        arena
    }

    /// Recomputes what the world derives from its vehicles: the reach of its
    /// neighbour queries, whether slots need velocities over ground (computed
    /// now if so), and the sensors' buffer sizes.
    pub fn derive(&mut self) {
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
            let t_s = self.clock.t_s;
            let m = &mut self.motion;
            for (i, model) in self.models.iter().enumerate() {
                let p = &m.poses[i];
                let c = self.current.at(p.x_m, p.y_m, t_s);
                m.velocities[i] = model.velocity_over_ground(&m.states[i], p, &self.inputs[i], c);
            }
        }
        let (navigated, believes) = self.derive_beliefs();
        let physical = self.models.iter().any(M::is_physical);
        self.derived = Derived {
            needs_velocity,
            navigated,
            believes,
            physical,
        };
    }

    /// Stages 1 and 2 of the current step (sense, estimate), unless they have
    /// run.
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
        schedule::each(&mut self.vehicles[..], |first, vehicles| {
            let poses = &scene.poses[first..first + vehicles.len()];
            for (k, (v, own)) in vehicles.iter_mut().zip(poses).enumerate() {
                sense::run(first + k, own, v, &scene);
                estimate::run(&scene.believed[first + k], v, &scene);
            }
        });
        self.sensed = true;
    }

    /// Takes one step; returns why the run stops, if it does after this step.
    pub fn step(&mut self, obs: &mut dyn Observer) -> Result<Option<StopReason>, SimError> {
        if self.clock.step >= self.clock.max_steps {
            return Ok(Some(StopReason::TimeLimit));
        }
        let t_s = self.clock.t_s;
        if let Some((i, f)) = self.run_stages(t_s) {
            self.sensed = false;
            return Err(SimError::Controller {
                t_s,
                vehicle: self.vehicles[i].name.clone(),
                message: f.0,
            });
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

    /// Runs until every mission is complete or the time limit.
    pub fn run(&mut self, obs: &mut dyn Observer) -> Result<StopReason, SimError> {
        loop {
            if let Some(reason) = self.step(obs)? {
                return Ok(reason);
            }
        }
    }

    /// The error for the first vehicle whose state its model does not admit.
    fn divergence(&self) -> SimError {
        let (i, (model, s)) = self
            .models
            .iter()
            .zip(&self.motion.states)
            .enumerate()
            .find(|(_, (m, s))| !m.admits(s))
            .expect("some state is not admitted");
        SimError::Diverged {
            t_s: self.clock.t_s,
            vehicle: self.vehicles[i].name.clone(),
            breach: model.breach(s).unwrap_or(Breach::NonFinite {
                quantity: "state",
                value: f64::NAN,
            }),
            state: s.components(),
        }
    }

    /// The scene at the current step's start.
    pub fn scene(&self) -> Scene<'_> {
        self.neighbours
            .scene(&self.motion.poses, self.clock.t_s, self.clock.dt_s)
            .with_obstacles(self.obstacles.as_deref())
            .believing(self.motion.believed(self.derived.navigated))
    }
}
