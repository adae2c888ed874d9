//! `shoal.Plan`, `shoal.Point`, `shoal.Row`: sweeps, run in Rust threads,
//! or point by point anywhere (a Dask or Ray cluster) and put back together.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock, mpsc};
use std::time::{Duration, Instant};

use pyo3::exceptions::{PyIndexError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyTuple, PyType};
use rayon::prelude::*;
use shoal::sweep::{
    Cell, MAX_RUNS, Options, Plan, Point, Row, SEED_KEY, SeedsUnused, SpecProblem, Status, Sweep,
    Table, Vary, VaryError, summary_columns,
};

use crate::arrow::PyTable;
use crate::controller::Controllers;
use crate::errors::{self, guard};
use crate::interrupt;
use crate::run::PyRun;
use crate::scenario::PyScenario;
use crate::values;

/// How often a running sweep reads Ctrl-C and reports progress.
const TICK: Duration = Duration::from_millis(100);

/// The plan of a sweep: every run of a scenario with some keys varied and
/// several seeds, as `shoal sweep` makes it (the same runs, ids and table).
///
/// `vary` maps a key to its values: a list (`[0.0, 0.1, 0.2]`) or a spec
/// as `--vary` writes it: `"a,b,c"`, a range `"start:stop:count"` (both ends
/// included), or random draws `"uniform(low,high)*N"`,
/// `"normal(mean,std_dev)*N"`. Lists and ranges form a grid; random specs
/// together one Monte Carlo axis. `seeds` repeats each point with seeds
/// `simulation.seed`, `+ 1`, ...; `draw_seed` seeds the random draws.
///
/// `plan.run(jobs=...)` runs it in Rust threads (what `shoal.sweep` does);
/// `plan.points` are its runs, to run anywhere as
/// `point.row(shoal.run(point.scenario, trace=False))` and put back with
/// `plan.table(rows)`.
#[pyclass(name = "Plan", module = "shoal", frozen)]
pub struct PyPlan {
    sweep: Arc<Sweep>,
    base: PyScenario,
}

/// One run of a plan: its index, id, values and seed, and the scenario.
#[pyclass(name = "Point", module = "shoal", frozen)]
pub struct PyPoint {
    point: Point,
    source: Source,
    scenario: OnceLock<PyScenario>,
}

/// Where a point's scenario comes from.
enum Source {
    /// Its plan, which makes it on demand.
    Plan(Arc<Sweep>, String),
    /// Given (an unpickled point).
    Given,
}

/// One row of a sweep's table: a finished run's values, seed, status and
/// metrics (the summary flattened, as `runs.csv` has it).
#[pyclass(name = "Row", module = "shoal", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyRow {
    pub row: Row,
}

