//! What can be wrong with a scenario, as data.
//!
//! Validation finds an [`Invalid`]: a dotted key path and an [`ErrorKind`] that
//! carries the numbers involved. Loading locates it in the text or in the
//! override that supplied the value, giving a [`ScenarioError`]. Parsing a
//! `KEY=VALUE` override gives an [`OverrideError`].
//!
//! None of these know about a command line: their `Display` says "override"
//! where a program would name its own flag. A program builds its own line from
//! the parts ([`ScenarioError::place`], [`ScenarioError::override_key`],
//! [`ScenarioError::key_beyond_override`], [`ScenarioError::message`]).

use std::fmt;

/// A semantic problem found by validation: the key and what is wrong with it.
#[derive(Debug, Clone, PartialEq)]
pub struct Invalid {
    /// Dotted key path, e.g. `vehicles.follower.follow.range_m`; empty when
    /// the deserialiser could not say where in the document it failed.
    pub key: String,
    /// What is wrong.
    pub kind: ErrorKind,
}

impl Invalid {
    /// A problem at `key`.
    pub fn at(key: impl Into<String>, kind: ErrorKind) -> Self {
        Invalid {
            key: key.into(),
            kind,
        }
    }

    /// Parameters that a model or controller design refused, in its own words.
    pub(crate) fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        Invalid::at(
            key,
            ErrorKind::Design {
                message: message.into(),
            },
        )
    }
}

/// `key 'k': message`, or the message alone when the key is empty (a problem
/// with the document as a whole).
impl fmt::Display for Invalid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.key.is_empty() {
            write!(f, "key '{}': ", self.key)?;
        }
        write!(f, "{}", one_line(&self.kind.to_string()))
    }
}

impl std::error::Error for Invalid {}

/// Which end points of a range are allowed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bounds {
    /// `min <= value <= max`.
    Closed,
    /// `min < value < max`.
    Open,
    /// `min < value <= max`.
    LeftOpen,
}

/// Why a name is refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NameProblem {
    /// No characters.
    #[error("it is empty")]
    Empty,
    /// Longer than [`MAX_NAME_LEN`](super::MAX_NAME_LEN).
    #[error("it has {len} characters, more than {max}")]
    TooLong {
        /// Its length in characters.
        len: usize,
        /// The most allowed.
        max: usize,
    },
    /// `.` or `..`, which name directories.
    #[error("'.' and '..' name directories")]
    Dots,
    /// A character outside the allowed set (ASCII letters, digits, `-`, `_`,
    /// and `.` in a scenario name).
    #[error("it contains {0:?}")]
    Character(char),
}

