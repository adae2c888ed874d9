//! Scenarios: the TOML a user writes, the built-in presets, `--set` overrides,
//! validation with errors that name the key and line, and the build into a
//! [`World`](crate::sim::World).
//!
//! This is an edge of the crate: it reads text. The simulation core never sees
//! TOML.

mod build;
mod locate;
mod overrides;
mod presets;
mod types;

pub use build::{Built, build};
pub use overrides::Override;
pub use presets::{PRESETS, Preset, preset};
pub use types::*;

use std::fmt;

/// A scenario that could not be loaded or built: where and why, on one line.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError {
    /// Where the scenario came from (a path or `preset NAME`).
    pub source: String,
    /// 1-based line in that source, when the error has one.
    pub line: Option<usize>,
    /// Dotted key path, when the error concerns one key.
    pub key: Option<String>,
    /// Set when the offending value came from `--set`.
    pub from_override: bool,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.source)?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
        }
        write!(f, ": ")?;
        if let Some(k) = &self.key {
            if self.from_override {
                write!(f, "--set {k}: ")?;
            } else {
                write!(f, "key '{k}': ")?;
            }
        }
        // One line: fold whatever the parser said.
        let msg = self
            .message
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        write!(f, "{msg}")
    }
}

impl std::error::Error for ScenarioError {}

/// A semantic problem found by validation: the key and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct Invalid {
    /// Dotted key path.
    pub key: String,
    /// What is wrong.
    pub message: String,
}

impl Invalid {
    pub(crate) fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        Invalid {
            key: key.into(),
            message: message.into(),
        }
    }
}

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
/// is used when the scenario has no `name` key.
pub fn load(
    text: &str,
    source: &str,
    default_name: &str,
    overrides: &[Override],
) -> Result<Loaded, ScenarioError> {
    let err_at =
        |line: Option<usize>, key: Option<String>, from_override: bool, message: String| {
            ScenarioError {
                source: source.to_string(),
                line,
                key,
                from_override,
                message,
            }
        };
    // 1. Syntax.
    let mut table: toml::Table = toml::from_str(text).map_err(|e| {
        let span = e.span();
        let line = span.as_ref().map(|s| locate::line_of_offset(text, s.start));
        err_at(
            line,
            span.and_then(|s| locate::path_at(text, s.start)),
            false,
            e.message().to_string(),
        )
    })?;
    // 2. Overrides.
    for o in overrides {
        o.apply(&mut table)
            .map_err(|m| err_at(None, Some(o.key.clone()), true, m))?;
    }
    // Where a key path sits: the override that wrote it (or a table above or
    // below it), or else a line of the source text.
    let place = |path: Option<String>| -> (Option<usize>, Option<String>, bool) {
        let Some(p) = path else {
            return (None, None, false);
        };
        let touches = |o: &&Override| {
            p == o.key
                || p.starts_with(&format!("{}.", o.key))
                || o.key.starts_with(&format!("{p}."))
        };
        match overrides.iter().find(touches) {
            Some(o) => (None, Some(o.key.clone()), true),
            None => (locate::line_of_path(text, &p), Some(p), false),
        }
    };
    // 3. Structure and types. With no overrides, deserialise the user's own text
    // so the parser's spans are lines of it; otherwise the merged document.
    let merged = if overrides.is_empty() {
        text.to_string()
    } else {
        toml::to_string(&table).map_err(|e| err_at(None, None, false, e.to_string()))?
    };
    let mut scenario: Scenario = toml::from_str(&merged).map_err(|e| {
        let path = e.span().and_then(|s| locate::path_at(&merged, s.start));
        let (line, key, from_override) = if overrides.is_empty() {
            (
                e.span().map(|s| locate::line_of_offset(text, s.start)),
                path,
                false,
            )
        } else {
            place(path)
        };
        err_at(line, key, from_override, e.message().to_string())
    })?;
    if scenario.name.is_none() {
        scenario.name = Some(default_name.to_string());
    }
    // 4. Meaning.
    scenario.validate().map_err(|inv| {
        let (line, key, from_override) = place(Some(inv.key.clone()));
        err_at(line, key, from_override, inv.message)
    })?;
    let resolved_toml =
        toml::to_string(&scenario).map_err(|e| err_at(None, None, false, e.to_string()))?;
    Ok(Loaded {
        scenario,
        resolved_toml,
        source: source.to_string(),
    })
}

/// Deserialises and validates an already-parsed, already-overridden scenario
/// table: the fast path for sweeps, which parse the text once and run it many
/// times. Errors name the key where validation finds one, but no line: check
/// the text with [`load`] first for those.
pub fn from_table(table: toml::Table, default_name: &str) -> Result<Scenario, String> {
    let mut scenario: Scenario = toml::Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| e.message().to_string())?;
    if scenario.name.is_none() {
        scenario.name = Some(default_name.to_string());
    }
    scenario
        .validate()
        .map_err(|inv| format!("key '{}': {}", inv.key, inv.message))?;
    Ok(scenario)
}
