//! Stage 4, actuate: the command limited to what the vehicle's actuators
//! deliver, held over the step.
//!
//! Ideal actuators (the appendix's) deliver the saturated command. A fin
//! servo ([`Fin`](crate::model::Fin)) moves the rudder toward the saturated
//! command over the step, and the hull sees its mean angle over the step; in
//! a run with depth the stern planes have a servo of their own, the same.
//! Propulsion's speed controller turns the commanded speed into the step's
//! thrust from the speed at the step's start; the advance then moves the
//! speed with the other states.

use crate::model::{Dynamics, Input};

use super::super::Vehicle;

/// The input vehicle `v` gets for its command from ideal actuators.
#[inline]
pub(in crate::sim) fn run<D: Dynamics>(v: &Vehicle<D>, input: &mut Input) {
    *input = v.actuators.deliver(&v.work.command);
}

/// The input vehicle `v` gets for its command, its actuators' dynamics
/// advanced over the step: the rudder the fin's mean angle, the speed (with
/// propulsion) the speed at the step's start, with the step's thrust set.
#[inline]
pub(in crate::sim) fn physical<D: Dynamics>(v: &mut Vehicle<D>, input: &mut Input) {
    let c = v.work.command;
    let a = &mut v.actuators;
    let rudder = a.saturate(c.rudder_rad);
    input.rudder_rad = match &mut a.fin {
        Some(fin) => fin.step(rudder),
        None => rudder,
    };
    input.stern_rad = match &mut a.stern_fin {
        Some(fin) => fin.step(c.stern_rad),
        None => c.stern_rad,
    };
    let speed = c.speed_mps.clamp(0.0, a.max_speed_mps);
    input.speed_mps = match &mut v.propulsion {
        Some(p) => {
            p.thrust_n = p.surge.thrust(speed, p.speed_mps);
            p.speed_mps
        }
        None => speed,
    };
}
