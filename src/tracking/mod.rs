//! The follower's estimate of its target from sonar detections (docs/sonar.md).
//!
//! - [`kalman`]: a constant-velocity Kalman filter on the target's world position
//!   and velocity; detections are placed in the world with the follower's own
//!   navigation (its position and heading, known exactly here);
//! - [`tracker`]: a track on every contact near the target, one named the
//!   target, with gating, global nearest-neighbour association, M-of-N
//!   confirmation, coasting and loss;
//! - [`search`]: what the follower does with no track: head for the target's last
//!   known (dead-reckoned) position, weaving, then turn circles to sweep the fan
//!   around the horizon.
//!
//! [`ContactState`] is the vocabulary of the trace's `contact` column.

pub mod kalman;
pub mod search;
pub mod tracker;

pub use search::{Search, SearchParams};
pub use tracker::{Estimate, Tracker, TrackerParams};

use serde::Serialize;

/// A follower's contact with its target, as the trace's `contact` column spells it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactState {
    /// No sensor or no target (mission vehicles).
    #[default]
    None,
    /// Gate or ideal sensor: the target is seen this step.
    Direct,
    /// Gate sensor: the target is outside the fan this step.
    Unseen,
    /// FLS: a new track awaits confirmation (the follower keeps searching).
    Tentative,
    /// FLS: a confirmed track updated at the last ping.
    Tracking,
    /// FLS: a confirmed track that missed its last ping(s), flown on its prediction.
    Coasting,
    /// FLS: no track; heading for the target's last known position.
    Lost,
    /// FLS: no track; turning circles to sweep the horizon.
    Searching,
}

impl ContactState {
    /// The trace spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            ContactState::None => "none",
            ContactState::Direct => "direct",
            ContactState::Unseen => "unseen",
            ContactState::Tentative => "tentative",
            ContactState::Tracking => "tracking",
            ContactState::Coasting => "coasting",
            ContactState::Lost => "lost",
            ContactState::Searching => "searching",
        }
    }

    /// Whether the follower steers from an estimate of its target (or sees it).
    pub fn has_target(self) -> bool {
        matches!(
            self,
            ContactState::Direct | ContactState::Tracking | ContactState::Coasting
        )
    }
}
