//! A point's scenario: the base scenario with the point's values written over
//! it, as `--set` would write them.
//!
//! Two rules make every key variable:
//! - Keys under `formation.` are written into the `[formation]` table before
//!   it is expanded into followers (the loaded base has it expanded already),
//!   so `formation.spacing_m` moves every follower of the template; the other
//!   keys are written over the expanded scenario, so a template's follower
//!   (`vehicles.f2.follow.range_m`) can be varied too.
//! - A value that makes a follower's sensor (or the template's) another kind
//!   than `fls` leaves out that vehicle's `tracker` and `search` tables, which
//!   only an fls sonar uses: `vehicles.follower.sonar.kind=gate,fls` on a
//!   scenario written for the fls compares the two sensors. What was left out
//!   is reported ([`Dropped`]).

use std::fmt;

use crate::scenario::{self, Override, Scenario, ScenarioError};

/// Tables only a follower with `sonar.kind = "fls"` uses.
const FLS_ONLY: [&str; 2] = ["tracker", "search"];

/// Tables left out of the runs where a varied value made a sensor another kind.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Dropped {
    /// Whose tables: `vehicles.NAME` or `formation`.
    pub owner: String,
    /// The tables left out (`tracker`, `search`).
    pub tables: Vec<String>,
    /// The sensor kind of those runs.
    pub kind: String,
}

impl Dropped {
    /// What was left out, in a sentence for a front end's note (it names no
    /// flag or parameter).
    pub fn note(&self) -> String {
        let tables: Vec<String> = self
            .tables
            .iter()
            .map(|t| format!("{}.{t}", self.owner))
            .collect();
        format!(
            "{} appl{} only to sonar.kind = \"fls\": left out of the runs where {}.sonar.kind is \"{}\"",
            tables.join(" and "),
            if tables.len() == 1 { "ies" } else { "y" },
            self.owner,
            self.kind
        )
    }
}

/// Why a point's value is invalid: the scenario's error, by part (no line:
/// the text checked is the base with the values written in, not the user's
/// file).
#[derive(Debug, Clone, PartialEq)]
pub struct ValueProblem {
    /// Where the base scenario came from (`preset thesis`, a path).
    pub source: String,
    /// The key the scenario's check names, if any.
    pub key: Option<String>,
    /// What is wrong, on one line.
    pub message: String,
}

impl ValueProblem {
    /// The problem as shown for a varied `key`: the key is not repeated when
    /// it is the varied one.
    pub fn shown_for<'a>(&'a self, key: &'a str) -> impl fmt::Display + 'a {
        Shown(self, key)
    }
}

struct Shown<'a>(&'a ValueProblem, &'a str);

impl fmt::Display for Shown<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = self.0;
        write!(f, "{}: ", p.source)?;
        if let Some(k) = p.key.as_deref().filter(|k| *k != self.1) {
            write!(f, "key '{k}': ")?;
        }
        write!(f, "{}", p.message)
    }
}

impl fmt::Display for ValueProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.shown_for("").fmt(f)
    }
}

/// Reads a scenario error into a [`ValueProblem`]: the one place that knows
/// the parts of [`ScenarioError`]. Its line is left out: it is a line of the
/// point's merged text, not of the user's file.
pub fn scenario_problem(e: ScenarioError) -> ValueProblem {
    ValueProblem {
        source: e.source.clone(),
        key: e.key().map(str::to_string),
        message: e.message(),
    }
}

/// Why a point has no scenario (its row's `error`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PointError {
    /// A value could not be written at its key.
    #[error("key '{key}': {message}")]
    Apply {
        /// The varied key.
        key: String,
        /// Why.
        message: String,
    },
    /// The scenario with the `formation.` values did not load.
    #[error("{0}")]
    Load(ValueProblem),
    /// The scenario with all the values is invalid.
    #[error("{0}")]
    Invalid(String),
}

/// The base scenario, kept both ways the points need it.
#[derive(Debug, Clone)]
pub(super) struct Base {
    /// After the overrides, before templates are expanded.
    raw: toml::Table,
    /// As loaded: templates expanded, every follower's sonar written out.
    resolved: toml::Table,
    source: String,
    name: String,
}

impl Base {
    pub(super) fn new(raw: toml::Table, resolved: toml::Table, source: &str, name: &str) -> Base {
        Base {
            raw,
            resolved,
            source: source.to_string(),
            name: name.to_string(),
        }
    }

    /// The point's scenario table (values written in, fls-only tables left
    /// out where the sensor is of another kind); what was left out goes to
    /// `dropped`.
    pub(super) fn table(
        &self,
        values: &[(String, toml::Value)],
        dropped: &mut Vec<Dropped>,
    ) -> Result<toml::Table, PointError> {
        let (before, after): (Vec<_>, Vec<_>) =
            values.iter().partition(|(k, _)| is_template_key(k));
        let mut table = if before.is_empty() {
            self.resolved.clone()
        } else {
            self.expanded(&before, dropped)?
        };
        write(&mut table, &after)?;
        drop_fls_only(&mut table, &after, dropped);
        Ok(table)
    }