/// What is wrong, with the numbers involved.
///
/// The `Display` text is the message without any key or place, e.g. `must be
/// greater than 0, got -1`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The TOML parser or the deserialiser refused the text (syntax, an unknown
    /// key, a wrong type); its own words.
    #[error("{message}")]
    Parse {
        /// The parser's message.
        message: String,
    },
    /// An integer literal beyond TOML's 64-bit signed range.
    #[error(
        "is larger than TOML's largest integer, 9223372036854775807; write a larger seed as a string, e.g. seed = \"18446744073709551615\""
    )]
    IntegerTooLarge,
    /// NaN or infinite.
    #[error("must be a finite number, got {value}")]
    NotFinite {
        /// The value.
        value: f64,
    },
    /// Zero or negative where a positive number is needed.
    #[error("must be greater than 0, got {value}")]
    NotPositive {
        /// The value.
        value: f64,
    },
    /// Negative where zero or more is needed.
    #[error("must not be negative, got {value}")]
    Negative {
        /// The value.
        value: f64,
    },
    /// Above a maximum.
    #[error("must be at most {max}, got {value}")]
    AboveMax {
        /// The value.
        value: f64,
        /// The maximum.
        max: f64,
    },
    /// Outside a range.
    #[error("{}", range_text(*.value, *.min, *.max, *.bounds))]
    OutOfRange {
        /// The value.
        value: f64,
        /// The lower end.
        min: f64,
        /// The upper end.
        max: f64,
        /// Which ends are allowed.
        bounds: Bounds,
    },
    /// A count below its minimum.
    #[error("must be at least {min}")]
    TooFew {
        /// The value.
        value: u64,
        /// The minimum.
        min: u64,
    },
    /// A lower limit above its upper limit (the key is the lower one).
    #[error("is above {max_key} ({min} > {max})")]
    MinAboveMax {
        /// The lower limit.
        min: f64,
        /// The upper limit.
        max: f64,
        /// The upper limit's key, relative to the same table.
        max_key: &'static str,
    },
    /// A value that must be below another one is not.
    #[error("must be below {other_key} ({value} >= {other})")]
    NotBelow {
        /// The value.
        value: f64,
        /// The other value.
        other: f64,
        /// The other key, relative to the same table.
        other_key: &'static str,
    },
    /// A value that must not be below another one is.
    #[error("must not be below {other_key} ({value} < {other})")]
    Below {
        /// The value.
        value: f64,
        /// The other value.
        other: f64,
        /// The other key, relative to the same table.
        other_key: &'static str,
    },
    /// Zero or positive where a negative number is needed.
    #[error("must be less than 0, got {value}")]
    NotNegative {
        /// The value.
        value: f64,
    },
    /// An added mass that leaves the surge inertia `m - X_udot` not positive.
    #[error(
        "leaves m - x_udot_kg = {inertia_kg} kg, which must be positive (m = {mass_kg} kg, the model's W / g)"
    )]
    SurgeInertia {
        /// m - X_udot, kg.
        inertia_kg: f64,
        /// m, kg.
        mass_kg: f64,
    },
    /// The step is longer than the time limit.
    #[error("is longer than the duration ({dt_s} s > {duration_s} s)")]
    StepLongerThanDuration {
        /// The step, s.
        dt_s: f64,
        /// The time limit, s.
        duration_s: f64,
    },
    /// The sonar's range cell is longer than its range span.
    #[error("is longer than the range span ({value} > {span} m)")]
    LongerThanSpan {
        /// The range cell, m.
        value: f64,
        /// Maximum minus minimum range, m.
        span: f64,
    },
    /// The tracker's M-of-N confirmation counts are inconsistent.
    #[error("needs 1 <= confirm_hits <= confirm_pings <= 32, got {hits} of {pings}")]
    ConfirmCounts {
        /// `confirm_hits`.
        hits: u64,
        /// `confirm_pings`.
        pings: u64,
    },
    /// The scenario has no vehicles.
    #[error("the scenario has no vehicles")]
    NoVehicles,
    /// More vehicles than [`MAX_VEHICLES`](super::MAX_VEHICLES).
    #[error("the scenario would have {count} vehicles; at most {max} are allowed")]
    TooManyVehicles {
        /// How many the scenario asks for.
        count: u64,
        /// The limit.
        max: u64,
    },
    /// A scenario or vehicle name that cannot be used.
    #[error("'{name}' cannot be a name: {problem} ({})", name_rule(*.vehicle))]
    BadName {
        /// The name, as written.
        name: String,
        /// What is wrong with it.
        problem: NameProblem,
        /// A vehicle name (no `.`: it is part of key paths) rather than the
        /// scenario's.
        vehicle: bool,
    },
    /// A vehicle with neither a mission nor a target.
    #[error("needs either a [mission] (waypoints) or a [follow] (a target)")]
    NoRole,
    /// A vehicle with both a mission and a target.
    #[error("a vehicle has either a mission or a target to follow, not both")]
    BothRoles,
    /// A sonar on a mission vehicle that does not avoid obstacles.
    #[error(
        "a mission vehicle carries a sonar only to avoid obstacles: give it avoid_obstacles and sonar.kind = \"fls\""
    )]
    SonarOnMissionVehicle,
    /// Obstacle avoidance without a forward-looking sonar to feed its map.
    #[error(
        "obstacle avoidance maps what the vehicle's own sonar sees: give it sonar.kind = \"fls\""
    )]
    AvoidWithoutFls,
    /// Obstacle avoidance on a follower of the bearing law.
    #[error(
        "obstacle avoidance bends a heading command: on a follower it needs follow.frame = \"target\""
    )]
    AvoidWithoutHeading,
    /// An obstacle entry with no shape or two.
    #[error(
        "an obstacle is either circle = {{ x_m, y_m, r_m }} or polygon = [[x_m, y_m], ...], {found}"
    )]
    ObstacleShape {
        /// What was given.
        found: &'static str,
    },
    /// A polygon with too few vertices.
    #[error("a polygon needs at least 3 vertices, got {count}")]
    PolygonTooFew {
        /// Vertices given.
        count: usize,
    },
    /// A polygon vertex with a NaN or infinite coordinate.
    #[error("vertex {index} is not finite: [{}, {}]", .point[0], .point[1])]
    VertexNotFinite {
        /// 1-based vertex number.
        index: usize,
        /// The vertex.
        point: [f64; 2],
    },
    /// A polygon vertex that is not two numbers.
    #[error("vertex {index} has {len} values; a vertex is [x_m north, y_m east], two numbers")]
    VertexArity {
        /// 1-based vertex number.
        index: usize,
        /// How many values it has.
        len: usize,
    },
    /// A polygon whose edges cross, or that encloses no area.
    #[error("the polygon's edges cross or enclose no area; list its vertices in order round it")]
    PolygonNotSimple,
    /// A sonar fan wider than the obstacle echoes allow.
    #[error(
        "with obstacles a sonar's fan is at most 180 degrees (faces are seen ahead), got {value}"
    )]
    FanTooWideForObstacles {
        /// The fan, degrees.
        value: f64,
    },
    /// A tracker or search manoeuvre on a mission vehicle.
    #[error("only fls followers track and search")]
    TrackerOnMissionVehicle,
    /// A tracker or search manoeuvre on a follower without an fls sonar.
    #[error("only a follower with sonar.kind = \"fls\" tracks and searches")]
    TrackerWithoutFls,
    /// `follow.speed_heading = "track"` without an fls tracker.
    #[error(
        "\"track\" uses an fls tracker's estimate; this follower's sonar is not kind = \"fls\""
    )]
    TrackWithoutFls,
    /// `follow.speed_heading = "target"` on an fls follower.
    #[error(
        "\"target\" reads the leader's true heading, which an fls cannot measure; use \"own\" or \"track\""
    )]
    TrueHeadingWithFls,
    /// A heading autopilot on a follower that steers by the bearing law.
    #[error(
        "a follower with frame = \"follower\" steers by the thesis's bearing law and has no heading autopilot"
    )]
    AutopilotOnBearingFollower,
    /// Collision avoidance outside the target-frame slot law.
    #[error(
        "collision avoidance is part of the target-frame slot law: set follow.frame = \"target\""
    )]
    AvoidanceWithoutSlot,
    /// A start speed on a vehicle whose speed is set directly.
    #[error(
        "a start speed is for a vehicle with [propulsion] (speed as a state); this vehicle's speed is set directly"
    )]
    SpeedWithoutPropulsion,
    /// A mission with no waypoints.
    #[error("the mission has no waypoints")]
    NoWaypoints,
    /// A waypoint that is not two numbers (or three, with a depth).
    #[error(
        "waypoint {index} has {len} values; a waypoint is [x_m north, y_m east], or [x_m, y_m, z_m depth] for a vehicle with a depth table"
    )]
    WaypointArity {
        /// 1-based waypoint number.
        index: usize,
        /// How many values it has.
        len: usize,
    },
    /// A waypoint with a NaN or infinite coordinate.
    #[error("waypoint {index} is not finite: [{}, {}]", .point[0], .point[1])]
    WaypointNotFinite {
        /// 1-based waypoint number.
        index: usize,
        /// The waypoint.
        point: [f64; 2],
    },
    /// A waypoint on the point before it (the start for the first).
    #[error("waypoint {index} coincides with the point before it, so its track has no direction")]
    WaypointRepeated {
        /// 1-based waypoint number.
        index: usize,
    },
    /// A follower with no target.
    #[error("is missing: name the vehicle to follow")]
    NoTarget,
    /// A follower following itself.
    #[error("a vehicle cannot follow itself")]
    FollowsItself,
    /// A name that is not one of the vehicles.
    #[error("no vehicle named '{name}' (vehicles: {})", list(known))]
    UnknownVehicle {
        /// The name given.
        name: String,
        /// The scenario's vehicles.
        known: Vec<String>,
    },
    /// Followers following one another round a loop, with no mission vehicle.
    #[error(
        "vehicles {} follow one another in a loop; a chain of followers must end at a vehicle with a mission",
        cycle_text(cycle)
    )]
    FollowCycle {
        /// The vehicles of the loop, in following order (each follows the next;
        /// the last follows the first).
        cycle: Vec<String>,
    },
    /// A modem follower in a scenario with no channel.
    #[error("a follower with sonar.kind = \"modem\" needs a [modem] table (the channel)")]
    ModemWithoutChannel,
    /// A modem follower whose target does not broadcast.
    #[error("its target '{target}' is not among modem.broadcasters, so it would never hear it")]
    TargetNotBroadcasting {
        /// The target's name.
        target: String,
    },
    /// A vehicle listed twice among the broadcasters.
    #[error("'{name}' is listed twice")]
    DuplicateBroadcaster {
        /// The name.
        name: String,
    },
    /// A report larger than a packet of the rate.
    #[error("a {bytes}-byte report does not fit a rate-{rate} packet ({frames} frames of {frame_bytes} bytes, {} bytes); reports are not split over packets", frames * frame_bytes)]
    MessageTooLarge {
        /// The report's size, bytes.
        bytes: u32,
        /// The rate.
        rate: u32,
        /// Frames per packet.
        frames: u32,
        /// Bytes per frame.
        frame_bytes: u32,
    },
    /// A slot too short for the packet it carries.
    #[error("is shorter than the packet's time on the air ({slot_s} s < {airtime_s} s)")]
    SlotShorterThanAirtime {
        /// The slot, s.
        slot_s: f64,
        /// The airtime, s.
        airtime_s: f64,
    },
    /// Two lists that must be as long as each other.
    #[error(
        "has {len} values but {other_key} has {other_len}; give one probability per range, at least one"
    )]
    LengthMismatch {
        /// This list's length.
        len: usize,
        /// The other list.
        other_key: &'static str,
        /// Its length.
        other_len: usize,
    },
    /// A list that must increase.
    #[error("must increase: value {index} ({value}) is not above the one before it")]
    NotIncreasing {
        /// The index of the value.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A formation key that the template sets itself.
    #[error("is set by the template; leave it out")]
    SetByTemplate,
    /// A formation vehicle with the name of a vehicle of the scenario.
    #[error("the template's vehicle '{name}' clashes with a vehicle of the scenario")]
    NameClash {
        /// The name.
        name: String,
    },
    /// An override that goes through a value as if it were a table.
    #[error("'{key}' is a {found}, not a table")]
    NotATable {
        /// The key that holds a value.
        key: String,
        /// The TOML type of that value.
        found: &'static str,
    },
    /// Steering model coefficients that the model refuses, in its words.
    #[error("{message}")]
    Model {
        /// The model's message.
        message: String,
    },
    /// Parameters that a model or controller design refused while the scenario
    /// was built, in its words.
    #[error("{message}")]
    Design {
        /// The design's message.
        message: String,
    },
}

