//! Tracks of every contact in the fan, one of them the follower's target.
//!
//! Every vehicle is a sonar target for every other, so a follower's fan holds
//! its target, other vehicles and clutter. The tracker keeps one
//! constant-velocity Kalman track per contact (up to `max_tracks`) and names one
//! of them the target (Blackman and Popoli, *Design and Analysis of Modern
//! Tracking Systems*, 1999, Ch. 6-7: gating, global nearest neighbour,
//! M-of-N track initiation):
//!
//! - Gating: a detection may update a track when its squared Mahalanobis
//!   distance `d^2 = nu' S^-1 nu` is within `gate_chi2` (chi-square with 2
//!   degrees of freedom; 13.8 keeps 99.9% of true detections) and, for a
//!   confirmed track, it is at most `level_gate_db` weaker than the track's
//!   running echo level (an exponential average, weight `level_weight` = 0.3
//!   for the newest): clutter sits just above the threshold while a vehicle at
//!   formation range echoes tens of dB stronger, so a coasting track, whose
//!   positional gate grows, is not captured by clutter.
//! - Association: each detection updates at most one track and each track takes
//!   at most one detection, the gated pairs taken confirmed tracks first, then
//!   in order of the generalised distance `d^2 + ln|S|` (greedy global nearest
//!   neighbour; it is the optimal assignment whenever no two tracks compete for
//!   a detection, the usual case for vehicles metres apart with gates a few
//!   decimetres wide; `ln|S|` prefers the sharper of two competing tracks).
//!   Another vehicle that passes through the target's gate, or through its
//!   prediction while the target is unseen, updates its own track, not the
//!   target's.
//! - Initiation: a detection inside no track's gate starts a tentative track
//!   at rest (velocity standard deviation `init_speed_sigma_mps`) if it is within
//!   `init_window_db` of the ping's strongest (vehicles, not clutter). A
//!   tentative track with `confirm_hits` associations (M) within its first
//!   `confirm_pings` (N) pings is confirmed; otherwise it is dropped.
//! - Neighbourhood: once the target's track is confirmed, only contacts within
//!   `watch_radius_m` of its prediction are tracked; a farther one cannot be
//!   taken for the target before it comes nearer (and has a track), and in a
//!   crowd each would cost a track.
//! - Continuation: a new track born within `continue_s` of the target's last
//!   update and within `continue_chi2` of its prediction (the target's echo
//!   just outside its gate after a manoeuvre) takes over the target's name when
//!   it is confirmed, if the target's track has not been updated since.
//! - Coasting and loss: a confirmed track with no association at its last ping
//!   is flown on its prediction; the target's is dropped after `coast_s`
//!   without one, another contact's after `coast_other_s` (its growing gate
//!   would otherwise catch echoes that are not its own).
//! - The target: with none named, the track nearest the follower's commanded
//!   slot (where the target would be seen if the follower held its slot: the
//!   commanded range and bearing) is named, so of several vehicles in view the
//!   one where the target should be is chosen (in a column, the next vehicle
//!   ahead, not the one behind it). The name stays with that track through
//!   crossings and coasting; when the target's track is dropped its last
//!   estimate is kept for the search and a new one is named at the next ping,
//!   never a track updated at a ping that also updated the target's (that is
//!   another contact), and with `min_target_speed_mps` never one slower than
//!   that (a rock's face, among obstacles); a named target slower than that
//!   for `coast_s` is lost.
//!
//! Tracks are in world coordinates: a detection is placed in the world with the
//! follower's own navigation ([`WorldFix::from_polar`]), so the follower's own
//! turns do not look like target motion.

use serde::{Deserialize, Serialize};

use crate::model::Pose;
use crate::sensor::{Contact, Detection, Measurements};

