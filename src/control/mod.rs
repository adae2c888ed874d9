//! Heading control (thesis Ch. IV.C): pole placement, the sliding surface derived
//! from it, and the sliding-mode heading controller that turns a heading error
//! into a rudder angle; a second-order reference model that smooths a noisy
//! commanded angle; and the vertical counterpart, the sliding-mode depth
//! autopilot ([`SlidingModeDepth`]).

mod depth;
mod pole_placement;
mod reference;
mod sliding;
pub mod tanh;

pub use depth::{DepthParams, SlidingModeDepth};
pub use pole_placement::{ControlDesignError, ackermann};
pub use reference::AngleReference;
pub use sliding::{SlidingModeHeading, SlidingModeParams, SurfaceSign, sliding_surface};

/// What a pilot asks of its vehicle's actuators in one step (the actuate stage
/// limits it to what they can deliver).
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