    /// The base with the template's values, loaded (expanded) and back as a table.
    fn expanded(
        &self,
        before: &[&(String, toml::Value)],
        dropped: &mut Vec<Dropped>,
    ) -> Result<toml::Table, PointError> {
        let mut raw = self.raw.clone();
        write(&mut raw, before)?;
        drop_fls_only(&mut raw, before, dropped);
        let text = toml::to_string(&raw).expect("a table serialises");
        let loaded = scenario::load(&text, &self.source, &self.name, &[])
            .map_err(|e| PointError::Load(scenario_problem(e)))?;
        Ok(as_table(&loaded.scenario))
    }

    /// The point's scenario, validated.
    pub(super) fn scenario(
        &self,
        values: &[(String, toml::Value)],
        dropped: &mut Vec<Dropped>,
    ) -> Result<Scenario, PointError> {
        let table = self.table(values, dropped)?;
        scenario::from_table(table, &self.name).map_err(PointError::Invalid)
    }

    /// Why the point's scenario is invalid, by part: through the full loader,
    /// which names the key.
    pub(super) fn explain(
        &self,
        values: &[(String, toml::Value)],
        fast: &PointError,
    ) -> ValueProblem {
        let fallback = |message: String| ValueProblem {
            source: self.source.clone(),
            key: None,
            message,
        };
        let table = match self.table(values, &mut Vec::new()) {
            Ok(t) => t,
            Err(PointError::Load(p)) => return p,
            Err(e) => return fallback(e.to_string()),
        };
        let text = toml::to_string(&table).expect("a table serialises");
        match scenario::load(&text, &self.source, &self.name, &[]) {
            Err(e) => scenario_problem(e),
            Ok(_) => fallback(fast.to_string()),
        }
    }

    /// Where the base came from.
    pub(super) fn source(&self) -> &str {
        &self.source
    }
}

/// The scenario as a TOML table.
pub(super) fn as_table(sc: &Scenario) -> toml::Table {
    match toml::Value::try_from(sc).expect("a scenario serialises") {
        toml::Value::Table(t) => t,
        _ => unreachable!("a scenario serialises to a table"),
    }
}

/// True for keys of the `[formation]` template.
fn is_template_key(key: &str) -> bool {
    key.split('.').next().map(str::trim) == Some("formation")
}

fn write(table: &mut toml::Table, values: &[&(String, toml::Value)]) -> Result<(), PointError> {
    for (key, value) in values {
        Override {
            key: key.clone(),
            value: value.clone(),
        }
        .apply(table)
        .map_err(|message| PointError::Apply {
            key: key.clone(),
            message,
        })?;
    }
    Ok(())
}

/// The table that holds a sensor a key sets: `vehicles.NAME` for
/// `vehicles.NAME.sonar...`, `formation` for `formation.sonar...`.
fn sensor_owner(key: &str) -> Option<Vec<&str>> {
    let parts: Vec<&str> = key.split('.').map(str::trim).collect();
    match parts.as_slice() {
        ["vehicles", name, "sonar", ..] => Some(vec!["vehicles", name]),
        ["formation", "sonar", ..] => Some(vec!["formation"]),
        _ => None,
    }
}

/// Leaves out the fls-only tables of every sensor the values set to another kind.
fn drop_fls_only(
    table: &mut toml::Table,
    values: &[&(String, toml::Value)],
    dropped: &mut Vec<Dropped>,
) {
    let mut owners: Vec<Vec<&str>> = values.iter().filter_map(|(k, _)| sensor_owner(k)).collect();
    owners.dedup();
    for owner in owners {
        let Some(t) = table_at(table, &owner) else {
            continue;
        };
        let kind = t
            .get("sonar")
            .and_then(|s| s.get("kind"))
            .and_then(toml::Value::as_str)
            .unwrap_or("gate")
            .to_string();
        if kind == "fls" {
            continue;
        }
        let tables: Vec<String> = FLS_ONLY
            .iter()
            .filter(|k| t.remove(**k).is_some())
            .map(|k| k.to_string())
            .collect();
        if !tables.is_empty() {
            let d = Dropped {
                owner: owner.join("."),
                tables,
                kind,
            };
            if !dropped.contains(&d) {
                dropped.push(d);
            }
        }
    }
}

/// The table at a path of keys, if there is one.
fn table_at<'a>(t: &'a mut toml::Table, path: &[&str]) -> Option<&'a mut toml::Table> {
    match path.split_first() {
        None => Some(t),
        Some((first, rest)) => match t.get_mut(*first) {
            Some(toml::Value::Table(inner)) => table_at(inner, rest),
            _ => None,
        },
    }
}
