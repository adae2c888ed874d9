//! The Python binding of shoal: the extension module `shoal._shoal`, which
//! the Python package `shoal` (beside this crate, in `shoal/`) wraps.
//!
//! It builds on the core's public API only: scenarios are loaded with
//! `scenario::load` (errors worded as the command line words them), runs
//! step a `World` with the core's `record::Recorder` and `Metrics` and end in
//! `run::summarize`, run directories are written by `output::run_writer`,
//! sweeps are `sweep::Sweep`'s points, and a vehicle flown from Python goes
//! through `World::sense`, `World::set_command` and `World::step`.
//!
//! - [`scenario`]: `Scenario` (presets, files, text, overrides);
//! - [`run`]: `run()` and `Run` (summary, trace, detections, `save`);
//! - [`arrow`]: `Table`, Arrow memory handed over through the PyCapsule
//!   interface;
//! - [`sim`]: `Sim`, a run stepped from Python;
//! - [`sweep`]: `Plan`, `Point`, `Row`: sweeps in Rust threads or anywhere;
//! - [`controller`]: a vehicle flown by a controller written in Python, in
//!   `run`, a sweep or a `Sim`;
//! - [`env`]: the reinforcement-learning environments' core, many worlds
//!   stepped per call;
//! - [`errors`], [`interrupt`], [`values`]: exceptions, Ctrl-C, conversions.
//!
//! No Rust panic reaches Python as one: every entry point catches them
//! ([`errors::guard`]) and raises `shoal.InternalError`.

mod arrow;
mod controller;
mod env;
mod errors;
mod interrupt;
mod run;
mod scenario;
mod sim;
mod sweep;
mod values;

use pyo3::prelude::*;

/// Raises `shoal.InternalError` from a Rust panic: for the tests of the
/// panic guard (no input of shoal's own panics on purpose).
#[pyfunction]
fn _panic_for_test(message: &str) -> PyResult<()> {
    errors::guard(|| panic!("{message}"))
}

/// The core of shoal, in Rust. Use it through the package `shoal`.
#[pymodule]
fn _shoal(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<run::PyRun>()?;
    m.add_class::<arrow::PyTable>()?;
    m.add_class::<sim::PySim>()?;
    m.add_class::<sim::PyMeasurements>()?;
    m.add_class::<sim::PyFix>()?;
    m.add_class::<sim::PyEstimate>()?;
    m.add_class::<controller::PySituation>()?;
    m.add_class::<controller::PyPose>()?;
    m.add_class::<sweep::PyPlan>()?;
    m.add_class::<sweep::PyPoint>()?;
    m.add_class::<sweep::PyRow>()?;
    m.add_class::<env::PyEnvCore>()?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    Ok(())
}
