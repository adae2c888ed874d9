//! Formation keeping (thesis Ch. IV.E): follower laws that turn what the
//! follower senses of its target into a speed and a rudder command.

mod range_bearing;

pub use range_bearing::{FollowParams, RangeBearingFollower, SpeedHeading};
