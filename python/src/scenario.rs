//! `shoal.Scenario`: a scenario from a preset, a file or text, with
//! overrides, validated at every change.

use std::path::Path;

use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple, PyType};
use shoal::output::run_writer::trace_size;
use shoal::scenario::{
    self, Invalid, Override, OverrideError, OverrideErrorKind, PRESETS, Scenario, ScenarioError,
};

use crate::errors::{self, guard};
use crate::values;

/// A scenario: where it came from (a preset, a file, text), the overrides
/// set on it, and the scenario they make, validated.
///
/// Make one with `Scenario.preset("thesis")`, `Scenario.load(path)` or
/// `Scenario.from_toml(text)`; change any key with `.set(key, value)`, as
/// `--set KEY=VALUE` does on the command line. Every change is checked at
/// once: a bad key or value raises `shoal.ScenarioError` with the command
/// line's one-line message, and leaves the scenario as it was.
#[pyclass(name = "Scenario", module = "shoal", from_py_object)]
#[derive(Debug, Clone)]
pub struct PyScenario {
    /// The text it was loaded from.
    pub text: String,
    /// How errors name the text (`preset thesis`, a path).
    pub source: String,
    /// The name when the text has none.
    pub default_name: String,
    /// The overrides, in order.
    pub overrides: Vec<Override>,
    /// The scenario they make, validated.
    pub scenario: Scenario,
}

impl PyScenario {
    /// Loads `text` with `overrides`; the error as the command line has it.
    pub fn load(
        text: String,
        source: String,
        default_name: String,
        overrides: Vec<Override>,
    ) -> Result<PyScenario, Box<ScenarioError>> {
        let loaded = scenario::load(&text, &source, &default_name, &overrides).map_err(Box::new)?;
        Ok(PyScenario {
            text,
            source,
            default_name,
            overrides,
            scenario: loaded.scenario,
        })
    }

    /// A scenario that is already validated (a sweep's run), as its own text.
    pub fn of(scenario: Scenario, source: String) -> PyScenario {
        PyScenario {
            text: toml::to_string(&scenario).expect("a scenario serialises"),
            default_name: scenario.name().to_string(),
            source,
            overrides: Vec::new(),
            scenario,
        }
    }

    /// A problem the build found, placed in the text or override it came
    /// from, as a Python exception.
    pub fn build_error(&self, problem: Invalid) -> PyErr {
        let detail = problem.to_string();
        let e = scenario::locate(&self.text, &self.source, &self.overrides, problem);
        errors::scenario_error(&e, Some(detail))
    }

    /// Resolves what a function was given: a `Scenario`, or the name of a
    /// preset or a scenario file (as the command line's `SCENARIO`).
    pub fn resolve(obj: &Bound<'_, PyAny>) -> PyResult<PyScenario> {
        if let Ok(s) = obj.cast::<PyScenario>() {
            return Ok(s.borrow().clone());
        }
        if let Ok(name) = obj.extract::<std::path::PathBuf>() {
            return from_name_or_path(&name.to_string_lossy());
        }
        Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "expected a shoal.Scenario, a preset name or a path, got {}",
            obj.get_type().name()?
        )))
    }

    /// The scenario with `new` set after its own overrides.
    fn with_overrides(&self, new: Vec<Override>) -> PyResult<PyScenario> {
        let mut overrides = self.overrides.clone();
        overrides.extend(new);
        PyScenario::load(
            self.text.clone(),
            self.source.clone(),
            self.default_name.clone(),
            overrides,
        )
        .map_err(|e| errors::scenario_error(&e, None))
    }
}

/// As the command line resolves `SCENARIO`: a preset name, else a file.
fn from_name_or_path(name: &str) -> PyResult<PyScenario> {
    if scenario::preset(name).is_some() {
        return preset(name);
    }
    if Path::new(name).exists() {
        return load_path(Path::new(name));
    }
    Err(errors::bad_input(&format!(
        "'{name}' is neither a scenario file nor a preset (presets: {})",
        errors::preset_names()
    )))
}

