//! Formation keeping (thesis Ch. IV.E): follower laws that turn what the
//! follower senses of its target into a speed and a rudder command, and
//! formation templates that expand into followers and slots.

mod range_bearing;
mod slot;
mod template;

pub use range_bearing::{FollowParams, RangeBearingFollower, SpeedHeading};
pub use slot::{
    AlphaBeta, AvoidanceParams, SlotFollower, SlotFrame, SlotLawParams, TargetEstimate,
};
pub use template::{FormationSpec, Template};
