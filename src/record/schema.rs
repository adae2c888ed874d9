//! The trace's columns, declared once: every writer (CSV, Arrow, the run
//! reader, MCAP, Python's `Run.trace`) takes its columns from a run's
//! [`Schema`], which holds the columns of the features the run has, in this
//! order:
//!
//! | provider | columns |
//! | --- | --- |
//! | run | `t_s`, `vehicle` |
//! | model | its state's components (`x_m, y_m, psi_rad, v_mps, r_radps` for the thesis's), `rudder_rad`, `speed_mps` |
//! | pilot, sensor | `waypoint`, `range_m`, `bearing_rad`, `contact`, `step`, `range_meas_m`, `bearing_meas_rad`, `range_est_m`, `bearing_est_rad`, `slot_x_m`, `slot_y_m` |
//! | commands | `rudder_cmd_rad`, `speed_cmd_mps`, `thrust_n` |
//! | beliefs | `x_est_m`, `y_est_m`, `reports` |
//! | vertical | `stern_rad`, `depth_cmd_m` |
//! | seabed | `altitude_m` |

use crate::model::Component;
use crate::sim::{Features, Telemetry};

use super::chunk::DetectionRow;
use super::column::{Column, Kind, Provider, Source, Value};

const fn real(
    name: &'static str,
    unit: &'static str,
    provider: Provider,
    doc: &'static str,
    get: fn(&Telemetry) -> f64,
) -> Column {
    Column {
        name,
        unit,
        kind: Kind::Real,
        provider,
        doc,
        source: Source::Real(get),
    }
}

/// `t_s`: the time at the start of the step.
pub const T_S: Column = Column {
    name: "t_s",
    unit: "s",
    kind: Kind::Real,
    provider: Provider::Run,
    doc: "time at the start of the step",
    source: Source::Time,
};

/// `vehicle`: the vehicle's name.
pub const VEHICLE: Column = Column {
    name: "vehicle",
    unit: "",
    kind: Kind::Vehicle,
    provider: Provider::Run,
    doc: "the vehicle",
    source: Source::Vehicle,
};

/// `step`: the step number, 0-based.
pub const STEP: Column = Column {
    name: "step",
    unit: "",
    kind: Kind::Count,
    provider: Provider::Run,
    doc: "step number, 0-based",
    source: Source::Step,
};

/// What the actuators applied (every model).
const APPLIED: [Column; 2] = [
    real(
        "rudder_rad",
        "rad",
        Provider::Model,
        "rudder the hull saw over the step (a servo's mean angle)",
        |t| t.rudder_rad,
    ),
    real(
        "speed_mps",
        "m/s",
        Provider::Model,
        "forward speed through the water",
        |t| t.speed_mps,
    ),
];

/// The pilot's and the sensor's columns, in order (`step` among them).
const PILOT: [Column; 11] = [
    Column {
        name: "waypoint",
        unit: "",
        kind: Kind::Index,
        provider: Provider::Pilot,
        doc: "a mission's active waypoint, 1-based (none for a follower)",
        source: Source::Index(|t| u64::from(t.waypoint)),
    },
    real(
        "range_m",
        "m",
        Provider::Pilot,
        "true range to the target",
        |t| t.range_m,
    ),
    real(
        "bearing_rad",
        "rad",
        Provider::Pilot,
        "true bearing to the target off own heading, unwrapped as the appendix computes it",
        // None where the range is none.
        |t| {
            if t.range_m.is_nan() {
                f64::NAN
            } else {
                t.bearing_rad
            }
        },
    ),
    Column {
        name: "contact",
        unit: "",
        kind: Kind::Word,
        provider: Provider::Sensor,
        doc: "the follower's contact with its target",
        source: Source::Word(|t| t.contact.as_str()),
    },
    STEP,
    real(
        "range_meas_m",
        "m",
        Provider::Sensor,
        "range of the detection the estimator used",
        |t| t.range_meas_m,
    ),
    real(
        "bearing_meas_rad",
        "rad",
        Provider::Sensor,
        "bearing of the detection the estimator used, off own heading",
        |t| t.bearing_meas_rad,
    ),
    real(
        "range_est_m",
        "m",
        Provider::Sensor,
        "estimated range to the target",
        |t| t.range_est_m,
    ),
    real(
        "bearing_est_rad",
        "rad",
        Provider::Sensor,
        "estimated bearing to the target off own heading, in [-pi, pi)",
        |t| t.bearing_est_rad,
    ),
    real(
        "slot_x_m",
        "m",
        Provider::Pilot,
        "where the follower should be, north",
        |t| t.slot_x_m,
    ),
    real(
        "slot_y_m",
        "m",
        Provider::Pilot,
        "where the follower should be, east",
        |t| t.slot_y_m,
    ),
];

