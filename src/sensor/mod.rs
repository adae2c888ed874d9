//! The seam every sensor plugs into: a [`Sensor`] looks at the start-of-step
//! [`Scene`] from its vehicle and delivers [`Measurements`].
//!
//! Measurements come in the kinds a follower's estimator understands: exact
//! relative [`Fix`]es of a named target (the thesis's geometric sonar),
//! unlabelled [`Detection`]s of a sonar image (a real FLS) and modem
//! [`Report`]s, each list with the time it was taken; [`ContactState`] is what a follower's estimator makes
//! of its target. This module is the low vocabulary the sensors, the
//! estimators and the trace share: the sensors themselves live in
//! their domains (`sonar::Gate`, `sonar::Fls`, `modem::Modem`), and
//! `sim::Sensors` holds the built-in ones and any other [`Sensor`].

mod contact;

pub use contact::ContactState;

use crate::model::Pose;
use crate::scene::Scene;
use crate::spatial::VehicleId;

/// Range and bearing from an observer to a target (thesis Eqs. 30-31).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Contact {
    /// Range, m: `sqrt((Y - Yf)^2 + (X - Xf)^2)`.
    pub range_m: f64,
    /// Bearing relative to the observer's heading, rad, clockwise positive:
    /// `atan2(Y - Yf, X - Xf) - psi_f` (not wrapped, as in the appendix).
    pub bearing_rad: f64,
    /// Target minus observer, north, m.
    pub dx_m: f64,
    /// Target minus observer, east, m.
    pub dy_m: f64,
    /// Target minus observer, down, m (0 in the horizontal plane). The range
    /// and bearing above are horizontal, the follow laws' geometry; a sonar's
    /// fan takes the slant range and the elevation from this.
    pub dz_m: f64,
}

impl Contact {
    /// The true geometry from `own` to `target`.
    #[inline]
    pub fn between(own: &Pose, target: &Pose) -> Contact {
        let dx = target.x_m - own.x_m;
        let dy = target.y_m - own.y_m;
        Contact {
            range_m: (dy * dy + dx * dx).sqrt(),
            bearing_rad: crate::angle::atan2(dy, dx) - own.psi_rad,
            dx_m: dx,
            dy_m: dy,
            dz_m: target.z_m - own.z_m,
        }
    }
}

/// An exact relative fix of a named vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fix {
    /// The vehicle seen.
    pub target: VehicleId,
    /// Its geometry from the observer.
    pub contact: Contact,
}

/// One detection in a sonar image: where the sonar saw an echo, and how
/// strong it was.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Detection {
    /// Range, m (a range-cell centre).
    pub range_m: f64,
    /// Bearing relative to the sonar axis, rad, clockwise positive (a beam centre).
    pub bearing_rad: f64,
    /// Echo-to-noise ratio, dB (at least the detection threshold).
    pub intensity_db: f64,
}

/// A position report heard over an acoustic modem: what the sender said of
/// itself when it sent it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Report {
    /// The sender.
    pub from: VehicleId,
    /// When the sender took the position, s (the packet's time stamp).
    pub t_s: f64,
    /// Its position then, north, m.
    pub x_m: f64,
    /// Its position then, east, m.
    pub y_m: f64,
    /// Its heading then, rad.
    pub psi_rad: f64,
    /// Its velocity over ground then, north, m/s.
    pub vx_mps: f64,
    /// Its velocity over ground then, east, m/s.
    pub vy_mps: f64,
    /// Its depth then, m, positive down (0 without a vertical plane): from
    /// its depth gauge, which does not drift.
    pub z_m: f64,
}

/// What a modem did in one step (for the statistics).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ModemTally {
    /// Bytes it sent.
    pub bytes_sent: u64,
    /// Packets of other vehicles on the channel.
    pub packets_heard: u64,
    /// Of them, packets lost (a frame not decoded).
    pub packets_lost: u64,
    /// Bytes of the packets decoded.
    pub bytes_received: u64,
}

/// What made a detection (ground truth, not for an estimator).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Origin {
    /// A false detection.
    Clutter,
    /// An echo of the seabed.
    Bottom,
    /// The vehicle with this arena index.
    Vehicle(u32),
    /// The face of the obstacle with this index (`obstacle::Obstacles`).
    Obstacle(u32),
}

/// What a sensor delivered in one step. The lists keep their memory from
/// step to step.
#[derive(Debug, Clone, Default)]
pub struct Measurements {
    /// Whether the sensor delivered in this step (a ping was sent, a fix read).
    pub delivered: bool,
    /// Whether a sonar pinged in this step (a fused sensor delivers every
    /// step, for its modem, and pings at its own rate).
    pub pinged: bool,
    /// The time the measurements were taken, s (the start of the step that
    /// took them).
    pub t_s: f64,
    /// Exact fixes of named vehicles (geometric sensors).
    pub fixes: Vec<Fix>,
    /// Unlabelled detections of a sonar image, sorted by bearing then range.
    pub detections: Vec<Detection>,
    /// What made each detection (same order): ground truth for statistics and
    /// tests, never read by an estimator.
    pub origins: Vec<Origin>,
    /// One standard deviation of a detection's range (m) and bearing (rad)
    /// about the truth.
    pub detection_sigmas: (f64, f64),
    /// Position reports that arrived over a modem, oldest first.
    pub reports: Vec<Report>,
    /// What the modem sent and heard in the step.
    pub modem: ModemTally,
}

impl Measurements {
    /// Empties the lists for a new step (keeping their memory).
    #[inline]
    pub fn clear(&mut self) {
        self.delivered = false;
        self.fixes.clear();
        self.detections.clear();
        self.origins.clear();
        self.reports.clear();
        self.pinged = false;
        self.modem = ModemTally::default();
    }
}

/// What a sensor is given to look from.
#[derive(Debug, Clone, Copy)]
pub struct Look<'a> {
    /// The observing vehicle.
    pub me: VehicleId,
    /// The fleet at the start of the step.
    pub scene: &'a Scene<'a>,
    /// The vehicle's target, when it has one, with its true geometry and
    /// whether it lies in this sensor's view (what a geometric sensor
    /// reports; computed once per step by the sense stage).
    pub target: Option<TargetTruth>,
}

/// A follower's target as the simulation knows it at a step's start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetTruth {
    /// The target.
    pub id: VehicleId,
    /// The true geometry from the follower.
    pub contact: Contact,
    /// Whether it lies inside the sensor's field of view ([`Sensor::in_view`]).
    pub in_view: bool,
}

impl Look<'_> {
    /// The observer's pose.
    #[inline]
    pub fn own(&self) -> &Pose {
        &self.scene.poses[self.me]
    }
}

/// A sensor: from the scene, the measurements of one step.
pub trait Sensor: std::fmt::Debug + Send + Sync {
    /// Senses at the start of a step into `out` (cleared by the caller); sets
    /// `out.delivered` and `out.t_s` when it delivers.
    fn sense(&mut self, look: &Look<'_>, out: &mut Measurements);

    /// How far it can see, m (the world's neighbour queries reach at least this).
    fn reach_m(&self) -> f64;

    /// Whether a target at true geometry `truth` from `own` is inside its field
    /// of view (for the record: the trace's and statistics' "in the fan").
    fn in_view(&self, truth: &Contact, own: &Pose) -> bool;

    /// Sizes its own buffers and the lists of `out` for a world of `others`
    /// other vehicles, so that no step allocates.
    fn prepare(&mut self, others: usize, out: &mut Measurements);
}
