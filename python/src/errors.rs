//! Errors as Python exceptions, worded as the command line words them.
//!
//! The exception classes are defined in Python (`shoal/errors.py`), so that
//! they can subclass both `ShoalError` and the built-in they stand for
//! (`ValueError`, `OSError`, ...); this module makes instances of them with
//! their attributes. Every entry point runs its body through [`guard`], so a
//! Rust panic reaches Python as `shoal.InternalError`, never as PyO3's
//! `PanicException` (a `BaseException` that `except Exception` misses).

use std::panic::{AssertUnwindSafe, catch_unwind};

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyString};
use shoal::output::limits::TooLarge;
use shoal::output::run_writer::{MARKER, Refusal, WriteError};
use shoal::scenario::{OverrideError, PRESETS, ScenarioError};
use shoal::sim::SimError;
use shoal::sweep::{PlanError, SEED_KEY, SweepError};

/// Runs `f`, turning a panic into `shoal.InternalError`.
pub fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => Err(internal(&panic_text(payload.as_ref()))),
    }
}

/// What a panic said.
pub fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic with no message".to_string()
    }
}

static ERRORS: PyOnceLock<Py<PyModule>> = PyOnceLock::new();

/// An instance of `shoal.errors.<class>` with `message` and keyword attributes.
fn make(class: &str, message: &str, attrs: &[(&str, Py<PyAny>)]) -> PyErr {
    Python::attach(|py| {
        let made = (|| -> PyResult<PyErr> {
            let module =
                ERRORS.get_or_try_init(py, || py.import("shoal.errors").map(Bound::unbind))?;
            let cls = module.bind(py).getattr(class)?;
            let kwargs = PyDict::new(py);
            for (k, v) in attrs {
                kwargs.set_item(*k, v.bind(py))?;
            }
            let value = cls.call((message,), Some(&kwargs))?;
            Ok(PyErr::from_value(value))
        })();
        made.unwrap_or_else(|e| e)
    })
}

fn opt_str(py: Python<'_>, s: Option<&str>) -> Py<PyAny> {
    match s {
        Some(s) => PyString::new(py, s).into_any().unbind(),
        None => py.None(),
    }
}

fn obj<'py, T: IntoPyObject<'py>>(py: Python<'py>, v: T) -> Py<PyAny> {
    use pyo3::BoundObject;
    v.into_pyobject(py)
        .map(|b| b.into_any().unbind())
        .unwrap_or_else(|_| py.None())
}

/// `shoal.InternalError`: a bug in shoal (a Rust panic), never bad input.
pub fn internal(message: &str) -> PyErr {
    let text = format!(
        "internal error in shoal: {message} (this is a bug: please report it with the input that caused it)"
    );
    let err = make("InternalError", &text, &[]);
    // Should the errors module be missing, a RuntimeError still says it.
    Python::attach(|py| {
        if err.get_type(py).name().is_ok_and(|n| n == "InternalError") {
            err
        } else {
            PyRuntimeError::new_err(text)
        }
    })
}

/// The command line's one line for a scenario that does not load:
/// `SOURCE[:LINE]: [--set KEY: ][key 'KEY': ]message`.
pub fn scenario_line(e: &ScenarioError) -> String {
    let mut line = format!("{}: ", e.place());
    if let Some(k) = e.override_key() {
        line.push_str(&format!("--set {k}: "));
    }
    if let Some(k) = e.key_beyond_override() {
        line.push_str(&format!("key '{k}': "));
    }
    line.push_str(&e.message());
    line
}

/// `shoal.ScenarioError` for a scenario that does not load or build, with
/// its parts as attributes. `detail` is the problem without its place (what
/// a sweep's table writes in its `error` column).
pub fn scenario_error(e: &ScenarioError, detail: Option<String>) -> PyErr {
    Python::attach(|py| {
        make(
            "ScenarioError",
            &scenario_line(e),
            &[
                ("source", obj(py, e.source.as_str())),
                ("line", obj(py, e.line)),
                ("key", opt_str(py, e.key())),
                ("override_key", opt_str(py, e.override_key())),
                ("reason", obj(py, e.message())),
                ("detail", opt_str(py, detail.as_deref())),
            ],
        )
    })
}

/// `shoal.ScenarioError` for bad input that is not a located scenario
/// problem (an unknown preset, a file that cannot be read, a bad value).
pub fn bad_input(message: &str) -> PyErr {
    make("ScenarioError", message, &[])
}

/// `shoal.TooLarge`: a run refused before it starts, its trace too large for
/// the memory left.
pub fn too_large(source: &str, e: &TooLarge) -> PyErr {
    let message = format!(
        "{source}: {e}: record fewer steps (every=N), shorten simulation.duration_s, or keep no trace (trace=False)"
    );
    Python::attach(|py| match e {
        TooLarge::Memory {
            need, room, from, ..
        } => make(
            "TooLarge",
            &message,
            &[
                ("need_bytes", obj(py, *need)),
                ("room_bytes", obj(py, *room)),
                ("limit", obj(py, *from)),
            ],
        ),
        TooLarge::Cap { need, cap, .. } => make(
            "TooLarge",
            &message,
            &[
                ("need_bytes", obj(py, *need)),
                ("room_bytes", obj(py, *cap)),
                ("limit", obj(py, "the cap")),
            ],
        ),
        TooLarge::Disk { need, free, .. } => make(
            "TooLarge",
            &message,
            &[
                ("need_bytes", obj(py, *need)),
                ("room_bytes", obj(py, *free)),
                ("limit", obj(py, "the free disk space")),
            ],
        ),
    })
}