/// Reads `vary`: each key to a spec text or a list of values.
fn varies(vary: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<Vary>> {
    let Some(vary) = vary else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for (k, v) in vary.iter() {
        let key: String = k
            .extract()
            .map_err(|_| PyTypeError::new_err("vary's keys are scenario keys (str)"))?;
        let spec_err = |e: VaryError| errors::sweep_message(&format!("--vary {e}"));
        if let Ok(text) = v.extract::<String>() {
            out.push(Vary::parse(&format!("{key}={text}")).map_err(spec_err)?);
            continue;
        }
        // A list, as `--vary KEY=a,b,c` would give it (the same reading:
        // `[0, 0.5]` is two reals, as `0,0.5` is).
        let value = values::to_toml(&v)?;
        let list = match value {
            toml::Value::Array(a) => a,
            other => vec![other],
        };
        if list.is_empty() {
            return Err(spec_err(VaryError {
                arg: format!("{key}="),
                problem: SpecProblem::NoValues,
            }));
        }
        let text = list
            .iter()
            .map(values::toml_text)
            .collect::<Vec<_>>()
            .join(",");
        out.push(Vary::parse(&format!("{key}={text}")).map_err(spec_err)?);
    }
    Ok(out)
}

/// Seeds that change nothing (`shoal sweep`'s warning, in this function's
/// parameters).
fn seed_warning(sw: &Sweep, name: &str) -> Option<String> {
    let why = shoal::sweep::seed_unused(name);
    Some(match sw.seeds_unused()? {
        SeedsUnused::Repeated { seeds } => format!(
            "seeds={seeds}: {why}, so the {seeds} seeds of each point are identical runs (seeds=1 gives the same results)"
        ),
        SeedsUnused::Varied => format!(
            "vary={{'{SEED_KEY}': ...}}: {why}, so runs that differ only in their seed are identical"
        ),
    })
}

fn warn(py: Python<'_>, message: &str) -> PyResult<()> {
    let cls = py.import("builtins")?.getattr("UserWarning")?;
    PyErr::warn(
        py,
        &cls,
        &std::ffi::CString::new(message).unwrap_or_default(),
        2,
    )
}

impl PyPlan {
    fn point(&self, p: &Point) -> PyPoint {
        PyPoint {
            point: p.clone(),
            source: Source::Plan(self.sweep.clone(), self.base.source.clone()),
            scenario: OnceLock::new(),
        }
    }
}

#[pymethods]
impl PyPlan {
    #[new]
    #[pyo3(signature = (scenario, vary = None, seeds = 1, draw_seed = None, allow_large = false))]
    fn new(
        py: Python<'_>,
        scenario: &Bound<'_, PyAny>,
        vary: Option<&Bound<'_, PyDict>>,
        seeds: usize,
        draw_seed: Option<u64>,
        allow_large: bool,
    ) -> PyResult<PyPlan> {
        guard(|| {
            let base = PyScenario::resolve(scenario)?;
            let varies = varies(vary)?;
            Plan::size(&varies, seeds)
                .map_err(|e| errors::sweep_message(&errors::plan_message(&e)))?;
            let opts = Options {
                seeds,
                draw_seed,
                traces: None,
                max_runs: if allow_large { usize::MAX } else { MAX_RUNS },
            };
            // Checking every value of a large plan takes a while: Ctrl-C
            // stops the wait.
            let (text, source, name, sets) = (
                base.text.clone(),
                base.source.clone(),
                base.default_name.clone(),
                base.overrides.clone(),
            );
            let sw = interrupt::abandonable(py, move || {
                Sweep::new(&text, &source, &name, &sets, varies, opts).map_err(Box::new)
            })?
            .map_err(|e| errors::sweep_error(&e))?;
            for d in &sw.dropped {
                warn(py, &format!("note: {}", d.note()))?;
            }
            if let Some(w) = seed_warning(&sw, base.scenario.name()) {
                warn(py, &w)?;
            }
            Ok(PyPlan {
                sweep: Arc::new(sw),
                base,
            })
        })
    }

    /// The varied keys, in order.
    #[getter]
    fn keys(&self) -> Vec<String> {
        self.sweep.plan.keys.clone()
    }

    /// Whether any run draws from its seed (some vehicle has an fls sonar);
    /// if none does, several seeds of a point are identical runs.
    #[getter]
    fn draws_from_seed(&self) -> bool {
        self.sweep.draws_from_seed
    }

    /// Every run, in order.
    #[getter]
    fn points(&self) -> Vec<PyPoint> {
        self.sweep
            .plan
            .points
            .iter()
            .map(|p| self.point(p))
            .collect()
    }

    /// The base scenario.
    #[getter]
    fn scenario(&self) -> PyScenario {
        self.base.clone()
    }

    fn __len__(&self) -> usize {
        self.sweep.plan.points.len()
    }

    fn __getitem__(&self, i: isize) -> PyResult<PyPoint> {
        let n = self.sweep.plan.points.len() as isize;
        let j = if i < 0 { i + n } else { i };
        if !(0..n).contains(&j) {
            return Err(PyIndexError::new_err(format!("run {i} of a plan of {n}")));
        }
        Ok(self.point(&self.sweep.plan.points[j as usize]))
    }

    /// The table of finished runs (rows in any order, each run once), with
    /// the columns of `runs.csv`.
    fn table(&self, rows: Vec<PyRow>) -> PyResult<PyTable> {
        guard(|| {
            let rows: Vec<Row> = rows.into_iter().map(|r| r.row).collect();
            Ok(PyTable::of_sweep(Table::new(&self.sweep.plan.keys, rows)))
        })
    }

    /// Runs every point on `jobs` Rust threads (default: all cores) with the
    /// GIL released, as `shoal sweep` does, and returns the table (the
    /// columns of `runs.csv`). `progress`: None shows a bar on a terminal or
    /// in a notebook, False none, True always; or a callable
    /// `progress(done, total)`. Ctrl-C stops it (`KeyboardInterrupt`).
    /// `controllers` flies vehicles with controllers written in Python, as
    /// `shoal.run` takes them: each run gets its own (a factory is called for
    /// each, an object deep-copied); a run whose controller raised is a row
    /// with the status `failed` and the exception in `error`.
    #[pyo3(signature = (jobs = None, progress = None, controllers = None))]
    fn run(
        &self,
        py: Python<'_>,
        jobs: Option<usize>,
        progress: Option<&Bound<'_, PyAny>>,
        controllers: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyTable> {
        guard(|| {
            let jobs = match jobs {
                Some(0) => return Err(errors::sweep_message("--jobs must be at least 1")),
                Some(n) => n,
                None => std::thread::available_parallelism().map_or(1, |n| n.get()),
            };
            let total = self.sweep.plan.points.len();
            let bar = progress_callable(py, progress, total)?;
            let controllers = controllers
                .map(|c| Controllers::from_dict(c, true))
                .transpose()?;
            let rows = run_points(py, &self.sweep, jobs, bar.as_ref(), controllers.as_ref())?;
            Ok(PyTable::of_sweep(Table::new(&self.sweep.plan.keys, rows)))
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "shoal.Plan({}: {} runs, varying {})",
            self.base.source,
            self.sweep.plan.points.len(),
            if self.sweep.record.vary.is_empty() {
                "nothing".to_string()
            } else {
                self.sweep.record.vary.join(" ")
            }
        )
    }
}

/// The progress callable: None (no bar), the `shoal._progress` bar, or the
/// caller's.
fn progress_callable(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    total: usize,
) -> PyResult<Option<Py<PyAny>>> {
    let module = || py.import("shoal._progress");
    let made = match progress {
        None => module()?.call_method1("auto", (total,))?,
        Some(p) if p.is_instance_of::<PyBool>() => {
            if p.extract::<bool>()? {
                module()?.call_method1("Bar", (total,))?
            } else {
                return Ok(None);
            }
        }
        Some(p) if p.is_none() => module()?.call_method1("auto", (total,))?,
        Some(p) if p.is_callable() => p.clone(),
        Some(p) => {
            return Err(PyTypeError::new_err(format!(
                "progress is None, a bool or a callable progress(done, total), got {}",
                p.get_type().name()?
            )));
        }
    };
    Ok((!made.is_none()).then(|| made.unbind()))
}

enum Msg {
    Row(Box<Row>),
    Done(Result<(), String>),
}

/// Runs the points on a pool of `jobs` threads; this thread collects the
/// rows, reads Ctrl-C and reports progress.
fn run_points(
    py: Python<'_>,
    sw: &Sweep,
    jobs: usize,
    progress: Option<&Py<PyAny>>,
    controllers: Option<&Controllers>,
) -> PyResult<Vec<Row>> {
    let fly = |w: &mut shoal::sim::World| controllers.map_or(Ok(()), |c| c.install(w));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| {
            PyErr::new::<pyo3::exceptions::PyOSError, _>(format!(
                "cannot start {jobs} threads: {e}"
            ))
        })?;
    let total = sw.plan.points.len();
    let stop = AtomicBool::new(false);
    let report = |done: usize| -> PyResult<()> {
        Python::attach(|py| {
            py.check_signals()?;
            if let Some(p) = progress {
                p.bind(py).call1((done, total))?;
            }
            Ok(())
        })
    };
    let (rows, failure) = py.detach(|| {
        let (tx, rx) = mpsc::channel::<Msg>();
        let mut rows: Vec<Row> = Vec::with_capacity(total);
        let mut failure: Option<PyErr> = None;
        std::thread::scope(|s| {
            let stop = &stop;
            let pool = &pool;
            s.spawn(move || {
                let tx_rows = tx.clone();
                let r = catch_unwind(AssertUnwindSafe(|| {
                    pool.install(|| {
                        sw.plan.points.par_iter().for_each_with(tx_rows, |tx, p| {
                            if stop.load(Ordering::Relaxed) {
                                return;
                            }
                            let row = sw.run_with(p, Some(&fly)).row;
                            let _ = tx.send(Msg::Row(Box::new(row)));
                        })
                    })
                }))
                .map_err(|p| errors::panic_text(p.as_ref()));
                let _ = tx.send(Msg::Done(r));
            });
            let mut last = Instant::now();
            loop {
                match rx.recv_timeout(TICK) {
                    Ok(Msg::Row(r)) => rows.push(*r),
                    Ok(Msg::Done(r)) => {
                        if let Err(m) = r {
                            failure.get_or_insert_with(|| errors::internal(&m));
                        }
                        break;
                    }
                    Err(mpsc::RecvTimeoutError::Timeout) => {}
                    Err(mpsc::RecvTimeoutError::Disconnected) => break,
                }
                if last.elapsed() >= TICK && failure.is_none() {
                    last = Instant::now();
                    if let Err(e) = report(rows.len()) {
                        failure = Some(e);
                        stop.store(true, Ordering::Relaxed);
                    }
                }
            }
        });
        (rows, failure)
    });
    if let Some(e) = failure {
        close(py, progress);
        return Err(e);
    }
    report(rows.len())?;
    close(py, progress);
    Ok(rows)
}

fn close(py: Python<'_>, progress: Option<&Py<PyAny>>) {
    if let Some(p) = progress {
        let p = p.bind(py);
        if p.hasattr("close").unwrap_or(false) {
            let _ = p.call_method0("close");
        }
    }
}

impl PyPoint {
    fn base_row(&self) -> Row {
        let p = &self.point;
        Row {
            run: p.index,
            id: p.id.clone(),
            values: p
                .values
                .iter()
                .map(|(k, v)| (k.clone(), Cell::from_toml(v)))
                .collect(),
            seed: p.seed,
            status: Status::Ok,
            error: None,
            metrics: Vec::new(),
        }
    }

    fn scenario_of(&self) -> PyResult<&PyScenario> {
        if let Some(s) = self.scenario.get() {
            return Ok(s);
        }
        let Source::Plan(sw, source) = &self.source else {
            unreachable!("a given point has its scenario");
        };
        let sc = sw
            .scenario(&self.point)
            .map_err(|e| errors::bad_input(&format!("{source}: run {}: {e}", self.point.id)))?;
        let made = PyScenario::of(sc, format!("{source} (sweep run {})", self.point.id));
        Ok(self.scenario.get_or_init(|| made))
    }
}

#[pymethods]
impl PyPoint {
    /// Position in the sweep, 0-based (grid order).
    #[getter]
    fn index(&self) -> usize {
        self.point.index
    }

    /// The run's stable id (a hash of its values and seed), as `runs.csv`'s
    /// `run_id`.
    #[getter]
    fn id(&self) -> String {
        self.point.id.clone()
    }

    /// The run's `simulation.seed`.
    #[getter]
    fn seed(&self) -> u64 {
        self.point.seed
    }

    /// The varied keys and this run's values.
    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.point.values {
            d.set_item(k, values::from_toml(py, v)?)?;
        }
        Ok(d)
    }

    /// The run's scenario: the base with this point's values and seed.
    #[getter]
    fn scenario(&self) -> PyResult<PyScenario> {
        guard(|| self.scenario_of().cloned())
    }

    /// This run's row of the table, from its result: the `shoal.Run` of
    /// `shoal.run(point.scenario, ...)`, or the exception it raised
    /// (`shoal.Diverged`, `shoal.ScenarioError`): the same row `shoal sweep`
    /// writes for the run.
    fn row(&self, py: Python<'_>, result: &Bound<'_, PyAny>) -> PyResult<PyRow> {
        guard(|| {
            let mut row = self.base_row();
            if let Ok(run) = result.cast::<PyRun>() {
                let mut summary = run.get().output.summary.clone();
                summary.timing = None;
                if summary
                    .followers
                    .iter()
                    .any(|f| f.time_to_converge_s.is_none())
                {
                    row.status = Status::NotConverged;
                }
                row.metrics = summary_columns(&summary);
                return Ok(PyRow { row });
            }
            let errors_mod = py.import("shoal.errors")?;
            let detail = || -> PyResult<String> {
                let d = result.getattr("detail")?;
                if d.is_none() {
                    Ok(result.str()?.to_string())
                } else {
                    d.extract()
                }
            };
            if result.is_instance(&errors_mod.getattr("Diverged")?)? {
                row.status = Status::Diverged;
                row.error = Some(detail()?);
            } else if result.is_instance(&errors_mod.getattr("ScenarioError")?)? {
                row.status = Status::Invalid;
                row.error = Some(detail()?);
            } else {
                return Err(PyTypeError::new_err(format!(
                    "a point's result is a shoal.Run, shoal.Diverged or shoal.ScenarioError, got {}",
                    result.get_type().name()?
                )));
            }
            Ok(PyRow { row })
        })
    }

    fn __repr__(&self) -> String {
        let vals: Vec<String> = self
            .point
            .values
            .iter()
            .map(|(k, v)| format!("{k}={}", values::toml_text(v)))
            .collect();
        format!(
            "shoal.Point(run {}, id {}, seed {}{}{})",
            self.point.index,
            self.point.id,
            self.point.seed,
            if vals.is_empty() { "" } else { ", " },
            vals.join(" ")
        )
    }

    /// Pickling (to send a point to another process): its place in the
    /// plan and its scenario.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        guard(|| reduce_point(slf))
    }

    #[classmethod]
    fn _restore(
        _cls: &Bound<'_, PyType>,
        index: usize,
        id: String,
        values: &str,
        seed: u64,
        scenario: PyRef<'_, PyScenario>,
    ) -> PyResult<PyPoint> {
        let bad = || PyValueError::new_err("not a pickled shoal.Point");
        let doc: toml::Table = toml::from_str(values).map_err(|_| bad())?;
        let list = doc
            .get("values")
            .and_then(toml::Value::as_array)
            .ok_or_else(bad)?;
        let values = list
            .iter()
            .map(|kv| {
                let kv = kv.as_array().ok_or_else(bad)?;
                let k = kv.first().and_then(toml::Value::as_str).ok_or_else(bad)?;
                let v = kv.get(1).cloned().ok_or_else(bad)?;
                Ok((k.to_string(), v))
            })
            .collect::<PyResult<Vec<_>>>()?;
        let cell = OnceLock::new();
        let _ = cell.set(scenario.clone());
        Ok(PyPoint {
            point: Point {
                index,
                id,
                values,
                seed,
            },
            source: Source::Given,
            scenario: cell,
        })
    }
}

