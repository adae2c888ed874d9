//! Vehicle models.
//!
//! [`Model`] is the seam a vehicle model plugs into: its [`State`] vector
//! (components declared once with [`state_vector!`](crate::state_vector)),
//! the actuators that turn a [`Command`] into the input its hull sees, and
//! the state's derivative. The thesis's vehicle is the first:
//! [`SteeringParams`] is a vehicle written as data (Table 2 of the thesis,
//! REMUS 100 by default), [`SteeringModel`] the horizontal-plane state-space
//! model built from it the way the appendix does, and [`Steering`] the
//! vehicle with its rudder; [`SteeringDepth`] adds the vertical plane
//! ([`VerticalModel`]: heave, pitch, depth) with the stern planes.
//! [`kinematics`] turns body velocities into north/east motion.
//!
//! The kinds of model a scenario names (`[vehicles.NAME.model] kind`) are
//! listed once, in the `models!` list at the end of this file, the default
//! first (`linear`, [`Linear`], the thesis's vehicle); [`KINDS`] names them
//! all. A kind is one file here and one entry there (docs/core.md, "Adding a
//! vehicle model").
//!
//! The actuators' physics: a control [`Surface`] (a deflection limit, and a
//! [`Fin`] servo's lag and rate limit) and [`Surge`], forward speed as a
//! state driven by thrust against drag and added mass, run with a body
//! model by [`Propelled`].

mod command;
mod depth;
mod dynamics;
mod fin;
mod horizontal;
mod kind;
mod kinematics;
mod pose;
mod propelled;
mod propulsion;
mod remus;
mod state;
mod steering;
mod surface;
mod vertical;

pub use command::Command;
pub use depth::{DepthInput, DepthState, SteeringDepth};
pub use dynamics::{ActuatorInfo, Applied, Breach, Model, SpeedInput};
pub use fin::{Fin, FinParams};
pub use horizontal::{Steering, SteeringInput, VehicleState};
pub use kind::{Assemble, KindVisitor, ModelKind, Parts};
pub use kinematics::kinematics;
pub use pose::{Pose, Start};
pub use propelled::{Propelled, PropelledState, SurgeState};
pub use propulsion::{PropulsionParams, Surge};
pub use remus::{MassMatrix, SpeedDependence, SteeringParams, SteeringSet, THESIS_SPEED_MPS};
pub use state::{Component, State, Vector};
pub use steering::{Envelope, SteadyTurn, SteeringDerivative, SteeringModel};
pub use surface::Surface;
pub use vertical::{SteadyDive, VerticalChoice, VerticalModel, VerticalParams, VerticalSet};

// The model kinds a scenario can name, the default first: one line a kind.
crate::models! {
    linear::Linear,
    nomoto::Nomoto,
}
