//! Reading a finished run directory back: `trace.csv`, `summary.json`,
//! `scenario.toml` and, when present, `detections.csv`. The report and MCAP
//! writers read only what this module loads, so they work on any recorded run.
//!
//! The trace's columns are found in its header by the names the record
//! declares for them ([`record::Schema`](crate::record::Schema), through
//! [`declared`]), in any order; a column may be missing (a trace of an older
//! version, or of a run without the feature) and a column the declaration does
//! not know is skipped, so traces with fewer or more columns load unchanged.

use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crate::angle::deg_to_rad;
use crate::model::{DepthState, Vector};
use crate::record::{Column, Kind, STEP, Schema, T_S, VEHICLE};
use crate::scenario::Scenario;
use crate::sensor::ContactState;
use crate::sonar::SonarParams;

/// What a run directory says about one vehicle besides its trace.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleInfo {
    /// Name.
    pub name: String,
    /// Index of the vehicle it follows, if a follower.
    pub target: Option<usize>,
    /// Commanded range R_com, m, and bearing B_com, rad (followers).
    pub command: Option<(f64, f64)>,
    /// Mission waypoints `[x_m north, y_m east]` (mission vehicles).
    pub waypoints: Vec<[f64; 2]>,
    /// Start position `[x_m, y_m]`.
    pub start: [f64; 2],
    /// The follower's sonar (followers; the default fan when the scenario has none).
    pub sonar: Option<SonarParams>,
}

/// One vehicle's recorded columns, one entry per frame (NaN where the run
/// recorded nothing for it).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Track {
    /// North, m.
    pub x_m: Vec<f64>,
    /// East, m.
    pub y_m: Vec<f64>,
    /// Heading, rad clockwise from north.
    pub psi_rad: Vec<f64>,
    /// Yaw rate, rad/s.
    pub r_radps: Vec<f64>,
    /// Rudder, rad.
    pub rudder_rad: Vec<f64>,
    /// Speed through the water, m/s.
    pub speed_mps: Vec<f64>,
    /// True range to the target, m.
    pub range_m: Vec<f64>,
    /// True bearing to the target relative to own heading, rad.
    pub bearing_rad: Vec<f64>,
    /// Contact state.
    pub contact: Vec<ContactState>,
    /// Measured range, m (column `range_meas_m`, when the trace has it).
    pub range_meas_m: Option<Vec<f64>>,
    /// Measured bearing, rad (column `bearing_meas_rad`).
    pub bearing_meas_rad: Option<Vec<f64>>,
    /// Slot `[x_m, y_m]` (columns `slot_x_m`, `slot_y_m`).
    pub slot_m: Option<Vec<[f64; 2]>>,
    /// Commanded rudder, rad (column `rudder_cmd_rad`, written for runs
    /// with physical actuators).
    pub rudder_cmd_rad: Option<Vec<f64>>,
    /// Commanded speed, m/s (column `speed_cmd_mps`).
    pub speed_cmd_mps: Option<Vec<f64>>,
    /// Modem reports of its target received in the step (column `reports`,
    /// when the trace has it).
    pub reports: Option<Vec<f64>>,
    /// The vertical plane (a run with depth tables), when the trace has its columns.
    pub depth: Option<DepthTrack>,
}

/// One vehicle's vertical-plane columns, one entry per frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DepthTrack {
    /// Depth, m, positive down (column `z_m`).
    pub z_m: Vec<f64>,
    /// Pitch, rad, positive nose up (column `theta_rad`).
    pub theta_rad: Vec<f64>,
    /// Commanded depth, m (column `depth_cmd_m`; NaN without it).
    pub depth_cmd_m: Vec<f64>,
    /// Height over the seabed, m (column `altitude_m`, a run with a seabed).
    pub altitude_m: Option<Vec<f64>>,
}

