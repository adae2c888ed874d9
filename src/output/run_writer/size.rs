//! How large a run's trace can grow: the rows recorded over the whole time
//! limit at `output.record_every` and the detections of their pings, their
//! size as `trace.csv` and `detections.csv` and in memory (a table that keeps
//! them all, as the Python binding's `shoal.run` does; `shoal run` streams
//! them to its files and keeps at most [`PLOT_ROWS`](super::PLOT_ROWS) for
//! its plots). The one estimate `shoal check` states and a run is refused by
//! ([`limits`](crate::output::limits)).

use crate::output::{detections_csv, trace_csv};
use crate::record::{DetectionRow, Kind, Table};
use crate::scenario::Scenario;

/// Vehicle-steps of the short run that measures a row of `trace.csv` and
/// the detections a step, and its least and most steps.
const SAMPLE_VEHICLE_STEPS: u64 = 8_000;
const SAMPLE_STEPS: (u64, u64) = (16, 256);

/// Characters of a real number at full precision, typically.
const FULL_FLOAT_BYTES: usize = 19;

/// Bytes of a `trace.csv` row, and the state components of a row in
/// memory, when the sample run cannot be made.
const FALLBACK_ROW_BYTES: f64 = 160.0;
const FALLBACK_STATE_DIM: usize = 12;

/// The trace of a run that goes to its time limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceSize {
    /// Steps the time limit allows.
    pub max_steps: u64,
    /// Every how many steps a row is recorded.
    pub record_every: u64,
    /// Steps recorded.
    pub recorded_steps: u64,
    /// Vehicles.
    pub vehicles: u64,
    /// Rows (recorded steps times vehicles).
    pub rows: u64,
    /// The rows and detections in memory (a table that keeps them all, as
    /// the Python binding's `shoal.run` does), bytes.
    pub memory_bytes: f64,
    /// The rows as `trace.csv`, bytes (measured on the first steps of the run).
    pub csv_bytes: f64,
    /// Detections over the recorded steps (at the rate of the first steps).
    pub detections: u64,
    /// The detections as `detections.csv`, bytes.
    pub detections_csv_bytes: f64,
}

impl TraceSize {
    /// The run directory's trace files, bytes: `trace.csv` and `detections.csv`.
    pub fn file_bytes(&self) -> f64 {
        self.csv_bytes + self.detections_csv_bytes
    }
}

/// The largest trace `sc` can record: at most this many rows, if the run goes
/// on to `simulation.duration_s` (a mission that ends earlier records less).
pub fn trace_size(sc: &Scenario) -> TraceSize {
    let max_steps = sc.simulation.max_steps();
    let every = sc.output.record_every.max(1);
    // Steps 0, every, 2 every, ... before the limit.
    let recorded_steps = max_steps.div_ceil(every).max(1);
    let vehicles = sc.vehicles.len() as u64;
    let rows = recorded_steps.saturating_mul(vehicles);
    let s = sample(sc);
    let detections = (s.detections_per_step * max_steps as f64).ceil();
    TraceSize {
        max_steps,
        record_every: every,
        recorded_steps,
        vehicles,
        rows,
        memory_bytes: rows as f64 * s.row_memory_bytes
            + detections * std::mem::size_of::<DetectionRow>() as f64,
        csv_bytes: rows as f64 * s.row_csv_bytes,
        detections: detections as u64,
        detections_csv_bytes: detections * s.detection_csv_bytes,
    }
}

/// What the first steps of a run measure.
struct Sample {
    row_csv_bytes: f64,
    row_memory_bytes: f64,
    detections_per_step: f64,
    detection_csv_bytes: f64,
}

