//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::collections::HashMap;

use shoal::run::{RunOutput, TraceRow};
use shoal::scenario::{self, Override, Scenario};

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

/// The rows of one vehicle (by arena index).
pub fn rows_of(out: &RunOutput, vehicle: u32) -> Vec<TraceRow> {
    out.trace
        .rows
        .iter()
        .filter(|r| r.vehicle == vehicle)
        .copied()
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