fn preset(name: &str) -> PyResult<PyScenario> {
    let p = scenario::preset(name).ok_or_else(|| {
        errors::bad_input(&format!(
            "no preset named '{name}' (presets: {})",
            errors::preset_names()
        ))
    })?;
    PyScenario::load(
        p.toml.to_string(),
        format!("preset {}", p.name),
        p.name.to_string(),
        Vec::new(),
    )
    .map_err(|e| errors::scenario_error(&e, None))
}

fn load_path(path: &Path) -> PyResult<PyScenario> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        let message = format!("{}: cannot read: {e}", path.display());
        match e.kind() {
            std::io::ErrorKind::NotFound => pyo3::exceptions::PyFileNotFoundError::new_err(message),
            _ => pyo3::exceptions::PyOSError::new_err(message),
        }
    })?;
    // A file without a `name` is named after its stem, made to follow the name rule.
    let stem = path
        .file_stem()
        .map(|s| scenario::scenario_name_from(&s.to_string_lossy()))
        .unwrap_or_else(|| "scenario".to_string());
    PyScenario::load(text, path.display().to_string(), stem, Vec::new())
        .map_err(|e| errors::scenario_error(&e, None))
}

/// Walks a dotted key into a TOML table.
fn lookup<'a>(t: &'a toml::Table, key: &str) -> Option<&'a toml::Value> {
    let mut parts = key.split('.');
    let mut v = t.get(parts.next()?)?;
    for p in parts {
        v = v.as_table()?.get(p)?;
    }
    Some(v)
}

/// Checks an override's key as `Override::parse` does.
fn check_key(key: &str, value: &toml::Value) -> Result<String, OverrideError> {
    let key = key.trim();
    if key.is_empty() || key.split('.').any(|p| p.trim().is_empty()) {
        return Err(OverrideError {
            text: format!("{key}={}", values::toml_text(value)),
            kind: OverrideErrorKind::EmptyKeyPart {
                key: key.to_string(),
            },
        });
    }
    Ok(key.to_string())
}

/// The overrides as a TOML document (for pickling).
fn overrides_toml(overrides: &[Override]) -> String {
    let list: Vec<toml::Value> = overrides
        .iter()
        .map(|o| {
            let mut t = toml::Table::new();
            t.insert("key".into(), toml::Value::String(o.key.clone()));
            t.insert("value".into(), o.value.clone());
            toml::Value::Table(t)
        })
        .collect();
    let mut doc = toml::Table::new();
    doc.insert("set".into(), toml::Value::Array(list));
    toml::to_string(&doc).expect("overrides serialise")
}

fn overrides_from_toml(text: &str) -> PyResult<Vec<Override>> {
    let bad = || pyo3::exceptions::PyValueError::new_err("not a pickled shoal.Scenario");
    let doc: toml::Table = toml::from_str(text).map_err(|_| bad())?;
    let list = doc
        .get("set")
        .and_then(toml::Value::as_array)
        .ok_or_else(bad)?;
    list.iter()
        .map(|o| {
            let key = o.get("key").and_then(toml::Value::as_str).ok_or_else(bad)?;
            let value = o.get("value").cloned().ok_or_else(bad)?;
            Ok(Override {
                key: key.to_string(),
                value,
            })
        })
        .collect()
}

#[pymethods]
impl PyScenario {
    /// The built-in scenario with this name (see `Scenario.presets()`).
    #[staticmethod]
    #[pyo3(name = "preset")]
    fn py_preset(name: &str) -> PyResult<PyScenario> {
        guard(|| preset(name))
    }

    /// The scenario in a TOML file. A file without a `name` key is named
    /// after its file name (its output directory `out/<name>`).
    #[staticmethod]
    #[pyo3(name = "load")]
    fn py_load(path: std::path::PathBuf) -> PyResult<PyScenario> {
        guard(|| load_path(&path))
    }

    /// A scenario from TOML text. `name` is its name when the text has none;
    /// `source` names the text in error messages.
    #[staticmethod]
    #[pyo3(signature = (text, name = "scenario", source = "<string>"))]
    fn from_toml(text: String, name: &str, source: &str) -> PyResult<PyScenario> {
        guard(|| {
            scenario::check_scenario_name(name)
                .map_err(|kind| errors::bad_input(&format!("{source}: name: {kind}")))?;
            PyScenario::load(text, source.to_string(), name.to_string(), Vec::new())
                .map_err(|e| errors::scenario_error(&e, None))
        })
    }

