//! Stage 3, command: the vehicle's pilot (its mission, its follow law fed by
//! the estimate, or the caller's command) decides the commanded speed and
//! rudder; a vehicle with obstacle avoidance then feeds its map with its
//! sonar's delivery and bends that command away from what the map holds.

use crate::model::{Dynamics, Pose};
use crate::scene::Scene;
use crate::spatial::VehicleId;
use crate::tracking::{Estimator, NO_ESTIMATE};

use super::super::{Pilot, Vehicle};

/// Commands vehicle `me`, at `own`.
#[inline]
pub(in crate::sim) fn run<D: Dynamics>(
    me: VehicleId,
    own: &Pose,
    v: &mut Vehicle<D>,
    scene: &Scene<'_>,
) {
    let est = v
        .estimator
        .as_ref()
        .map_or(&NO_ESTIMATE, Estimator::estimate);
    v.work.heading_cmd_rad = f64::NAN;
    v.pilot.command(me, own, est, scene, &mut v.work);
    if let Some(a) = &mut v.avoidance {
        let w = &mut v.work;
        a.sense(own, &w.measurements, est);
        if !matches!(v.pilot, Pilot::Outside(_)) {
            a.steer(own, w.heading_cmd_rad, &mut w.command);
        }
    }
}
