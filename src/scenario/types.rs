//! The scenario file's types (serde), with defaults and validation.

use indexmap::IndexMap;
use serde::{Deserialize, Serialize};

use crate::angle::AngleWrap;
use crate::avoidance::AvoidParams;
use crate::control::SlidingModeParams;
use crate::formation::SearchParams;
use crate::formation::{FollowParams, FormationSpec};
use crate::guidance::MissionParams;
use crate::model::{FinParams, PropulsionParams};
use crate::modem::ModemParams;
use crate::navigation::NavigationParams;
use crate::obstacle::{FieldParams, ObstacleSpec};
use crate::ocean::Current;
use crate::sim::Integrator;
use crate::sonar::SonarParams;
use crate::tracking::TrackerParams;

/// A whole scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name, used for the default output directory `out/<name>`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// One line on what it is.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// Stepping.
    #[serde(default)]
    pub simulation: SimulationSpec,
    /// Ocean current (uniform), m/s.
    #[serde(default)]
    pub current: Current,
    /// Summary statistics settings.
    #[serde(default)]
    pub metrics: MetricsSpec,
    /// What to write.
    #[serde(default)]
    pub output: OutputSpec,
    /// Separation safety thresholds.
    #[serde(default)]
    pub separation: SeparationSpec,
    /// The vehicles by name, in order.
    #[serde(default)]
    pub vehicles: IndexMap<String, VehicleSpec>,
    /// A formation template, expanded into followers when the scenario is loaded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub formation: Option<FormationSpec>,
    /// The seabed (with a vertical plane only: `scenario::depth`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seabed: Option<super::SeabedSpec>,
    /// Obstacles: circles and polygons (`[[obstacles]]`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<ObstacleSpec>,
    /// A field of rocks drawn from a seed (`[obstacle_field]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacle_field: Option<FieldParams>,
    /// The acoustic modem channel of followers with `sonar.kind = "modem"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modem: Option<ModemParams>,
    /// Every vehicle's navigation errors (a vehicle's own `navigation` table
    /// replaces it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub navigation: Option<NavigationParams>,
}

/// Separation safety: thresholds for the closest-approach statistics and events.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SeparationSpec {
    /// Two vehicles closer than this have collided, m (two REMUS hulls, 1.6 m
    /// long, side by side touch at about 0.2 m; end to end at 1.6 m).
    pub collision_m: f64,
    /// Closer than this is a near miss, m.
    pub near_miss_m: f64,
    /// Pairs are looked for within this distance; the fleet minimum separation is
    /// reported when it is below it, m.
    pub search_radius_m: f64,
}

impl Default for SeparationSpec {
    fn default() -> Self {
        SeparationSpec {
            collision_m: 1.0,
            near_miss_m: 3.0,
            search_radius_m: 25.0,
        }
    }
}

/// Stepping settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSpec {
    /// Step, s (appendix: 0.0625).
    pub dt_s: f64,
    /// Time limit, s (appendix: 1800).
    pub duration_s: f64,
    /// Integration scheme.
    pub integrator: Integrator,
    /// How heading and bearing errors are wrapped.
    pub angle_wrap: AngleWrap,
    /// Seed of every random draw in the run (sensor noise, clutter): the same
    /// scenario and seed give the same bits out. Any u64: TOML integers stop
    /// at i64::MAX, so larger seeds are written as decimal strings.
    #[serde(with = "seed")]
    pub seed: u64,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        SimulationSpec {
            dt_s: 0.0625,
            duration_s: 1800.0,
            integrator: Integrator::LaggedEuler,
            angle_wrap: AngleWrap::Appendix,
            seed: 1,
        }
    }
}

impl SimulationSpec {
    /// Number of steps the time limit allows (the appendix's `length(t) - 1`).
    pub fn max_steps(&self) -> u64 {
        (self.duration_s / self.dt_s + 1e-9).floor() as u64
    }
}

/// Summary statistics settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MetricsSpec {
    /// A follower has converged once its range is within this of the command, m.
    pub converge_tol_m: f64,
    /// For the effort on straight legs: a mission vehicle turning faster than
    /// this is turning, degrees per second.
    pub straight_yaw_rate_degps: f64,
    /// A step is on a straight leg once every mission vehicle has not turned
    /// for this long, s.
    pub straight_settle_s: f64,
}

impl Default for MetricsSpec {
    fn default() -> Self {
        MetricsSpec {
            converge_tol_m: 0.1,
            straight_yaw_rate_degps: 1.0,
            straight_settle_s: 20.0,
        }
    }
}

