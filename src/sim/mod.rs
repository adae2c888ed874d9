//! The simulation: vehicles in an arena ([`World`]) and the fixed-step loop
//! that runs a pipeline of stages over them.
//!
//! One step, from the states at its start (thesis Appendix A's loop body):
//!
//! 1. **sense** (`stages::sense`): each follower's true geometry to its
//!    target, then its [`Sensor`](crate::sensor::Sensor)'s look at the
//!    start-of-step scene gives [`Measurements`](crate::sensor::Measurements);
//! 2. **estimate** (`stages::estimate`): its
//!    [`Estimator`](crate::tracking::Estimator) turns them into an estimate of
//!    its target;
//! 3. **command** (`stages::command`): each [`Pilot`] (a mission's LOS
//!    guidance and autopilot, a follow law fed by the estimate, or a command
//!    set from outside) gives the commanded speed and rudder, which a
//!    vehicle's obstacle [`Avoidance`](crate::avoidance::Avoidance), fed by
//!    its own sonar, bends away from what its map holds;
//! 4. **actuate** (`stages::actuate`): the command limited to what the
//!    actuators deliver; a fin servo moves the rudder toward it over the step
//!    (lag and rate limit), and propulsion's speed controller turns the
//!    commanded speed into thrust;
//! 5. **advance** (`stages::advance`): every state moves through the
//!    [`Integrator`] under its vehicle's [`Model`](crate::model::Model),
//!    the input and the current; with propulsion, its speed is a state
//!    advanced with the others ([`Propelled`](crate::model::Propelled));
//! 6. **observe** (`stages::observe`): the [`Observer`]s see every sensor's
//!    delivery, the step (each start-of-step state with what was computed from
//!    it, its [`Telemetry`]) and the waypoints reached; then a non-finite state
//!    stops the run with the time and the vehicle, and the run ends when every
//!    mission is complete or at the time limit.
//!
//! Why this order: the appendix computes every command from the states at the
//! step's start and only then updates them, so no vehicle sees another's
//! new state within a step (stages 1-4 of one vehicle read only the
//! start-of-step scene, and run vehicle by vehicle, on all cores for a fleet,
//! with results independent of the thread count). Its lagged Euler then moves
//! the dynamic states (sway, yaw rate, heading) with the derivative of the
//! *previous* step: a rudder commanded in step i changes the heading from step
//! i + 2, a one-step lag the thesis's figures contain.
//!
//! A world whose vehicles all have ideal actuators (the appendix's: the
//! rudder is the saturated command and the speed is set directly) runs the
//! stages without the actuators' dynamics and records no commanded values
//! ([`Telemetry::rudder_cmd_rad`] and the rest stay NaN): one check a step
//! chooses between the two forms of the loop, so the thesis's loop pays
//! nothing for physical actuators.
//!
//! The loop touches only preallocated buffers.

mod arena;
use arena::Arena;
mod error;
mod integrator;
mod motion;
mod observer;
mod pilot;
mod schedule;
mod sensors;
mod stages;
mod vehicle;
mod work;
mod world;

pub use crate::spatial::VehicleId;
pub use arena::Settings;
pub use error::{SimError, StopReason};
pub use integrator::{Integrator, Motion};
pub use observer::{MeasurementView, NoObserver, Observer, StateRows, StepView, Telemetry};
pub use pilot::{
    Controller, Decision, Fault, Follow, FollowLaw, Mission, Outside, Pilot, Situation,
};
pub use sensors::Sensors;
pub use vehicle::{Role, Vehicle};
pub use world::{Features, VehicleMut, World};