/// Mean bytes of a `trace.csv` row, from a run of the first steps, and of a
/// row kept in memory; the detections of a step and the bytes of one. The
/// first steps print shorter numbers than the rest of a run (a leader on its
/// first leg has a heading of `0`), so every real number but the time counts
/// as at least [`FULL_FLOAT_BYTES`], the typical width of a full-precision
/// value.
fn sample(sc: &Scenario) -> Sample {
    let mut short = sc.clone();
    let n = (sc.vehicles.len() as u64).max(1);
    let steps = (SAMPLE_VEHICLE_STEPS / n)
        .clamp(SAMPLE_STEPS.0, SAMPLE_STEPS.1)
        .min(sc.simulation.max_steps())
        .max(1);
    short.simulation.duration_s = steps as f64 * sc.simulation.dt_s;
    short.output.record_every = 1;
    let every = sc.output.record_every.max(1);
    let fallback = Sample {
        row_csv_bytes: FALLBACK_ROW_BYTES,
        row_memory_bytes: Table::row_bytes(FALLBACK_STATE_DIM) as f64,
        detections_per_step: 0.0,
        detection_csv_bytes: 0.0,
    };
    let Ok(r) = crate::run::run(&short, None) else {
        return fallback;
    };
    let memory = Table::row_bytes(r.trace.schema().state_dim()) as f64;
    if r.trace.is_empty() {
        return Sample {
            row_memory_bytes: memory,
            ..fallback
        };
    }
    // The run records the detections of the pings at its recorded steps.
    let dets = r.trace.detections().len();
    let recorded_dets = r
        .trace
        .detections()
        .iter()
        .filter(|d| d.step.is_multiple_of(every))
        .count();
    let detection_csv_bytes = if dets == 0 {
        0.0
    } else {
        // Reals at full width here too.
        (detections_csv(&r.trace)
            .lines()
            .skip(1)
            .map(|l| l.len() + 1)
            .sum::<usize>() as f64
            / dets as f64)
            .max((FULL_FLOAT_BYTES * 4 + 12) as f64)
    };
    let csv = trace_csv(&r.trace);
    // The time and the columns that are not reals print as they will later.
    let columns = r.trace.schema().columns();
    let exact = |c: usize| {
        columns
            .get(c)
            .is_none_or(|c| c.kind != Kind::Real || c.name == "t_s")
    };
    let bytes: usize = csv
        .lines()
        .skip(1)
        .map(|line| {
            line.split(',')
                .enumerate()
                .map(|(c, cell)| match cell.len() {
                    0 => 1,
                    len if exact(c) => len + 1,
                    len => len.max(FULL_FLOAT_BYTES) + 1,
                })
                .sum::<usize>()
        })
        .sum();
    Sample {
        row_csv_bytes: bytes as f64 / r.trace.len() as f64,
        row_memory_bytes: memory,
        detections_per_step: recorded_dets as f64 / steps as f64,
        detection_csv_bytes,
    }
}

/// Bytes for people: `1.5 kB`, `48.6 GB` (powers of 1000).
pub fn human_bytes(b: f64) -> String {
    const UNITS: [&str; 6] = ["B", "kB", "MB", "GB", "TB", "PB"];
    let mut x = b;
    let mut u = 0;
    while x >= 1000.0 && u + 1 < UNITS.len() {
        x /= 1000.0;
        u += 1;
    }
    if u == 0 {
        format!("{x:.0} {}", UNITS[u])
    } else {
        format!("{x:.1} {}", UNITS[u])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_thesis_trace_is_sized_for_its_time_limit() {
        let p = crate::scenario::preset("thesis").unwrap();
        let mut sc = crate::scenario::load(p.toml, "preset thesis", "thesis", &[])
            .unwrap()
            .scenario;
        let s = trace_size(&sc);
        assert_eq!(s.max_steps, 28800);
        assert_eq!(s.rows, 2 * 28800);
        // Against the trace of the whole mission: 8690 steps, 2 vehicles.
        let run = crate::run::run(&sc, None).unwrap();
        let csv = trace_csv(&run.trace).len() as f64;
        let per_row = s.csv_bytes / s.rows as f64;
        let real = csv / run.trace.len() as f64;
        assert!((per_row / real - 1.0).abs() < 0.15, "{per_row} vs {real}");
        sc.simulation.duration_s = 1e7;
        sc.output.record_every = 16;
        let s = trace_size(&sc);
        assert_eq!(s.recorded_steps, 160_000_000 / 16);
        assert_eq!(human_bytes(1500.0), "1.5 kB");
        assert_eq!(human_bytes(48_640_000_304.0), "48.6 GB");
    }
}