/// One sonar detection from `detections.csv`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Detection {
    /// Ping time, s.
    pub t_s: f64,
    /// Index of the observing follower.
    pub vehicle: usize,
    /// Range, m.
    pub range_m: f64,
    /// Bearing relative to the observer's heading, rad.
    pub bearing_rad: f64,
    /// Echo intensity, dB (NaN when not given).
    pub intensity_db: f64,
    /// Whether the tracker associated it with the target.
    pub associated: bool,
}

/// A recorded run, loaded.
#[derive(Debug, Clone)]
pub struct RunDir {
    /// The directory.
    pub path: PathBuf,
    /// Scenario name.
    pub name: String,
    /// The resolved scenario.
    pub scenario: Scenario,
    /// `summary.json` as written.
    pub summary: serde_json::Value,
    /// Vehicles, in the summary's (arena) order.
    pub vehicles: Vec<VehicleInfo>,
    /// Step number of each frame.
    pub steps: Vec<u64>,
    /// Time of each frame, s.
    pub t_s: Vec<f64>,
    /// Per vehicle, its recorded columns.
    pub tracks: Vec<Track>,
    /// Detections, in time order (empty without `detections.csv`).
    pub detections: Vec<Detection>,
}

/// Why a run directory could not be read: the file, the line when known, what.
#[derive(Debug, Clone, PartialEq)]
pub struct RunDirError {
    /// The file.
    pub file: PathBuf,
    /// 1-based line, when the problem is in one.
    pub line: Option<u64>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for RunDirError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for RunDirError {}

fn err(file: &Path, line: Option<u64>, message: impl Into<String>) -> RunDirError {
    RunDirError {
        file: file.to_path_buf(),
        line,
        message: message.into(),
    }
}

fn read(file: &Path) -> Result<String, RunDirError> {
    std::fs::read_to_string(file).map_err(|e| err(file, None, format!("cannot read: {e}")))
}

/// A CSV file's header, by column name.
struct Columns {
    index: HashMap<String, usize>,
}

impl Columns {
    fn new(h: &csv::StringRecord) -> Self {
        Columns {
            index: h
                .iter()
                .enumerate()
                .map(|(i, n)| (n.trim().to_string(), i))
                .collect(),
        }
    }
    fn get(&self, name: &str) -> Option<usize> {
        self.index.get(name).copied()
    }
}

fn number(file: &Path, line: u64, col: &str, cell: &str) -> Result<f64, RunDirError> {
    let c = cell.trim();
    if c.is_empty() {
        return Ok(f64::NAN);
    }
    c.parse::<f64>().map_err(|_| {
        err(
            file,
            Some(line),
            format!("column '{col}': not a number: '{c}'"),
        )
    })
}

impl RunDir {
    /// Loads a run directory.
    pub fn load(dir: &Path) -> Result<RunDir, RunDirError> {
        let scen_path = dir.join("scenario.toml");
        let scenario: Scenario = toml::from_str(&read(&scen_path)?)
            .map_err(|e| err(&scen_path, None, e.message().to_string()))?;
        let sum_path = dir.join("summary.json");
        let summary: serde_json::Value = serde_json::from_str(&read(&sum_path)?)
            .map_err(|e| err(&sum_path, Some(e.line() as u64), e.to_string()))?;
        let mut names: Vec<String> = summary
            .get("vehicles")
            .and_then(|v| v.as_array())
            .map(|a| {
                a.iter()
                    .filter_map(|n| n.as_str().map(str::to_string))
                    .collect()
            })
            .unwrap_or_default();
        for n in scenario.vehicles.keys() {
            if !names.contains(n) {
                names.push(n.clone());
            }
        }
        let name = summary
            .get("scenario")
            .and_then(|v| v.as_str())
            .unwrap_or(scenario.name())
            .to_string();
        let trace_path = dir.join("trace.csv");
        let (steps, t_s, tracks, names) = read_trace(&trace_path, names)?;
        let vehicles = vehicle_info(&scenario, &names);
        let det_path = dir.join("detections.csv");
        let detections = if det_path.exists() {
            read_detections(&det_path, &names)?
        } else {
            Vec::new()
        };
        Ok(RunDir {
            path: dir.to_path_buf(),
            name,
            scenario,
            summary,
            vehicles,
            steps,
            t_s,
            tracks,
            detections,
        })
    }