/// Output settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// Record every Nth step in the trace (statistics use every step).
    pub record_every: u64,
    /// Write PNG and SVG plots.
    pub plots: bool,
    /// Time of the `sonar_fan` plot, s (the ping nearest it); absent = mid-run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fan_time_s: Option<f64>,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            record_every: 1,
            plots: true,
            fan_time_s: None,
        }
    }
}

/// Where a vehicle starts.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StartSpec {
    /// North, m.
    pub x_m: f64,
    /// East, m.
    pub y_m: f64,
    /// Heading, degrees clockwise from north.
    pub heading_deg: f64,
    /// Sway velocity, m/s.
    pub v_mps: f64,
    /// Yaw rate, degrees/s.
    pub r_degps: f64,
    /// Forward speed through the water, m/s, for a vehicle with propulsion
    /// (absent: its cruise speed, the mission's speed or the follower's
    /// nominal speed within its limits). A vehicle whose speed is set
    /// directly has none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub u_mps: Option<f64>,
}

/// One vehicle: its model, and either a mission or a target to follow.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// Initial state.
    #[serde(default)]
    pub start: StartSpec,
    /// Its model: the kind (the thesis's `linear` by default) and its
    /// parameters (`scenario::ModelSpec`).
    #[serde(default)]
    pub model: super::ModelSpec,
    /// Heading autopilot for a mission vehicle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub autopilot: Option<SlidingModeParams>,
    /// A waypoint mission (makes this a mission vehicle).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mission: Option<MissionParams>,
    /// A target to follow (makes this a follower).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub follow: Option<FollowParams>,
    /// The follower's forward-looking sonar.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sonar: Option<SonarParams>,
    /// The tracker of an fls follower.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tracker: Option<TrackerParams>,
    /// The search manoeuvre of an fls follower.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub search: Option<SearchParams>,
    /// The rudder's servo (absent: ideal, the rudder is the saturated command,
    /// as in the appendix).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuators: Option<FinParams>,
    /// Propulsion: surge as a state driven by thrust (absent: the speed is
    /// set directly, as in the appendix).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub propulsion: Option<PropulsionParams>,
    /// Its vertical plane (with one, every vehicle has one: `scenario::depth`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<super::DepthSpec>,
    /// Obstacle avoidance from the vehicle's own sonar.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub avoid_obstacles: Option<AvoidParams>,
    /// This vehicle's navigation errors (instead of the scenario's `[navigation]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub navigation: Option<NavigationParams>,
}

impl Scenario {
    /// The navigation errors of `v`: its own, else the scenario's.
    pub fn navigation_of(&self, v: &VehicleSpec) -> Option<NavigationParams> {
        v.navigation.or(self.navigation)
    }

    /// The scenario's name (set by the loader when the file has none).
    pub fn name(&self) -> &str {
        self.name.as_deref().unwrap_or("scenario")
    }
}

/// A u64 seed in TOML, whose integers are i64: an integer from 0 to i64::MAX,
/// or a string of decimal digits for any u64 (written so above i64::MAX).
mod seed {
    use serde::de::{self, Visitor};
    use serde::{Deserializer, Serializer};
    use std::fmt;

    pub fn serialize<S: Serializer>(seed: &u64, s: S) -> Result<S::Ok, S::Error> {
        match i64::try_from(*seed) {
            Ok(i) => s.serialize_i64(i),
            Err(_) => s.serialize_str(&seed.to_string()),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<u64, D::Error> {
        d.deserialize_any(Seed)
    }

    struct Seed;

    const RANGE: &str = "a seed is a whole number from 0 to 18446744073709551615";

    impl Visitor<'_> for Seed {
        type Value = u64;

        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            write!(
                f,
                "a whole number from 0 to 18446744073709551615 (above 9223372036854775807 as a string, e.g. \"18446744073709551615\")"
            )
        }

        fn visit_u64<E: de::Error>(self, v: u64) -> Result<u64, E> {
            Ok(v)
        }

        fn visit_i64<E: de::Error>(self, v: i64) -> Result<u64, E> {
            u64::try_from(v).map_err(|_| E::custom(format!("{RANGE}, got {v}")))
        }

        fn visit_str<E: de::Error>(self, v: &str) -> Result<u64, E> {
            if !v.is_empty() && v.bytes().all(|b| b.is_ascii_digit()) {
                v.parse()
                    .map_err(|_| E::custom(format!("{RANGE}, got {v} (too large)")))
            } else {
                Err(E::custom(format!("{RANGE}, got \"{v}\"")))
            }
        }
    }
}