    /// The built-in scenarios: name to a line on what each is.
    #[staticmethod]
    fn presets<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for p in PRESETS {
            d.set_item(p.name, p.summary)?;
        }
        Ok(d)
    }

    /// Sets a key by its dotted path, as `--set KEY=VALUE` does, and returns
    /// the scenario (changed in place, so that calls chain).
    ///
    /// `value` is a bool, int, float, str, list or dict (a str is a string,
    /// not TOML text). Given one `"KEY=VALUE"` text instead, the value is read
    /// as the command line reads it (TOML, or a bare word as a string).
    /// Given a mapping of keys to values, sets them all at once, as several
    /// `--set` on one command line do: checked together, so that keys which
    /// only agree with each other (every vehicle's `model.kind`) change in
    /// one call. A bad key or value raises `shoal.ScenarioError` and changes
    /// nothing.
    #[pyo3(signature = (key, value = None))]
    fn set<'py>(
        mut slf: PyRefMut<'py, Self>,
        key: &Bound<'py, PyAny>,
        value: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let next = guard(|| {
            let one = |key: &str, value: Option<&Bound<'py, PyAny>>| -> PyResult<Override> {
                match value {
                    None => Override::parse(key).map_err(|e| errors::override_error(&e)),
                    Some(v) => {
                        let value = values::to_toml(v)?;
                        let key = check_key(key, &value).map_err(|e| errors::override_error(&e))?;
                        Ok(Override { key, value })
                    }
                }
            };
            let new = match key.cast::<PyDict>() {
                Ok(map) => {
                    if value.is_some() {
                        return Err(pyo3::exceptions::PyTypeError::new_err(
                            "set(mapping) takes no value: the mapping holds the values",
                        ));
                    }
                    map.iter()
                        .map(|(k, v)| one(&k.extract::<String>()?, Some(&v)))
                        .collect::<PyResult<Vec<_>>>()?
                }
                Err(_) => vec![one(&key.extract::<String>()?, value)?],
            };
            slf.with_overrides(new)
        })?;
        *slf = next;
        Ok(slf)
    }

    /// Removes a key or a whole table by its dotted path (from the text and
    /// from any `.set()` of it or inside it), e.g.
    /// `unset("vehicles.follower.tracker")`, and returns the scenario. The
    /// text is edited, so error messages then name the source as edited.
    fn unset<'py>(mut slf: PyRefMut<'py, Self>, key: &str) -> PyResult<PyRefMut<'py, Self>> {
        let next = guard(|| {
            let key = key.trim();
            let mut doc: toml_edit::DocumentMut =
                slf.text.parse().map_err(|e: toml_edit::TomlError| {
                    errors::bad_input(&format!("{}: {}", slf.source, e.message()))
                })?;
            let parts: Vec<&str> = key.split('.').map(str::trim).collect();
            let (last, parents) = parts.split_last().expect("split gives one part");
            let mut table: Option<&mut dyn toml_edit::TableLike> = Some(doc.as_table_mut());
            for p in parents {
                table = table
                    .and_then(|t| t.get_mut(p))
                    .and_then(toml_edit::Item::as_table_like_mut);
            }
            let in_text = table.is_some_and(|t| t.remove(last).is_some());
            let inside = format!("{key}.");
            let overrides: Vec<Override> = slf
                .overrides
                .iter()
                .filter(|o| o.key != key && !o.key.starts_with(&inside))
                .cloned()
                .collect();
            if !in_text && overrides.len() == slf.overrides.len() {
                return Err(PyKeyError::new_err(format!(
                    "{key}: {} has no such key to remove",
                    slf.source
                )));
            }
            let source = if in_text && !slf.source.ends_with(" (edited)") {
                format!("{} (edited)", slf.source)
            } else {
                slf.source.clone()
            };
            let text = if in_text {
                doc.to_string()
            } else {
                slf.text.clone()
            };
            PyScenario::load(text, source, slf.default_name.clone(), overrides)
                .map_err(|e| errors::scenario_error(&e, None))
        })?;
        *slf = next;
        Ok(slf)
    }

    /// The value at a dotted key of the scenario as it runs (after the
    /// overrides, formations expanded), e.g. `get("current.north")`.
    fn get<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let table = toml::Table::try_from(&self.scenario).expect("a scenario serialises");
            match lookup(&table, key) {
                Some(v) => values::from_toml(py, v),
                None => Err(PyKeyError::new_err(format!(
                    "{key}: the scenario has no value there"
                ))),
            }
        })
    }

    /// The scenario as it runs, as TOML: what a run writes as its
    /// `scenario.toml` (overrides applied, formations expanded).
    fn to_toml(&self) -> String {
        toml::to_string(&self.scenario).expect("a scenario serialises")
    }

    /// Builds the scenario without running it (what `shoal check` does):
    /// raises `shoal.ScenarioError` for a problem only the build finds (a
    /// controller design), else returns what the run will be: vehicles, step,
    /// steps at most, and how large its trace can grow.
    fn check<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            scenario::build(&self.scenario).map_err(|e| self.build_error(e))?;
            let sc = &self.scenario;
            let size = trace_size(sc);
            let d = PyDict::new(py);
            d.set_item("vehicles", sc.vehicles.len())?;
            d.set_item("dt_s", sc.simulation.dt_s)?;
            d.set_item("max_steps", sc.simulation.max_steps())?;
            d.set_item("record_every", size.record_every)?;
            d.set_item("trace_rows", size.rows)?;
            d.set_item("trace_memory_bytes", size.memory_bytes)?;
            d.set_item("trace_csv_bytes", size.csv_bytes)?;
            Ok(d)
        })
    }

    /// A copy, to change without changing this one.
    fn copy(&self) -> PyScenario {
        self.clone()
    }

    /// The scenario's name (its output directory `out/<name>`).
    #[getter]
    fn name(&self) -> String {
        self.scenario.name().to_string()
    }

    /// Where it came from, as error messages name it (`preset thesis`, a path).
    #[getter]
    fn source(&self) -> String {
        self.source.clone()
    }

    /// The vehicles' names, in order (formations expanded).
    #[getter]
    fn vehicles(&self) -> Vec<String> {
        self.scenario.vehicles.keys().cloned().collect()
    }

    /// The followers' names (vehicles with a target), in order.
    #[getter]
    fn followers(&self) -> Vec<String> {
        self.scenario
            .vehicles
            .iter()
            .filter(|(_, v)| v.follow.is_some())
            .map(|(k, _)| k.clone())
            .collect()
    }

    /// The overrides set, as `KEY=VALUE` texts.
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.overrides
            .iter()
            .map(|o| format!("{}={}", o.key, values::toml_text(&o.value)))
            .collect()
    }

    fn __repr__(&self) -> String {
        let sets = self.overrides();
        if sets.is_empty() {
            format!(
                "Scenario({}, {} vehicles)",
                self.source,
                self.scenario.vehicles.len()
            )
        } else {
            format!(
                "Scenario({}, {} vehicles, set {})",
                self.source,
                self.scenario.vehicles.len(),
                sets.join(" ")
            )
        }
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyScenario>()
            .is_ok_and(|o| o.borrow().scenario == self.scenario)
    }

    /// Pickling: the text, its source and name, the overrides.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let me = slf.borrow();
        let restore = slf.get_type().getattr("_restore")?;
        let args = PyTuple::new(
            py,
            [
                me.text.clone(),
                me.source.clone(),
                me.default_name.clone(),
                overrides_toml(&me.overrides),
            ],
        )?;
        PyTuple::new(py, [restore, args.into_any()])
    }

    #[classmethod]
    fn _restore(
        _cls: &Bound<'_, PyType>,
        text: String,
        source: String,
        default_name: String,
        overrides: &str,
    ) -> PyResult<PyScenario> {
        guard(|| {
            let overrides = overrides_from_toml(overrides)?;
            PyScenario::load(text, source, default_name, overrides)
                .map_err(|e| errors::scenario_error(&e, None))
        })
    }
}
