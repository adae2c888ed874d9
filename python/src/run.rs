//! `shoal.run` and `shoal.Run`: a whole run, as `shoal run` does it.

use std::path::PathBuf;
use std::time::Instant;

use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyDict;
use shoal::output::limits::{self, Room};
use shoal::output::run_writer::{RunWriter, WriteOptions, trace_size};
use shoal::record::{Schema, Table};
use shoal::run::{Recording, RunError, RunOutput, Summary, Timing};
use shoal::scenario::{self, Invalid, Override, Scenario};
use shoal::sim::{SimError, StopReason};

use crate::arrow::{self, PyTable};
use crate::controller::Controllers;
use crate::errors::{self, guard};
use crate::interrupt;
use crate::scenario::PyScenario;

/// Fleets this large step on all cores, so their runs start on rayon's pool.
pub const POOL_FROM: usize = 128;

/// Why a run did not finish.
pub enum Failure {
    /// The scenario could not be built.
    Build(Invalid),
    /// The simulation diverged.
    Sim(SimError),
    /// Ctrl-C.
    Interrupted,
    /// The record could not be kept.
    Record(String),
    /// The controllers given could not fly the vehicles named.
    Controllers(String),
}

impl Failure {
    /// As a Python exception, placed in `sc`'s text and overrides.
    pub fn into_py(self, sc: &PyScenario) -> PyErr {
        match self {
            Failure::Build(inv) => sc.build_error(inv),
            Failure::Sim(e) => errors::diverged(&sc.source, &e),
            Failure::Interrupted => PyKeyboardInterrupt::new_err("interrupted"),
            Failure::Record(m) => errors::internal(&m),
            Failure::Controllers(m) => PyValueError::new_err(m),
        }
    }
}

impl From<RunError> for Failure {
    fn from(e: RunError) -> Failure {
        match e {
            RunError::Build(inv) => Failure::Build(inv),
            RunError::Sim(e) => Failure::Sim(e),
            RunError::Interrupted => Failure::Interrupted,
            RunError::Record(e) => Failure::Record(e.to_string()),
        }
    }
}

/// Builds and runs `sc` as `shoal run` does (`run::execute`): the trace every
/// `output.record_every` steps into a table in memory (none unless
/// `record`), the metrics every step, and the summary with the wall time of
/// the whole; `poll` is asked every few steps whether to stop.
pub fn execute(
    sc: &Scenario,
    record: bool,
    controllers: Option<&Controllers>,
    poll: &dyn Fn() -> bool,
) -> Result<RunOutput, Failure> {
    let started = Instant::now();
    let mut built = scenario::build(sc).map_err(Failure::Build)?;
    if let Some(c) = controllers {
        c.install(&mut built.world).map_err(Failure::Controllers)?;
    }
    let every = sc.output.record_every;
    let mut table = Table::new(
        Schema::of(&built.world),
        shoal::run::names(&built.world),
        every,
        usize::MAX,
    );
    let recording = record.then_some(Recording {
        every,
        sink: &mut table,
    });
    let mut done = shoal::run::execute(sc, built, recording, Some(poll))?;
    done.summary.timing = Some(timing(&done.summary, started.elapsed().as_secs_f64()));
    Ok(RunOutput {
        trace: table,
        fleet: done.fleet,
        summary: done.summary,
    })
}

/// The wall-clock figures `shoal run` writes into the summary.
pub fn timing(s: &Summary, wall: f64) -> Timing {
    let n = s.vehicles.len() as f64;
    Timing {
        wall_time_s: wall,
        real_time_factor: s.end_time_s / wall.max(1e-12),
        vehicle_steps_per_s: s.steps as f64 * n / wall.max(1e-12),
    }
}

/// A finished run: its summary, its trace and detections as Arrow tables,
/// and `save(dir)` to write the run directory `shoal run` writes.
#[pyclass(name = "Run", module = "shoal", frozen)]
pub struct PyRun {
    pub output: RunOutput,
    /// The scenario as run.
    pub scenario: PyScenario,
    /// Whether the trace was recorded.
    pub recorded: bool,
    trace: PyOnceLock<Py<PyTable>>,
    detections: PyOnceLock<Py<PyTable>>,
}

impl PyRun {
    pub fn new(output: RunOutput, scenario: PyScenario, recorded: bool) -> PyRun {
        PyRun {
            output,
            scenario,
            recorded,
            trace: PyOnceLock::new(),
            detections: PyOnceLock::new(),
        }
    }

    fn recorded(&self) -> PyResult<()> {
        if self.recorded {
            Ok(())
        } else {
            Err(PyValueError::new_err(
                "this run kept no trace: run it with trace=True",
            ))
        }
    }
}

