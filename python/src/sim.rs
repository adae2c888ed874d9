//! `shoal.Sim`: a run stepped from Python, any vehicle flown by the caller.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;

use numpy::PyArray1;
use pyo3::exceptions::{PyIndexError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use shoal::control::Command;
use shoal::metrics::Metrics;
use shoal::record::{Column, Kind, Recorder, Row, Schema, Table};
use shoal::run::RunOutput;
use shoal::scenario;
use shoal::sensor::Contact;
use shoal::sim::{SimError, StopReason, World};
use shoal::tracking::TargetEstimate;

use crate::controller::{PyController, Raised};
use crate::errors::{self, guard};
use crate::interrupt;
use crate::run::{self as pyrun, Failure, PyRun, stop_name};
use crate::scenario::PyScenario;

/// A vehicle by name or by index.
#[derive(FromPyObject)]
pub enum VehicleRef {
    Name(String),
    Index(usize),
}

/// The field names of `Measurements.detections`.
pub const DETECTION_FIELDS: [&str; 3] = ["range_m", "bearing_rad", "intensity_db"];

static DETECTION_DTYPE: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// The NumPy dtype of records of `fields`, all float64.
fn dtype<'py>(py: Python<'py>, fields: &[&str]) -> PyResult<Bound<'py, PyAny>> {
    let spec: Vec<(&str, &str)> = fields.iter().map(|f| (*f, "<f8")).collect();
    py.import("numpy")?.getattr("dtype")?.call1((spec,))
}

/// A NumPy structured array of records of `fields` (all float64) from their
/// values, record by record; the dtype made once into `cache` when given.
pub fn records<'py>(
    py: Python<'py>,
    cache: Option<&PyOnceLock<Py<PyAny>>>,
    fields: &[&str],
    values: Vec<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let dtype = match cache {
        Some(c) => c
            .get_or_try_init(py, || dtype(py, fields).map(Bound::unbind))?
            .bind(py)
            .clone(),
        None => dtype(py, fields)?,
    };
    PyArray1::from_vec(py, values).call_method1("view", (dtype,))
}

/// A step's measurements of one vehicle's sensor.
#[pyclass(name = "Measurements", module = "shoal", frozen)]
pub struct PyMeasurements {
    /// Whether the sensor delivered in this step (a ping was sent, a fix read).
    #[pyo3(get)]
    delivered: bool,
    /// When they were taken, s (the start of the step that took them).
    #[pyo3(get)]
    t_s: f64,
    /// Exact fixes of named vehicles (the gate and ideal sensors).
    #[pyo3(get)]
    fixes: Vec<Py<PyFix>>,
    detections: Vec<f64>,
}

#[pymethods]
impl PyMeasurements {
    /// The detections of an fls sonar's image: a NumPy structured array with
    /// fields `range_m`, `bearing_rad` (relative to the sonar axis, clockwise)
    /// and `intensity_db` (echo-to-noise), sorted by bearing then range.
    #[getter]
    fn detections<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        records(
            py,
            Some(&DETECTION_DTYPE),
            &DETECTION_FIELDS,
            self.detections.clone(),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "shoal.Measurements(t_s={}, delivered={}, {} fixes, {} detections)",
            self.t_s,
            if self.delivered { "True" } else { "False" },
            self.fixes.len(),
            self.detections.len() / 3
        )
    }
}

/// An exact relative fix of a vehicle.
#[pyclass(name = "Fix", module = "shoal", frozen)]
pub struct PyFix {
    /// The vehicle seen.
    #[pyo3(get)]
    target: String,
    /// Range, m.
    #[pyo3(get)]
    range_m: f64,
    /// Bearing relative to the observer's heading, rad, clockwise positive,
    /// not wrapped (as the appendix computes it).
    #[pyo3(get)]
    bearing_rad: f64,
    /// Target minus observer, north, m.
    #[pyo3(get)]
    dx_m: f64,
    /// Target minus observer, east, m.
    #[pyo3(get)]
    dy_m: f64,
}

#[pymethods]
impl PyFix {
    fn __repr__(&self) -> String {
        format!(
            "shoal.Fix(target={:?}, range_m={}, bearing_rad={})",
            self.target, self.range_m, self.bearing_rad
        )
    }
}

