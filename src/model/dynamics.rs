//! The seam every vehicle model plugs into: a state vector, the input it takes,
//! and the state's time derivative (Fossen, *Handbook of Marine Craft
//! Hydrodynamics and Motion Control*, 2011, Ch. 7: `xdot = f(x, u, t)`).
//!
//! The integrator (`sim::Integrator`) knows nothing of a model's fields: it
//! adds, scales and splits [`State`]s and asks [`Dynamics::derivative`] for
//! rates. The stages of a step see a vehicle through its [`Pose`], which every
//! state provides.

use std::fmt::Debug;
use std::ops::{Add, Div, Mul};

/// Where a vehicle is and how it turns, as sensors, pilots and observers see it:
/// position (X north, Y east, m), heading clockwise from north (rad, not
/// wrapped) with its cosine and sine, and yaw rate (rad/s); with a vertical
/// plane, depth, pitch, heave and pitch rate (zero without). Derived from the
/// state once per step ([`State::pose`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// North, m.
    pub x_m: f64,
    /// East, m.
    pub y_m: f64,
    /// Heading, rad, clockwise from north.
    pub psi_rad: f64,
    /// cos(psi).
    pub cos_psi: f64,
    /// sin(psi).
    pub sin_psi: f64,
    /// Yaw rate, rad/s.
    pub r_radps: f64,
    /// Depth, m, positive down (0 for a model without a vertical plane).
    pub z_m: f64,
    /// Pitch, rad, positive nose up.
    pub theta_rad: f64,
    /// cos(theta).
    pub cos_theta: f64,
    /// sin(theta).
    pub sin_theta: f64,
    /// Heave velocity, m/s, positive down.
    pub w_mps: f64,
    /// Pitch rate, rad/s.
    pub q_radps: f64,
}

impl Default for Pose {
    fn default() -> Self {
        Pose {
            x_m: 0.0,
            y_m: 0.0,
            psi_rad: 0.0,
            cos_psi: 1.0,
            sin_psi: 0.0,
            r_radps: 0.0,
            z_m: 0.0,
            theta_rad: 0.0,
            cos_theta: 1.0,
            sin_theta: 0.0,
            w_mps: 0.0,
            q_radps: 0.0,
        }
    }
}

impl Pose {
    /// The heading's (cos, sin).
    #[inline]
    pub fn trig(&self) -> (f64, f64) {
        (self.cos_psi, self.sin_psi)
    }

    /// The pitch's (cos, sin).
    #[inline]
    pub fn pitch_trig(&self) -> (f64, f64) {
        (self.cos_theta, self.sin_theta)
    }
}

/// What the actuators deliver to the hull over one step (held constant over
/// it): the rudder angle, the forward speed through the water, and the stern
/// planes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Input {
    /// Rudder angle, rad (what it does is the model's: for REMUS, B2 < 0, a
    /// positive rudder turns to port).
    pub rudder_rad: f64,
    /// Forward speed through the water U, m/s.
    pub speed_mps: f64,
    /// Stern-plane angle, rad (a model without a vertical plane ignores it).
    pub stern_rad: f64,
}

/// A model's state vector: the vector space the integrator works in, and the
/// pose it places the vehicle at.
///
/// A rate (a state's time derivative) has the same type. `+`, `* h` and `/ n`
/// act component by component.
pub trait State:
    Copy
    + Debug
    + Default
    + PartialEq
    + Send
    + Sync
    + Add<Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + 'static
{
    /// The pose at this state (one cosine and sine of the heading).
    fn pose(&self) -> Pose;

    /// The appendix's lagged Euler (thesis Appendix A): the rate whose
    /// kinematic components (positions) are those of `now` and whose dynamic
    /// components (velocities, attitude) are those of `before`, the rate of the
    /// previous step.
    fn lagged(now: &Self, before: &Self) -> Self;

    /// True when every component is finite.
    fn is_finite(&self) -> bool;

    /// Each component's name (with its unit) and value, for reports.
    fn components(&self) -> Vec<(&'static str, f64)>;
}

/// A vehicle's equations of motion.
pub trait Dynamics: Debug + Send + Sync {
    /// The state vector.
    type State: State;

    /// `d state / dt` at `state` (whose pose is `pose`, computed once by the
    /// caller) under `input`, with the water moving at `current_mps` (north,
    /// east) over ground.
    fn derivative(
        &self,
        state: &Self::State,
        pose: &Pose,
        input: &Input,
        current_mps: (f64, f64),
    ) -> Self::State;

    /// Whether `state` is one the vehicle can be in: finite, and within the
    /// model's physical envelope. The world stops a run as diverged when it is
    /// not ([`Dynamics::breach`] says why).
    fn admits(&self, state: &Self::State) -> bool {
        state.is_finite()
    }

    /// Why `state` is not admitted, if it is not.
    fn breach(&self, state: &Self::State) -> Option<Breach> {
        state
            .components()
            .into_iter()
            .find(|(_, v)| !v.is_finite())
            .map(|(quantity, value)| Breach::NonFinite { quantity, value })
    }

    /// The velocity over ground at `state` under `input`, m/s (north, east):
    /// the position part of [`Dynamics::derivative`].
    fn velocity_over_ground(
        &self,
        state: &Self::State,
        pose: &Pose,
        input: &Input,
        current_mps: (f64, f64),
    ) -> (f64, f64);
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