/// Runs a scenario to its end, as `shoal run` does, and returns the `Run`.
///
/// `scenario` is a `Scenario`, or a preset name or scenario file as the
/// command line takes them. `every` records every Nth step in the trace (the
/// scenario's `output.record_every` unless given; the summary always uses
/// every step); `trace=False` keeps only the summary (a sweep's runs). The
/// GIL is released while it runs, and Ctrl-C stops it
/// (`KeyboardInterrupt`). `controllers` flies vehicles with controllers
/// written in Python: a dict of vehicle names to objects with a method
/// `command(situation)` (or factories that make one), which replace the
/// vehicles' own pilots; an exception one raises stops the run and is
/// raised here. Raises `shoal.ScenarioError` for a scenario that does not
/// build, `shoal.Diverged` for a simulation that blows up.
#[pyfunction]
#[pyo3(signature = (scenario, every = None, trace = true, controllers = None))]
pub fn run(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    every: Option<u64>,
    trace: bool,
    controllers: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyRun> {
    guard(|| {
        let mut sc = PyScenario::resolve(scenario)?;
        if let Some(n) = every {
            if n == 0 {
                return Err(errors::bad_input("every must be at least 1"));
            }
            sc = with_record_every(&sc, n)?;
        }
        let controllers = controllers
            .map(|c| Controllers::from_dict(c, false))
            .transpose()?;
        if trace {
            check_memory(&sc)?;
        }
        let on_pool = sc.scenario.vehicles.len() >= POOL_FROM;
        let result = interrupt::detached(py, on_pool, |poll| {
            execute(&sc.scenario, trace, controllers.as_ref(), poll)
        })?;
        if let Some(e) = controllers.as_ref().and_then(Controllers::take_raised) {
            return Err(e);
        }
        let output = result.map_err(|f| f.into_py(&sc))?;
        Ok(PyRun::new(output, sc, trace))
    })
}

/// Refuses a run whose trace, kept in memory whole with the Arrow table made
/// of it, could pass the memory this process may take.
fn check_memory(sc: &PyScenario) -> PyResult<()> {
    let mut size = trace_size(&sc.scenario);
    size.memory_bytes *= 2.0;
    let room = Room {
        disk_bytes: None,
        memory: limits::memory_bytes(),
    };
    limits::check_memory(&size, &room, None).map_err(|e| errors::too_large(&sc.source, &e))
}

/// The scenario with `output.record_every` set (the scenario as run).
pub fn with_record_every(sc: &PyScenario, n: u64) -> PyResult<PyScenario> {
    let mut overrides = sc.overrides.clone();
    overrides.push(Override {
        key: "output.record_every".into(),
        value: toml::Value::Integer(i64::try_from(n).unwrap_or(i64::MAX)),
    });
    PyScenario::load(
        sc.text.clone(),
        sc.source.clone(),
        sc.default_name.clone(),
        overrides,
    )
    .map_err(|e| errors::scenario_error(&e, None))
}

#[pymethods]
impl PyRun {
    /// The summary, as `summary.json` holds it (a new dict each time).
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| crate::values::from_json(py, &self.output.summary))
    }

    /// The trace: one row per vehicle per recorded step, the columns of
    /// `trace.csv` (empty cells as nulls), in Arrow memory.
    #[getter]
    fn trace(&self, py: Python<'_>) -> PyResult<Py<PyTable>> {
        guard(|| {
            self.recorded()?;
            let t = self.trace.get_or_try_init(py, || {
                let b = arrow::trace_batch(&self.output.trace);
                Py::new(py, PyTable::new(b, "trace"))
            })?;
            Ok(t.clone_ref(py))
        })
    }

    /// Every detection of every recorded ping, the columns of
    /// `detections.csv` (no rows without an fls sonar).
    #[getter]
    fn detections(&self, py: Python<'_>) -> PyResult<Py<PyTable>> {
        guard(|| {
            self.recorded()?;
            let t = self.detections.get_or_try_init(py, || {
                let b = arrow::detections_batch(&self.output.trace);
                Py::new(py, PyTable::new(b, "detections"))
            })?;
            Ok(t.clone_ref(py))
        })
    }

    /// The scenario as run (`output.record_every` the trace's interval).
    #[getter]
    fn scenario(&self) -> PyScenario {
        self.scenario.clone()
    }

    /// Why it stopped: `"mission-complete"` or `"time-limit"`.
    #[getter]
    fn stop_reason(&self) -> &'static str {
        stop_name(self.output.summary.stop_reason)
    }

    /// Steps taken.
    #[getter]
    fn steps(&self) -> u64 {
        self.output.summary.steps
    }

    /// Simulated time at the end, s.
    #[getter]
    fn end_time_s(&self) -> f64 {
        self.output.summary.end_time_s
    }

    /// Vehicle names, in arena order.
    #[getter]
    fn vehicles(&self) -> Vec<String> {
        self.output.summary.vehicles.clone()
    }

    /// Writes the run directory `shoal run` writes: `trace.csv`,
    /// `detections.csv` (with an fls sonar), `summary.json`,
    /// `scenario.toml`, the `.shoal-run` marker, the plots (`plots=True`,
    /// when the scenario's `output.plots` is on), `report.html` (`html=True`)
    /// and `run.mcap` (`mcap=True`). Staged, then moved into place; `dir` is
    /// replaced only if it is empty, absent or a run directory shoal wrote
    /// (else `shoal.OutputError`). Returns the directory.
    #[pyo3(signature = (dir, plots = true, html = false, mcap = false))]
    fn save(
        &self,
        py: Python<'_>,
        dir: PathBuf,
        plots: bool,
        html: bool,
        mcap: bool,
    ) -> PyResult<PathBuf> {
        guard(|| {
            self.recorded()?;
            let opts = WriteOptions { plots, html, mcap };
            let out = &self.output;
            let sc = &self.scenario.scenario;
            let written = py
                .detach(|| RunWriter::prepare(&dir).and_then(|w| w.write(out, sc, opts)))
                .map_err(errors::write_error)?;
            Ok(written.dir)
        })
    }

    fn __repr__(&self) -> String {
        let s = &self.output.summary;
        format!(
            "shoal.Run({}: {} steps, ended at t = {} s ({}), {} vehicles)",
            s.scenario,
            s.steps,
            s.end_time_s,
            stop_name(s.stop_reason),
            s.vehicles.len()
        )
    }
}

/// A stop reason as the summary spells it.
pub fn stop_name(r: StopReason) -> &'static str {
    match r {
        StopReason::MissionComplete => "mission-complete",
        StopReason::TimeLimit => "time-limit",
    }
}