use super::kalman::{CvKalman, WorldFix};
use super::{ContactState, Estimator, TargetEstimate};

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
    /// Most tracks kept at once (16); a detection that would start one more
    /// starts none.
    pub max_tracks: u32,
    /// A confirmed track of another contact with no association for this long
    /// is dropped, s (1): its growing gate would otherwise catch the target's
    /// detections.
    pub coast_other_s: f64,
    /// A new track born within `continue_s` of the target's last update and
    /// within `continue_chi2` of its prediction, with the target unseen since,
    /// continues the target's track when it is confirmed, s (1).
    pub continue_s: f64,
    /// The squared Mahalanobis distance of that test (55.3 = 4 gate_chi2).
    pub continue_chi2: f64,
    /// Once the target's track is confirmed, only contacts within this distance
    /// of its prediction are tracked, m (12): farther ones cannot be taken for
    /// it, and in a crowd they would cost a track each.
    pub watch_radius_m: f64,
    /// Only a track moving at least this fast over ground is named the
    /// target, m/s (0: any). A rock's face is a persistent, strong, unlabeled
    /// contact like a vehicle; it does not move.
    pub min_target_speed_mps: f64,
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
            max_tracks: 16,
            coast_other_s: 1.0,
            continue_s: 1.0,
            continue_chi2: 55.3,
            watch_radius_m: 12.0,
            min_target_speed_mps: 0.0,
        }
    }
}

/// The target's estimated world position and velocity at a time.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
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
    pub fn contact(&self, own: &Pose) -> Contact {
        let dx = self.x_m - own.x_m;
        let dy = self.y_m - own.y_m;
        Contact {
            range_m: (dx * dx + dy * dy).sqrt(),
            bearing_rad: dy.atan2(dx) - own.psi_rad,
            dx_m: dx,
            dy_m: dy,
            dz_m: 0.0,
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

/// One contact's track.
#[derive(Debug, Clone, Copy)]
struct Track {
    filter: CvKalman,
    confirmed: bool,
    /// Associations at the last pings, newest in bit 0.
    hits: u32,
    pings: u32,
    last_update_s: f64,
    missed_last: bool,
    level_db: f64,
    /// Updated at a ping that also updated the target's track: another contact.
    other: bool,
    /// Born close to the target's prediction just after the target's track
    /// missed: may be the target seen off its prediction.
    heir: bool,
    born_s: f64,
    /// Since when the target's track has been slower than
    /// `min_target_speed_mps`, s (NaN: it is not).
    slow_since_s: f64,
}

impl Track {
    fn estimate(&self) -> Estimate {
        let f = &self.filter;
        Estimate {
            t_s: f.t_s,
            x_m: f.x[0],
            y_m: f.x[1],
            vx_mps: f.x[2],
            vy_mps: f.x[3],
        }
    }
}

/// No detection / no track.
const NONE: u16 = u16::MAX;

/// The tracker: every contact's track, one of them named the target.
#[derive(Debug, Clone)]
pub struct Tracker {
    p: TrackerParams,
    q: f64,
    tracks: Vec<Track>,
    target: Option<usize>,
    last_known: Option<Estimate>,
    slot: (f64, f64),
    out: TargetEstimate,
}

/// A ping's working buffers, one set per thread, shared by its trackers (a
/// fleet's trackers then do not crowd the cache); they grow to the largest
/// ping a thread has seen and are not freed.
struct Scratch {
    /// (confirmed first, cost, |S^-1|, track, detection).
    pairs: Vec<(u8, f64, f64, u16, u16)>,
    fixes: Vec<Option<WorldFix>>,
    det_gated: Vec<bool>,
    det_far: Vec<bool>,
    det_used: Vec<bool>,
    track_det: Vec<u16>,
}

impl Scratch {
    /// Empties the buffers for a ping of `m` detections and a tracker keeping
    /// up to `n` tracks. They start at the sizes each tracker's own had (64
    /// detections, 4 pairs per track), so they rarely grow.
    fn reset(&mut self, m: usize, n: usize) {
        self.pairs.clear();
        self.pairs.reserve(4 * n);
        self.track_det.clear();
        self.track_det.reserve(n);
        for v in [&mut self.det_gated, &mut self.det_far, &mut self.det_used] {
            v.clear();
            v.reserve(m.max(64));
            v.resize(m, false);
        }
        self.fixes.clear();
        self.fixes.reserve(m.max(64));
        self.fixes.resize(m, None);
    }

    /// Association of the gated pairs of `n` tracks and `m` detections: greedy
    /// global nearest neighbour, confirmed tracks first (a new track on a
    /// contact that already has one does not take its detections), then by the
    /// generalised distance d^2 + ln|S| (the negative log-likelihood up to a
    /// constant): of two tracks that gate a detection the sharper is preferred,
    /// so a track whose uncertainty has grown does not take another's echo.
    /// Only pairs that share a track or a detection with another need the
    /// logarithm; the order of the rest does not change the assignment.
    fn associate(&mut self, n: usize, m: usize) {
        let np = self.pairs.len();
        for a in 0..np {
            let (_, _, _, i, j) = self.pairs[a];
            if (0..np).any(|b| b != a && (self.pairs[b].3 == i || self.pairs[b].4 == j)) {
                self.pairs[a].1 -= self.pairs[a].2.ln();
            }
        }
        self.pairs.sort_unstable_by(|a, b| {
            a.0.cmp(&b.0)
                .then(a.1.total_cmp(&b.1))
                .then(a.3.cmp(&b.3))
                .then(a.4.cmp(&b.4))
        });
        self.track_det.clear();
        self.track_det.resize(n, NONE);
        self.det_used.clear();
        self.det_used.resize(m, false);
        for &(_, _, _, i, j) in &self.pairs {
            if self.track_det[i as usize] == NONE && !self.det_used[j as usize] {
                self.track_det[i as usize] = j;
                self.det_used[j as usize] = true;
            }
        }
    }
}

/// One ping as the tracker's steps see it.
struct PingInput<'a> {
    t_s: f64,
    own: &'a Pose,
    detections: &'a [Detection],
    sr: f64,
    sb: f64,
}

impl PingInput<'_> {
    /// A detection placed in the world with the follower's own navigation.
    #[inline]
    fn fix(&self, d: &Detection) -> WorldFix {
        WorldFix::from_polar(
            self.own.x_m,
            self.own.y_m,
            self.own.psi_rad,
            d.range_m,
            d.bearing_rad,
            self.sr,
            self.sb,
        )
    }
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Scratch> = const {
        std::cell::RefCell::new(Scratch {
            pairs: Vec::new(),
            fixes: Vec::new(),
            det_gated: Vec::new(),
            det_far: Vec::new(),
            det_used: Vec::new(),
            track_det: Vec::new(),
        })
    };
}

