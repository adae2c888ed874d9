//! Loading: the text, then the overrides, then the types, the formation and
//! the meaning; each problem located in the text or in the override that
//! supplied the value.

use super::error::{ErrorKind, Invalid, Origin, ScenarioError};
use super::locate as text;
use super::{Override, Scenario};

/// A scenario loaded from text, with the text kept for error locations.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The parsed, overridden scenario.
    pub scenario: Scenario,
    /// The effective scenario as TOML (after overrides), for the run directory.
    pub resolved_toml: String,
    /// Where it came from.
    pub source: String,
}

/// Parses scenario text, applies overrides and validates it.
///
/// `source` names the text in errors (a path or `preset thesis`); `default_name`
/// is used when the scenario has no `name` key (it must follow the name rule,
/// [`check_scenario_name`](super::check_scenario_name)).
#[allow(
    clippy::result_large_err,
    reason = "the error is rare and smaller than the Loaded it replaces"
)]
pub fn load(
    text: &str,
    source: &str,
    default_name: &str,
    overrides: &[Override],
) -> Result<Loaded, ScenarioError> {
    let loc = Locator {
        text,
        source,
        overrides,
    };
    // 1. Syntax.
    let mut table: toml::Table = toml::from_str(text).map_err(|e| loc.syntax(&e))?;
    // 2. Overrides.
    for (i, o) in overrides.iter().enumerate() {
        o.set_in(&mut table)
            .map_err(|inv| loc.of_override(i, inv.kind))?;
    }
    // 3. What the types let through; a waypoint's depth into its vehicle's legs.
    let lifted = lift_waypoint_depths(&mut table).map_err(|inv| loc.locate(inv))?;
    check_shape(&table).map_err(|inv| loc.locate(inv))?;
    // 4. Structure and types. With no overrides, deserialise the user's own text
    // so the parser's spans are lines of it; otherwise the merged document.
    let merged = if overrides.is_empty() && !lifted {
        text.to_string()
    } else {
        toml::to_string(&table).map_err(|e| loc.unplaced(e.to_string()))?
    };
    let mut scenario: Scenario = toml::from_str(&merged).map_err(|e| loc.types(&e, &merged))?;
    if scenario.name.is_none() {
        scenario.name = Some(default_name.to_string());
    }
    // 5. Templates, then meaning. Every follower's sonar table is written out in
    // full (a viewer draws fans from fov_deg, min_range_m and max_range_m).
    let written = scenario.vehicles.len();
    scenario.expand_formation().map_err(|inv| loc.locate(inv))?;
    for v in scenario.vehicles.values_mut() {
        if v.follow.is_some() && v.sonar.is_none() {
            v.sonar = Some(Default::default());
        }
    }
    scenario
        .validate()
        .map_err(|inv| loc.locate(to_formation_key(&scenario, written, inv)))?;
    scenario.resolve_models().map_err(|inv| loc.locate(inv))?;
    let resolved_toml = toml::to_string(&scenario).map_err(|e| loc.unplaced(e.to_string()))?;
    Ok(Loaded {
        scenario,
        resolved_toml,
        source: source.to_string(),
    })
}

/// Locates a problem found after loading (by [`build`](super::build), say) in
/// the text and overrides that [`load`] was given.
pub fn locate(text: &str, source: &str, overrides: &[Override], problem: Invalid) -> ScenarioError {
    Locator {
        text,
        source,
        overrides,
    }
    .locate(problem)
}

impl Scenario {
    /// Deserialises and validates an already-parsed, already-overridden
    /// scenario table: the fast path for sweeps, which parse the text once and
    /// run it many times. The table is taken as it is (a formation is not
    /// expanded: give it [`Loaded::resolved_toml`], parsed). Errors name the
    /// key but no line: [`load`] the text for those.
    pub fn from_table(mut table: toml::Table, default_name: &str) -> Result<Scenario, Invalid> {
        lift_waypoint_depths(&mut table)?;
        check_shape(&table)?;
        let mut scenario: Scenario =
            toml::Value::Table(table)
                .try_into()
                .map_err(|e: toml::de::Error| {
                    Invalid::at(
                        keys_of(&e),
                        ErrorKind::Parse {
                            message: e.message().to_string(),
                        },
                    )
                })?;
        if scenario.name.is_none() {
            scenario.name = Some(default_name.to_string());
        }
        scenario.validate()?;
        scenario.resolve_models()?;
        Ok(scenario)
    }
}

/// [`Scenario::from_table`] with the error as text (`key 'k': message`), for
/// callers that pass errors on as text.
pub fn from_table(table: toml::Table, default_name: &str) -> Result<Scenario, String> {
    Scenario::from_table(table, default_name).map_err(|e| e.to_string())
}

