//! The simulation: vehicles in an arena ([`World`]), the fixed-step loop, the
//! integration schemes and the observers that see each step.

mod integrator;
mod observer;
mod sonar_pilot;
mod world;

pub use integrator::Integrator;
pub use observer::{NoObserver, Observer, PingView, StepView, Telemetry};
pub use sonar_pilot::{PingOutcome, SonarFollower};
pub use world::{FollowLaw, Pilot, SimError, StopReason, Vehicle, VehicleId, World};
