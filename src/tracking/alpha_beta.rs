//! An alpha-beta (g-h) filter of the target's world position from exact fixes
//! (Brookner, *Tracking and Kalman Filtering Made Easy*, 1998, ch. 1): the
//! estimator of the target-frame slot law with a geometric sensor.
//!
//! ```text
//! predict:  p += v dt                 (while measured within COAST_S)
//! correct:  p += alpha (z - p),   v += beta / dt (z - p)
//! ```
//!
//! The first fix starts the estimate at rest.

use crate::model::Pose;
use crate::sensor::Measurements;

use super::{ContactState, Estimate, Estimator, TargetEstimate};

/// The filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlphaBeta {
    alpha: f64,
    beta: f64,
    est: Estimate,
    initialised: bool,
    /// Time since the last measurement, s.
    pub age_s: f64,
    out: TargetEstimate,
}

impl AlphaBeta {
    /// A filter with position gain `alpha` and velocity gain `beta` (0..1).
    pub fn new(alpha: f64, beta: f64) -> Self {
        AlphaBeta {
            alpha,
            beta,
            est: Estimate::default(),
            initialised: false,
            age_s: f64::INFINITY,
            out: TargetEstimate::default(),
        }
    }

    /// The gains the slot law uses (alpha 0.3, beta 0.02).
    pub fn slot_law() -> Self {
        Self::new(0.3, 0.02)
    }

    /// After this long without a measurement the estimate stops moving: the
    /// target is lost and the follower searches where it was last predicted, s.
    pub const COAST_S: f64 = 5.0;

    /// True when the target has not been measured for longer than [`Self::COAST_S`].
    pub fn is_lost(&self) -> bool {
        self.age_s > Self::COAST_S
    }

    /// Predicts by `dt` and, with a measured target position, corrects.
    pub fn correct(&mut self, dt: f64, measured: Option<(f64, f64)>) -> Option<Estimate> {
        let e = &mut self.est;
        if self.initialised && self.age_s <= Self::COAST_S {
            e.x_m += e.vx_mps * dt;
            e.y_m += e.vy_mps * dt;
        }
        self.age_s += dt;
        if let Some((x, y)) = measured {
            if !self.initialised {
                *e = Estimate {
                    t_s: e.t_s,
                    x_m: x,
                    y_m: y,
                    vx_mps: 0.0,
                    vy_mps: 0.0,
                };
                self.initialised = true;
            } else {
                let (rx, ry) = (x - e.x_m, y - e.y_m);
                e.x_m += self.alpha * rx;
                e.y_m += self.alpha * ry;
                e.vx_mps += self.beta / dt * rx;
                e.vy_mps += self.beta / dt * ry;
            }
            self.age_s = 0.0;
        }
        self.initialised.then_some(self.est)
    }
}

impl Estimator for AlphaBeta {
    /// The world position of the step's first fix (own position plus its
    /// offset) is the measurement.
    #[inline]
    fn update(&mut self, t_s: f64, dt_s: f64, own: &Pose, m: &Measurements) {
        let fix = m.fixes.first().map(|f| f.contact);
        let measured = fix.map(|c| (own.x_m + c.dx_m, own.y_m + c.dy_m));
        // The depth of the last fix (depth is not smoothed: a fix's is exact).
        if let Some(c) = fix {
            self.out.z_m = Some(own.z_m + c.dz_m);
        }
        self.est.t_s = t_s;
        self.out.state = self.correct(dt_s, measured);
        self.out.contact = if fix.is_some() {
            ContactState::Direct
        } else {
            ContactState::Unseen
        };
        self.out.lost = self.is_lost();
    }

    #[inline]
    fn estimate(&self) -> &TargetEstimate {
        &self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alpha_beta_learns_a_constant_velocity() {
        let mut f = AlphaBeta::slot_law();
        let dt = 0.0625;
        let mut last = None;
        for k in 0..2000 {
            let t = k as f64 * dt;
            last = f.correct(dt, Some((1.2 * t, -0.4 * t + 5.0)));
        }
        let e = last.unwrap();
        assert!((e.vx_mps - 1.2).abs() < 1e-6 && (e.vy_mps + 0.4).abs() < 1e-6);
        // Coasting: the estimate moves on with the velocity.
        let c = f.correct(1.0, None).unwrap();
        assert!((c.x_m - (e.x_m + 1.2)).abs() < 1e-9);
    }

    #[test]
    fn after_coast_s_without_a_fix_it_is_lost_and_stops() {
        let mut f = AlphaBeta::slot_law();
        f.correct(0.5, Some((1.0, 2.0)));
        f.correct(0.5, Some((1.5, 2.0)));
        let mut e = None;
        for _ in 0..11 {
            e = f.correct(0.5, None);
        }
        assert!(f.is_lost());
        let stopped = f.correct(0.5, None);
        assert_eq!(e, stopped);
    }
}