/// The key path a deserialiser error names when it has no span (its
/// `Display` ends with ``in `a.b` ``).
fn keys_of(e: &toml::de::Error) -> String {
    e.to_string()
        .lines()
        .rev()
        .find_map(|l| l.strip_prefix("in `")?.strip_suffix('`'))
        .unwrap_or("")
        .to_string()
}

/// Waypoints `[x, y, z]`: the third number is the depth on the way to that
/// waypoint, m; a waypoint `[x, y]` among them holds the depth of the leg
/// before it (the vehicle's start depth for the first). They become the
/// vehicle's `depth.legs_m`, and the waypoints `[x, y]`, so the resolved
/// scenario says it one way. A waypoint's depth needs a `[depth]` table without
/// `legs_m` of its own (without a table the waypoints are left for
/// [`check_shape`] to refuse). Returns whether any waypoint had one.
fn lift_waypoint_depths(table: &mut toml::Table) -> Result<bool, Invalid> {
    let Some(toml::Value::Table(vehicles)) = table.get_mut("vehicles") else {
        return Ok(false);
    };
    let number = |z: &toml::Value| z.as_float().or(z.as_integer().map(|i| i as f64));
    let mut lifted = false;
    for (name, v) in vehicles.iter_mut() {
        let Some(v) = v.as_table_mut() else { continue };
        let has_depth = v.get("depth").is_some_and(toml::Value::is_table);
        let Some(toml::Value::Array(waypoints)) =
            v.get_mut("mission").and_then(|m| m.get_mut("waypoints"))
        else {
            continue;
        };
        let three = |w: &toml::Value| w.as_array().is_some_and(|w| w.len() == 3);
        if !has_depth || !waypoints.iter().any(three) {
            continue;
        }
        let key = format!("vehicles.{name}.mission.waypoints");
        let depths = waypoints
            .iter_mut()
            .map(|w| match w.as_array_mut() {
                Some(a) if a.len() == 3 => {
                    a.pop().as_ref().and_then(number).map(Some).ok_or_else(|| {
                        Invalid::new(key.clone(), "a waypoint's depth must be a number, m")
                    })
                }
                _ => Ok(None),
            })
            .collect::<Result<Vec<Option<f64>>, Invalid>>()?;
        let depth = v
            .get_mut("depth")
            .and_then(toml::Value::as_table_mut)
            .expect("a depth table, checked above");
        if depth.contains_key("legs_m") {
            return Err(Invalid::new(
                format!("vehicles.{name}.depth.legs_m"),
                "give the legs' depths as legs_m or as waypoints [x, y, z], not both",
            ));
        }
        let mut held = depth.get("start_m").and_then(number).unwrap_or(0.0);
        let legs = depths
            .into_iter()
            .map(|z| {
                held = z.unwrap_or(held);
                toml::Value::Float(held)
            })
            .collect();
        depth.insert("legs_m".to_string(), toml::Value::Array(legs));
        lifted = true;
    }
    Ok(lifted)
}

/// What the deserialiser lets through: a waypoint of three or more numbers
/// would lose all but the first two.
fn check_shape(table: &toml::Table) -> Result<(), Invalid> {
    if let Some(toml::Value::Array(obstacles)) = table.get("obstacles") {
        for (k, o) in obstacles.iter().enumerate() {
            let Some(p) = o.get("polygon").and_then(toml::Value::as_array) else {
                continue;
            };
            for (i, w) in p.iter().enumerate() {
                if let Some(w) = w.as_array()
                    && w.len() != 2
                {
                    return Err(Invalid::at(
                        format!("obstacles[{k}].polygon"),
                        ErrorKind::VertexArity {
                            index: i + 1,
                            len: w.len(),
                        },
                    ));
                }
            }
        }
    }
    let Some(toml::Value::Table(vehicles)) = table.get("vehicles") else {
        return Ok(());
    };
    for (name, v) in vehicles {
        let Some(waypoints) = v
            .get("mission")
            .and_then(|m| m.get("waypoints"))
            .and_then(toml::Value::as_array)
        else {
            continue;
        };
        for (i, w) in waypoints.iter().enumerate() {
            if let Some(w) = w.as_array()
                && w.len() != 2
            {
                return Err(Invalid::at(
                    format!("vehicles.{name}.mission.waypoints"),
                    ErrorKind::WaypointArity {
                        index: i + 1,
                        len: w.len(),
                    },
                ));
            }
        }
    }
    Ok(())
}