/// A follower's estimate of its target, from its own sensor and estimator.
#[pyclass(name = "Estimate", module = "shoal", frozen)]
pub struct PyEstimate {
    /// The contact: `none`, `direct`, `unseen`, `tentative`, `tracking`,
    /// `coasting`, `no-track`.
    #[pyo3(get)]
    contact: &'static str,
    /// The range the follower steers by, m (None without a contact).
    #[pyo3(get)]
    range_m: Option<f64>,
    /// The bearing it steers by, rad, relative to its heading (None without).
    #[pyo3(get)]
    bearing_rad: Option<f64>,
    /// Target minus follower, north, m (None without).
    #[pyo3(get)]
    dx_m: Option<f64>,
    /// Target minus follower, east, m (None without).
    #[pyo3(get)]
    dy_m: Option<f64>,
    /// A tracker's world estimate of the target: `(x_m, y_m, vx_mps, vy_mps)`.
    #[pyo3(get)]
    state: Option<(f64, f64, f64, f64)>,
    /// Not measured for longer than the estimator coasts.
    #[pyo3(get)]
    lost: bool,
}

impl PyEstimate {
    /// The estimate `e`, for Python.
    pub fn of(e: &TargetEstimate) -> PyEstimate {
        let rel = e.relative;
        PyEstimate {
            contact: e.contact.as_str(),
            range_m: rel.map(|c| c.range_m),
            bearing_rad: rel.map(|c| c.bearing_rad),
            dx_m: rel.map(|c| c.dx_m),
            dy_m: rel.map(|c| c.dy_m),
            state: e.state.map(|s| (s.x_m, s.y_m, s.vx_mps, s.vy_mps)),
            lost: e.lost,
        }
    }
}

#[pymethods]
impl PyEstimate {
    fn __repr__(&self) -> String {
        format!(
            "shoal.Estimate(contact={:?}, range_m={:?}, bearing_rad={:?})",
            self.contact, self.range_m, self.bearing_rad
        )
    }
}

/// A run stepped from Python.
///
/// ```python
/// sim = shoal.Sim(shoal.Scenario.preset("thesis"))
/// while sim.step() is None:       # None while the run goes on
///     ...
/// run = sim.finish()              # a shoal.Run, as shoal.run gives
/// ```
///
/// Each step is the core's: `measurements(name)` and `estimate(name)` run
/// the current step's sense and estimate stages and give what the vehicle's
/// own sensor and estimator make of the scene; `set_command(name, ...)`
/// flies the vehicle from then on with the caller's command (its sensor and
/// estimator go on); `step()` runs the rest of the step. Every step is
/// recorded as `shoal.run` records it, so `finish()` gives the same trace
/// and summary.
#[pyclass(name = "Sim", module = "shoal")]
pub struct PySim {
    world: World,
    trace: Option<Recorder<Table>>,
    schema: Schema,
    metrics: Metrics,
    scenario: PyScenario,
    names: Vec<String>,
    stop: Option<StopReason>,
    diverged: Option<SimError>,
    /// The exception a controller of the caller's raised.
    raised: Raised,
    broken: Option<String>,
    finished: bool,
}

impl PySim {
    fn id(&self, v: &VehicleRef) -> PyResult<usize> {
        match v {
            VehicleRef::Index(i) if *i < self.names.len() => Ok(*i),
            VehicleRef::Index(i) => Err(PyIndexError::new_err(format!(
                "no vehicle {i}: the world has {} (0 to {})",
                self.names.len(),
                self.names.len().saturating_sub(1)
            ))),
            VehicleRef::Name(n) => self.world.id(n).ok_or_else(|| {
                PyValueError::new_err(format!(
                    "no vehicle named '{n}' (vehicles: {})",
                    self.names.join(", ")
                ))
            }),
        }
    }

    /// Refuses a world that can no longer step.
    fn usable(&self) -> PyResult<()> {
        if self.finished {
            return Err(PyRuntimeError::new_err(
                "the Sim is finished: finish() handed its run over",
            ));
        }
        if let Some(m) = &self.broken {
            return Err(errors::internal(&format!("an earlier step failed ({m})")));
        }
        if let Some(e) = &self.diverged {
            return Err(errors::diverged(&self.scenario.source, e));
        }
        Ok(())
    }

