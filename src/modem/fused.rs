//! A fused follower's sensors: a forward-looking sonar and a modem on one
//! vehicle.

use crate::model::Pose;
use crate::sensor::{Contact, Look, Measurements, Sensor};
use crate::sonar::Fls;

use super::Modem;

/// An FLS and a modem. Every step it delivers (the modem listens every step)
/// and says whether the sonar pinged ([`Measurements::pinged`]); the sonar's
/// detections and the modem's reports share the step's measurements.
#[derive(Debug, Clone)]
pub struct FusedSensor {
    /// The sonar.
    pub fls: Fls,
    /// The modem.
    pub modem: Modem,
}

impl Sensor for FusedSensor {
    fn sense(&mut self, look: &Look<'_>, out: &mut Measurements) {
        self.fls.sense(look, out);
        self.modem.hear(look, out);
        out.delivered = true;
        out.t_s = look.scene.t_s;
    }

    /// The sonar's reach (the modem hears through the scene's poses).
    fn reach_m(&self) -> f64 {
        self.fls.reach_m()
    }

    /// In view of the sonar.
    fn in_view(&self, truth: &Contact, own: &Pose) -> bool {
        self.fls.in_view(truth, own)
    }

    fn prepare(&mut self, others: usize, out: &mut Measurements) {
        self.fls.prepare(others, out);
        self.modem.prepare(others, out);
    }
}