impl Tracker {
    /// A tracker with no track.
    pub fn new(p: &TrackerParams) -> Tracker {
        let n = p.max_tracks.clamp(1, NONE as u32 - 1) as usize;
        Tracker {
            p: *p,
            q: p.accel_sigma_mps2 * p.accel_sigma_mps2,
            tracks: Vec::with_capacity(n),
            target: None,
            last_known: None,
            slot: (0.0, 0.0),
            out: TargetEstimate::default(),
        }
    }

    /// Sets the commanded slot (range m, bearing rad relative to own heading)
    /// where the target is looked for.
    pub fn with_slot(mut self, range_m: f64, bearing_rad: f64) -> Tracker {
        let (s, c) = bearing_rad.sin_cos();
        self.slot = (range_m * c, range_m * s);
        self
    }

    /// Drops track `i`, keeping the target's name on the same track.
    fn remove(&mut self, i: usize) {
        let last = self.tracks.len() - 1;
        self.tracks.swap_remove(i);
        self.target = match self.target {
            Some(t) if t == i => None,
            Some(t) if t == last => Some(i),
            t => t,
        };
    }

    /// Moves every prediction to `t_s` and drops the confirmed tracks that have
    /// coasted longer than `coast_s`; returns true when the target's was one.
    #[inline]
    pub fn predict(&mut self, t_s: f64) -> bool {
        let mut lost = false;
        let mut i = self.tracks.len();
        while i > 0 {
            i -= 1;
            let tr = &mut self.tracks[i];
            tr.filter.predict_mean(t_s);
            let coast = if self.target == Some(i) {
                self.p.coast_s
            } else {
                self.p.coast_other_s
            };
            // A named target that has not moved for `coast_s` is a rock's
            // face its gate caught: lost like a target unseen that long.
            let v_min = self.p.min_target_speed_mps;
            let mut stalled = false;
            if v_min > 0.0 && self.target == Some(i) && tr.confirmed {
                if tr.filter.x[2].hypot(tr.filter.x[3]) >= v_min {
                    tr.slow_since_s = f64::NAN;
                } else if tr.slow_since_s.is_nan() {
                    tr.slow_since_s = t_s;
                } else {
                    stalled = t_s - tr.slow_since_s > coast;
                }
            }
            if tr.confirmed && (t_s - tr.last_update_s > coast || stalled) {
                if self.target == Some(i) {
                    self.last_known = Some(tr.estimate());
                    lost = true;
                }
                self.remove(i);
            }
        }
        lost
    }

