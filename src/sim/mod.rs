//! The simulation: vehicles in an arena ([`World`]), the fixed-step loop, the
//! integration schemes and the observers that see each step.

mod grid;
mod integrator;
mod observer;
mod sonar_pilot;
mod world;

pub use grid::Grid;
pub use integrator::Integrator;
pub use observer::{NoObserver, Observer, PingView, StepView, Telemetry};
pub use sonar_pilot::SonarFollower;
pub use world::{Pilot, SimError, StopReason, Vehicle, VehicleId, World};
