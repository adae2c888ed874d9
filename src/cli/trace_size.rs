//! The trace size line of `shoal check`.

use shoal::output::run_writer::{human_bytes, trace_size};
use shoal::scenario::Scenario;

/// Above this much memory the line suggests recording fewer steps.
const LARGE_BYTES: f64 = 1e9;

/// Prints how large the trace of a run to the time limit would be.
pub fn print_trace_size(sc: &Scenario) {
    let s = trace_size(sc);
    let every = match s.record_every {
        1 => "every step".to_string(),
        n => format!("one in {n}"),
    };
    let hint = if s.memory_bytes > LARGE_BYTES {
        "; record fewer steps with output.record_every or `shoal run --every N`"
    } else {
        ""
    };
    let detections = if s.detections > 0 {
        format!(
            ", {} as detections.csv ({} detections)",
            human_bytes(s.detections_csv_bytes),
            s.detections
        )
    } else {
        String::new()
    };
    say!(
        "  trace: at most {} rows ({} of {} steps recorded, {every}, x {} vehicles): about {} as trace.csv{detections}; {} in memory for Python's shoal.run{hint}",
        s.rows,
        s.recorded_steps,
        s.max_steps,
        s.vehicles,
        human_bytes(s.csv_bytes),
        human_bytes(s.memory_bytes)
    );
}