/// What the pilots commanded, beside what was applied.
const COMMANDS: [Column; 3] = [
    real(
        "rudder_cmd_rad",
        "rad",
        Provider::Commands,
        "rudder the pilot commanded",
        |t| t.rudder_cmd_rad,
    ),
    real(
        "speed_cmd_mps",
        "m/s",
        Provider::Commands,
        "speed the pilot commanded",
        |t| t.speed_cmd_mps,
    ),
    real(
        "thrust_n",
        "N",
        Provider::Commands,
        "the propeller's thrust over the step (none without propulsion)",
        |t| t.thrust_n,
    ),
];

/// Where each vehicle believes it is, and the reports it heard.
const BELIEFS: [Column; 3] = [
    real(
        "x_est_m",
        "m",
        Provider::Beliefs,
        "where the vehicle believes it is, north",
        |t| t.x_est_m,
    ),
    real(
        "y_est_m",
        "m",
        Provider::Beliefs,
        "where the vehicle believes it is, east",
        |t| t.y_est_m,
    ),
    Column {
        name: "reports",
        unit: "",
        kind: Kind::Count,
        provider: Provider::Beliefs,
        doc: "position reports of its target that reached it in the step",
        source: Source::Count(|t| u64::from(t.reports)),
    },
];

/// The vertical plane's pilot and actuator.
const VERTICAL: [Column; 2] = [
    real(
        "stern_rad",
        "rad",
        Provider::Vertical,
        "stern planes the hull saw over the step",
        |t| t.stern_rad,
    ),
    real(
        "depth_cmd_m",
        "m",
        Provider::Vertical,
        "depth commanded",
        |t| t.depth_cmd_m,
    ),
];

/// Over a seabed.
const SEABED: [Column; 1] = [real(
    "altitude_m",
    "m",
    Provider::Seabed,
    "height over the seabed",
    |t| t.altitude_m,
)];

/// The columns of one run's trace.
#[derive(Debug, Clone, PartialEq)]
pub struct Schema {
    columns: Vec<Column>,
    /// The state components a row keeps.
    state_dim: usize,
}

impl Schema {
    /// The columns of a world with these `features` whose model's state has
    /// `state` (its recorded components).
    pub fn new(features: Features, state: &[Component]) -> Schema {
        let mut columns = vec![T_S, VEHICLE];
        columns.extend(state.iter().enumerate().map(|(i, c)| Column {
            name: c.name,
            unit: c.unit,
            kind: Kind::Real,
            provider: Provider::Model,
            doc: "a component of the vehicle's state",
            source: Source::State(i),
        }));
        columns.extend(APPLIED);
        columns.extend(PILOT);
        if features.physical {
            columns.extend(COMMANDS);
        }
        if features.believes {
            columns.extend(BELIEFS);
        }
        if features.vertical {
            columns.extend(VERTICAL);
        }
        if features.seabed {
            columns.extend(SEABED);
        }
        Schema {
            columns,
            state_dim: state.len(),
        }
    }

    /// The columns of the trace of `world`.
    pub fn of(world: &crate::sim::World) -> Schema {
        let states = world.states();
        let mut state = states.components();
        state.truncate(states.recorded());
        Schema::new(world.features(), &state)
    }

    /// The columns, in order.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    /// The state components a row keeps.
    pub fn state_dim(&self) -> usize {
        self.state_dim
    }

    /// Every column any run can have, with a state of `state` (all features on).
    pub fn every(state: &[Component]) -> Schema {
        Schema::new(
            Features {
                physical: true,
                believes: true,
                vertical: true,
                seabed: true,
            },
            state,
        )
    }
}

/// The columns of `detections.csv`, in order.
pub const DETECTION_COLUMNS: [(&str, &str, Kind, &str); 6] = [
    ("t_s", "s", Kind::Real, "time of the ping"),
    ("vehicle", "", Kind::Vehicle, "the observing vehicle"),
    (
        "range_m",
        "m",
        Kind::Real,
        "range of the detection (a range cell's centre)",
    ),
    (
        "bearing_rad",
        "rad",
        Kind::Real,
        "bearing off the sonar axis, clockwise (a beam's centre)",
    ),
    ("intensity_db", "dB", Kind::Real, "echo-to-noise ratio"),
    (
        "associated",
        "",
        Kind::Flag,
        "whether the tracker used it for its target",
    ),
];

/// A detection's values, in the order of [`DETECTION_COLUMNS`].
pub fn detection_values<'a>(r: &DetectionRow, names: &'a [String]) -> [Value<'a>; 6] {
    let d = &r.detection;
    [
        Value::Real(r.t_s),
        Value::Vehicle(&names[r.vehicle as usize]),
        Value::Real(d.range_m),
        Value::Real(d.bearing_rad),
        Value::Real(d.intensity_db),
        Value::Flag(r.associated),
    ]
}