fn name_rule(vehicle: bool) -> String {
    let max = super::MAX_NAME_LEN;
    if vehicle {
        format!("a vehicle name is 1 to {max} ASCII letters, digits, '-' and '_'")
    } else {
        format!("a scenario name is 1 to {max} ASCII letters, digits, '-', '_' and '.'")
    }
}

fn range_text(value: f64, min: f64, max: f64, bounds: Bounds) -> String {
    match bounds {
        Bounds::Closed => format!("must be between {min} and {max}, got {value}"),
        Bounds::Open => format!("must be strictly between {min} and {max}, got {value}"),
        Bounds::LeftOpen => format!("must be in ({min}, {max}], got {value}"),
    }
}

/// The names a one-line message lists before it says how many there are.
const LISTED_NAMES: usize = 12;

fn list(names: &[String]) -> String {
    let shown: Vec<&str> = names
        .iter()
        .take(LISTED_NAMES)
        .map(String::as_str)
        .collect();
    if names.len() > LISTED_NAMES {
        format!("{}, ... {} in all", shown.join(", "), names.len())
    } else {
        shown.join(", ")
    }
}

fn cycle_text(cycle: &[String]) -> String {
    let mut names: Vec<&str> = cycle.iter().map(String::as_str).collect();
    if let Some(first) = cycle.first() {
        names.push(first);
    }
    names.join(" -> ")
}

