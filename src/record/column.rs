//! A column of a run's record: its name, unit, type, what provides it, and
//! how its value is read from a recorded row.

use crate::sim::Telemetry;

/// The type of a column's values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A real number (NaN where it does not apply: an empty CSV cell, a null).
    Real,
    /// A whole number.
    Count,
    /// A 1-based index, 0 where there is none (an empty cell, a null).
    Index,
    /// A vehicle, by name.
    Vehicle,
    /// A word of a fixed vocabulary (the contact state).
    Word,
    /// True or false (`1` or `0` in CSV).
    Flag,
}

/// What provides a column: the run itself, the vehicle model, or a feature
/// the run has (a world without the feature records none of its columns).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Provider {
    /// Every run: time, vehicle, step.
    Run,
    /// The vehicle model: its state, what its actuators applied.
    Model,
    /// The pilots: missions, follow laws, their targets.
    Pilot,
    /// Sensors and estimators.
    Sensor,
    /// Actuators with dynamics: the commands beside what was applied.
    Commands,
    /// Dead reckoning or a modem: beliefs and reports.
    Beliefs,
    /// A vertical plane.
    Vertical,
    /// A seabed.
    Seabed,
}

impl Provider {
    /// Its name, as the docs and schemas give it.
    pub fn as_str(self) -> &'static str {
        match self {
            Provider::Run => "run",
            Provider::Model => "model",
            Provider::Pilot => "pilot",
            Provider::Sensor => "sensor",
            Provider::Commands => "commands",
            Provider::Beliefs => "beliefs",
            Provider::Vertical => "vertical",
            Provider::Seabed => "seabed",
        }
    }
}

/// One cell's value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value<'a> {
    /// A real number (NaN: none).
    Real(f64),
    /// A whole number.
    Count(u64),
    /// An index, 0 for none.
    Index(u64),
    /// A vehicle's name.
    Vehicle(&'a str),
    /// A word.
    Word(&'static str),
    /// A flag.
    Flag(bool),
}

impl Value<'_> {
    /// The value as a real number (a count or index as its number, an index
    /// of 0 or a word as NaN, a flag as 0 or 1).
    pub fn as_f64(&self) -> f64 {
        match *self {
            Value::Real(x) => x,
            Value::Count(n) => n as f64,
            Value::Index(0) => f64::NAN,
            Value::Index(n) => n as f64,
            Value::Flag(b) => f64::from(u8::from(b)),
            Value::Vehicle(_) | Value::Word(_) => f64::NAN,
        }
    }
}

/// One recorded row of a vehicle at a step, as a column reads it.
#[derive(Debug, Clone, Copy)]
pub struct Row<'a> {
    /// The step, 0-based.
    pub step: u64,
    /// The time at its start, s.
    pub t_s: f64,
    /// The vehicle's name.
    pub vehicle: &'a str,
    /// Its state's recorded components, in its model's order.
    pub state: &'a [f64],
    /// What it computed in the step.
    pub telemetry: &'a Telemetry,
}

/// How a column's value is read from a row.
#[derive(Clone, Copy)]
pub(crate) enum Source {
    Time,
    Vehicle,
    Step,
    State(usize),
    Real(fn(&Telemetry) -> f64),
    Index(fn(&Telemetry) -> u64),
    Count(fn(&Telemetry) -> u64),
    Word(fn(&Telemetry) -> &'static str),
}

/// A column of the record.
#[derive(Clone, Copy)]
pub struct Column {
    /// Its name (with its unit where it has one: `x_m`, `bearing_rad`).
    pub name: &'static str,
    /// Its unit (empty for none).
    pub unit: &'static str,
    /// Its values' type.
    pub kind: Kind,
    /// What provides it.
    pub provider: Provider,
    /// What it is.
    pub doc: &'static str,
    pub(crate) source: Source,
}

impl std::fmt::Debug for Column {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Column")
            .field("name", &self.name)
            .field("unit", &self.unit)
            .field("kind", &self.kind)
            .field("provider", &self.provider)
            .finish()
    }
}

impl PartialEq for Column {
    fn eq(&self, o: &Column) -> bool {
        (self.name, self.unit, self.kind, self.provider) == (o.name, o.unit, o.kind, o.provider)
    }
}

impl Column {
    /// The value of this column in `row`.
    #[inline]
    pub fn value<'a>(&self, row: &Row<'a>) -> Value<'a> {
        match self.source {
            Source::Time => Value::Real(row.t_s),
            Source::Vehicle => Value::Vehicle(row.vehicle),
            Source::Step => Value::Count(row.step),
            Source::State(i) => Value::Real(row.state[i]),
            Source::Real(get) => Value::Real(get(row.telemetry)),
            Source::Index(get) => Value::Index(get(row.telemetry)),
            Source::Count(get) => Value::Count(get(row.telemetry)),
            Source::Word(get) => Value::Word(get(row.telemetry)),
        }
    }

    /// Whether it is a component of the vehicle's state.
    pub fn is_state(&self) -> bool {
        matches!(self.source, Source::State(_))
    }

    /// Whether it is read from what the vehicle computed in the step (its
    /// telemetry), not from the run or the state.
    pub fn is_telemetry(&self) -> bool {
        matches!(
            self.source,
            Source::Real(_) | Source::Index(_) | Source::Count(_) | Source::Word(_)
        )
    }

    /// Whether its values can be missing (NaN, an index of 0): an empty CSV
    /// cell, a null.
    pub fn nullable(&self) -> bool {
        matches!(self.kind, Kind::Real | Kind::Index)
    }
}
