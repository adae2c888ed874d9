//! One track on the follower's target.
//!
//! - Start: with no track, a tentative track starts at rest (velocity standard
//!   deviation `init_speed_sigma_mps`) on one of the ping's strong detections:
//!   among those within `init_window_db` of the strongest, the one nearest the
//!   follower's commanded slot (its commanded range and bearing). Clutter is
//!   weak beside a vehicle's echo, and of several vehicles in view the one where
//!   the leader should be is chosen (in a column, the next vehicle ahead, not
//!   the one behind it).
//! - Gating and association: at each ping the detection with the smallest
//!   Mahalanobis distance `d^2` inside the gate (`gate_chi2`, chi-square with 2
//!   degrees of freedom; 13.8 keeps 99.9% of true detections) updates the track;
//!   every other detection (clutter, other vehicles) is ignored.
//! - Amplitude gate: the track keeps a running level of its echoes (an
//!   exponential average, weight `level_weight` = 0.3 for the newest), and a
//!   detection more than `level_gate_db` (20 dB) weaker than it is not
//!   associated. Clutter sits just above the threshold while a vehicle at
//!   formation range echoes tens of dB stronger, so a coasting track, whose
//!   positional gate grows, is not captured by clutter.
//! - Confirmation: `confirm_hits` associations (M) within `confirm_pings` (N)
//!   pings make the track confirmed; a tentative track without M hits in its first
//!   N pings is dropped.
//! - Coasting: a confirmed track with no association at its last ping is flown
//!   on its prediction; after `coast_s` without one it is dropped (lost), and its
//!   last estimate is kept for the search.

use serde::{Deserialize, Serialize};

use crate::model::VehicleState;
use crate::sonar::{Contact, Detection};

use super::kalman::{CvKalman, WorldFix};

/// Tracker settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrackerParams {
    /// Standard deviation of the target's acceleration, m/s^2 (0.5: a REMUS
    /// turning at 0.1 rad/s and 1.5 m/s needs 0.15; a followed follower steps
    /// its speed between 1 and 2 m/s under the thesis's bang-bang speed law).
    pub accel_sigma_mps2: f64,
    /// Velocity standard deviation of a new track, m/s (2).
    pub init_speed_sigma_mps: f64,
    /// Gate on the squared Mahalanobis distance (13.8 = chi-square 2 dof, 99.9%).
    pub gate_chi2: f64,
    /// Associations M needed to confirm (3).
    pub confirm_hits: u32,
    /// Within this many pings N (4).
    pub confirm_pings: u32,
    /// A confirmed track with no association for this long is lost, s (5).
    pub coast_s: f64,
    /// A new track starts on a detection at most this much weaker than the
    /// ping's strongest, dB (20).
    pub init_window_db: f64,
    /// A detection more than this much weaker than the track's running echo
    /// level is not associated, dB (20; 3.6 standard deviations of a
    /// Rayleigh-fading echo).
    pub level_gate_db: f64,
    /// Weight of the newest echo in the running level (0.3).
    pub level_weight: f64,
}

impl Default for TrackerParams {
    fn default() -> Self {
        TrackerParams {
            accel_sigma_mps2: 0.5,
            init_speed_sigma_mps: 2.0,
            gate_chi2: 13.8,
            confirm_hits: 3,
            confirm_pings: 4,
            coast_s: 5.0,
            init_window_db: 20.0,
            level_gate_db: 20.0,
            level_weight: 0.3,
        }
    }
}

/// The target's estimated world position and velocity at a time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Time, s.
    pub t_s: f64,
    /// North, m.
    pub x_m: f64,
    /// East, m.
    pub y_m: f64,
    /// North velocity, m/s.
    pub vx_mps: f64,
    /// East velocity, m/s.
    pub vy_mps: f64,
}

impl Estimate {
    /// Range and bearing of the estimate from `own` (bearing relative to heading,
    /// as [`Contact::between`] computes it).
    pub fn contact(&self, own: &VehicleState) -> Contact {
        let dx = self.x_m - own.x_m;
        let dy = self.y_m - own.y_m;
        Contact {
            range_m: (dx * dx + dy * dy).sqrt(),
            bearing_rad: dy.atan2(dx) - own.psi_rad,
            dx_m: dx,
            dy_m: dy,
        }
    }

    /// Dead-reckoned to `t_s`, at most `horizon_s` past its own time.
    pub fn extrapolated(&self, t_s: f64, horizon_s: f64) -> (f64, f64) {
        let dt = (t_s - self.t_s).clamp(0.0, horizon_s);
        (self.x_m + self.vx_mps * dt, self.y_m + self.vy_mps * dt)
    }
}

/// Where the track stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrackStatus {
    /// No track.
    None,
    /// Awaiting confirmation.
    Tentative,
    /// Confirmed, associated at the last ping.
    Tracking,
    /// Confirmed, missed the last ping(s).
    Coasting,
}

