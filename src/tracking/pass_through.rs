//! The thesis's estimator: none. A geometric sensor's exact fix of the target
//! is what the follower steers by, as the appendix feeds its law.

use crate::model::Pose;
use crate::sensor::Measurements;

use super::{ContactState, Estimator, TargetEstimate};

/// Passes the step's first fix on: `Direct` when there is one, `Unseen` when not.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PassThrough {
    est: TargetEstimate,
}

impl Estimator for PassThrough {
    #[inline]
    fn update(&mut self, _t_s: f64, _dt_s: f64, own: &Pose, m: &Measurements) {
        let fix = m.fixes.first().map(|f| f.contact);
        self.est.z_m = fix.map(|c| own.z_m + c.dz_m);
        self.est.contact = if fix.is_some() {
            ContactState::Direct
        } else {
            ContactState::Unseen
        };
        self.est.relative = fix;
    }

    #[inline]
    fn estimate(&self) -> &TargetEstimate {
        &self.est
    }
}
