//! Writers at the edge: the run directory ([`run_writer`], the mirror of the
//! reader [`run_dir`]): trace CSV, summary JSON, plots, the HTML report and the
//! MCAP recording; sweep tables (CSV, Parquet) and sweep plots. Every file is
//! written atomically (a temporary file in the same directory, then a rename).
//! The report and MCAP writers ([`viewers`]) read a finished run directory
//! through [`run_dir`], never the simulation.

mod atomic;
mod csv;
pub mod html;
pub mod limits;
pub mod mcap;
pub mod parquet;
pub mod plots;
pub mod run_dir;
pub mod run_writer;
pub mod sweep;
pub mod sweep_plots;
pub mod viewers;

pub use atomic::{OutputDir, write_atomic};
pub use csv::{CsvSink, detections_csv, trace_csv};