/// A point as its restore function and arguments (for pickling).
fn reduce_point<'py>(slf: &Bound<'py, PyPoint>) -> PyResult<Bound<'py, PyTuple>> {
    let py = slf.py();
    let me = slf.get();
    let sc = me.scenario_of()?.clone();
    let sc = Py::new(py, sc)?;
    let mut values = toml::Table::new();
    values.insert(
        "values".into(),
        toml::Value::Array(
            me.point
                .values
                .iter()
                .map(|(k, v)| toml::Value::Array(vec![toml::Value::String(k.clone()), v.clone()]))
                .collect(),
        ),
    );
    let args = (
        me.point.index,
        me.point.id.clone(),
        toml::to_string(&values).expect("values serialise"),
        me.point.seed,
        sc,
    )
        .into_pyobject(py)?;
    let restore = slf.get_type().getattr("_restore")?;
    PyTuple::new(py, [restore, args.into_any()])
}

fn cell_to_py<'py>(py: Python<'py>, c: &Cell) -> PyResult<Bound<'py, PyAny>> {
    Ok(match c {
        Cell::Empty => py.None().into_bound(py),
        Cell::Int(i) => i.into_pyobject(py)?.into_any(),
        Cell::Float(v) => v.into_pyobject(py)?.into_any(),
        Cell::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Cell::Text(s) => s.into_pyobject(py)?.into_any(),
    })
}

