//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::collections::HashMap;
use std::path::Path;
use std::process::{Command, Output};

use shoal::run::RunOutput;
use shoal::scenario::{self, Override, Scenario};
use shoal::sim::Telemetry;

/// Loads a preset with `--set`-style overrides.
pub fn preset(name: &str, sets: &[&str]) -> Scenario {
    let p = scenario::preset(name).expect("preset exists");
    let overrides: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    scenario::load(p.toml, &format!("preset {name}"), name, &overrides)
        .unwrap()
        .scenario
}

/// Runs a scenario recording every step.
pub fn run(sc: &Scenario) -> RunOutput {
    shoal::run::run(sc, Some(1)).expect("run succeeds")
}

/// A recorded state, by its components' names (0 for a component the
/// model does not have).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StateView {
    pub x_m: f64,
    pub y_m: f64,
    pub psi_rad: f64,
    pub v_mps: f64,
    pub r_radps: f64,
    pub z_m: f64,
    pub theta_rad: f64,
    pub w_mps: f64,
    pub q_radps: f64,
}

impl StateView {
    pub fn is_finite(&self) -> bool {
        [
            self.x_m,
            self.y_m,
            self.psi_rad,
            self.v_mps,
            self.r_radps,
            self.z_m,
            self.theta_rad,
            self.w_mps,
            self.q_radps,
        ]
        .iter()
        .all(|v| v.is_finite())
    }
}

/// One recorded row, owned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceRow {
    pub step: u64,
    pub t_s: f64,
    pub vehicle: u32,
    pub state: StateView,
    pub telemetry: Telemetry,
}

/// Every recorded row, in order.
pub fn rows(out: &RunOutput) -> Vec<TraceRow> {
    let schema = out.trace.schema();
    let names: Vec<&str> = schema
        .columns()
        .iter()
        .filter(|c| c.is_state())
        .map(|c| c.name)
        .collect();
    out.trace
        .rows()
        .map(|(v, r)| {
            let mut s = StateView::default();
            for (name, &x) in names.iter().zip(r.state) {
                let slot = match *name {
                    "x_m" => &mut s.x_m,
                    "y_m" => &mut s.y_m,
                    "psi_rad" => &mut s.psi_rad,
                    "v_mps" => &mut s.v_mps,
                    "r_radps" => &mut s.r_radps,
                    "z_m" => &mut s.z_m,
                    "theta_rad" => &mut s.theta_rad,
                    "w_mps" => &mut s.w_mps,
                    "q_radps" => &mut s.q_radps,
                    other => panic!("a state component the tests do not know: {other}"),
                };
                *slot = x;
            }
            TraceRow {
                step: r.step,
                t_s: r.t_s,
                vehicle: v as u32,
                state: s,
                telemetry: *r.telemetry,
            }
        })
        .collect()
}

/// The rows of one vehicle (by arena index).
pub fn rows_of(out: &RunOutput, vehicle: u32) -> Vec<TraceRow> {
    rows(out)
        .into_iter()
        .filter(|r| r.vehicle == vehicle)
        .collect()
}

/// A CSV file as a header map and rows of strings.
pub struct Csv {
    pub header: HashMap<String, usize>,
    pub rows: Vec<Vec<String>>,
}

impl Csv {
    pub fn parse(text: &str) -> Csv {
        let mut lines = text.lines();
        let header = lines
            .next()
            .expect("header")
            .split(',')
            .enumerate()
            .map(|(i, h)| (h.to_string(), i))
            .collect();
        let rows = lines
            .filter(|l| !l.is_empty())
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect();
        Csv { header, rows }
    }

    pub fn col(&self, name: &str) -> usize {
        *self
            .header
            .get(name)
            .unwrap_or_else(|| panic!("column {name}"))
    }

    pub fn f(&self, row: usize, name: &str) -> f64 {
        self.rows[row][self.col(name)].parse().unwrap()
    }
}

/// Runs the `shoal` binary with `args` in `cwd`, as a user would.
pub fn shoal(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("shoal runs")
}

/// What a run printed on standard error.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// What a run printed on standard output.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Every preset, by name, as `shoal presets` lists them.
pub fn preset_names() -> Vec<String> {
    scenario::PRESETS
        .iter()
        .map(|p| p.name.to_string())
        .collect()
}

/// Presets too long to run whole in a test, and the overrides that shorten them.
pub const SHORTENED: &[(&str, &[&str])] = &[(
    "fleet-1000",
    &["simulation.duration_s=10", "output.record_every=8"],
)];

/// The overrides that shorten `preset` for a test (none for most).
pub fn shortening(preset: &str) -> &'static [&'static str] {
    SHORTENED
        .iter()
        .find(|(p, _)| *p == preset)
        .map_or(&[][..], |(_, s)| *s)
}
