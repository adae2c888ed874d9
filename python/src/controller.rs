//! A vehicle flown by a controller written in Python: any object with a
//! method `command(situation)` that returns `(speed_mps, rudder_rad)` or
//! `(speed_mps, rudder_rad, stern_rad)`, called once a step with what the
//! vehicle knows ([`PySituation`]), inside `shoal.run`, a sweep or a `Sim`.
//!
//! The run calls it with the GIL taken for the call (released between
//! calls); an exception it raises stops the run at that step and is raised
//! to the caller of the run.

use std::sync::{Arc, Mutex};

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use shoal::control::Command;
use shoal::model::Pose;
use shoal::sim::{Controller, Decision, Fault, Situation};

use crate::sim::PyEstimate;

/// Where a Python controller keeps the exception that stopped its run.
pub type Raised = Arc<Mutex<Option<PyErr>>>;

/// A controller written in Python.
#[derive(Debug)]
pub struct PyController {
    obj: Py<PyAny>,
    target: Option<usize>,
    raised: Raised,
}

impl PyController {
    /// A controller calling `obj.command` for a vehicle whose target (the
    /// vehicle its role follows) is `target`, keeping what it raises in `raised`.
    pub fn new(
        py: Python<'_>,
        obj: Py<PyAny>,
        target: Option<usize>,
        raised: Raised,
    ) -> PyResult<PyController> {
        if !obj.bind(py).hasattr("command")? {
            return Err(PyTypeError::new_err(format!(
                "a controller needs a method command(situation); {} has none",
                obj.bind(py).repr()?
            )));
        }
        Ok(PyController {
            obj,
            target,
            raised,
        })
    }
}

impl Controller for PyController {
    fn decide(&mut self, s: &Situation<'_>, out: &mut Decision) -> Result<(), Fault> {
        Python::attach(|py| -> PyResult<()> {
            let situation = PySituation {
                t_s: s.scene.t_s,
                dt_s: s.scene.dt_s,
                own: PyPose::of(s.own),
                estimate: Py::new(py, PyEstimate::of(s.estimate))?,
                target: self.target.map(|t| PyPose::of(&s.scene.poses[t])),
            };
            let r = self.obj.bind(py).call_method1("command", (situation,))?;
            let (speed_mps, rudder_rad, stern_rad) = match r.extract::<(f64, f64, f64)>() {
                Ok(c) => c,
                Err(_) => {
                    let (u, d): (f64, f64) = r.extract().map_err(|_| {
                        PyTypeError::new_err(format!(
                            "command() must return (speed_mps, rudder_rad) or (speed_mps, rudder_rad, stern_rad), got {}",
                            r.repr().map_or_else(|_| "?".into(), |s| s.to_string())
                        ))
                    })?;
                    (u, d, 0.0)
                }
            };
            out.command = Command {
                rudder_rad,
                speed_mps,
                stern_rad,
            };
            Ok(())
        })
        .map_err(|e| {
            let message = Python::attach(|py| {
                let name = e
                    .get_type(py)
                    .name()
                    .map_or_else(|_| "Exception".into(), |n| n.to_string());
                format!("{name}: {}", e.value(py))
            });
            let mut raised = self.raised.lock().unwrap_or_else(|p| p.into_inner());
            raised.get_or_insert(e);
            Fault(message)
        })
    }

    fn as_any_mut(&mut self) -> &mut dyn std::any::Any {
        self
    }
}

/// What a vehicle knows when its Python controller decides: passed to
/// `command(situation)` each step.
#[pyclass(name = "Situation", module = "shoal", frozen)]
pub struct PySituation {
    /// The time at the step's start, s.
    #[pyo3(get)]
    t_s: f64,
    /// The step, s.
    #[pyo3(get)]
    dt_s: f64,
    /// Where the vehicle believes it is (the truth when it does not navigate).
    #[pyo3(get)]
    own: PyPose,
    /// Its estimator's estimate of its target (`shoal.Estimate`).
    #[pyo3(get)]
    estimate: Py<PyEstimate>,
    /// Its target's true pose (None for a vehicle without one): what the
    /// appendix's speed law reads of the leader, its heading, which a sonar
    /// cannot measure.
    #[pyo3(get)]
    target: Option<PyPose>,
}

#[pymethods]
impl PySituation {
    fn __repr__(&self) -> String {
        format!("shoal.Situation(t_s={}, own={})", self.t_s, self.own.repr())
    }
}

