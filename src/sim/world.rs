//! The world: vehicles in an arena, addressed by index, and the fixed-step loop.
//!
//! One step (thesis Appendix A's loop body), for every vehicle from the states at
//! the start of the step:
//! 1. guidance and control compute the command (rudder, speed);
//! 2. observers see the start-of-step states and what was computed;
//! 3. every state advances by the integration scheme;
//! 4. missions test their waypoint with the values of step 1;
//! 5. a non-finite state stops the run with the time and the vehicle.
//!
//! The loop touches only preallocated buffers.

use crate::control::SlidingModeHeading;
use crate::formation::RangeBearingFollower;
use crate::guidance::{LosGuidance, Progress};
use crate::model::{Command, SteeringDerivative, SteeringModel, VehicleState};
use crate::ocean::CurrentField;
use crate::sonar::{Contact, Sonar};

use super::integrator::{Integrator, advance};
use super::observer::{Observer, StepView, Telemetry};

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
        law: RangeBearingFollower,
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
    commands: Vec<Command>,
    telemetry: Vec<Telemetry>,
    current: CurrentField,
    integrator: Integrator,
    dt_s: f64,
    max_steps: u64,
    step: u64,
    missions_left: usize,
}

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
        let missions_left = vehicles
            .iter()
            .filter(|v| matches!(v.pilot, Pilot::Mission { .. }))
            .count();
        World {
            vehicles,
            states: initial,
            lag: vec![SteeringDerivative::default(); n],
            trig: vec![(1.0, 0.0); n],
            commands: vec![Command::default(); n],
            telemetry: vec![Telemetry::default(); n],
            current,
            integrator,
            dt_s,
            max_steps,
            step: 0,
            missions_left,
        }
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
        self.step as f64 * self.dt_s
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
    pub fn run(&mut self, obs: &mut dyn Observer) -> Result<StopReason, SimError> {
        loop {
            if let Some(reason) = self.step(obs)? {
                return Ok(reason);
            }
        }
    }

    /// Takes one step; returns why the run stops, if it does after this step.
    pub fn step(&mut self, obs: &mut dyn Observer) -> Result<Option<StopReason>, SimError> {
        if self.step >= self.max_steps {
            return Ok(Some(StopReason::TimeLimit));
        }
        let t_s = self.time_s();
        for (trig, s) in self.trig.iter_mut().zip(&self.states) {
            let (sin, cos) = s.psi_rad.sin_cos();
            *trig = (cos, sin);
        }
        self.command_all();
        obs.on_step(&StepView {
            step: self.step,
            t_s,
            states: &self.states,
            telemetry: &self.telemetry,
        });
        for i in 0..self.vehicles.len() {
            advance(
                self.integrator,
                &self.vehicles[i].model,
                &self.current,
                t_s,
                self.dt_s,
                &mut self.states[i],
                self.trig[i],
                self.commands[i],
                &mut self.lag[i],
            );
        }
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
        if let Some(i) = self.states.iter().position(|s| !s.is_finite()) {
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

    /// Step 1 of the loop: every vehicle's command from the start-of-step states.
    fn command_all(&mut self) {
        for i in 0..self.vehicles.len() {
            let own = self.states[i];
            let (cmd, tel) = match &mut self.vehicles[i].pilot {
                Pilot::Mission {
                    guidance,
                    autopilot,
                    speed_mps,
                } => {
                    let rudder = if guidance.is_finished() {
                        // After its last waypoint a vehicle holds its heading.
                        autopilot.rudder(own.r_radps, 0.0)
                    } else {
                        let o = guidance.guide(own.x_m, own.y_m, own.psi_rad);
                        autopilot.rudder(own.r_radps, o.psi_err_rad)
                    };
                    let cmd = Command {
                        rudder_rad: rudder,
                        speed_mps: *speed_mps,
                    };
                    let tel = Telemetry {
                        rudder_rad: rudder,
                        speed_mps: *speed_mps,
                        waypoint: guidance.active_waypoint() as u32,
                        ..Telemetry::default()
                    };
                    (cmd, tel)
                }
                Pilot::Follow { target, sonar, law } => {
                    let target_state = self.states[*target];
                    let truth = Contact::between(&own, &target_state);
                    let seen = sonar.sense(&truth, self.trig[i]);
                    let cmd = law.command(&own, self.trig[i], self.trig[*target], seen.as_ref());
                    let tel = Telemetry {
                        rudder_rad: cmd.rudder_rad,
                        speed_mps: cmd.speed_mps,
                        waypoint: 0,
                        range_m: truth.range_m,
                        bearing_rad: truth.bearing_rad,
                        contact: seen.is_some(),
                    };
                    (cmd, tel)
                }
            };
            self.commands[i] = cmd;
            self.telemetry[i] = tel;
        }
    }
}
