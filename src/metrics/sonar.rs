//! Statistics of an FLS follower's sensor and tracker.
//!
//! Per ping: detections and what made them (clutter, the target, other
//! vehicles), missed detections (the target inside the fan but not detected) and
//! false associations (the tracker used a detection that was not the target).
//! Per step: the time the target spent in the fan, in each contact state, the
//! track losses and reacquisitions, and the errors of the measurements and of the
//! estimate against the truth.

use serde::Serialize;

use crate::angle::{rad_to_deg, ssa};
use crate::sensor::{ContactState, Origin};
use crate::sim::{MeasurementView, Telemetry};

/// A track loss and when the target was tracked again.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrackLoss {
    /// Start of the step in which the follower lost its track, s.
    pub lost_at_s: f64,
    /// Start of the step in which a new track was confirmed, s (None: never).
    pub reacquired_at_s: Option<f64>,
    /// Time without a track, s.
    pub gap_s: Option<f64>,
}

/// Time spent in each FLS contact state, s.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct StateTimes {
    /// Tentative.
    pub tentative_s: f64,
    /// Tracking.
    pub tracking_s: f64,
    /// Coasting.
    pub coasting_s: f64,
    /// Lost.
    pub lost_s: f64,
    /// Searching.
    pub searching_s: f64,
}

/// What the summary reports of an FLS follower.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SonarSummary {
    /// Effective ping rate, Hz.
    pub ping_rate_hz: f64,
    /// Pings sent.
    pub pings: u64,
    /// Detections reported, all origins.
    pub detections: u64,
    /// Detections of the target.
    pub target_detections: u64,
    /// Pings with the target inside the fan but not detected (occluded, below
    /// threshold, or pushed out of the fan by noise).
    pub missed_detections: u64,
    /// Clutter detections.
    pub false_detections: u64,
    /// Detections of vehicles other than the target.
    pub other_vehicle_detections: u64,
    /// Associations of a detection that was not the target.
    pub false_associations: u64,
    /// Echoes of the seabed (absent when the fan never met one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bottom_detections: Option<u64>,
    /// Associations of a bottom echo, of the false ones (absent when none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bottom_associations: Option<u64>,
    /// Detections of obstacles (absent when there were none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub obstacle_detections: Option<u64>,
    /// Associations of an obstacle's echo with the target, also counted in
    /// `false_associations` (absent when no obstacle was detected).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub obstacle_associations: Option<u64>,
    /// Share of steps with the target inside the fan, percent.
    pub target_in_fov_percent: f64,
    /// First confirmed track on the target, s.
    pub first_track_at_s: Option<f64>,
    /// Track losses with their reacquisition times.
    pub track_losses: Vec<TrackLoss>,
    /// Time in each contact state.
    pub time_in_state: StateTimes,
    /// RMS of associated range measurement minus true range while tracking or coasting, m.
    pub range_meas_rms_error_m: Option<f64>,
    /// RMS of associated bearing measurement minus true bearing while tracking or coasting, degrees.
    pub bearing_meas_rms_error_deg: Option<f64>,
    /// RMS of estimated minus true range while tracking or coasting, m.
    pub range_est_rms_error_m: Option<f64>,
    /// RMS of estimated minus true bearing while tracking or coasting, degrees.
    pub bearing_est_rms_error_deg: Option<f64>,
}

/// The accumulator.
#[derive(Debug, Clone)]
pub struct SonarAcc {
    target: u32,
    dt_s: f64,
    s: SonarSummary,
    steps: u64,
    in_fov: u64,
    prev: ContactState,
    meas: (u64, f64, f64),
    est: (u64, f64, f64),
    /// Obstacle detections and associations.
    obstacle: (u64, u64),
}

fn rms(n: u64, sum2: f64) -> Option<f64> {
    (n > 0).then(|| (sum2 / n as f64).sqrt())
}

impl SonarAcc {
    /// For a follower of `target` pinging at `rate_hz`, stepping at `dt_s`.
    pub fn new(target: usize, rate_hz: f64, dt_s: f64) -> SonarAcc {
        SonarAcc {
            target: target as u32,
            dt_s,
            s: SonarSummary {
                ping_rate_hz: rate_hz,
                pings: 0,
                detections: 0,
                target_detections: 0,
                missed_detections: 0,
                false_detections: 0,
                other_vehicle_detections: 0,
                false_associations: 0,
                bottom_detections: None,
                bottom_associations: None,
                obstacle_detections: None,
                obstacle_associations: None,
                target_in_fov_percent: 0.0,
                first_track_at_s: None,
                track_losses: Vec::with_capacity(16),
                time_in_state: StateTimes::default(),
                range_meas_rms_error_m: None,
                bearing_meas_rms_error_deg: None,
                range_est_rms_error_m: None,
                bearing_est_rms_error_deg: None,
            },
            steps: 0,
            in_fov: 0,
            prev: ContactState::None,
            meas: (0, 0.0, 0.0),
            est: (0, 0.0, 0.0),
            obstacle: (0, 0),
        }
    }

