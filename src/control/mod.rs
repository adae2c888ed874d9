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
pub use sliding::{
    SlidingModeHeading, SlidingModeParams, SurfaceSign, has_no_sway, sliding_surface,
};

pub use crate::model::Command;