    /// Number of recorded frames.
    pub fn frames(&self) -> usize {
        self.t_s.len()
    }

    /// Recording interval, s (time between the first two frames; the
    /// scenario's step when there is one frame).
    pub fn frame_dt_s(&self) -> f64 {
        if self.t_s.len() > 1 {
            self.t_s[1] - self.t_s[0]
        } else {
            self.scenario.simulation.dt_s
        }
    }

    /// The follower's slot at a frame, `[x_m, y_m]`: the `slot_x_m,slot_y_m`
    /// columns when the trace has them, otherwise the point from which the
    /// target would be seen at the commanded range and bearing with the
    /// follower's current heading:
    /// `slot = p_target - R_com (cos(psi_f + B_com), sin(psi_f + B_com))`.
    /// This is the point the range/bearing law (thesis Eqs. 45, 49) steers to.
    pub fn slot(&self, v: usize, frame: usize) -> Option<[f64; 2]> {
        let tr = &self.tracks[v];
        if let Some(s) = &tr.slot_m {
            let p = s[frame];
            return (p[0].is_finite() && p[1].is_finite()).then_some(p);
        }
        let info = &self.vehicles[v];
        let (target, (r_com, b_com)) = (info.target?, info.command?);
        let t = &self.tracks[target];
        let a = tr.psi_rad[frame] + b_com;
        let p = [
            t.x_m[frame] - r_com * a.cos(),
            t.y_m[frame] - r_com * a.sin(),
        ];
        (p[0].is_finite() && p[1].is_finite()).then_some(p)
    }

    /// Whether the run has a vertical plane (its trace has depth and pitch).
    pub fn has_depth(&self) -> bool {
        self.tracks.iter().any(|t| t.depth.is_some())
    }

    /// Whether the run has a seabed (its trace has the altitude).
    pub fn has_altitude(&self) -> bool {
        self.tracks
            .iter()
            .any(|t| t.depth.as_ref().is_some_and(|d| d.altitude_m.is_some()))
    }

    /// Distance from the follower to its slot, m (NaN when it has none).
    pub fn slot_error_m(&self, v: usize, frame: usize) -> f64 {
        let tr = &self.tracks[v];
        match self.slot(v, frame) {
            Some(s) => (tr.x_m[frame] - s[0]).hypot(tr.y_m[frame] - s[1]),
            None => f64::NAN,
        }
    }
}

type Trace = (Vec<u64>, Vec<f64>, Vec<Track>, Vec<String>);

/// Every column a trace can have: the record's declaration
/// ([`Schema::every`]) with the depth model's state, whose components
/// include the horizontal model's.
pub fn trace_schema() -> &'static Schema {
    static EVERY: OnceLock<Schema> = OnceLock::new();
    EVERY.get_or_init(|| Schema::every(&DepthState::declared()))
}

/// The declared trace column `name` (of [`trace_schema`]). The reader, and
/// the writers that mirror a trace column, name a column only through this,
/// so a name they use is a declared one.
///
/// # Panics
/// If no column of that name is declared (a caller's bug, met by its tests).
pub fn declared(name: &str) -> &'static Column {
    trace_schema()
        .column(name)
        .unwrap_or_else(|| panic!("no trace column '{name}' is declared"))
}