/// Where the offending value came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Origin {
    /// The scenario text (a file or a preset).
    Text,
    /// An override passed to [`load`](super::load).
    Override {
        /// Its position in the overrides.
        index: usize,
        /// Its key, as given.
        key: String,
        /// The vehicle this override brings into being, when the scenario text
        /// has no vehicle of that name (often a misspelt name).
        creates_vehicle: Option<String>,
    },
}

/// A scenario that could not be loaded: where and why.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError {
    /// Where the scenario came from (a path or `preset NAME`).
    pub source: String,
    /// 1-based line in that source, when the error has one.
    pub line: Option<usize>,
    /// Dotted key path, when the error concerns one key.
    pub key: Option<String>,
    /// Whether the value came from the text or an override.
    pub origin: Origin,
    /// What is wrong.
    pub kind: ErrorKind,
}

impl ScenarioError {
    /// `source` or `source:line`.
    pub fn place(&self) -> String {
        match self.line {
            Some(l) => format!("{}:{l}", self.source),
            None => self.source.clone(),
        }
    }

    /// The key the error concerns, if any.
    pub fn key(&self) -> Option<&str> {
        self.key.as_deref()
    }

    /// The key of the override that supplied the value, if one did.
    pub fn override_key(&self) -> Option<&str> {
        match &self.origin {
            Origin::Override { key, .. } => Some(key),
            Origin::Text => None,
        }
    }