    /// Runs the current step's sense and estimate stages.
    fn sense(&mut self) -> PyResult<()> {
        self.usable()?;
        let world = &mut self.world;
        catch_unwind(AssertUnwindSafe(|| world.sense())).map_err(|p| {
            let m = errors::panic_text(p.as_ref());
            self.broken = Some(m.clone());
            errors::internal(&m)
        })
    }

    fn outcome(
        &mut self,
        r: Result<Option<StopReason>, Failure>,
    ) -> PyResult<Option<&'static str>> {
        match r {
            Ok(Some(reason)) => {
                self.stop = Some(reason);
                Ok(Some(stop_name(reason)))
            }
            Ok(None) => Ok(None),
            Err(Failure::Sim(e)) => {
                let raised = self.raised.lock().unwrap_or_else(|p| p.into_inner()).take();
                let err = raised.unwrap_or_else(|| errors::diverged(&self.scenario.source, &e));
                self.diverged = Some(e);
                Err(err)
            }
            Err(f) => Err(f.into_py(&self.scenario)),
        }
    }
}

#[pymethods]
impl PySim {
    /// A world built from `scenario` (a `Scenario`, a preset name or a file),
    /// at t = 0. `every` records every Nth step in the trace (the scenario's
    /// `output.record_every` unless given).
    #[new]
    #[pyo3(signature = (scenario, every = None))]
    fn new(scenario: &Bound<'_, PyAny>, every: Option<u64>) -> PyResult<PySim> {
        guard(|| {
            let mut sc = PyScenario::resolve(scenario)?;
            if let Some(n) = every {
                if n == 0 {
                    return Err(errors::bad_input("every must be at least 1"));
                }
                sc = pyrun::with_record_every(&sc, n)?;
            }
            let built = scenario::build(&sc.scenario).map_err(|e| sc.build_error(e))?;
            let world = built.world;
            let every = sc.scenario.output.record_every;
            let schema = Schema::of(&world);
            let names = shoal::run::names(&world);
            let table = Table::new(schema.clone(), names.clone(), every, usize::MAX);
            let trace = Recorder::new(every, schema.state_dim(), table);
            Ok(PySim {
                names,
                world,
                trace: Some(trace),
                schema,
                metrics: built.metrics,
                scenario: sc,
                stop: None,
                diverged: None,
                raised: Raised::default(),
                broken: None,
                finished: false,
            })
        })
    }