    /// Processes a ping's detections seen from `own` at `t_s` (the predictions
    /// must be at `t_s`), with the sensor's standard deviations (`sr` m, `sb`
    /// rad). Returns the index of the detection that updated the target's
    /// track (or started it), if any.
    pub fn on_ping(
        &mut self,
        t_s: f64,
        own: &Pose,
        detections: &[Detection],
        sr: f64,
        sb: f64,
    ) -> Option<usize> {
        let m = detections.len().min(NONE as usize);
        let ping = PingInput {
            t_s,
            own,
            detections: &detections[..m],
            sr,
            sb,
        };
        SCRATCH.with_borrow_mut(|s| {
            s.reset(m, self.tracks.capacity());
            self.watch_neighbourhood(s, &ping);
            self.gate(s, &ping);
            s.associate(self.tracks.len(), m);
            let mut target_det = self.update_and_confirm(s, &ping);
            self.continue_target(s, &mut target_det);
            self.initiate(s, &ping);
            if self.target.is_none() {
                target_det = self.name_target(s, &ping);
            }
            target_det
        })
    }

    /// With a confirmed target, watch its neighbourhood only: the other tracks
    /// farther than `watch_radius_m` from its prediction are dropped, and the
    /// detections farther than that update no other track and start none (the
    /// target's own track still gates them all).
    fn watch_neighbourhood(&mut self, s: &mut Scratch, ping: &PingInput<'_>) {
        let Some(t) = self.target.filter(|&t| self.tracks[t].confirmed) else {
            return;
        };
        let own = ping.own;
        let (tx, ty) = (self.tracks[t].filter.x[0], self.tracks[t].filter.x[1]);
        let r = self.p.watch_radius_m;
        let far = |x: f64, y: f64| (x - tx).powi(2) + (y - ty).powi(2) > r * r;
        let mut i = self.tracks.len();
        while i > 0 {
            i -= 1;
            let x = &self.tracks[i].filter.x;
            if self.target != Some(i) && far(x[0], x[1]) {
                self.remove(i);
            }
        }
        let (dx, dy) = (tx - own.x_m, ty - own.y_m);
        let r_t = dx.hypot(dy);
        let b_t = dy.atan2(dx) - own.psi_rad;
        for (j, d) in ping.detections.iter().enumerate() {
            // Cheap tests first: the distance is at least the range
            // difference, and at least r sin(db) >= r 2 db / pi (db <= pi / 2)
            // or r (db > pi / 2) from the ray toward the target.
            let db = crate::angle::ssa(d.bearing_rad - b_t).abs();
            let off_ray = if db <= std::f64::consts::FRAC_PI_2 {
                d.range_m * db * std::f64::consts::FRAC_2_PI
            } else {
                d.range_m
            };
            s.det_far[j] = (d.range_m - r_t).abs() > r || off_ray > r || {
                let w = *s.fixes[j].get_or_insert_with(|| ping.fix(d));
                far(w.z[0], w.z[1])
            };
        }
    }

    /// Gating: the (track, detection) pairs within `gate_chi2`, and the
    /// detections inside some gate. Pre-gate without trigonometry: the world
    /// distance of a detection from a prediction is at least the difference of
    /// their ranges, and d^2 >= distance^2 / trace(S), so a detection with
    /// (r - r_pred)^2 > gate trace(S) cannot pass the gate.
    fn gate(&mut self, s: &mut Scratch, ping: &PingInput<'_>) {
        let (own, sr, sb) = (ping.own, ping.sr, ping.sb);
        for (i, tr) in self.tracks.iter_mut().enumerate() {
            let f = &mut tr.filter;
            f.predict_covariance();
            let (px, py) = (f.x[0] - own.x_m, f.x[1] - own.y_m);
            let r_pred = (px * px + py * py).sqrt();
            let p_tr = f.p[(0, 0)] + f.p[(1, 1)] + sr * sr;
            let min_level = if tr.confirmed {
                tr.level_db - self.p.level_gate_db
            } else {
                f64::NEG_INFINITY
            };
            let rank = u8::from(!tr.confirmed);
            let is_target = self.target == Some(i);
            for (j, d) in ping.detections.iter().enumerate() {
                // Both cheap tests at once, one branch (each alone is one
                // the predictor often loses).
                let dr = d.range_m - r_pred;
                let outside = dr * dr > self.p.gate_chi2 * (p_tr + d.range_m * d.range_m * sb * sb);
                if (s.det_far[j] & !is_target) | outside {
                    continue;
                }
                let w = *s.fixes[j].get_or_insert_with(|| ping.fix(d));
                let (d2, si) = f.distance2(&w);
                if d2 <= self.p.gate_chi2 {
                    // Inside a gate: this detection starts no new track.
                    s.det_gated[j] = true;
                    if d.intensity_db >= min_level {
                        s.pairs
                            .push((rank, d2, si.determinant(), i as u16, j as u16));
                    }
                }
            }
        }
    }

