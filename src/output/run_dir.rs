//! Reading a finished run directory back: `trace.csv`, `summary.json`,
//! `scenario.toml` and, when present, `detections.csv`. The report and MCAP
//! writers read only what this module loads, so they work on any recorded run.
//!
//! Columns are found by header name; optional columns may be missing and unknown
//! columns are ignored, so traces with more columns (measured range and bearing,
//! slots) load unchanged.

use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};

use crate::angle::deg_to_rad;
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

/// The optional numeric columns of `trace.csv`, in the order of a row's
/// values after `x_m, y_m, psi_rad`.
const OPTIONAL: [&str; 16] = [
    "r_radps",
    "rudder_rad",
    "speed_mps",
    "range_m",
    "bearing_rad",
    "range_meas_m",
    "bearing_meas_rad",
    "slot_x_m",
    "slot_y_m",
    "rudder_cmd_rad",
    "speed_cmd_mps",
    "reports",
    "z_m",
    "theta_rad",
    "depth_cmd_m",
    "altitude_m",
];

/// Where `trace.csv`'s columns are.
struct TraceColumns {
    t: usize,
    vehicle: usize,
    x: usize,
    y: usize,
    psi: usize,
    optional: [Option<usize>; 16],
    contact: Option<usize>,
    step: Option<usize>,
}

impl TraceColumns {
    fn new(path: &Path, head: &csv::StringRecord) -> Result<TraceColumns, RunDirError> {
        let cols = Columns::new(head);
        let need = |c: &str| {
            cols.get(c)
                .ok_or_else(|| err(path, Some(1), format!("no column '{c}' in the header")))
        };
        Ok(TraceColumns {
            t: need("t_s")?,
            vehicle: need("vehicle")?,
            x: need("x_m")?,
            y: need("y_m")?,
            psi: need("psi_rad")?,
            optional: OPTIONAL.map(|c| cols.get(c)),
            contact: cols.get("contact"),
            step: cols.get("step"),
        })
    }

    /// Measured range and bearing both present.
    fn has_meas(&self) -> bool {
        self.optional[5].is_some() && self.optional[6].is_some()
    }

    /// Slot coordinates both present.
    fn has_slot(&self) -> bool {
        self.optional[7].is_some() && self.optional[8].is_some()
    }

    /// Commanded rudder and speed present.
    fn has_commands(&self) -> (bool, bool) {
        (self.optional[9].is_some(), self.optional[10].is_some())
    }

    /// Depth and pitch present (a run with a vertical plane).
    fn has_depth(&self) -> bool {
        self.optional[12].is_some() && self.optional[13].is_some()
    }
}

/// One parsed row: its frame, vehicle, values and contact.
type ParsedRow = (usize, usize, [f64; 19], ContactState);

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
    let mut rows: Vec<ParsedRow> = Vec::new();
    let mut rec = csv::StringRecord::new();
    loop {
        match rd.read_record(&mut rec) {
            Ok(false) => break,
            Ok(true) => rows.push(parse_row(path, &rec, &cols, &mut frames, &mut names)?),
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

/// Parses one row: its frame (a new one for a step not seen before), its
/// vehicle (a new name is added), its values and contact state.
fn parse_row(
    path: &Path,
    rec: &csv::StringRecord,
    cols: &TraceColumns,
    frames: &mut Frames,
    names: &mut Vec<String>,
) -> Result<ParsedRow, RunDirError> {
    let line = rec.position().map(|p| p.line()).unwrap_or(0);
    let cell = |i: usize| rec.get(i).unwrap_or("");
    let t = number(path, line, "t_s", cell(cols.t))?;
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
    let mut vals = [f64::NAN; 19];
    vals[0] = number(path, line, "x_m", cell(cols.x))?;
    vals[1] = number(path, line, "y_m", cell(cols.y))?;
    vals[2] = number(path, line, "psi_rad", cell(cols.psi))?;
    for (k, (c, i)) in OPTIONAL.iter().zip(cols.optional).enumerate() {
        if let Some(i) = i {
            vals[3 + k] = number(path, line, c, cell(i))?;
        }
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
    Ok((frame, v, vals, contact))
}

/// Places the parsed rows into per-vehicle tracks of `n` frames (NaN where a
/// vehicle has no row).
fn place_rows(n: usize, vehicles: usize, cols: &TraceColumns, rows: Vec<ParsedRow>) -> Vec<Track> {
    let nan = || vec![f64::NAN; n];
    let (has_meas, has_slot) = (cols.has_meas(), cols.has_slot());
    let (has_rudder_cmd, has_speed_cmd) = cols.has_commands();
    let has_reports = cols.optional[11].is_some();
    let has_depth = cols.has_depth();
    let has_altitude = has_depth && cols.optional[15].is_some();
    let mut tracks: Vec<Track> = (0..vehicles)
        .map(|_| Track {
            x_m: nan(),
            y_m: nan(),
            psi_rad: nan(),
            r_radps: nan(),
            rudder_rad: nan(),
            speed_mps: nan(),
            range_m: nan(),
            bearing_rad: nan(),
            contact: vec![ContactState::None; n],
            range_meas_m: has_meas.then(nan),
            bearing_meas_rad: has_meas.then(nan),
            slot_m: has_slot.then(|| vec![[f64::NAN; 2]; n]),
            rudder_cmd_rad: has_rudder_cmd.then(nan),
            speed_cmd_mps: has_speed_cmd.then(nan),
            reports: has_reports.then(nan),
            depth: has_depth.then(|| DepthTrack {
                z_m: nan(),
                theta_rad: nan(),
                depth_cmd_m: nan(),
                altitude_m: has_altitude.then(nan),
            }),
        })
        .collect();
    for (f, v, x, c) in rows {
        let tr = &mut tracks[v];
        tr.x_m[f] = x[0];
        tr.y_m[f] = x[1];
        tr.psi_rad[f] = x[2];
        tr.r_radps[f] = x[3];
        tr.rudder_rad[f] = x[4];
        tr.speed_mps[f] = x[5];
        tr.range_m[f] = x[6];
        tr.bearing_rad[f] = x[7];
        tr.contact[f] = c;
        if let (Some(r), Some(b)) = (&mut tr.range_meas_m, &mut tr.bearing_meas_rad) {
            r[f] = x[8];
            b[f] = x[9];
        }
        if let Some(s) = &mut tr.slot_m {
            s[f] = [x[10], x[11]];
        }
        if let Some(r) = &mut tr.rudder_cmd_rad {
            r[f] = x[12];
        }
        if let Some(u) = &mut tr.speed_cmd_mps {
            u[f] = x[13];
        }
        if let Some(r) = &mut tr.reports {
            r[f] = x[14];
        }
        if let Some(d) = &mut tr.depth {
            d.z_m[f] = x[15];
            d.theta_rad[f] = x[16];
            d.depth_cmd_m[f] = x[17];
            if let Some(a) = &mut d.altitude_m {
                a[f] = x[18];
            }
        }
    }
    tracks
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
