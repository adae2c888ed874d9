//! Python values to TOML and JSON values and back.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// A Python value as a TOML value: `bool`, `int`, `float`, `str`, lists and
/// tuples of them, dicts with string keys. An `int` beyond TOML's 64-bit
/// range becomes its decimal text (as the command line's `--set` reads it:
/// `simulation.seed` takes such seeds as strings). NumPy scalars and arrays
/// count as their Python values.
pub fn to_toml(v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(match v.extract::<i64>() {
            Ok(i) => toml::Value::Integer(i),
            Err(_) => toml::Value::String(v.str()?.to_string()),
        });
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, x) in d.iter() {
            let key: String = k.extract().map_err(|_| {
                PyTypeError::new_err(format!(
                    "a table's keys are strings, got {}",
                    k.repr().map_or("?".into(), |r| r.to_string())
                ))
            })?;
            t.insert(key, to_toml(&x)?);
        }
        return Ok(toml::Value::Table(t));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        return v
            .try_iter()?
            .map(|x| to_toml(&x?))
            .collect::<PyResult<Vec<_>>>()
            .map(toml::Value::Array);
    }
    // NumPy: a scalar or an array, through its Python value.
    if v.hasattr("tolist")? && v.hasattr("dtype")? {
        return to_toml(&v.call_method0("tolist")?);
    }
    let kind = v.get_type().name()?.to_string();
    Err(PyTypeError::new_err(format!(
        "a scenario value is a bool, int, float, str, list or dict, got {kind}"
    )))
}

/// A TOML value as a Python value.
pub fn from_toml<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => PyString::new(py, s).into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(x) => PyFloat::new(py, *x).into_any(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
        toml::Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| from_toml(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, from_toml(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A JSON value as a Python value, through Python's own `json` (floats
/// round-trip exactly: serde_json writes the shortest exact form).
pub fn from_json<'py>(py: Python<'py>, v: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v)
        .map_err(|e| PyTypeError::new_err(format!("not serialisable: {e}")))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// The TOML text of a value, as a list item of a sweep spec or in messages:
/// a bare word for a string that the command line reads back as the same
/// string, else TOML (`0.1`, `"a b"`, `[1, 2]`).
pub fn toml_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s)
            if !s.is_empty()
                && s.chars().all(|c| c.is_alphanumeric() || "-_./".contains(c))
                && toml::from_str::<toml::Table>(&format!("v = {s}")).is_err() =>
        {
            s.clone()
        }
        other => {
            let mut t = toml::Table::new();
            t.insert("v".into(), other.clone());
            let doc = toml::to_string(&t).unwrap_or_default();
            doc.trim()
                .strip_prefix("v = ")
                .map_or_else(|| other.to_string(), str::to_string)
        }
    }
}
