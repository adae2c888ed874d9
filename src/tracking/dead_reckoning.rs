//! A modem follower's estimator: the newest position report of the target,
//! dead-reckoned to the present with the velocity it carries.
//!
//! ```text
//! p(t) = p_r + v_r (t - t_r)        for t - t_r <= coast_s
//! p(t) = p_r + v_r coast_s          after: lost, the estimate stops
//! ```
//!
//! Reports arrive late (travel and airtime) and out of their own order is
//! possible in principle: each is taken at its own time stamp `t_r`, and one
//! older than the report held is discarded, so a late packet never moves the
//! estimate back in time.

use crate::model::Pose;
use crate::sensor::{Contact, Measurements, Report};

use super::{ContactState, Estimate, Estimator, TargetEstimate};

/// Dead reckoning from the newest report.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeadReckoning {
    coast_s: f64,
    held: Option<Report>,
    out: TargetEstimate,
}

impl DeadReckoning {
    /// An estimator that holds a report for up to `coast_s` seconds.
    pub fn new(coast_s: f64) -> DeadReckoning {
        DeadReckoning {
            coast_s,
            held: None,
            out: TargetEstimate::default(),
        }
    }

    /// The report it reckons from.
    pub fn held(&self) -> Option<&Report> {
        self.held.as_ref()
    }
}

impl Estimator for DeadReckoning {
    #[inline]
    fn update(&mut self, t_s: f64, _dt_s: f64, own: &Pose, m: &Measurements) {
        let mut fresh = false;
        for r in &m.reports {
            if self.held.is_none_or(|h| r.t_s > h.t_s) {
                self.held = Some(*r);
                fresh = true;
            }
        }
        let Some(r) = self.held else {
            self.out.contact = ContactState::Unseen;
            return;
        };
        let age_s = t_s - r.t_s;
        let lost = age_s > self.coast_s;
        let dt = age_s.min(self.coast_s);
        let e = Estimate {
            t_s,
            x_m: r.x_m + r.vx_mps * dt,
            y_m: r.y_m + r.vy_mps * dt,
            vx_mps: r.vx_mps,
            vy_mps: r.vy_mps,
        };
        let (dx, dy) = (e.x_m - own.x_m, e.y_m - own.y_m);
        let relative = Contact {
            range_m: (dy * dy + dx * dx).sqrt(),
            bearing_rad: crate::angle::atan2(dy, dx) - own.psi_rad,
            dx_m: dx,
            dy_m: dy,
            // A report carries a horizontal position only.
            dz_m: 0.0,
        };
        self.out.state = Some(e);
        self.out.lost = lost;
        self.out.relative = (!lost).then_some(relative);
        self.out.estimated = Some(relative);
        self.out.contact = if lost {
            ContactState::Unseen
        } else if fresh {
            ContactState::Reported
        } else {
            ContactState::Reckoned
        };
    }

    #[inline]
    fn estimate(&self) -> &TargetEstimate {
        &self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{State, VehicleState};

    fn report(t_s: f64, x_m: f64, vx_mps: f64) -> Report {
        Report {
            from: 0,
            t_s,
            x_m,
            y_m: 5.0,
            psi_rad: 0.0,
            vx_mps,
            vy_mps: -0.5,
        }
    }

    fn with(reports: &[Report]) -> Measurements {
        let mut m = Measurements::default();
        m.reports.extend_from_slice(reports);
        m
    }

    #[test]
    fn a_report_is_reckoned_forward_with_its_velocity_then_stops() {
        let own = VehicleState::default().pose();
        let mut d = DeadReckoning::new(10.0);
        d.update(0.0, 0.5, &own, &Measurements::default());
        assert_eq!(d.estimate().contact, ContactState::Unseen);
        assert!(d.estimate().state.is_none());
        // Sent at 2 s from x = 10 at 1.5 m/s north, 0.5 m/s west; heard at 3 s.
        d.update(3.0, 0.5, &own, &with(&[report(2.0, 10.0, 1.5)]));
        let e = d.estimate();
        assert_eq!(e.contact, ContactState::Reported);
        let s = e.state.unwrap();
        assert_eq!((s.x_m, s.y_m), (11.5, 4.5));
        let c = e.relative.unwrap();
        assert!((c.range_m - (11.5f64 * 11.5 + 4.5 * 4.5).sqrt()).abs() < 1e-12);
        // 7 s later, no report: 10 + 1.5 x 8.
        d.update(10.0, 0.5, &own, &Measurements::default());
        assert_eq!(d.estimate().contact, ContactState::Reckoned);
        assert_eq!(d.estimate().state.unwrap().x_m, 22.0);
        // Past the coast: lost, held at 10 s after the report.
        d.update(20.0, 0.5, &own, &Measurements::default());
        let e = d.estimate();
        assert!(e.lost && e.relative.is_none());
        assert_eq!(e.state.unwrap().x_m, 25.0);
    }

    #[test]
    fn an_older_report_arriving_late_is_discarded() {
        let own = VehicleState::default().pose();
        let mut d = DeadReckoning::new(10.0);
        d.update(5.0, 0.5, &own, &with(&[report(4.0, 0.0, 1.0)]));
        d.update(6.0, 0.5, &own, &with(&[report(3.0, 100.0, 1.0)]));
        assert_eq!(d.held().unwrap().t_s, 4.0);
        assert_eq!(d.estimate().state.unwrap().x_m, 2.0);
        assert_eq!(d.estimate().contact, ContactState::Reckoned);
        // Of two in one step the newer wins, whatever their order.
        d.update(
            7.0,
            0.5,
            &own,
            &with(&[report(6.5, 50.0, 0.0), report(6.0, 9.0, 0.0)]),
        );
        assert_eq!(d.held().unwrap().x_m, 50.0);
    }
}