    /// Updates the associated tracks, confirms those with M hits in their
    /// first N pings and drops the tentative ones that failed; returns the
    /// detection that updated the target's track.
    fn update_and_confirm(&mut self, s: &mut Scratch, ping: &PingInput<'_>) -> Option<usize> {
        let window = self.p.confirm_pings.min(32);
        let mask = if window >= 32 {
            u32::MAX
        } else {
            (1u32 << window) - 1
        };
        let mut target_det = None;
        let target_seen = self.target.is_some_and(|t| s.track_det[t] != NONE);
        let mut i = self.tracks.len();
        while i > 0 {
            i -= 1;
            let j = s.track_det[i];
            let tr = &mut self.tracks[i];
            tr.pings += 1;
            tr.hits <<= 1;
            tr.missed_last = j == NONE;
            if j != NONE {
                let w = s.fixes[j as usize].expect("gated detections have fixes");
                let (_, si) = tr.filter.distance2(&w);
                tr.filter.update_with(&w, &si);
                let a = self.p.level_weight;
                tr.level_db =
                    (1.0 - a) * tr.level_db + a * ping.detections[j as usize].intensity_db;
                tr.hits |= 1;
                tr.last_update_s = ping.t_s;
                if self.target == Some(i) {
                    target_det = Some(j as usize);
                } else if target_seen {
                    tr.other = true;
                }
            }
            if !tr.confirmed {
                if (tr.hits & mask).count_ones() >= self.p.confirm_hits {
                    tr.confirmed = true;
                } else if tr.pings >= window {
                    // M of the first N pings failed: not a persistent contact.
                    self.remove(i);
                    s.track_det.swap_remove(i);
                }
            }
        }
        target_det
    }

    /// Continuation: a confirmed heir while the target's track has not been
    /// updated since the heir's birth is the target seen off its prediction; it
    /// takes the target's name and the old track is dropped.
    fn continue_target(&mut self, s: &mut Scratch, target_det: &mut Option<usize>) {
        let Some(t) = self.target.filter(|&t| self.tracks[t].confirmed) else {
            return;
        };
        let Some(k) = self.tracks.iter().position(|x| x.heir && x.confirmed) else {
            return;
        };
        self.tracks[k].heir = false;
        if self.tracks[t].last_update_s < self.tracks[k].born_s {
            if s.track_det[k] != NONE {
                *target_det = Some(s.track_det[k] as usize);
            }
            let last = self.tracks.len() - 1;
            self.tracks.swap_remove(t);
            s.track_det.swap_remove(t);
            self.target = Some(if k == last { t } else { k });
        }
    }

