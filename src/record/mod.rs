//! A run's record: the trace's columns declared once ([`Schema`]), the
//! [`Recorder`] that keeps every Nth step as the run goes and hands it on a
//! [`Chunk`] at a time to a [`Sink`], and the [`Table`], a sink that keeps
//! the rows in memory. No IO: the files a sink writes are the edge's
//! (`output`), so memory stays bounded whatever the run's length.

mod chunk;
mod column;
mod recorder;
mod schema;
mod table;

pub use chunk::{Chunk, DetectionRow};
pub(crate) use column::Source;
pub use column::{Column, Kind, Provider, Row, Value};
pub use recorder::{CHUNK_ROWS, Recorder, Sink, SinkError, Tee};
pub use schema::{DETECTION_COLUMNS, STEP, Schema, T_S, VEHICLE, detection_values};
pub use table::Table;