/// Keys of a follower that a formation writes from its own table, so that a
/// problem with one is a problem with `formation.KEY`, not with the vehicle
/// (which the text does not have). The target and the slot are the
/// template's.
fn to_formation_key(sc: &Scenario, written: usize, inv: Invalid) -> Invalid {
    let from_template = |rest: &str| {
        [
            "follow.",
            "sonar.",
            "tracker.",
            "search.",
            "avoid_obstacles.",
        ]
        .iter()
        .any(|p| rest.starts_with(p))
            && ![
                "follow.target",
                "follow.range_m",
                "follow.angle_deg",
                "follow.bearing_deg",
            ]
            .contains(&rest)
    };
    let rest = inv.key.strip_prefix("vehicles.").and_then(|k| {
        let (name, rest) = k.split_once('.')?;
        let i = sc.vehicles.get_index_of(name)?;
        (i >= written && from_template(rest)).then_some(rest)
    });
    match rest {
        Some(rest) => Invalid::at(format!("formation.{rest}"), inv.kind),
        None => inv,
    }
}

/// The text and overrides a scenario was loaded from, to say where a problem is.
struct Locator<'a> {
    text: &'a str,
    source: &'a str,
    overrides: &'a [Override],
}

impl Locator<'_> {
    fn error(
        &self,
        line: Option<usize>,
        key: Option<String>,
        origin: Origin,
        kind: ErrorKind,
    ) -> ScenarioError {
        ScenarioError {
            source: self.source.to_string(),
            line,
            key,
            origin,
            kind,
        }
    }

    fn unplaced(&self, message: String) -> ScenarioError {
        self.error(None, None, Origin::Text, ErrorKind::Parse { message })
    }

    /// A problem with the override itself (it goes through a value).
    fn of_override(&self, index: usize, kind: ErrorKind) -> ScenarioError {
        let key = self.overrides[index].key.clone();
        let origin = self.override_origin(index, &key);
        self.error(None, Some(key), origin, kind)
    }

    fn override_origin(&self, index: usize, key: &str) -> Origin {
        let o = &self.overrides[index];
        let seg = text::segments(&o.key);
        let k = text::segments(key);
        // `vehicles.NAME...` where the text has no vehicle NAME.
        let creates_vehicle = match (seg.as_slice(), k.as_slice()) {
            (["vehicles", name, ..], ["vehicles", kname, ..]) if name == kname => {
                let text: Option<toml::Table> = toml::from_str(self.text).ok();
                let known = text
                    .as_ref()
                    .and_then(|t| t.get("vehicles"))
                    .and_then(|v| v.get(*name))
                    .is_some();
                (!known).then(|| name.to_string())
            }
            _ => None,
        };
        Origin::Override {
            index,
            key: o.key.clone(),
            creates_vehicle,
        }
    }

    /// Blames the last override that wrote this key, a table above it or a key
    /// below it, or that created a table the text does not have on the way to
    /// it; otherwise the line of the text that writes the key (or the nearest
    /// table above it).
    fn locate(&self, problem: Invalid) -> ScenarioError {
        let Invalid { key, kind } = problem;
        if key.is_empty() {
            return self.error(None, None, Origin::Text, kind);
        }
        let written = text::written_prefix(self.text, &key);
        let in_text = written.as_ref().map_or(0, |w| w.segments);
        let k = text::segments(&key);
        let blamed = self.overrides.iter().rposition(|o| {
            let ok: Vec<&str> = o.key.split('.').map(str::trim).collect();
            let common = ok.iter().zip(&k).take_while(|(a, b)| a == b).count();
            common == ok.len() || common == k.len() || common > in_text
        });
        match blamed {
            Some(i) => {
                let origin = self.override_origin(i, &key);
                self.error(None, Some(key), origin, kind)
            }
            None => self.error(written.and_then(|w| w.line), Some(key), Origin::Text, kind),
        }
    }

    /// The TOML parser refused the text.
    fn syntax(&self, e: &toml::de::Error) -> ScenarioError {
        let span = e.span();
        let line = span
            .as_ref()
            .map(|s| text::line_of_offset(self.text, s.start));
        let key = span.and_then(|s| {
            text::path_at(self.text, s.start).or_else(|| text::key_near(self.text, s.start))
        });
        let kind = if key.as_deref() == Some("simulation.seed") && e.message().contains("too large")
        {
            ErrorKind::IntegerTooLarge
        } else {
            ErrorKind::Parse {
                message: e.message().to_string(),
            }
        };
        self.error(line, key, Origin::Text, kind)
    }

    /// The deserialiser refused the (merged) document.
    fn types(&self, e: &toml::de::Error, merged: &str) -> ScenarioError {
        let kind = ErrorKind::Parse {
            message: e.message().to_string(),
        };
        let path = e.span().and_then(|s| text::path_at(merged, s.start));
        if self.overrides.is_empty() {
            let line = e.span().map(|s| text::line_of_offset(self.text, s.start));
            self.error(line, path, Origin::Text, kind)
        } else {
            match path {
                Some(key) => self.locate(Invalid::at(key, kind)),
                None => self.error(None, None, Origin::Text, kind),
            }
        }
    }
}
