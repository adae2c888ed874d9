//! Heading control (thesis Ch. IV.C): pole placement, the sliding surface derived
//! from it, and the sliding-mode heading controller that turns a heading error
//! into a rudder angle.

mod pole_placement;
mod sliding;

pub use pole_placement::{ControlDesignError, ackermann};
pub use sliding::{SlidingModeHeading, SlidingModeParams, sliding_surface};