    /// Takes `n` steps (1 by default); returns None while the run goes on,
    /// else why it stopped (`"mission-complete"`, `"time-limit"`), and takes
    /// no step once it has. Raises `shoal.Diverged` if a state blows up. A
    /// long `step(n)` releases the GIL and stops at Ctrl-C.
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<Option<&'static str>> {
        self.usable()?;
        if let Some(reason) = self.stop {
            return Ok(Some(stop_name(reason)));
        }
        let (world, trace, metrics) = (
            &mut self.world,
            self.trace
                .as_mut()
                .expect("a Sim not finished has its trace"),
            &mut self.metrics,
        );
        let result = if n == 1 {
            catch_unwind(AssertUnwindSafe(|| {
                world.step(&mut (trace, metrics)).map_err(Failure::Sim)
            }))
            .map_err(|p| errors::panic_text(p.as_ref()))
        } else {
            let on_pool = world.vehicles().len() >= pyrun::POOL_FROM;
            let r = interrupt::detached(py, on_pool, |poll| {
                let mut obs = (trace, metrics);
                for i in 0..n {
                    if let Some(reason) = world.step(&mut obs).map_err(Failure::Sim)? {
                        return Ok(Some(reason));
                    }
                    if i % 64 == 63 && poll() {
                        return Err(Failure::Interrupted);
                    }
                }
                Ok(None)
            });
            match r {
                Ok(r) => Ok(r),
                Err(e) if e.is_instance_of::<pyo3::exceptions::PyKeyboardInterrupt>(py) => {
                    return Err(e);
                }
                Err(e) => {
                    self.broken = Some(e.to_string());
                    return Err(e);
                }
            }
        };
        match result {
            Ok(r) => self.outcome(r),
            Err(m) => {
                self.broken = Some(m.clone());
                Err(errors::internal(&m))
            }
        }
    }

    /// Simulated time now, s (the start of the next step).
    #[getter]
    fn t(&self) -> f64 {
        self.world.time_s()
    }

    /// Steps taken.
    #[getter]
    fn steps(&self) -> u64 {
        self.world.steps()
    }

    /// The step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.world.dt_s()
    }

    /// The step limit (the time limit over the step).
    #[getter]
    fn max_steps(&self) -> u64 {
        self.world.max_steps()
    }

    /// Whether the run has stopped.
    #[getter]
    fn done(&self) -> bool {
        self.stop.is_some()
    }

    /// Why the run stopped (None while it goes on).
    #[getter]
    fn stop_reason(&self) -> Option<&'static str> {
        self.stop.map(stop_name)
    }

    /// The vehicles' names, in arena order (index = row of `states()`).
    #[getter]
    fn vehicles(&self) -> Vec<String> {
        self.names.clone()
    }

    /// The scenario being run.
    #[getter]
    fn scenario(&self) -> PyScenario {
        self.scenario.clone()
    }

    /// Every vehicle's state now: a NumPy structured array, one record per
    /// vehicle in arena order, a float64 field per component of its model's
    /// state, as the trace names them (the thesis's vehicle: `x_m` north,
    /// `y_m` east, `psi_rad` heading clockwise from north, not wrapped,
    /// `v_mps` sway, `r_radps` yaw rate).
    /// `numpy.lib.recfunctions.structured_to_unstructured(s)` makes it an
    /// (n, components) float array.
    fn states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let fields: Vec<&str> = self
                .schema
                .columns()
                .iter()
                .filter(|c| c.is_state())
                .map(|c| c.name)
                .collect();
            let dim = fields.len();
            let mut v = vec![0.0; self.names.len() * dim];
            let states = self.world.states();
            for (i, out) in v.chunks_mut(dim.max(1)).enumerate().take(self.names.len()) {
                states.write(i, out);
            }
            records(py, None, &fields, v)
        })
    }

    /// What each vehicle computed in the last step, from its state at that
    /// step's start (as the trace records it): a NumPy structured array with
    /// a float64 field for each real column of the trace beyond the time and
    /// the state (`rudder_rad`, `speed_mps` applied; `range_m`, `bearing_rad`
    /// true, to the target; `range_meas_m`, `bearing_meas_rad` the detection
    /// used; `range_est_m`, `bearing_est_rad` an estimate; `slot_x_m`,
    /// `slot_y_m` the slot, true; and the columns of the run's features);
    /// NaN where none.
    fn telemetry<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let columns: Vec<&Column> = self
                .schema
                .columns()
                .iter()
                .filter(|c| c.kind == Kind::Real && c.is_telemetry())
                .collect();
            let fields: Vec<&str> = columns.iter().map(|c| c.name).collect();
            let mut v = Vec::with_capacity(self.names.len() * fields.len());
            for (t, name) in self.world.telemetry().iter().zip(&self.names) {
                let row = Row {
                    step: self.world.steps(),
                    t_s: self.world.time_s(),
                    vehicle: name,
                    state: &[],
                    telemetry: t,
                };
                v.extend(columns.iter().map(|c| c.value(&row).as_f64()));
            }
            records(py, None, &fields, v)
        })
    }

    /// What `vehicle`'s sensor delivers in the current step (running the
    /// step's sense and estimate stages if they have not run).
    fn measurements(&mut self, py: Python<'_>, vehicle: VehicleRef) -> PyResult<PyMeasurements> {
        guard(|| {
            let id = self.id(&vehicle)?;
            self.sense()?;
            let m = self.world.vehicles()[id].measurements();
            let fixes = m
                .fixes
                .iter()
                .map(|f| {
                    let c: Contact = f.contact;
                    Py::new(
                        py,
                        PyFix {
                            target: self.names[f.target].clone(),
                            range_m: c.range_m,
                            bearing_rad: c.bearing_rad,
                            dx_m: c.dx_m,
                            dy_m: c.dy_m,
                        },
                    )
                })
                .collect::<PyResult<Vec<_>>>()?;
            let mut detections = Vec::with_capacity(m.detections.len() * 3);
            for d in &m.detections {
                detections.extend_from_slice(&[d.range_m, d.bearing_rad, d.intensity_db]);
            }
            Ok(PyMeasurements {
                delivered: m.delivered,
                t_s: m.t_s,
                fixes,
                detections,
            })
        })
    }

    /// `vehicle`'s estimate of its target in the current step, from its own
    /// sensor and estimator (running the step's sense and estimate stages if
    /// they have not run): what its law steers by, not the truth.
    fn estimate(&mut self, vehicle: VehicleRef) -> PyResult<PyEstimate> {
        guard(|| {
            let id = self.id(&vehicle)?;
            self.sense()?;
            Ok(PyEstimate::of(self.world.vehicles()[id].estimate()))
        })
    }

    /// Flies `vehicle` from now on with `controller`, an object with a method
    /// `command(situation)` returning `(speed_mps, rudder_rad)` (or with
    /// `stern_rad` third), called once a step with what the vehicle knows (a
    /// `shoal.Situation`): as `shoal.run(..., controllers=...)` flies it. An
    /// exception it raises is raised by the `step()` it happens in.
    fn set_controller(&mut self, vehicle: VehicleRef, controller: Py<PyAny>) -> PyResult<()> {
        guard(|| {
            let id = self.id(&vehicle)?;
            self.usable()?;
            let target = self.world.vehicles()[id].role.map(|r| r.target);
            let c = Python::attach(|py| {
                PyController::new(py, controller, target, Arc::clone(&self.raised))
            })?;
            self.world.set_controller(id, Box::new(c));
            Ok(())
        })
    }

    /// Flies `vehicle` from now on with this command, held until the next
    /// call: `speed_mps` forward through the water, `rudder_rad` (positive
    /// turns to port, as REMUS's). Either left out keeps its last value. Its
    /// sensor and estimator go on; its actuators limit the command as they
    /// limit its own pilot's.
    #[pyo3(signature = (vehicle, speed_mps = None, rudder_rad = None))]
    fn set_command(
        &mut self,
        vehicle: VehicleRef,
        speed_mps: Option<f64>,
        rudder_rad: Option<f64>,
    ) -> PyResult<()> {
        guard(|| {
            let id = self.id(&vehicle)?;
            self.usable()?;
            for (name, v) in [("speed_mps", speed_mps), ("rudder_rad", rudder_rad)] {
                if let Some(v) = v
                    && !v.is_finite()
                {
                    return Err(PyValueError::new_err(format!(
                        "{name} must be a finite number, got {v}"
                    )));
                }
            }
            let last = match self.world.vehicles()[id].pilot.held() {
                Some(c) => c,
                None => {
                    let t = &self.world.telemetry()[id];
                    Command {
                        rudder_rad: t.rudder_rad,
                        speed_mps: t.speed_mps,
                        stern_rad: t.stern_rad,
                    }
                }
            };
            let command = Command {
                rudder_rad: rudder_rad.unwrap_or(last.rudder_rad),
                speed_mps: speed_mps.unwrap_or(last.speed_mps),
                stern_rad: last.stern_rad,
            };
            self.world.set_command(id, command);
            Ok(())
        })
    }

    /// The run as `shoal.run` gives it: summary, trace, detections, `save()`.
    /// The Sim is done with after this. Before the run has stopped, raises
    /// unless `early=True`, which ends it here (its summary then says
    /// `time-limit`: the caller's).
    #[pyo3(signature = (early = false))]
    fn finish(&mut self, early: bool) -> PyResult<PyRun> {
        guard(|| {
            self.usable()?;
            let stop = match (self.stop, early) {
                (Some(s), _) => s,
                (None, true) => StopReason::TimeLimit,
                (None, false) => {
                    return Err(PyRuntimeError::new_err(format!(
                        "the run has not stopped (t = {} s): step it to its end, or finish(early=True) to end it here",
                        self.world.time_s()
                    )));
                }
            };
            let trace = self.trace.take().expect("a Sim not finished has its trace");
            self.finished = true;
            let table = trace
                .finish()
                .map_err(|e| errors::internal(&e.to_string()))?;
            let output = RunOutput {
                summary: shoal::run::summarize(
                    &self.scenario.scenario,
                    &self.world,
                    stop,
                    &self.metrics,
                ),
                fleet: self.metrics.samples().to_vec(),
                trace: table,
            };
            Ok(PyRun::new(output, self.scenario.clone(), true))
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "shoal.Sim({}: t = {} s, step {} of at most {}{})",
            self.scenario.scenario.name(),
            self.world.time_s(),
            self.world.steps(),
            self.world.max_steps(),
            self.stop
                .map_or(String::new(), |s| format!(", stopped: {}", stop_name(s)))
        )
    }
}
