//! A vehicle's sensor: the built-in kinds (the sonars, the modem, both) or
//! any other [`Sensor`]. It sits above the domains that implement the seam
//! (`sonar`, `modem`), which depend only on [`crate::sensor`].

use crate::model::Pose;
use crate::modem::{FusedSensor, Modem};
use crate::sensor::{Contact, Look, Measurements, Sensor};
use crate::sonar::{Fls, Gate};

/// A vehicle's sensor: the built-in kinds, or any other [`Sensor`].
#[derive(Debug)]
pub enum Sensors {
    /// The thesis's geometric sonar, or an ideal one ([`Gate`]).
    Gate(Gate),
    /// A forward-looking sonar ([`Fls`]).
    Fls(Box<Fls>),
    /// An acoustic modem hearing position reports ([`Modem`]).
    Modem(Box<Modem>),
    /// A forward-looking sonar and a modem ([`FusedSensor`]).
    Fused(Box<FusedSensor>),
    /// Any other sensor.
    Custom(Box<dyn Sensor>),
}

impl Sensors {
    /// The sensor as a [`Sensor`].
    #[inline]
    fn get(&self) -> &dyn Sensor {
        match self {
            Sensors::Gate(s) => s,
            Sensors::Fls(s) => s.as_ref(),
            Sensors::Modem(s) => s.as_ref(),
            Sensors::Fused(s) => s.as_ref(),
            Sensors::Custom(s) => s.as_ref(),
        }
    }
}

impl Sensor for Sensors {
    #[inline]
    fn sense(&mut self, look: &Look<'_>, out: &mut Measurements) {
        // The built-in kinds directly, so that the compiler sees their code.
        match self {
            Sensors::Gate(s) => s.sense(look, out),
            Sensors::Fls(s) => s.sense(look, out),
            Sensors::Modem(s) => s.sense(look, out),
            Sensors::Fused(s) => s.sense(look, out),
            Sensors::Custom(s) => s.sense(look, out),
        }
    }

    fn reach_m(&self) -> f64 {
        self.get().reach_m()
    }

    #[inline]
    fn in_view(&self, truth: &Contact, own: &Pose) -> bool {
        match self {
            Sensors::Gate(s) => s.in_view(truth, own),
            Sensors::Fls(s) => s.in_view(truth, own),
            Sensors::Modem(s) => s.in_view(truth, own),
            Sensors::Fused(s) => s.in_view(truth, own),
            Sensors::Custom(s) => s.in_view(truth, own),
        }
    }

    fn prepare(&mut self, others: usize, out: &mut Measurements) {
        match self {
            Sensors::Gate(s) => s.prepare(others, out),
            Sensors::Fls(s) => s.prepare(others, out),
            Sensors::Modem(s) => s.prepare(others, out),
            Sensors::Fused(s) => s.prepare(others, out),
            Sensors::Custom(s) => s.prepare(others, out),
        }
    }
}