/// Where `trace.csv`'s columns are, by their declared names. `t_s`,
/// `vehicle`, `x_m`, `y_m` and `psi_rad` are needed; every other column may
/// be missing, and a column the declaration does not know is skipped.
struct TraceColumns {
    t: usize,
    vehicle: usize,
    step: Option<usize>,
    contact: Option<usize>,
    /// The declared numeric columns the header has (`t_s` and `step`
    /// aside): name and position.
    numbers: Vec<(&'static str, usize)>,
}

impl TraceColumns {
    fn new(path: &Path, head: &csv::StringRecord) -> Result<TraceColumns, RunDirError> {
        let cols = Columns::new(head);
        let need = |c: &Column| {
            cols.get(c.name).ok_or_else(|| {
                err(
                    path,
                    Some(1),
                    format!("no column '{}' in the header", c.name),
                )
            })
        };
        let (t, vehicle) = (need(&T_S)?, need(&VEHICLE)?);
        for c in ["x_m", "y_m", "psi_rad"] {
            need(declared(c))?;
        }
        let numbers = head
            .iter()
            .enumerate()
            .filter_map(|(i, name)| {
                let c = trace_schema().column(name.trim())?;
                let numeric = matches!(c.kind, Kind::Real | Kind::Count | Kind::Index);
                (numeric && c.name != T_S.name && c.name != STEP.name).then_some((c.name, i))
            })
            .collect();
        Ok(TraceColumns {
            t,
            vehicle,
            step: cols.get(STEP.name),
            contact: cols.get(declared("contact").name),
            numbers,
        })
    }
}

/// The rows read so far: each row's frame, vehicle and contact, and the
/// values of each numeric column (in [`TraceColumns::numbers`]' order), a
/// value a row.
#[derive(Default)]
struct Rows {
    at: Vec<(usize, usize)>,
    contact: Vec<ContactState>,
    numbers: Vec<Vec<f64>>,
}

/// The frames seen so far: step numbers and times, by step (or time).
#[derive(Default)]
struct Frames {
    steps: Vec<u64>,
    t_s: Vec<f64>,
    index: HashMap<u64, usize>,
}

fn read_trace(path: &Path, mut names: Vec<String>) -> Result<Trace, RunDirError> {
    let mut rd = csv::ReaderBuilder::new()
        .flexible(false)
        .from_path(path)
        .map_err(|e| err(path, None, format!("cannot read: {e}")))?;
    let head = rd
        .headers()
        .map_err(|e| err(path, Some(1), e.to_string()))?
        .clone();
    let cols = TraceColumns::new(path, &head)?;
    let mut frames = Frames::default();
    // Rows are placed once the frame count is known.
    let mut rows = Rows {
        numbers: vec![Vec::new(); cols.numbers.len()],
        ..Rows::default()
    };
    let mut rec = csv::StringRecord::new();
    loop {
        match rd.read_record(&mut rec) {
            Ok(false) => break,
            Ok(true) => read_row(path, &rec, &cols, &mut frames, &mut names, &mut rows)?,
            Err(e) => {
                let line = e.position().map(|p| p.line());
                return Err(err(path, line, e.to_string()));
            }
        }
    }
    if frames.t_s.is_empty() {
        return Err(err(path, None, "the trace has no rows"));
    }
    let tracks = place_rows(frames.t_s.len(), names.len(), &cols, rows);
    Ok((frames.steps, frames.t_s, tracks, names))
}

/// Reads one row into `rows`: its frame (a new one for a step not seen
/// before), its vehicle (a new name is added), its values and contact state.
fn read_row(
    path: &Path,
    rec: &csv::StringRecord,
    cols: &TraceColumns,
    frames: &mut Frames,
    names: &mut Vec<String>,
    rows: &mut Rows,
) -> Result<(), RunDirError> {
    let line = rec.position().map(|p| p.line()).unwrap_or(0);
    let cell = |i: usize| rec.get(i).unwrap_or("");
    let t = number(path, line, T_S.name, cell(cols.t))?;
    if !t.is_finite() {
        return Err(err(path, Some(line), "column 't_s': empty"));
    }
    let key = match cols.step {
        Some(c) => cell(c).trim().parse::<u64>().map_err(|_| {
            err(
                path,
                Some(line),
                format!("column 'step': not a step number: '{}'", cell(c)),
            )
        })?,
        None => t.to_bits(),
    };
    let frame = *frames.index.entry(key).or_insert_with(|| {
        let step = if cols.step.is_some() {
            key
        } else {
            frames.steps.len() as u64
        };
        frames.steps.push(step);
        frames.t_s.push(t);
        frames.t_s.len() - 1
    });
    let name = cell(cols.vehicle).trim();
    let v = match names.iter().position(|n| n == name) {
        Some(v) => v,
        None => {
            names.push(name.to_string());
            names.len() - 1
        }
    };
    for (&(c, i), values) in cols.numbers.iter().zip(&mut rows.numbers) {
        values.push(number(path, line, c, cell(i))?);
    }
    let contact = match cols.contact {
        Some(c) => ContactState::parse(cell(c)).ok_or_else(|| {
            err(
                path,
                Some(line),
                format!("column 'contact': unknown state '{}'", cell(c)),
            )
        })?,
        None => ContactState::None,
    };
    rows.at.push((frame, v));
    rows.contact.push(contact);
    Ok(())
}

/// The numeric columns spread into frames: per column (by declared name),
/// per vehicle, a value a frame (NaN where a vehicle has no row).
struct Spread {
    frames: usize,
    columns: HashMap<&'static str, Vec<Vec<f64>>>,
}

impl Spread {
    /// Whether the trace has the column `name`.
    fn has(&self, name: &str) -> bool {
        self.columns.contains_key(declared(name).name)
    }

