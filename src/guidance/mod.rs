//! Guidance (thesis Ch. IV.D): waypoint missions flown with line-of-sight (LOS)
//! guidance and a look-ahead ("rabbit") cross-track correction.

mod los;

pub use los::{CrossTrack, LosGuidance, LosOutput, MissionParams, Progress};
