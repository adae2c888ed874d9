//! The seam every vehicle model plugs into ([`Model`]): a state vector, the
//! actuators that turn a command into the input the hull sees, and the
//! state's time derivative (Fossen, *Handbook of Marine Craft Hydrodynamics
//! and Motion Control*, 2011, Ch. 7: `xdot = f(x, u, t)`).
//!
//! The integrator (`sim::Integrator`) knows nothing of a model's fields: it
//! adds, scales and splits [`State`]s and asks [`Model::derivative`] for
//! rates. The stages of a step see a vehicle through its [`Pose`], which every
//! state provides, and its actuators through [`Applied`].

use std::fmt::Debug;

use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

use super::command::Command;
use super::pose::{Pose, Start};
use super::propulsion::Surge;
use super::state::{State, Vector};

/// What a vehicle's actuators delivered over a step, in the vocabulary
/// every model shares: what the record's common columns and the effort
/// statistics read, whatever the model's own input is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Applied {
    /// Rudder angle the hull saw over the step, rad (with a fin servo, the
    /// fin's mean angle).
    pub rudder_rad: f64,
    /// Forward speed through the water, m/s (with propulsion, the speed at
    /// the step's start, a state).
    pub speed_mps: f64,
    /// Stern-plane angle, rad (0 for a model without a vertical plane).
    pub stern_rad: f64,
    /// The propeller's thrust over the step, N (NaN without propulsion).
    pub thrust_n: f64,
    /// The work the thrust did over the step, J (NaN without propulsion):
    /// the thrust times the distance run through the water.
    pub thrust_work_j: f64,
}

impl Default for Applied {
    fn default() -> Self {
        Applied {
            rudder_rad: 0.0,
            speed_mps: 0.0,
            stern_rad: 0.0,
            thrust_n: f64::NAN,
            thrust_work_j: f64::NAN,
        }
    }
}

/// A vehicle's actuators as the statistics describe them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorInfo {
    /// The rudder's deflection limit, rad (infinite: none, as the appendix's
    /// follower).
    pub rudder_limit_rad: f64,
    /// The rudder servo's deflection limit, rad, when the rudder is a servo
    /// (None: ideal, the rudder is the saturated command).
    pub servo_limit_rad: Option<f64>,
    /// Whether the speed is a state driven by thrust.
    pub propulsion: bool,
    /// The surge model the propulsive energy is priced with: the vehicle's
    /// own with propulsion, else Prestero's at the vehicle's mass.
    pub surge: Surge,
}

