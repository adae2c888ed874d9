//! Dead reckoning, after the advance: each navigating vehicle's estimate of
//! its own position moves with the step's true displacement as its
//! [`Navigation`](crate::navigation::Navigation) measures it; the believed
//! poses are what its estimator and pilot see in the next step.

use crate::model::{Model, Pose};

use super::super::Arena;
use super::super::Sensors;
use super::super::motion::Motions;

impl<S> Motions<S> {
    /// The poses the vehicles believe they are at: `believed` when some
    /// vehicle navigates, else the true ones.
    #[inline]
    pub(in crate::sim) fn believed(&self, navigated: bool) -> &[Pose] {
        if navigated {
            &self.believed
        } else {
            &self.poses
        }
    }
}

impl<M: Model> Arena<M> {
    /// Whether some vehicle navigates (its believed pose set now), and
    /// whether the record keeps beliefs (some vehicle navigates or hears a
    /// modem).
    pub(in crate::sim) fn derive_beliefs(&mut self) -> (bool, bool) {
        let navigated = self.vehicles.iter().any(|v| v.navigation.is_some());
        if navigated {
            self.believe();
        }
        let hears = self
            .vehicles
            .iter()
            .any(|v| matches!(v.sensor, Some(Sensors::Modem(_) | Sensors::Fused(_))));
        (navigated, navigated || hears)
    }

    /// Every vehicle's believed pose from its true one and its navigation.
    pub(in crate::sim) fn believe(&mut self) {
        let m = &mut self.motion;
        for ((v, b), p) in self.vehicles.iter().zip(&mut m.believed).zip(&m.poses) {
            *b = v.navigation.as_ref().map_or(*p, |n| n.believe(p));
        }
    }

    /// Dead-reckons every navigating vehicle over the step just advanced
    /// (from `motion.start_poses` to `motion.poses`), if any.
    pub(in crate::sim) fn navigate(&mut self) {
        if !self.derived.navigated {
            return;
        }
        let dt_s = self.clock.dt_s;
        let m = &mut self.motion;
        for (i, v) in self.vehicles.iter_mut().enumerate() {
            if let Some(n) = &mut v.navigation {
                n.advance(&m.start_poses[i], &m.poses[i], dt_s);
            }
        }
        self.believe();
    }

    /// The poses the vehicles believe they are at now (the true ones for
    /// vehicles that do not navigate).
    pub fn believed_poses(&self) -> &[Pose] {
        self.motion.believed(self.derived.navigated)
    }
}
