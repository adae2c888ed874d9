//! A fused follower's estimator: its sonar's track near, its modem's
//! report filter far away and while the sonar has no track.
//!
//! ```text
//! sonar target track confirmed (tracking, coasting)  -> the sonar's estimate
//! else a modem report taken and not past its coast   -> the modem's (reported, reckoned)
//! else                                               -> the sonar's (tentative, no track: search)
//! ```
//!
//! The sonar measures the target relative to the follower, so near it its
//! estimate carries neither vehicle's navigation error nor the channel's
//! delay; the modem's carries both but reaches past the sonar's range. Flying
//! the law on the modem's estimate brings the follower back to its slot,
//! where the tracker names the track nearest the slot as the target
//! ([`Tracker`]): that is the reacquisition.

use crate::model::Pose;
use crate::sensor::Measurements;

use super::{ContactState, Estimator, ReportFilter, TargetEstimate, Tracker};

/// The sonar's tracker and the modem's report filter, one of them used.
#[derive(Debug, Clone)]
pub struct Fused {
    tracker: Box<Tracker>,
    modem: ReportFilter,
    out: TargetEstimate,
}

impl Fused {
    /// The fused estimator of this tracker and report filter.
    pub fn new(tracker: Tracker, modem: ReportFilter) -> Fused {
        Fused {
            tracker: Box::new(tracker),
            modem,
            out: TargetEstimate::default(),
        }
    }

    /// The sonar's tracker.
    pub fn tracker(&self) -> &Tracker {
        &self.tracker
    }

    /// The modem's report filter.
    pub fn modem(&self) -> &ReportFilter {
        &self.modem
    }
}

impl Estimator for Fused {
    fn update(&mut self, t_s: f64, dt_s: f64, own: &Pose, m: &Measurements) {
        self.tracker.update_pinged(t_s, own, m, m.pinged);
        self.modem.update(t_s, dt_s, own, m);
        let sonar = *self.tracker.estimate();
        let modem = self.modem.estimate();
        let heard = modem.state.is_some() && !modem.lost;
        self.out = if matches!(
            sonar.contact,
            ContactState::Tracking | ContactState::Coasting
        ) {
            // The sonar measures no depth: the reports' while they come.
            TargetEstimate {
                z_m: if heard { modem.z_m } else { None },
                ..sonar
            }
        } else if heard {
            TargetEstimate {
                dropped: sonar.dropped,
                last_known: sonar.last_known,
                used: sonar.used,
                ..*modem
            }
        } else {
            sonar
        };
    }

    fn estimate(&self) -> &TargetEstimate {
        &self.out
    }
}
