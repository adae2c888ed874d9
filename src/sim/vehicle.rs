//! One vehicle as the world holds it: its dynamics, its pilot, and what a
//! follower has besides (its target and slot, its sensor, its estimator), with
//! the actuators' limits.

use crate::control::Command;
use crate::formation::SlotGeometry;
use crate::model::{Dynamics, Input};
use crate::navigation::Navigation;
use crate::sensor::{Measurements, Sensors};
use crate::spatial::VehicleId;
use crate::tracking::{Estimator, Estimators, NO_ESTIMATE, TargetEstimate};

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

/// What the actuators can deliver: the command is limited to these.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuators {
    /// Largest rudder angle, rad (infinite: no limit, as the appendix's follower).
    pub rudder_limit_rad: f64,
    /// Largest forward speed, m/s (infinite: no limit).
    pub max_speed_mps: f64,
}

impl Default for Actuators {
    fn default() -> Self {
        Actuators {
            rudder_limit_rad: f64::INFINITY,
            max_speed_mps: f64::INFINITY,
        }
    }
}

impl Actuators {
    /// The input delivered for `command`: the rudder saturated at its limit
    /// (sign kept), the speed clamped to [0, max].
    #[inline]
    pub fn deliver(&self, command: &Command) -> Input {
        let d = command.rudder_rad;
        Input {
            rudder_rad: if d.abs() > self.rudder_limit_rad {
                self.rudder_limit_rad * d.signum()
            } else {
                d
            },
            speed_mps: command.speed_mps.clamp(0.0, self.max_speed_mps),
        }
    }
}

/// One vehicle.
#[derive(Debug)]
pub struct Vehicle<D: Dynamics> {
    /// Name, unique in the world.
    pub name: String,
    /// Its equations of motion.
    pub dynamics: D,
    /// What commands it.
    pub pilot: Pilot,
    /// A follower's target and slot.
    pub role: Option<Role>,
    /// Its sensor.
    pub sensor: Option<Sensors>,
    /// Its estimator of its target, fed by the sensor.
    pub estimator: Option<Estimators>,
    /// Its actuators' limits.
    pub actuators: Actuators,
    /// Its dead reckoning of its own position (None: it knows where it is).
    pub navigation: Option<Navigation>,
    pub(super) work: Work,
}

impl<D: Dynamics> Vehicle<D> {
    /// A vehicle with no role, sensor or estimator, and unlimited actuators.
    pub fn new(name: impl Into<String>, dynamics: D, pilot: Pilot) -> Self {
        Vehicle {
            name: name.into(),
            dynamics,
            pilot,
            role: None,
            sensor: None,
            estimator: None,
            actuators: Actuators::default(),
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

    /// With these actuator limits.
    pub fn with_actuators(mut self, actuators: Actuators) -> Self {
        self.actuators = actuators;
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