/// A `KEY=VALUE` text that does not parse: `--set 'TEXT': what is wrong`.
pub fn override_error(e: &OverrideError) -> PyErr {
    Python::attach(|py| {
        make(
            "ScenarioError",
            &format!("--set {e}"),
            &[("reason", obj(py, e.kind.to_string()))],
        )
    })
}

/// The presets, listed as the command line lists them in its messages.
pub fn preset_names() -> String {
    PRESETS
        .iter()
        .map(|p| p.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// `shoal.Diverged`: `SOURCE: simulation diverged at t = ... s: vehicle ...`,
/// with the time, the vehicle, what is wrong with its state and the state as
/// attributes.
pub fn diverged(source: &str, e: &SimError) -> PyErr {
    let SimError::Diverged {
        t_s,
        vehicle,
        breach,
        state,
        ..
    } = e
    else {
        // A controller of the caller's failed (its own exception is raised
        // where it is kept).
        return pyo3::exceptions::PyRuntimeError::new_err(format!("{source}: {e}"));
    };
    Python::attach(|py| {
        let st = PyDict::new(py);
        for (k, v) in state {
            let _ = st.set_item(*k, *v);
        }
        make(
            "Diverged",
            &format!("{source}: {e}"),
            &[
                ("t_s", obj(py, *t_s)),
                ("vehicle", obj(py, vehicle.as_str())),
                ("breach", obj(py, breach.to_string())),
                ("state", st.into_any().unbind()),
                ("detail", obj(py, e.to_string())),
            ],
        )
    })
}

/// `shoal.OutputError` for a run directory not written.
pub fn write_error(e: WriteError) -> PyErr {
    let path = match &e {
        WriteError::Refused(r) => Some(r.path().display().to_string()),
        WriteError::Io { path, .. } => Some(path.display().to_string()),
        WriteError::Plot { dir, .. } => Some(dir.display().to_string()),
        WriteError::ReadBack(r) => Some(r.file.display().to_string()),
    };
    let message = match &e {
        WriteError::Refused(r) => refusal_message(r),
        e => e.to_string(),
    };
    Python::attach(|py| {
        make(
            "OutputError",
            &message,
            &[("path", opt_str(py, path.as_deref()))],
        )
    })
}

/// What a refused directory is and what to do instead (the command line's
/// words, for the `dir` argument of `Run.save`).
fn refusal_message(r: &Refusal) -> String {
    let p = r.path().display();
    let flag = "dir";
    match r {
        Refusal::NotShoals { entries, .. } => format!(
            "{p} holds {entries} entr{} that shoal did not write (it has no {MARKER} marker), so it is not replaced: choose another {flag}, or remove {p} yourself first",
            if *entries == 1 { "y" } else { "ies" }
        ),
        Refusal::NotADirectory { .. } => format!(
            "{p} is a file, not a directory: choose another {flag} (the file is left as it is)"
        ),
        Refusal::HoldsWorkingDirectory { .. } => format!(
            "{p} is the working directory or holds it, and a run directory cannot replace it: give a directory inside it, e.g. out/run"
        ),
        Refusal::Symlink { .. } => {
            format!("{p} is a symbolic link: give the directory itself, or another {flag}")
        }
    }
}

/// `shoal.SweepError` worded as `shoal sweep` words it (`--vary KEY ...`);
/// a base scenario that does not load is a `shoal.ScenarioError`.
pub fn sweep_error(e: &SweepError) -> PyErr {
    match e {
        SweepError::Base(e) => scenario_error(e, None),
        SweepError::AlsoSet { key } => make(
            "SweepError",
            &format!("--vary {key}: the key is also given with --set; drop one"),
            &[],
        ),
        SweepError::Plan(p) => make("SweepError", &plan_message(p), &[]),
        SweepError::Value {
            key,
            value,
            problem,
        } => Python::attach(|py| {
            make(
                "SweepError",
                &format!("--vary {key} (value {value}): {}", problem.shown_for(key)),
                &[
                    ("key", obj(py, key.as_str())),
                    ("value", obj(py, value.as_str())),
                ],
            )
        }),
    }
}

/// A plan that cannot be made, in `shoal sweep`'s words.
pub fn plan_message(e: &PlanError) -> String {
    match e {
        PlanError::Duplicate(k) => format!("--vary {k}: the key is varied twice"),
        PlanError::SeedTwice => {
            format!("--vary {SEED_KEY} and --seeds both set the seed; use one")
        }
        PlanError::DrawCounts(a, n, b, m) => format!(
            "random draws form one Monte Carlo axis and must draw the same number: --vary {a} draws {n}, --vary {b} draws {m}"
        ),
        PlanError::NoSeeds => "--seeds must be at least 1".to_string(),
        PlanError::TooLarge { runs, limit } => format!(
            "the sweep has {} runs, more than the limit of {limit} (each run's row is kept in memory, about 10 kB, and each run takes a millisecond of a core or more): pass --allow-large to run it anyway",
            runs.map_or("more than 2^64".to_string(), |r| r.to_string())
        ),
    }
}

/// `shoal.SweepError` with a message of its own.
pub fn sweep_message(message: &str) -> PyErr {
    make("SweepError", message, &[])
}
