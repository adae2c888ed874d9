//! Every preset's `trace.csv` and `detections.csv`, column by column, value
//! by value: the f64 bits of every number (an empty cell is NaN) and the
//! text of every word, against `tests/data/preset_values.txt`.
//!
//! The reference was written by `shoal run PRESET --no-plots` of commit
//! f7abe9a, whose traces `tests/preset_golden.rs` pinned byte for byte to the
//! implementation before the stage pipeline (commit edfa019); the thesis
//! presets among them agree with GNU Octave's run of the appendix
//! (`tests/appendix.rs`). The values are compared, not the text: the float
//! formatter may change, a value moved by one ulp may not.
//!
//! The test runs the command-line binary, as a user does, over every preset
//! `shoal presets` lists (a new preset without a reference fails here) and
//! the variants of [`VARIANTS`]. `SHOAL_BLESS=1` writes the reference anew
//! from the binary under test: only for a preset that is new or whose change
//! is intended, and the commit says which.

mod common;

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

use sha2::{Digest, Sha256};

/// Runs beyond the presets as they are: other integrators, wraps, models.
const VARIANTS: &[(&str, &[&str])] = &[
    ("thesis", &["simulation.integrator=euler"]),
    (
        "thesis",
        &["simulation.integrator=rk4", "simulation.angle_wrap=ssa"],
    ),
    (
        "thesis-corrected-ideal",
        &[
            "vehicles.follower.model.speed_dependence=scaled",
            "vehicles.leader.model.speed_dependence=scaled",
            "current.north=0.2",
        ],
    ),
    (
        "thesis-sonar",
        &[
            "vehicles.follower.follow.frame=target",
            "vehicles.follower.follow.angle_deg=180",
        ],
    ),
    ("thesis-depth", &["simulation.integrator=rk4"]),
    ("thesis-corrected", &["simulation.integrator=rk4"]),
];

const REFERENCE: &str = "tests/data/preset_values.txt";

/// Every run of the test: each preset (shortened where listed), then the variants.
fn runs() -> Vec<(String, Vec<String>)> {
    let mut runs: Vec<(String, Vec<String>)> = common::preset_names()
        .into_iter()
        .map(|p| {
            let sets = common::shortening(&p).iter().map(|s| s.to_string());
            (p, sets.collect())
        })
        .collect();
    runs.extend(
        VARIANTS
            .iter()
            .map(|(p, s)| (p.to_string(), s.iter().map(|s| s.to_string()).collect())),
    );
    runs
}

/// A run's key in the reference: the preset and its overrides.
fn key(preset: &str, sets: &[String]) -> String {
    if sets.is_empty() {
        preset.to_string()
    } else {
        format!("{preset} {}", sets.join(" "))
    }
}

/// Column name -> (cells, SHA-256 of the values) of a CSV file.
fn column_digests(text: &str) -> BTreeMap<String, (usize, String)> {
    let mut rd = csv::ReaderBuilder::new()
        .flexible(false)
        .from_reader(text.as_bytes());
    let names: Vec<String> = rd.headers().unwrap().iter().map(str::to_string).collect();
    let mut hashers: Vec<Sha256> = names.iter().map(|_| Sha256::new()).collect();
    let mut cells = 0usize;
    for rec in rd.records() {
        let rec = rec.unwrap();
        cells += 1;
        for (h, cell) in hashers.iter_mut().zip(rec.iter()) {
            let c = cell.trim();
            // A number (an empty cell is NaN, as the run reader reads it) by
            // its bits, a word by its text; a tag keeps them apart.
            let value = if c.is_empty() {
                Some(f64::NAN)
            } else {
                c.parse::<f64>().ok()
            };
            match value {
                Some(v) => {
                    let bits = if v.is_nan() {
                        f64::NAN.to_bits()
                    } else {
                        v.to_bits()
                    };
                    h.update([0u8]);
                    h.update(bits.to_le_bytes());
                }
                None => {
                    h.update([1u8]);
                    h.update((c.len() as u64).to_le_bytes());
                    h.update(c.as_bytes());
                }
            }
        }
    }
    names
        .into_iter()
        .zip(hashers)
        .map(|(n, h)| {
            let d: String = h.finalize().iter().map(|b| format!("{b:02x}")).collect();
            (n, (cells, d))
        })
        .collect()
}

/// `trace.csv` and `detections.csv` digests of one run: (file, column) -> (rows, digest).
fn digests(preset: &str, sets: &[String]) -> BTreeMap<(String, String), (usize, String)> {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_shoal"));
    cmd.args(["run", preset, "--no-plots", "--out"]).arg(&out);
    for s in sets {
        cmd.args(["--set", s]);
    }
    let r = cmd.output().expect("shoal run runs");
    assert!(
        r.status.success(),
        "{}: {}",
        key(preset, sets),
        String::from_utf8_lossy(&r.stderr)
    );
    let mut all = BTreeMap::new();
    for file in ["trace.csv", "detections.csv"] {
        let p = out.join(file);
        if !p.exists() {
            continue;
        }
        let text = std::fs::read_to_string(&p).unwrap();
        for (col, d) in column_digests(&text) {
            all.insert((file.to_string(), col), d);
        }
    }
    all
}

type Reference = BTreeMap<String, BTreeMap<(String, String), (usize, String)>>;

fn read_reference(path: &Path) -> Reference {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let mut r = Reference::new();
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
    {
        let f: Vec<&str> = line.split('|').collect();
        assert_eq!(f.len(), 5, "{REFERENCE}: bad line {line}");
        r.entry(f[0].to_string()).or_default().insert(
            (f[1].to_string(), f[2].to_string()),
            (f[3].parse().unwrap(), f[4].to_string()),
        );
    }
    r
}

fn write_reference(path: &Path, r: &Reference) {
    let mut text = String::from(
        "# run|file|column|rows|SHA-256 of the column's values (tests/preset_values.rs)\n",
    );
    for (run, cols) in r {
        for ((file, col), (rows, d)) in cols {
            text.push_str(&format!("{run}|{file}|{col}|{rows}|{d}\n"));
        }
    }
    std::fs::write(path, text).unwrap();
}

#[test]
fn every_preset_keeps_its_values() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(REFERENCE);
    let bless = std::env::var_os("SHOAL_BLESS").is_some();
    let reference = read_reference(&path);
    let mut measured = Reference::new();
    let mut failures = Vec::new();
    for (preset, sets) in runs() {
        let k = key(&preset, &sets);
        let got = digests(&preset, &sets);
        match reference.get(&k) {
            None => failures.push(format!("{k}: no reference (a new preset?)")),
            Some(want) => {
                for (col, w) in want {
                    match got.get(col) {
                        None => failures.push(format!("{k}: {}:{} is gone", col.0, col.1)),
                        Some(g) if g != w => failures.push(format!(
                            "{k}: {}:{} differs ({} rows, reference {} rows)",
                            col.0, col.1, g.0, w.0
                        )),
                        Some(_) => {}
                    }
                }
                for col in got.keys().filter(|c| !want.contains_key(*c)) {
                    failures.push(format!("{k}: {}:{} is new", col.0, col.1));
                }
            }
        }
        measured.insert(k, got);
    }
    if bless {
        write_reference(&path, &measured);
        return;
    }
    assert!(
        failures.is_empty(),
        "{} differences:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