    /// A ping of this follower.
    pub fn on_ping(&mut self, p: &MeasurementView<'_>) {
        let s = &mut self.s;
        let m = p.measurements;
        s.pings += 1;
        s.detections += m.detections.len() as u64;
        // Counted without branches (the origins come in no order a branch
        // predictor could learn): each is clutter, the target or another vehicle.
        let (mut clutter, mut target, mut bottom, mut obstacle) = (0u64, 0u64, 0u64, 0u64);
        for o in &m.origins {
            clutter += matches!(o, Origin::Clutter) as u64;
            target += matches!(o, Origin::Vehicle(v) if *v == self.target) as u64;
            bottom += matches!(o, Origin::Bottom) as u64;
            obstacle += matches!(o, Origin::Obstacle(_)) as u64;
        }
        s.false_detections += clutter;
        s.target_detections += target;
        self.obstacle.0 += obstacle;
        s.other_vehicle_detections += m.origins.len() as u64 - clutter - target - bottom - obstacle;
        if bottom > 0 {
            *s.bottom_detections.get_or_insert(0) += bottom;
        }
        let seen = target > 0;
        if p.target_in_fov && !seen {
            s.missed_detections += 1;
        }
        if let Some(k) = p.used
            && m.origins[k] != Origin::Vehicle(self.target)
        {
            s.false_associations += 1;
            if m.origins[k] == Origin::Bottom {
                *s.bottom_associations.get_or_insert(0) += 1;
            }
            self.obstacle.1 += matches!(m.origins[k], Origin::Obstacle(_)) as u64;
        }
    }

    /// A step of this follower.
    pub fn on_step(&mut self, t_s: f64, tel: &Telemetry) {
        self.steps += 1;
        self.in_fov += tel.target_in_fov as u64;
        let dt = self.dt_s;
        let times = &mut self.s.time_in_state;
        match tel.contact {
            ContactState::Tentative => times.tentative_s += dt,
            ContactState::Tracking => times.tracking_s += dt,
            ContactState::Coasting => times.coasting_s += dt,
            ContactState::Lost => times.lost_s += dt,
            ContactState::Searching => times.searching_s += dt,
            _ => {}
        }
        let (had, has) = (self.prev.has_target(), tel.contact.has_target());
        if had && !has {
            self.s.track_losses.push(TrackLoss {
                lost_at_s: t_s,
                reacquired_at_s: None,
                gap_s: None,
            });
        }
        if !had && tel.contact == ContactState::Tracking {
            if self.s.first_track_at_s.is_none() {
                self.s.first_track_at_s = Some(t_s);
            }
            if let Some(l) = self.s.track_losses.last_mut()
                && l.reacquired_at_s.is_none()
            {
                l.reacquired_at_s = Some(t_s);
                l.gap_s = Some(t_s - l.lost_at_s);
            }
        }
        self.prev = tel.contact;
        if has && tel.range_meas_m.is_finite() {
            let er = tel.range_meas_m - tel.range_m;
            let eb = ssa(tel.bearing_meas_rad - tel.bearing_rad);
            self.meas.0 += 1;
            self.meas.1 += er * er;
            self.meas.2 += eb * eb;
        }
        if has && tel.range_est_m.is_finite() {
            let er = tel.range_est_m - tel.range_m;
            let eb = ssa(tel.bearing_est_rad - tel.bearing_rad);
            self.est.0 += 1;
            self.est.1 += er * er;
            self.est.2 += eb * eb;
        }
    }

    /// The summary so far.
    pub fn summary(&self) -> SonarSummary {
        let mut s = self.s.clone();
        if self.obstacle.0 > 0 {
            s.obstacle_detections = Some(self.obstacle.0);
            s.obstacle_associations = Some(self.obstacle.1);
        }
        s.target_in_fov_percent = if self.steps > 0 {
            100.0 * self.in_fov as f64 / self.steps as f64
        } else {
            0.0
        };
        s.range_meas_rms_error_m = rms(self.meas.0, self.meas.1);
        s.bearing_meas_rms_error_deg = rms(self.meas.0, self.meas.2).map(rad_to_deg);
        s.range_est_rms_error_m = rms(self.est.0, self.est.1);
        s.bearing_est_rms_error_deg = rms(self.est.0, self.est.2).map(rad_to_deg);
        s
    }
}
