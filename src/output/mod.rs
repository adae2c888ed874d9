//! Writers at the edge: trace CSV, summary JSON, plots, sweep tables (CSV,
//! Parquet) and sweep plots; every file written
//! atomically (a temporary file in the same directory, then a rename).

mod atomic;
mod csv;
pub mod parquet;
pub mod plots;
pub mod sonar_plots;
pub mod sweep;
pub mod sweep_plots;

pub use atomic::{OutputDir, write_atomic};
pub use csv::{DETECTION_COLUMNS, TRACE_COLUMNS, write_detections_csv, write_trace_csv};
