//! Vehicle dynamics.
//!
//! [`SteeringParams`] is a vehicle written as data (Table 2 of the thesis, REMUS 100
//! by default); [`SteeringModel`] is the horizontal-plane state-space model built
//! from it the way the appendix does; [`kinematics`] turns body velocities into
//! north/east motion.

mod kinematics;
mod remus;
mod steering;

pub use kinematics::kinematics;
pub use remus::{MassMatrix, SpeedDependence, SteeringParams};
pub use steering::{SteeringDerivative, SteeringModel};

/// The state of one vehicle in the horizontal plane.
///
/// Position in metres (X north, Y east), heading `psi` in radians clockwise from
/// north, sway velocity `v` in m/s (positive to starboard), yaw rate `r` in rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct VehicleState {
    /// North position, m.
    pub x_m: f64,
    /// East position, m.
    pub y_m: f64,
    /// Heading, rad, clockwise from north (not wrapped).
    pub psi_rad: f64,
    /// Sway velocity, m/s.
    pub v_mps: f64,
    /// Yaw rate, rad/s.
    pub r_radps: f64,
}

impl VehicleState {
    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.x_m.is_finite()
            && self.y_m.is_finite()
            && self.psi_rad.is_finite()
            && self.v_mps.is_finite()
            && self.r_radps.is_finite()
    }
}

/// What a vehicle's autopilot asks of its actuators in one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    /// Rudder angle, rad (positive turns to starboard for REMUS's sign convention
    /// through B; the model decides what it does).
    pub rudder_rad: f64,
    /// Forward speed through the water, m/s.
    pub speed_mps: f64,
}
