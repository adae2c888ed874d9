//! What a vehicle's stages hand each other within a step.

use crate::control::Command;
use crate::guidance::Progress;
use crate::sensor::{ContactState, Measurements, TargetTruth};

/// What a vehicle's stages hand each other within a step.
#[derive(Debug, Default)]
pub(super) struct Work {
    /// Its target at the step's start: the true geometry, and whether it is
    /// in the sensor's view.
    pub truth: Option<TargetTruth>,
    /// The sensor's delivery.
    pub measurements: Measurements,
    /// The pilot's command.
    pub command: Command,
    /// The heading the pilot steered for, rad (NaN when it steered for none).
    pub heading_cmd_rad: f64,
    /// The contact state the pilot reports.
    pub contact: ContactState,
    /// A mission's active waypoint this step (1-based), else 0.
    pub waypoint: u32,
    /// A mission's waypoint test this step.
    pub progress: Option<Progress>,
    /// The depth commanded this step, m (0 without a vertical plane).
    pub depth_cmd_m: f64,
}
