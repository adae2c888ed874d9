//! What a pilot asks of a vehicle's actuators in one step.

/// What a pilot asks of its vehicle's actuators in one step; the model's
/// actuators ([`Model::actuate`](super::Model::actuate)) limit it to what
/// they can deliver.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    /// Rudder angle, rad (for REMUS, B2 < 0: a positive rudder turns to port).
    pub rudder_rad: f64,
    /// Forward speed through the water, m/s.
    pub speed_mps: f64,
    /// Stern-plane angle, rad (positive pitches the nose down; 0 without a
    /// vertical plane).
    pub stern_rad: f64,
}