/// The tracker.
#[derive(Debug, Clone)]
pub struct Tracker {
    p: TrackerParams,
    q: f64,
    filter: Option<CvKalman>,
    confirmed: bool,
    hits: u32,
    pings_in_track: u32,
    last_update_s: f64,
    missed_last: bool,
    last_known: Option<Estimate>,
    slot: (f64, f64),
    level_db: f64,
}

impl Tracker {
    /// A tracker with no track.
    pub fn new(p: &TrackerParams) -> Tracker {
        Tracker {
            p: *p,
            q: p.accel_sigma_mps2 * p.accel_sigma_mps2,
            filter: None,
            confirmed: false,
            hits: 0,
            pings_in_track: 0,
            last_update_s: f64::NEG_INFINITY,
            missed_last: false,
            last_known: None,
            slot: (0.0, 0.0),
            level_db: 0.0,
        }
    }

    /// Sets the commanded slot (range m, bearing rad relative to own heading)
    /// where a new track is looked for first.
    pub fn with_slot(mut self, range_m: f64, bearing_rad: f64) -> Tracker {
        let (s, c) = bearing_rad.sin_cos();
        self.slot = (range_m * c, range_m * s);
        self
    }

    /// Moves the prediction to `t_s`; drops a confirmed track that has coasted
    /// longer than `coast_s` (returns true when it did).
    #[inline]
    pub fn predict(&mut self, t_s: f64) -> bool {
        let Some(f) = &mut self.filter else {
            return false;
        };
        f.predict_mean(t_s);
        if self.confirmed && t_s - self.last_update_s > self.p.coast_s {
            self.last_known = self.estimate();
            self.drop_track();
            return true;
        }
        false
    }

    fn drop_track(&mut self) {
        self.filter = None;
        self.confirmed = false;
        self.hits = 0;
        self.pings_in_track = 0;
    }

    /// Processes a ping's detections seen from `own` at `t_s` (the prediction must
    /// be at `t_s`), with the sensor's standard deviations (`sr` m, `sb` rad).
    /// Returns the index of the detection used for the target, if any.
    pub fn on_ping(
        &mut self,
        t_s: f64,
        own: &VehicleState,
        detections: &[Detection],
        sr: f64,
        sb: f64,
    ) -> Option<usize> {
        let fix = |d: &Detection| {
            WorldFix::from_polar(
                own.x_m,
                own.y_m,
                own.psi_rad,
                d.range_m,
                d.bearing_rad,
                sr,
                sb,
            )
        };
        let Some(f) = &mut self.filter else {
            let strongest = detections
                .iter()
                .map(|d| d.intensity_db)
                .fold(f64::NEG_INFINITY, f64::max);
            let slot = self.slot;
            let off = |d: &Detection| {
                let (s, c) = d.bearing_rad.sin_cos();
                (d.range_m * c - slot.0).powi(2) + (d.range_m * s - slot.1).powi(2)
            };
            let (i, d) = detections
                .iter()
                .enumerate()
                .filter(|(_, d)| d.intensity_db >= strongest - self.p.init_window_db)
                .min_by(|a, b| off(a.1).total_cmp(&off(b.1)))?;
            self.filter = Some(CvKalman::start(
                t_s,
                &fix(d),
                self.p.init_speed_sigma_mps,
                self.q,
            ));
            self.hits = 1;
            self.pings_in_track = 1;
            self.last_update_s = t_s;
            self.missed_last = false;
            self.confirmed = self.p.confirm_hits <= 1;
            return Some(i);
        };
        f.predict_covariance();
        // Pre-gate without trigonometry: the world distance of a detection from
        // the prediction is at least the difference of their ranges, and
        // d^2 >= distance^2 / trace(S), so a detection with
        // (r - r_pred)^2 > gate trace(S) cannot pass the gate.
        let (px, py) = (f.x[0] - own.x_m, f.x[1] - own.y_m);
        let r_pred = (px * px + py * py).sqrt();
        let p_tr = f.p[(0, 0)] + f.p[(1, 1)] + sr * sr;
        let mut best: Option<(usize, f64, WorldFix, nalgebra::Matrix2<f64>)> = None;
        let min_level = self.level_db - self.p.level_gate_db;
        for (i, d) in detections.iter().enumerate() {
            if d.intensity_db < min_level {
                continue;
            }
            let dr = d.range_m - r_pred;
            if dr * dr > self.p.gate_chi2 * (p_tr + d.range_m * d.range_m * sb * sb) {
                continue;
            }
            let w = fix(d);
            let (d2, si) = f.distance2(&w);
            if d2 <= self.p.gate_chi2 && best.is_none_or(|b| d2 < b.1) {
                best = Some((i, d2, w, si));
            }
        }
        self.pings_in_track += 1;
        self.hits <<= 1;
        let used = best.map(|(i, _, w, si)| {
            f.update_with(&w, &si);
            let a = self.p.level_weight;
            self.level_db = (1.0 - a) * self.level_db + a * detections[i].intensity_db;
            self.hits |= 1;
            self.last_update_s = t_s;
            i
        });
        self.missed_last = used.is_none();
        if !self.confirmed {
            let window = self.p.confirm_pings.min(32);
            let mask = if window >= 32 {
                u32::MAX
            } else {
                (1u32 << window) - 1
            };
            let got = (self.hits & mask).count_ones();
            if got >= self.p.confirm_hits {
                self.confirmed = true;
            } else if self.pings_in_track >= window {
                // M of the first N pings failed: the track was not the target.
                self.drop_track();
            }
        }
        used
    }