    /// Whether the value came from the override with this key.
    pub fn is_from_override(&self, key: &str) -> bool {
        self.override_key() == Some(key)
    }

    /// The key when it differs from the override's key (for a line that
    /// already names the override).
    pub fn key_beyond_override(&self) -> Option<&str> {
        let k = self.key.as_deref()?;
        match &self.origin {
            Origin::Override { key, .. } if key == k => None,
            _ => Some(k),
        }
    }

    /// What is wrong, on one line, with no place or key: the kind's text, and
    /// for an override that creates a vehicle, a note saying so.
    pub fn message(&self) -> String {
        let mut m = one_line(&self.kind.to_string());
        if let Origin::Override {
            creates_vehicle: Some(v),
            ..
        } = &self.origin
        {
            m.push_str(&format!(
                " (there is no vehicle '{v}' in {}: this override creates it)",
                self.source
            ));
        }
        m
    }
}

/// Folds whatever a parser said onto one line.
fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// `source:line: key 'k': message`, or for a value from an override
/// `source: override 'k': message` (with `key 'j':` after it when the error
/// concerns another key).
impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: ", self.place())?;
        if let Some(o) = self.override_key() {
            write!(f, "override '{o}': ")?;
        }
        if let Some(k) = self.key_beyond_override() {
            write!(f, "key '{k}': ")?;
        }
        write!(f, "{}", self.message())
    }
}

impl std::error::Error for ScenarioError {}

/// A `KEY=VALUE` override that could not be parsed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("'{text}': {kind}")]
pub struct OverrideError {
    /// The whole text given.
    pub text: String,
    /// What is wrong.
    pub kind: OverrideErrorKind,
}

/// What is wrong with an override's text.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum OverrideErrorKind {
    /// No `=`.
    #[error("expected KEY=VALUE, e.g. current.north=0.2")]
    NoEquals,
    /// A key such as `a..b` or `.a`.
    #[error("the key '{key}' has an empty part")]
    EmptyKeyPart {
        /// The key.
        key: String,
    },
    /// Nothing after `=`.
    #[error("no value after '='")]
    NoValue,
    /// A value that is neither TOML nor a bare word.
    #[error("'{value}' is not a TOML value ({message})")]
    NotToml {
        /// The value text.
        value: String,
        /// The TOML parser's message.
        message: String,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cycle_is_written_round_to_its_first_vehicle() {
        let k = ErrorKind::FollowCycle {
            cycle: vec!["a".into(), "b".into()],
        };
        assert!(k.to_string().starts_with("vehicles a -> b -> a follow"));
    }

    #[test]
    fn a_long_list_of_vehicles_is_cut() {
        let k = ErrorKind::UnknownVehicle {
            name: "x".into(),
            known: (0..1000).map(|i| format!("f{i}")).collect(),
        };
        let m = k.to_string();
        assert!(m.ends_with("f11, ... 1000 in all)"), "{m}");
    }

    #[test]
    fn the_library_names_no_flag() {
        let e = ScenarioError {
            source: "preset thesis".into(),
            line: None,
            key: Some("simulation.dt_s".into()),
            origin: Origin::Override {
                index: 0,
                key: "simulation.dt_s".into(),
                creates_vehicle: None,
            },
            kind: ErrorKind::NotPositive { value: 0.0 },
        };
        assert_eq!(
            e.to_string(),
            "preset thesis: override 'simulation.dt_s': must be greater than 0, got 0"
        );
        assert!(e.is_from_override("simulation.dt_s"));
        assert_eq!(e.key_beyond_override(), None);
        assert_eq!(e.message(), "must be greater than 0, got 0");
    }
}
