//! One vehicle as the world holds it: its dynamics, its pilot, and what a
//! follower has besides (its target and slot, its sensor, its estimator), with
//! its actuators (their limits, and a fin servo) and its propulsion (surge as
//! a state, when its speed is not set directly).

use crate::avoidance::Avoidance;
use crate::control::Command;
use crate::formation::SlotGeometry;
use crate::model::{Dynamics, Fin, Input, Surge, SurgeState};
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

/// What the actuators can deliver: the command is limited to these, and
/// with a fin servo the rudder follows it with a lag and a rate limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuators {
    /// Largest rudder angle, rad (infinite: no limit, as the appendix's follower).
    pub rudder_limit_rad: f64,
    /// Largest forward speed, m/s (infinite: no limit).
    pub max_speed_mps: f64,
    /// The rudder's servo (None: ideal, the rudder is the saturated command,
    /// as in the appendix).
    pub fin: Option<Fin>,
    /// The stern planes' servo, in a run with a vertical plane and physical
    /// actuators (None: the planes are the depth autopilot's command).
    pub stern_fin: Option<Fin>,
}

impl Default for Actuators {
    fn default() -> Self {
        Actuators {
            rudder_limit_rad: f64::INFINITY,
            max_speed_mps: f64::INFINITY,
            fin: None,
            stern_fin: None,
        }
    }
}

impl Actuators {
    /// The input delivered for `command`: the rudder saturated at its limit
    /// (sign kept), the speed clamped to [0, max], the stern planes as
    /// commanded (the depth autopilot limits them).
    #[inline]
    pub fn deliver(&self, command: &Command) -> Input {
        Input {
            rudder_rad: self.saturate(command.rudder_rad),
            speed_mps: command.speed_mps.clamp(0.0, self.max_speed_mps),
            stern_rad: command.stern_rad,
        }
    }

    /// The rudder `d` saturated at the limit.
    #[inline]
    pub fn saturate(&self, d: f64) -> f64 {
        if d.abs() > self.rudder_limit_rad {
            self.rudder_limit_rad * d.signum()
        } else {
            d
        }
    }

    /// Whether the rudder is a servo with dynamics (not the command itself).
    pub fn is_physical(&self) -> bool {
        self.fin.is_some()
    }
}

/// A vehicle's propulsion: its surge model and speed controller
/// ([`Surge`]), and its forward speed through the water, a state that the
/// thrust drives (advanced with the vehicle's other states).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Propulsion {
    /// The surge model and speed controller.
    pub surge: Surge,
    /// The speed now, m/s.
    pub(super) speed_mps: f64,
    /// The lagged-Euler memory of the surge (the last step's rate).
    pub(super) lag: SurgeState,
    /// The thrust of the step under way, N.
    pub(super) thrust_n: f64,
}

impl Propulsion {
    /// Propulsion by `surge`, the vehicle moving at `speed_mps`.
    pub fn new(surge: Surge, speed_mps: f64) -> Propulsion {
        Propulsion {
            surge,
            speed_mps,
            lag: SurgeState::default(),
            thrust_n: 0.0,
        }
    }

    /// The forward speed through the water now, m/s.
    pub fn speed_mps(&self) -> f64 {
        self.speed_mps
    }

    /// The thrust of the last step, N.
    pub fn thrust_n(&self) -> f64 {
        self.thrust_n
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
    /// Its actuators.
    pub actuators: Actuators,
    /// Its propulsion (None: its speed is the command, set directly, as in
    /// the appendix).
    pub propulsion: Option<Propulsion>,
    /// Its obstacle avoidance, fed by its own sonar.
    pub avoidance: Option<Box<Avoidance>>,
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
            propulsion: None,
            avoidance: None,
            navigation: None,
            work: Work::default(),
        }
    }

    /// The same vehicle with other dynamics.
    pub fn with_dynamics<E: Dynamics>(self, dynamics: E) -> Vehicle<E> {
        Vehicle {
            name: self.name,
            dynamics,
            pilot: self.pilot,
            role: self.role,
            sensor: self.sensor,
            estimator: self.estimator,
            actuators: self.actuators,
            propulsion: self.propulsion,
            avoidance: self.avoidance,
            navigation: self.navigation,
            work: self.work,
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

    /// With these actuator limits.
    pub fn with_actuators(mut self, actuators: Actuators) -> Self {
        self.actuators = actuators;
        self
    }

    /// With this propulsion.
    pub fn with_propulsion(mut self, propulsion: Propulsion) -> Self {
        self.propulsion = Some(propulsion);
        self
    }

    /// Whether an actuator of the vehicle has dynamics: a fin servo or
    /// propulsion.
    pub fn is_physical(&self) -> bool {
        self.actuators.is_physical() || self.propulsion.is_some()
    }

    /// Whether `state` (with its speed, with propulsion) is one the vehicle
    /// can be in ([`Dynamics::admits`], and a finite speed).
    #[inline]
    pub(super) fn admits(&self, state: &D::State) -> bool {
        self.dynamics.admits(state) && self.speed_mps().is_none_or(f64::is_finite)
    }

    /// Its forward speed through the water now, when it is a state (with
    /// propulsion), m/s.
    pub fn speed_mps(&self) -> Option<f64> {
        self.propulsion.as_ref().map(Propulsion::speed_mps)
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
