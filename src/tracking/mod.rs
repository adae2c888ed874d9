//! The seam every estimator plugs into: an [`Estimator`] turns a follower's
//! [`Measurements`] into a [`TargetEstimate`] of its target, which the follow
//! laws steer by (docs/sonar.md).
//!
//! - [`PassThrough`]: a geometric sensor's exact fix, as the thesis's law reads it;
//! - [`AlphaBeta`]: the target's world position and velocity smoothed from
//!   exact fixes (for the target-frame slot law);
//! - [`Tracker`]: a constant-velocity Kalman track ([`kalman`]) on every
//!   contact near the target of an FLS, one named the target, with gating,
//!   global nearest-neighbour association, M-of-N confirmation, coasting and loss;
//! - [`ReportFilter`]: a constant-velocity Kalman filter on the target's
//!   delayed, time-stamped modem reports (out-of-sequence ones reprocessed),
//!   propagated to the present;
//! - [`Fused`]: a tracker's target near, the modem's report filter far and
//!   while the tracker has none.
//!
//! [`ContactState`] (the trace's `contact` vocabulary) is [`crate::sensor`]'s,
//! re-exported here.

mod alpha_beta;
mod fused;
pub mod kalman;
mod pass_through;
mod report_filter;
pub mod tracker;

pub use alpha_beta::AlphaBeta;
pub use fused::Fused;
pub use pass_through::PassThrough;
pub use report_filter::{HISTORY, ReportFilter, ReportModel};
pub use tracker::{Estimate, Tracker, TrackerParams};

pub use crate::sensor::ContactState;

use nalgebra::Matrix4;

use crate::model::Pose;
use crate::sensor::{Contact, Measurements};

/// What a follower's estimator makes of its target at one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetEstimate {
    /// The contact: `Direct`/`Unseen` for exact fixes, `Tentative`,
    /// `Tracking`, `Coasting` or `NoTrack` for a tracker.
    pub contact: ContactState,
    /// The target's geometry from the follower (a fix passed on, or the
    /// estimate's): what the thesis's range/bearing law steers by.
    pub relative: Option<Contact>,
    /// The target's world position and velocity, when estimated.
    pub state: Option<Estimate>,
    /// Not measured for longer than the estimator coasts: the estimate has
    /// stopped moving and the follower should look for the target there.
    pub lost: bool,
    /// The target's track was dropped in this step.
    pub dropped: bool,
    /// The target's last confirmed estimate before its track was dropped.
    pub last_known: Option<Estimate>,
    /// The detection (index into the step's detections) that updated the
    /// target, if any.
    pub used: Option<usize>,
    /// The estimated range and bearing for the record (the trace's estimate
    /// columns): given by estimators that estimate from noisy detections (a
    /// tracker, also while its track is tentative), not by those that pass
    /// exact fixes on or smooth them.
    pub estimated: Option<Contact>,
    /// The covariance of [`TargetEstimate::state`], order `[x, y, vx, vy]`
    /// (m^2, m^2/s, m^2/s^2), from estimators that keep one for the follow
    /// laws' estimate (the modem's [`ReportFilter`]).
    pub covariance: Option<Matrix4<f64>>,
    /// The target's depth, m, positive down, when the estimator has one: a
    /// geometric fix's vertical offset added to the follower's own depth, or
    /// the depth in the target's modem reports (a vehicle's depth gauge does
    /// not drift). A 2D FLS measures no elevation, so its tracker has none.
    pub z_m: Option<f64>,
}

impl Default for TargetEstimate {
    fn default() -> Self {
        NO_ESTIMATE
    }
}

/// An estimator of one follower's target: it keeps its estimate, updated
/// once a step.
pub trait Estimator: std::fmt::Debug + Send + Sync {
    /// Updates the estimate to the start of the step at `t_s` (length `dt_s`)
    /// from this step's measurements `m` (delivered or not), seen from `own`.
    fn update(&mut self, t_s: f64, dt_s: f64, own: &Pose, m: &Measurements);

    /// The estimate after the last update.
    fn estimate(&self) -> &TargetEstimate;
}

/// The estimate of a vehicle with no estimator.
pub const NO_ESTIMATE: TargetEstimate = TargetEstimate {
    contact: ContactState::None,
    relative: None,
    state: None,
    lost: false,
    dropped: false,
    last_known: None,
    used: None,
    estimated: None,
    covariance: None,
    z_m: None,
};

/// A follower's estimator: the built-in kinds, or any other [`Estimator`].
#[derive(Debug)]
pub enum Estimators {
    /// See [`PassThrough`].
    PassThrough(PassThrough),
    /// See [`AlphaBeta`].
    AlphaBeta(AlphaBeta),
    /// See [`Tracker`].
    Tracker(Box<Tracker>),
    /// See [`ReportFilter`].
    ReportFilter(Box<ReportFilter>),
    /// See [`Fused`].
    Fused(Box<Fused>),
    /// Any other estimator.
    Custom(Box<dyn Estimator>),
}

impl Estimator for Estimators {
    #[inline]
    fn update(&mut self, t_s: f64, dt_s: f64, own: &Pose, m: &Measurements) {
        match self {
            Estimators::PassThrough(e) => e.update(t_s, dt_s, own, m),
            Estimators::AlphaBeta(e) => e.update(t_s, dt_s, own, m),
            Estimators::Tracker(e) => e.update(t_s, dt_s, own, m),
            Estimators::ReportFilter(e) => e.update(t_s, dt_s, own, m),
            Estimators::Fused(e) => e.update(t_s, dt_s, own, m),
            Estimators::Custom(e) => e.update(t_s, dt_s, own, m),
        }
    }

    #[inline]
    fn estimate(&self) -> &TargetEstimate {
        match self {
            Estimators::PassThrough(e) => e.estimate(),
            Estimators::AlphaBeta(e) => e.estimate(),
            Estimators::Tracker(e) => e.estimate(),
            Estimators::ReportFilter(e) => e.estimate(),
            Estimators::Fused(e) => e.estimate(),
            Estimators::Custom(e) => e.estimate(),
        }
    }
}
