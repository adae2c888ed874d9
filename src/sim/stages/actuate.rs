//! Stage 4, actuate: the command limited to what the vehicle's actuators
//! deliver, held over the step ([`Model::actuate`]).
//!
//! Ideal actuators (the appendix's) deliver the saturated command. A fin
//! servo ([`Fin`](crate::model::Fin)) moves the rudder toward the saturated
//! command over the step, and the hull sees its mean angle over the step; in
//! a run with depth the stern planes have a servo of their own, the same.
//! Propulsion's speed controller turns the commanded speed into the step's
//! thrust from the speed at the step's start; the advance then moves the
//! speed with the other states.

use crate::model::Model;

use super::super::Vehicle;

/// The input vehicle `v` of model `model`, at `state`, gets for its command.
#[inline]
pub(in crate::sim) fn run<M: Model>(model: &mut M, v: &Vehicle, state: &M::State) -> M::Input {
    model.actuate(&v.work.decision.command, state)
}