    /// Initiation on the strong detections inside no gate.
    fn initiate(&mut self, s: &mut Scratch, ping: &PingInput<'_>) {
        let t_s = ping.t_s;
        let strongest = ping
            .detections
            .iter()
            .zip(&s.det_far)
            .filter(|(_, far)| !**far)
            .map(|(d, _)| d.intensity_db)
            .fold(f64::NEG_INFINITY, f64::max);
        for (j, d) in ping.detections.iter().enumerate() {
            if s.det_gated[j]
                || s.det_far[j]
                || d.intensity_db < strongest - self.p.init_window_db
                || self.tracks.len() >= self.tracks.capacity()
            {
                continue;
            }
            let w = *s.fixes[j].get_or_insert_with(|| ping.fix(d));
            let heir = self.target.is_some_and(|t| {
                let tt = &self.tracks[t];
                tt.confirmed
                    && t_s - tt.last_update_s <= self.p.continue_s
                    && tt.filter.distance2(&w).0 <= self.p.continue_chi2
            });
            self.tracks.push(Track {
                filter: CvKalman::start(t_s, &w, self.p.init_speed_sigma_mps, self.q),
                confirmed: self.p.confirm_hits <= 1,
                hits: 1,
                pings: 1,
                last_update_s: t_s,
                missed_last: false,
                level_db: d.intensity_db,
                other: false,
                heir,
                born_s: t_s,
                slow_since_s: f64::NAN,
            });
            s.det_gated[j] = true;
            s.track_det.push(j as u16);
        }
    }

    /// Names the track nearest where the target would be seen from the slot
    /// (never one seen at the same ping as the target's: that is another
    /// contact); returns the detection that updated it at this ping.
    fn name_target(&mut self, s: &Scratch, ping: &PingInput<'_>) -> Option<usize> {
        let own = ping.own;
        let (sin, cos) = own.psi_rad.sin_cos();
        let (ax, ay) = (
            own.x_m + self.slot.0 * cos - self.slot.1 * sin,
            own.y_m + self.slot.0 * sin + self.slot.1 * cos,
        );
        let off = |t: &Track| (t.filter.x[0] - ax).powi(2) + (t.filter.x[1] - ay).powi(2);
        let v_min = self.p.min_target_speed_mps;
        let moving = |t: &Track| v_min <= 0.0 || t.filter.x[2].hypot(t.filter.x[3]) >= v_min;
        self.target = self
            .tracks
            .iter()
            .enumerate()
            .filter(|(_, t)| !t.other && moving(t))
            .min_by(|a, b| off(a.1).total_cmp(&off(b.1)))
            .map(|(i, _)| i);
        self.target.and_then(|i| {
            let j = s.track_det[i];
            (j != NONE && !self.tracks[i].missed_last).then_some(j as usize)
        })
    }

    /// The target's track status.
    pub fn status(&self) -> TrackStatus {
        match self.target.map(|i| &self.tracks[i]) {
            None => TrackStatus::None,
            Some(t) if !t.confirmed => TrackStatus::Tentative,
            Some(t) if t.missed_last => TrackStatus::Coasting,
            Some(_) => TrackStatus::Tracking,
        }
    }

    /// The target's current estimate, if it has a track.
    pub fn target_estimate(&self) -> Option<Estimate> {
        self.target.map(|i| self.tracks[i].estimate())
    }

    /// The target's estimate when its last confirmed track was lost.
    pub fn last_known(&self) -> Option<&Estimate> {
        self.last_known.as_ref()
    }

    /// Tracks held now (the target's and every other contact's).
    pub fn track_count(&self) -> usize {
        self.tracks.len()
    }

    /// Every track's estimate and whether it is confirmed, in no particular order.
    pub fn tracks(&self) -> impl Iterator<Item = (Estimate, bool)> + '_ {
        self.tracks.iter().map(|t| (t.estimate(), t.confirmed))
    }
}

impl Estimator for Tracker {
    /// Every track's prediction moves to `t_s` (the target's is dropped when it
    /// has coasted past `coast_s`); a ping's detections are then associated.
    fn update(&mut self, t_s: f64, _dt_s: f64, own: &Pose, m: &Measurements) {
        self.update_pinged(t_s, own, m, m.delivered);
    }

    fn estimate(&self) -> &TargetEstimate {
        &self.out
    }
}

