//! Stage 3, command: the vehicle's controller (its mission, its follow law
//! fed by the estimate, a caller's command, or a controller of the caller's)
//! decides the commanded speed and rudder; a vehicle with obstacle avoidance
//! then feeds its map with its sonar's delivery and bends that command away
//! from what the map holds.

use crate::model::Pose;
use crate::scene::Scene;
use crate::spatial::VehicleId;
use crate::tracking::{Estimator, NO_ESTIMATE};

use super::super::Vehicle;
use super::super::pilot::{Fault, Situation};

/// Commands vehicle `me`, at `own`; a controller's fault is the step's.
#[inline]
pub(in crate::sim) fn run(
    me: VehicleId,
    own: &Pose,
    v: &mut Vehicle,
    scene: &Scene<'_>,
) -> Result<(), Fault> {
    let estimate = v
        .estimator
        .as_ref()
        .map_or(&NO_ESTIMATE, Estimator::estimate);
    let d = &mut v.work.decision;
    d.heading_cmd_rad = f64::NAN;
    d.contact = estimate.contact;
    let situation = Situation {
        me,
        own,
        estimate,
        scene,
    };
    v.pilot.decide(&situation, d)?;
    if let Some(a) = &mut v.avoidance {
        let w = &mut v.work;
        a.sense(own, &w.measurements, estimate);
        if v.pilot.held().is_none() {
            let d = &mut w.decision;
            a.steer(own, d.heading_cmd_rad, &mut d.command);
        }
    }
    Ok(())
}
