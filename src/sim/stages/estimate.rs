//! Stage 2, estimate: the vehicle's estimator turns this step's measurements
//! (delivered or not) into its estimate of its target.

use crate::model::Pose;
use crate::scene::Scene;
use crate::tracking::Estimator;

use super::super::Vehicle;

/// Estimates for the vehicle at `own`.
#[inline]
pub(in crate::sim) fn run(own: &Pose, v: &mut Vehicle, scene: &Scene<'_>) {
    if let Some(e) = &mut v.estimator {
        e.update(scene.t_s, scene.dt_s, own, &v.work.measurements);
    }
}
