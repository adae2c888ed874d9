//! Stage 1, sense: the true geometry to the vehicle's target (what a
//! geometric sensor reports and the record keeps), then its sensor's look at
//! the scene.

use crate::model::Pose;
use crate::scene::Scene;
use crate::sensor::{Contact, Look, Sensor, TargetTruth};
use crate::spatial::VehicleId;

use super::super::Vehicle;

/// Senses for vehicle `me`, at `own`.
#[inline]
pub(in crate::sim) fn run(me: VehicleId, own: &Pose, v: &mut Vehicle, scene: &Scene<'_>) {
    let target = v.role.as_ref().map(|r| {
        let contact = Contact::between(own, &scene.poses[r.target]);
        let in_view = v.sensor.as_ref().is_some_and(|s| s.in_view(&contact, own));
        TargetTruth {
            id: r.target,
            contact,
            in_view,
        }
    });
    let w = &mut v.work;
    w.truth = target;
    if let Some(sensor) = &mut v.sensor {
        w.measurements.clear();
        sensor.sense(&Look { me, scene, target }, &mut w.measurements);
    }
}