    /// The track's status.
    pub fn status(&self) -> TrackStatus {
        match (&self.filter, self.confirmed, self.missed_last) {
            (None, _, _) => TrackStatus::None,
            (Some(_), false, _) => TrackStatus::Tentative,
            (Some(_), true, false) => TrackStatus::Tracking,
            (Some(_), true, true) => TrackStatus::Coasting,
        }
    }

    /// The current estimate, if there is a track.
    pub fn estimate(&self) -> Option<Estimate> {
        self.filter.as_ref().map(|f| Estimate {
            t_s: f.t_s,
            x_m: f.x[0],
            y_m: f.x[1],
            vx_mps: f.x[2],
            vy_mps: f.x[3],
        })
    }

    /// The estimate when the last confirmed track was lost.
    pub fn last_known(&self) -> Option<&Estimate> {
        self.last_known.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn det(r: f64, b: f64, i: f64) -> Detection {
        Detection {
            range_m: r,
            bearing_rad: b,
            intensity_db: i,
        }
    }

    #[test]
    fn confirms_ignores_clutter_coasts_and_loses() {
        let own = VehicleState::default();
        let mut t = Tracker::new(&TrackerParams::default());
        let mut time = 0.0;
        // A target 10 m ahead, with a weaker clutter echo far off.
        for k in 0..3 {
            t.predict(time);
            let dets = [det(50.0, 0.3, 14.0), det(10.0, 0.0, 60.0)];
            assert_eq!(t.on_ping(time, &own, &dets, 0.1, 0.01), Some(1));
            assert_eq!(
                t.status(),
                if k < 2 {
                    TrackStatus::Tentative
                } else {
                    TrackStatus::Tracking
                }
            );
            time += 0.15;
        }
        // Only clutter: not associated, coasting.
        t.predict(time);
        assert_eq!(
            t.on_ping(time, &own, &[det(50.0, 0.3, 40.0)], 0.1, 0.01),
            None
        );
        assert_eq!(t.status(), TrackStatus::Coasting);
        // Nothing for longer than coast_s: lost, last known kept.
        let mut lost = false;
        while time < 6.0 {
            time += 0.0625;
            lost |= t.predict(time);
        }
        assert!(lost);
        assert_eq!(t.status(), TrackStatus::None);
        let lk = t.last_known().unwrap();
        assert!((lk.x_m - 10.0).abs() < 0.5 && lk.y_m.abs() < 0.5);
    }

    #[test]
    fn a_new_track_starts_on_the_strong_echo_nearest_the_slot() {
        let own = VehicleState::default();
        let dets = [
            det(9.0, 0.9, 14.0),  // weak clutter near the slot
            det(10.2, 0.2, 75.0), // the vehicle ahead
            det(20.0, 0.0, 80.0), // the one beyond it, stronger this ping
        ];
        let mut t = Tracker::new(&TrackerParams::default()).with_slot(10.0, 0.0);
        assert_eq!(t.on_ping(0.0, &own, &dets, 0.1, 0.01), Some(1));
        // With no slot preference (slot far ahead), the far one wins.
        let mut t = Tracker::new(&TrackerParams::default()).with_slot(30.0, 0.0);
        assert_eq!(t.on_ping(0.0, &own, &dets, 0.1, 0.01), Some(2));
    }

    #[test]
    fn tentative_track_on_clutter_dies() {
        let own = VehicleState::default();
        let mut t = Tracker::new(&TrackerParams::default());
        t.on_ping(0.0, &own, &[det(30.0, 0.5, 13.0)], 0.1, 0.01);
        assert_eq!(t.status(), TrackStatus::Tentative);
        for k in 1..8 {
            let time = k as f64 * 0.15;
            t.predict(time);
            t.on_ping(
                time,
                &own,
                &[det(80.0, -0.5 + 0.1 * k as f64, 12.0)],
                0.1,
                0.01,
            );
        }
        assert_eq!(t.status(), TrackStatus::None);
    }
}