#[pymethods]
impl PyRow {
    /// The run's position in the sweep.
    #[getter]
    fn run(&self) -> usize {
        self.row.run
    }

    /// The run's id.
    #[getter]
    fn id(&self) -> String {
        self.row.id.clone()
    }

    /// Its seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.row.seed
    }

    /// `ok`, `not-converged`, `diverged` or `invalid`.
    #[getter]
    fn status(&self) -> &'static str {
        self.row.status.as_str()
    }

    /// Why it failed, if it did.
    #[getter]
    fn error(&self) -> Option<String> {
        self.row.error.clone()
    }

    /// The varied values.
    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.row.values {
            d.set_item(k, cell_to_py(py, v)?)?;
        }
        Ok(d)
    }

    /// The metrics: the summary flattened, column name to value.
    #[getter]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.row.metrics {
            d.set_item(k, cell_to_py(py, v)?)?;
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "shoal.Row(run {}, id {}, {}, {} metrics)",
            self.row.run,
            self.row.id,
            self.row.status.as_str(),
            self.row.metrics.len()
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyRow>().is_ok_and(|o| o.get().row == self.row)
    }

    /// Pickling: the row as JSON (floats exactly).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let json = serde_json::to_string(&slf.get().row).expect("a row serialises");
        let restore = slf.get_type().getattr("_restore")?;
        let args = PyTuple::new(py, [json])?;
        PyTuple::new(py, [restore, args.into_any()])
    }

    #[classmethod]
    fn _restore(_cls: &Bound<'_, PyType>, json: &str) -> PyResult<PyRow> {
        let row: Row = serde_json::from_str(json)
            .map_err(|e| PyValueError::new_err(format!("not a pickled shoal.Row: {e}")))?;
        Ok(PyRow { row })
    }
}
