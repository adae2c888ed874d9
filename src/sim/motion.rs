//! What the world keeps of its vehicles' motion, and what it derives from
//! its vehicles.

use crate::model::Pose;

/// Every vehicle's motion, by id.
#[derive(Debug, Clone)]
pub(super) struct Motions<S> {
    /// States now.
    pub states: Vec<S>,
    /// The lagged-Euler memory (the last step's rates).
    pub lags: Vec<S>,
    /// Poses of the states now.
    pub poses: Vec<Pose>,
    /// Velocities over ground now (with the last step's input), when a slot
    /// needs them; else zero.
    pub velocities: Vec<(f64, f64)>,
    /// States at the start of the step just taken (what observers see).
    pub start_states: Vec<S>,
    /// Their poses.
    pub start_poses: Vec<Pose>,
    /// The poses the vehicles believe they are at now, while some navigates.
    pub believed: Vec<Pose>,
}

/// What the world derives from its vehicles, recomputed whenever one changes
/// ([`World::vehicle_mut`], [`World::set_command`]), never patched.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Derived {
    /// Some follower's slot moves with its target's course over ground.
    pub needs_velocity: bool,
    /// Some vehicle navigates: scenes carry `Motions::believed` (`stages::navigate`).
    pub navigated: bool,
    /// The record keeps own position estimates and reports received.
    pub believes: bool,
    /// Some vehicle has an actuator with dynamics (a fin servo, propulsion):
    /// the step runs the actuators' dynamics and records the commands.
    pub physical: bool,
}