    /// Vehicle `v`'s values of the column `name`, if the trace has it.
    fn take(&mut self, name: &str, v: usize) -> Option<Vec<f64>> {
        let c = self.columns.get_mut(declared(name).name)?;
        Some(std::mem::take(&mut c[v]))
    }

    /// Vehicle `v`'s values of the column `name`, NaN if the trace has none.
    fn or_nan(&mut self, name: &str, v: usize) -> Vec<f64> {
        let n = self.frames;
        self.take(name, v).unwrap_or_else(|| vec![f64::NAN; n])
    }
}

/// Places the rows read into per-vehicle tracks of `n` frames (NaN where a
/// vehicle has no row), each track's field from its declared column.
fn place_rows(n: usize, vehicles: usize, cols: &TraceColumns, rows: Rows) -> Vec<Track> {
    let mut contacts = vec![vec![ContactState::None; n]; vehicles];
    for (&(f, v), c) in rows.at.iter().zip(rows.contact) {
        contacts[v][f] = c;
    }
    let mut s = Spread {
        frames: n,
        columns: HashMap::new(),
    };
    for (&(name, _), values) in cols.numbers.iter().zip(rows.numbers) {
        let mut grid = vec![vec![f64::NAN; n]; vehicles];
        for (&(f, v), x) in rows.at.iter().zip(values) {
            grid[v][f] = x;
        }
        s.columns.insert(name, grid);
    }
    let has_meas = s.has("range_meas_m") && s.has("bearing_meas_rad");
    let has_slot = s.has("slot_x_m") && s.has("slot_y_m");
    let has_depth = s.has("z_m") && s.has("theta_rad");
    contacts
        .into_iter()
        .enumerate()
        .map(|(v, contact)| Track {
            x_m: s.or_nan("x_m", v),
            y_m: s.or_nan("y_m", v),
            psi_rad: s.or_nan("psi_rad", v),
            r_radps: s.or_nan("r_radps", v),
            rudder_rad: s.or_nan("rudder_rad", v),
            speed_mps: s.or_nan("speed_mps", v),
            range_m: s.or_nan("range_m", v),
            bearing_rad: s.or_nan("bearing_rad", v),
            contact,
            range_meas_m: has_meas.then(|| s.or_nan("range_meas_m", v)),
            bearing_meas_rad: has_meas.then(|| s.or_nan("bearing_meas_rad", v)),
            slot_m: has_slot.then(|| {
                let (x, y) = (s.or_nan("slot_x_m", v), s.or_nan("slot_y_m", v));
                x.into_iter().zip(y).map(|(x, y)| [x, y]).collect()
            }),
            rudder_cmd_rad: s.take("rudder_cmd_rad", v),
            speed_cmd_mps: s.take("speed_cmd_mps", v),
            reports: s.take("reports", v),
            depth: has_depth.then(|| DepthTrack {
                z_m: s.or_nan("z_m", v),
                theta_rad: s.or_nan("theta_rad", v),
                depth_cmd_m: s.or_nan("depth_cmd_m", v),
                altitude_m: s.take("altitude_m", v),
            }),
        })
        .collect()
}

fn vehicle_info(sc: &Scenario, names: &[String]) -> Vec<VehicleInfo> {
    names
        .iter()
        .map(|n| match sc.vehicles.get(n) {
            Some(spec) => VehicleInfo {
                name: n.clone(),
                target: spec
                    .follow
                    .as_ref()
                    .and_then(|f| names.iter().position(|m| *m == f.target)),
                command: spec
                    .follow
                    .as_ref()
                    .map(|f| (f.range_m, deg_to_rad(f.bearing_deg))),
                waypoints: spec
                    .mission
                    .as_ref()
                    .map(|m| m.waypoints.clone())
                    .unwrap_or_default(),
                start: [spec.start.x_m, spec.start.y_m],
                sonar: spec.follow.as_ref().map(|_| spec.sonar.unwrap_or_default()),
            },
            None => VehicleInfo {
                name: n.clone(),
                target: None,
                command: None,
                waypoints: Vec::new(),
                start: [f64::NAN; 2],
                sonar: None,
            },
        })
        .collect()
}

fn read_detections(path: &Path, names: &[String]) -> Result<Vec<Detection>, RunDirError> {
    let mut rd =
        csv::Reader::from_path(path).map_err(|e| err(path, None, format!("cannot read: {e}")))?;
    let head = rd
        .headers()
        .map_err(|e| err(path, Some(1), e.to_string()))?
        .clone();
    let cols = Columns::new(&head);
    let need = |c: &str| {
        cols.get(c)
            .ok_or_else(|| err(path, Some(1), format!("no column '{c}' in the header")))
    };
    let (c_t, c_v, c_r, c_b) = (
        need("t_s")?,
        need("vehicle")?,
        need("range_m")?,
        need("bearing_rad")?,
    );
    let (c_i, c_a) = (cols.get("intensity_db"), cols.get("associated"));
    let mut out = Vec::new();
    for rec in rd.records() {
        let rec = rec.map_err(|e| err(path, e.position().map(|p| p.line()), e.to_string()))?;
        let line = rec.position().map(|p| p.line()).unwrap_or(0);
        let cell = |i: usize| rec.get(i).unwrap_or("");
        let name = cell(c_v).trim();
        let vehicle = names.iter().position(|n| n == name).ok_or_else(|| {
            err(
                path,
                Some(line),
                format!("column 'vehicle': no vehicle named '{name}' in the trace"),
            )
        })?;
        out.push(Detection {
            t_s: number(path, line, "t_s", cell(c_t))?,
            vehicle,
            range_m: number(path, line, "range_m", cell(c_r))?,
            bearing_rad: number(path, line, "bearing_rad", cell(c_b))?,
            intensity_db: c_i
                .map(|c| number(path, line, "intensity_db", cell(c)))
                .transpose()?
                .unwrap_or(f64::NAN),
            associated: c_a
                .map(|c| matches!(cell(c).trim(), "1" | "true"))
                .unwrap_or(false),
        });
    }
    out.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    Ok(out)
}

#[cfg(test)]
pub(crate) mod tests;
