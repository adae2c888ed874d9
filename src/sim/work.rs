//! What a vehicle's stages hand each other within a step.

use crate::sensor::{Measurements, TargetTruth};

use super::pilot::Decision;

/// What a vehicle's stages hand each other within a step.
#[derive(Debug, Default)]
pub(super) struct Work {
    /// Its target at the step's start: the true geometry, and whether it is
    /// in the sensor's view.
    pub truth: Option<TargetTruth>,
    /// The sensor's delivery.
    pub measurements: Measurements,
    /// What its controller decided.
    pub decision: Decision,
}
