//! One vehicle as the world holds it: its pilot, and what a follower has
//! besides (its target and slot, its sensor, its estimator), its obstacle
//! avoidance and its navigation. Its model (dynamics and actuators) is the
//! world's, beside it ([`World::new`](super::World::new)).

use crate::avoidance::Avoidance;
use crate::formation::SlotGeometry;
use crate::navigation::Navigation;
use crate::sensor::Measurements;
use crate::spatial::VehicleId;
use crate::tracking::{Estimator, Estimators, NO_ESTIMATE, TargetEstimate};

use super::Sensors;
use super::pilot::Pilot;
use super::work::Work;

/// A follower's place in the formation: the vehicle it follows and where it
/// should be relative to it (for the record: the truth of its slot, its true
/// range and bearing; its pilot has its own copy of what it steers for).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Role {
    /// The vehicle followed.
    pub target: VehicleId,
    /// Where the follower should be.
    pub slot: SlotGeometry,
}

/// One vehicle.
#[derive(Debug)]
pub struct Vehicle {
    /// Name, unique in the world.
    pub name: String,
    /// What commands it.
    pub pilot: Pilot,
    /// A follower's target and slot.
    pub role: Option<Role>,
    /// Its sensor.
    pub sensor: Option<Sensors>,
    /// Its estimator of its target, fed by the sensor.
    pub estimator: Option<Estimators>,
    /// Its obstacle avoidance, fed by its own sonar.
    pub avoidance: Option<Box<Avoidance>>,
    /// Its dead reckoning of its own position (None: it knows where it is).
    pub navigation: Option<Navigation>,
    pub(super) work: Work,
}

impl Vehicle {
    /// A vehicle with no role, sensor or estimator.
    pub fn new(name: impl Into<String>, pilot: Pilot) -> Self {
        Vehicle {
            name: name.into(),
            pilot,
            role: None,
            sensor: None,
            estimator: None,
            avoidance: None,
            navigation: None,
            work: Work::default(),
        }
    }

    /// With a target and slot.
    pub fn with_role(mut self, role: Role) -> Self {
        self.role = Some(role);
        self
    }

    /// With a sensor.
    pub fn with_sensor(mut self, sensor: Sensors) -> Self {
        self.sensor = Some(sensor);
        self
    }

    /// With an estimator.
    pub fn with_estimator(mut self, estimator: Estimators) -> Self {
        self.estimator = Some(estimator);
        self
    }

    /// With obstacle avoidance.
    pub fn with_avoidance(mut self, avoidance: Avoidance) -> Self {
        self.avoidance = Some(Box::new(avoidance));
        self
    }

    /// With this dead reckoning of its own position.
    pub fn with_navigation(mut self, navigation: Navigation) -> Self {
        self.navigation = Some(navigation);
        self
    }

    /// The measurements its sensor delivered in the current step (empty before
    /// the step's sense stage, or with no sensor).
    pub fn measurements(&self) -> &Measurements {
        &self.work.measurements
    }

    /// Its estimator's estimate of its target in the current step (after the
    /// step's estimate stage; [`NO_ESTIMATE`] with no estimator).
    #[inline]
    pub fn estimate(&self) -> &TargetEstimate {
        self.estimator
            .as_ref()
            .map_or(&NO_ESTIMATE, Estimator::estimate)
    }
}
