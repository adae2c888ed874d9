//! Writers at the edge: trace CSV, summary JSON, plots, sweep tables (CSV,
//! Parquet) and sweep plots, the HTML report and the MCAP recording; every file
//! written atomically (a temporary file in the same directory, then a rename).
//! The report and MCAP writers read a finished run directory through
//! [`run_dir`], never the simulation.

mod atomic;
mod csv;
pub mod html;
pub mod mcap;
pub mod parquet;
pub mod plots;
pub mod run_dir;
pub mod sonar_plots;
pub mod sweep;
pub mod sweep_plots;

pub use atomic::{OutputDir, write_atomic};
pub use csv::{DETECTION_COLUMNS, TRACE_COLUMNS, write_detections_csv, write_trace_csv};