/// A vehicle's pose: position (north, east, depth; m), heading clockwise
/// from north with its cosine and sine (as the core computes them), yaw
/// rate, pitch.
#[pyclass(name = "Pose", module = "shoal", frozen, from_py_object)]
#[derive(Debug, Clone, Copy)]
pub struct PyPose {
    /// North, m.
    #[pyo3(get)]
    x_m: f64,
    /// East, m.
    #[pyo3(get)]
    y_m: f64,
    /// Depth, m, positive down (0 without a vertical plane).
    #[pyo3(get)]
    z_m: f64,
    /// Heading, rad, clockwise from north (not wrapped).
    #[pyo3(get)]
    psi_rad: f64,
    /// cos(psi), as the core computes it (its kinematics and sensors use it).
    #[pyo3(get)]
    cos_psi: f64,
    /// sin(psi).
    #[pyo3(get)]
    sin_psi: f64,
    /// Yaw rate, rad/s.
    #[pyo3(get)]
    r_radps: f64,
    /// Pitch, rad, positive nose up.
    #[pyo3(get)]
    theta_rad: f64,
}

impl PyPose {
    fn of(p: &Pose) -> PyPose {
        PyPose {
            x_m: p.x_m,
            y_m: p.y_m,
            z_m: p.z_m,
            psi_rad: p.psi_rad,
            cos_psi: p.cos_psi,
            sin_psi: p.sin_psi,
            r_radps: p.r_radps,
            theta_rad: p.theta_rad,
        }
    }

    fn repr(&self) -> String {
        format!(
            "shoal.Pose(x_m={}, y_m={}, psi_rad={})",
            self.x_m, self.y_m, self.psi_rad
        )
    }
}

#[pymethods]
impl PyPose {
    fn __repr__(&self) -> String {
        self.repr()
    }
}

/// The controllers a run's vehicles are flown by, by vehicle name: each an
/// object with `command(situation)`, or a factory (a class, a function of no
/// arguments) that makes one. A sweep's runs get their own: a factory is
/// called for each, an object deep-copied (`copy.deepcopy`).
#[derive(Debug)]
pub struct Controllers {
    entries: Vec<(String, Py<PyAny>)>,
    per_run: bool,
    /// The exception that stopped a run, when one did.
    pub raised: Raised,
}

impl Controllers {
    /// From a dict of vehicle names to controllers or factories; `per_run`:
    /// each run gets its own (a sweep).
    pub fn from_dict(
        dict: &Bound<'_, pyo3::types::PyDict>,
        per_run: bool,
    ) -> PyResult<Controllers> {
        let entries = dict
            .iter()
            .map(|(k, v)| Ok((k.extract::<String>()?, v.unbind())))
            .collect::<PyResult<Vec<_>>>()?;
        Ok(Controllers {
            entries,
            per_run,
            raised: Arc::default(),
        })
    }

    /// The exception a controller raised, if one did (taken).
    pub fn take_raised(&self) -> Option<PyErr> {
        self.raised.lock().unwrap_or_else(|p| p.into_inner()).take()
    }

    /// Flies `world`'s vehicles with them; an error names the vehicle or
    /// says what the factory raised.
    pub fn install(&self, world: &mut shoal::sim::World) -> Result<(), String> {
        Python::attach(|py| {
            for (name, obj) in &self.entries {
                let id = world.id(name).ok_or_else(|| {
                    let names: Vec<&str> =
                        world.vehicles().iter().map(|v| v.name.as_str()).collect();
                    format!(
                        "controllers: no vehicle named '{name}' (vehicles: {})",
                        names.join(", ")
                    )
                })?;
                let o = obj.bind(py);
                // A class, or a callable without `command`, is a factory.
                let has_command = o.hasattr("command").unwrap_or(false);
                let factory =
                    o.is_instance_of::<pyo3::types::PyType>() || (o.is_callable() && !has_command);
                if !factory && !has_command {
                    return Err(format!(
                        "controllers['{name}']: an object with a method command(situation), or a class or function that makes one, got {}",
                        o.repr().map_or_else(|_| "?".into(), |r| r.to_string())
                    ));
                }
                let made = match (factory, self.per_run) {
                    (true, _) => o.call0(),
                    (false, false) => Ok(o.clone()),
                    (false, true) => py
                        .import("copy")
                        .and_then(|c| c.getattr("deepcopy"))
                        .and_then(|d| d.call1((o,))),
                }
                .map_err(|e| format!("controllers['{name}']: {e}"))?;
                let target = world.vehicles()[id].role.map(|r| r.target);
                let c = PyController::new(py, made.unbind(), target, Arc::clone(&self.raised))
                    .map_err(|e| format!("controllers['{name}']: {e}"))?;
                world.set_controller(id, Box::new(c));
            }
            Ok(())
        })
    }
}
