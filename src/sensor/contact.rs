//! A follower's contact with its target: the vocabulary of `trace.csv`'s
//! `contact` column, set by the estimators, written by the trace writer and
//! read back by the run reader ([`ContactState::as_str`] and
//! [`ContactState::parse`] are each other's inverse).

use serde::Serialize;

/// A follower's contact with its target, as the trace's `contact` column spells it.
///
/// The discriminant is the state's code in the MCAP recording and the HTML
/// replay (`0 none` ... `9 reckoned`; `no-track`, added last, is 10).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
#[repr(u8)]
pub enum ContactState {
    /// No sensor or no target (mission vehicles).
    #[default]
    None = 0,
    /// Gate or ideal sensor: the target is seen this step.
    Direct = 1,
    /// Gate sensor: the target is outside the fan this step.
    Unseen = 2,
    /// FLS: a new track awaits confirmation (the follower keeps searching).
    Tentative = 3,
    /// FLS: a confirmed track updated at the last ping.
    Tracking = 4,
    /// FLS: a confirmed track that missed its last ping(s), flown on its prediction.
    Coasting = 5,
    /// FLS: no track; heading for the target's last known position.
    Lost = 6,
    /// FLS: no track; turning circles to sweep the horizon.
    Searching = 7,
    /// Modem: a report of the target arrived this step.
    Reported = 8,
    /// Modem: no report this step; flown on the filter's prediction.
    Reckoned = 9,
    /// FLS: no track, and the vehicle is not searching (it is flown from outside).
    NoTrack = 10,
}

impl ContactState {
    /// Every state, in code order (`ALL[c as usize] == c`).
    pub const ALL: [ContactState; 11] = [
        ContactState::None,
        ContactState::Direct,
        ContactState::Unseen,
        ContactState::Tentative,
        ContactState::Tracking,
        ContactState::Coasting,
        ContactState::Lost,
        ContactState::Searching,
        ContactState::Reported,
        ContactState::Reckoned,
        ContactState::NoTrack,
    ];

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
            ContactState::Reported => "reported",
            ContactState::Reckoned => "reckoned",
            ContactState::NoTrack => "no-track",
        }
    }

    /// Parses a `contact` cell: a trace spelling, or the older `1`
    /// ([`Direct`](Self::Direct)), `0` ([`Unseen`](Self::Unseen)) or empty
    /// ([`None`](Self::None)).
    pub fn parse(cell: &str) -> Option<ContactState> {
        match cell.trim() {
            "" => Some(ContactState::None),
            "1" => Some(ContactState::Direct),
            "0" => Some(ContactState::Unseen),
            word => Self::ALL.into_iter().find(|c| c.as_str() == word),
        }
    }

    /// Whether the follower steers from an estimate of its target (or sees it).
    pub fn has_target(self) -> bool {
        matches!(
            self,
            ContactState::Direct
                | ContactState::Tracking
                | ContactState::Coasting
                | ContactState::Reported
                | ContactState::Reckoned
        )
    }

    /// Whether the follower has the target in view or in a live track (a
    /// tentative one too): what a viewer draws as held.
    pub fn held(self) -> bool {
        self.has_target() || self == ContactState::Tentative
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_state_round_trips_and_sits_at_its_code() {
        for (i, c) in ContactState::ALL.into_iter().enumerate() {
            assert_eq!(ContactState::parse(c.as_str()), Some(c));
            assert_eq!(c as usize, i);
            assert_eq!(
                serde_json::to_value(c).unwrap(),
                serde_json::json!(c.as_str())
            );
        }
        assert_eq!(ContactState::parse("1"), Some(ContactState::Direct));
        assert_eq!(ContactState::parse("0"), Some(ContactState::Unseen));
        assert_eq!(ContactState::parse(" "), Some(ContactState::None));
        assert_eq!(ContactState::parse("no track"), None);
    }
}