/// A vehicle model: the equations of motion of its state and the actuators
/// (control surfaces, propulsion) that turn a pilot's [`Command`] into the
/// input its hull sees (Fossen's vehicles: `u_control` in, the actuators'
/// own state `u_actual` inside; *Handbook of Marine Craft Hydrodynamics and
/// Motion Control*, 2021, Ch. 9).
///
/// A step calls [`Model::actuate`] once, then the integrator calls
/// [`Model::derivative`] (once or more) with that input held over the step,
/// then [`Model::settle`]. A model is one per vehicle, so its actuators'
/// state is its own.
pub trait Model: Debug + Clone + Send + Sync + 'static {
    /// The state vector the integrator advances.
    type State: State;
    /// What the hull sees over a step.
    type Input: Copy + Debug + Default + Send + Sync + 'static;

    /// The state of the vehicle at `start`.
    fn initial_state(&self, start: &Start) -> Self::State;

    /// The input over the step starting at `state` for `command`: the
    /// command limited to what the actuators deliver, their dynamics (a fin
    /// servo's lag and rate limit, a speed controller's thrust) advanced
    /// over the step.
    fn actuate(&mut self, command: &Command, state: &Self::State) -> Self::Input;

    /// `d state / dt` at `state` (whose pose is `pose`, computed once by the
    /// caller) under `input`, with the water moving at `current_mps` (north,
    /// east) over ground.
    fn derivative(
        &self,
        state: &Self::State,
        pose: &Pose,
        input: &Self::Input,
        current_mps: (f64, f64),
    ) -> Self::State;

    /// The velocity over ground at `state` under `input`, m/s (north, east):
    /// the position part of [`Model::derivative`].
    fn velocity_over_ground(
        &self,
        state: &Self::State,
        pose: &Pose,
        input: &Self::Input,
        current_mps: (f64, f64),
    ) -> (f64, f64);

    /// After the advance to `state`: closes what the actuators account for
    /// over a step (the thrust's work), resetting a component that counts
    /// within a step.
    #[inline]
    fn settle(&mut self, _state: &mut Self::State) {}

    /// What the actuators delivered over the step with `input` from `state`.
    fn applied(&self, input: &Self::Input, state: &Self::State) -> Applied;

    /// The actuators, as the statistics describe them.
    fn actuators(&self) -> ActuatorInfo;

    /// Whether an actuator has dynamics (a servo, propulsion): a world with
    /// one records the commands beside what was applied.
    fn is_physical(&self) -> bool;

    /// The forward speed through the water at `state`, when it is a state
    /// (propulsion), m/s.
    #[inline]
    fn speed_state_mps(&self, _state: &Self::State) -> Option<f64> {
        None
    }

    /// The linear steering plant `xdot = A x + B delta` on `[v, r, psi]`
    /// that the heading autopilots are designed on (thesis Ch. IV.C). A
    /// model without sway gives its sway row, column and input zero: the
    /// design is then on `[r, psi]`
    /// ([`has_no_sway`](crate::control::has_no_sway)).
    fn heading_plant(&self) -> (Matrix3<f64>, Vector3<f64>);

    /// The linear vertical plant on `[w, q, theta, z]` that the depth
    /// autopilot is designed on, for a model with a vertical plane.
    fn depth_plant(&self) -> Option<(Matrix4<f64>, Vector4<f64>)> {
        None
    }

    /// Whether `state` is one the vehicle can be in: finite, and within the
    /// model's physical envelope. The world stops a run as diverged when it is
    /// not ([`Model::breach`] says why).
    fn admits(&self, state: &Self::State) -> bool {
        state.is_finite()
    }

    /// Why `state` is not admitted, if it is not.
    fn breach(&self, state: &Self::State) -> Option<Breach> {
        Breach::non_finite(state)
    }
}

/// An input with a forward speed through the water, which propulsion
/// ([`Propelled`](super::Propelled)) sets from its surge state.
pub trait SpeedInput: Copy {
    /// The forward speed through the water, m/s.
    fn speed_mps(&self) -> f64;
    /// The input with forward speed `u_mps`.
    fn with_speed(self, u_mps: f64) -> Self;
}

/// Why a state is not one a vehicle can be in.
#[derive(Debug, Clone, PartialEq)]
pub enum Breach {
    /// A component is NaN or infinite.
    NonFinite {
        /// Its name (with unit).
        quantity: &'static str,
        /// Its value.
        value: f64,
    },
    /// A component is beyond what the vehicle can do.
    Beyond {
        /// Its name (with unit).
        quantity: &'static str,
        /// Its value.
        value: f64,
        /// The largest magnitude the vehicle can reach.
        limit: f64,
        /// Where the limit comes from.
        why: &'static str,
    },
}

impl Breach {
    /// The first non-finite component of `state`, if any.
    pub fn non_finite<V: Vector>(state: &V) -> Option<Breach> {
        let mut found = None;
        state.visit(&mut |c, value| {
            if found.is_none() && !value.is_finite() {
                found = Some(Breach::NonFinite {
                    quantity: c.name,
                    value,
                });
            }
        });
        found
    }

    /// The first of `(quantity, value, limit, why)` whose magnitude is beyond
    /// its limit, if any.
    pub fn beyond(checks: &[(&'static str, f64, f64, &'static str)]) -> Option<Breach> {
        checks
            .iter()
            .find(|(_, value, limit, _)| value.abs() > *limit)
            .map(|&(quantity, value, limit, why)| Breach::Beyond {
                quantity,
                value,
                limit,
                why,
            })
    }
}

impl std::fmt::Display for Breach {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Breach::NonFinite { quantity, value } => {
                write!(f, "a non-finite state ({quantity} = {value})")
            }
            Breach::Beyond {
                quantity,
                value,
                limit,
                why,
            } => write!(
                f,
                "a state no vehicle can reach ({quantity} = {value:.6e}, beyond +/-{limit:.4}: {why})"
            ),
        }
    }
}
