//! Guidance (thesis Ch. IV.D): waypoint missions flown with line-of-sight (LOS)
//! guidance and a look-ahead ("rabbit") cross-track correction; and the depth
//! a vehicle holds ([`DepthPilot`]).

mod depth;
mod los;

pub use depth::{DepthPilot, DepthTarget};
pub use los::{CrossTrack, LosGuidance, LosOutput, MissionParams, Progress};