impl Tracker {
    /// [`Estimator::update`] with the ping said apart from the delivery (a
    /// fused sensor delivers every step and pings at its own rate).
    pub fn update_pinged(&mut self, t_s: f64, own: &Pose, m: &Measurements, pinged: bool) {
        let dropped = self.predict(t_s);
        let used = if pinged {
            let (sr, sb) = m.detection_sigmas;
            self.on_ping(t_s, own, &m.detections, sr, sb)
        } else {
            None
        };
        let state = self.target_estimate();
        let relative = state.map(|e| e.contact(own));
        self.out = TargetEstimate {
            contact: match self.status() {
                TrackStatus::None => ContactState::NoTrack,
                TrackStatus::Tentative => ContactState::Tentative,
                TrackStatus::Tracking => ContactState::Tracking,
                TrackStatus::Coasting => ContactState::Coasting,
            },
            relative,
            state,
            lost: false,
            dropped,
            last_known: self.last_known,
            used,
            estimated: relative,
            covariance: None,
            z_m: None,
        };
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
        let own = Pose::default();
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
        let own = Pose::default();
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
        // Clutter wanders: every ping's echo starts a tentative track (the
        // strongest of its ping), none is confirmed, and each is dropped after N
        // pings without M hits.
        let own = Pose::default();
        let p = TrackerParams::default();
        let mut t = Tracker::new(&p);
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
            assert_eq!(t.status(), TrackStatus::Tentative);
            assert!(t.tracks().all(|(_, confirmed)| !confirmed));
            assert!(t.track_count() <= p.confirm_pings as usize);
        }
        // The first one, 30 m out, is gone.
        assert!(t.tracks().all(|(e, _)| e.x_m.hypot(e.y_m) > 50.0));
    }

    /// A detection of a point at (x, y) seen from the origin heading north.
    fn at(x: f64, y: f64, level: f64) -> Detection {
        det(x.hypot(y), y.atan2(x), level)
    }

    #[test]
    fn another_vehicle_crossing_the_unseen_targets_prediction_keeps_its_own_track() {
        // The target T moves east at 1 m/s, 30 m ahead; another vehicle O moves
        // west on the same line, and they meet at t = 5 s. T is unseen (say,
        // occluded) from 3.5 to 6.5 s, so its track coasts through the meeting
        // point with a grown gate, just as O's echo passes through it.
        let own = Pose::default();
        let mut t = Tracker::new(&TrackerParams::default()).with_slot(30.0, -0.2);
        let (mut k, dt) = (0, 0.15);
        loop {
            let time = k as f64 * dt;
            if time > 10.0 {
                break;
            }
            let ty = -5.0 + time;
            let oy = 5.0 - time;
            let mut dets = vec![at(30.0, oy, 70.0)];
            if !(3.5..6.5).contains(&time) {
                dets.push(at(30.0, ty, 72.0));
            }
            dets.sort_by(|a, b| a.bearing_rad.total_cmp(&b.bearing_rad));
            t.predict(time);
            t.on_ping(time, &own, &dets, 0.1, 0.01);
            if time > 1.0 {
                let e = t.target_estimate().expect("a track on T");
                assert!(
                    (e.x_m - 30.0).abs() < 1.0 && (e.y_m - ty).abs() < 1.0,
                    "t = {time}: {e:?}, T at y = {ty}, O at y = {oy}"
                );
            }
            k += 1;
        }
        // T's track and O's (10 m apart now, inside the watch radius).
        assert_eq!(t.status(), TrackStatus::Tracking);
        assert_eq!(t.track_count(), 2);
    }

    #[test]
    fn a_contact_seen_beside_the_target_is_not_taken_for_it_after_a_loss() {
        // T 20 m ahead at rest, O 25 m ahead to starboard; T disappears for
        // longer than coast_s: the target is lost, and O (seen together with T
        // before) is not named the target, though it is nearest the slot.
        let own = Pose::default();
        let p = TrackerParams::default();
        let mut t = Tracker::new(&p).with_slot(20.0, 0.0);
        let mut lost = false;
        for k in 0..100 {
            let time = k as f64 * 0.15;
            let mut dets = vec![at(25.0, 10.0, 70.0)];
            if !(3.0..=12.0).contains(&time) {
                dets.push(at(20.0, 0.0, 72.0));
            }
            lost |= t.predict(time);
            t.on_ping(time, &own, &dets, 0.1, 0.01);
            let e = t.target_estimate();
            if (3.0 + p.coast_s + 0.2..12.0).contains(&time) {
                assert!(e.is_none(), "t = {time}: {e:?}");
            } else if time > 0.5 && time < 3.0 || time > 13.0 {
                let e = e.expect("a track on T");
                assert!((e.x_m - 20.0).abs() < 0.5 && e.y_m.abs() < 0.5, "{e:?}");
            }
        }
        assert!(lost);
        assert_eq!(t.status(), TrackStatus::Tracking);
    }
}
