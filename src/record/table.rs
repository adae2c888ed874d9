//! A run's record in memory: the sink the Python binding's `Run.trace`, the
//! plots and the tests read. It can be bounded: past its row limit it keeps
//! every second recorded step it held (and thereafter every second of those),
//! so a run of any length keeps a trace of bounded size, evenly thinned.

use super::chunk::{Chunk, DetectionRow};
use super::column::{Column, Row, Value};
use super::recorder::{CHUNK_ROWS, Sink, SinkError};
use super::schema::Schema;

/// A run's recorded rows and detections, in memory.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    schema: Schema,
    names: Vec<String>,
    every: u64,
    chunks: Vec<Chunk>,
    detections: Vec<DetectionRow>,
    max_rows: usize,
    /// Of the recorded steps, every `stride`-th is kept.
    stride: u64,
    rows: usize,
}

impl Table {
    /// A table of the trace of `schema` (vehicles `names`, in arena order)
    /// recorded every `every` steps, keeping at most `max_rows` rows
    /// (`usize::MAX`: all).
    pub fn new(schema: Schema, names: Vec<String>, every: u64, max_rows: usize) -> Table {
        Table {
            schema,
            names,
            every: every.max(1),
            chunks: Vec::new(),
            detections: Vec::new(),
            max_rows: max_rows.max(1),
            stride: 1,
            rows: 0,
        }
    }

    /// An empty table (a run recorded nothing).
    pub fn empty(schema: Schema, names: Vec<String>) -> Table {
        Table::new(schema, names, 1, usize::MAX)
    }

    /// The columns.
    pub fn schema(&self) -> &Schema {
        &self.schema
    }

    /// The vehicles' names, in arena order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Every how many steps the rows kept were recorded: the recording
    /// interval times the thinning stride.
    pub fn every(&self) -> u64 {
        self.every.saturating_mul(self.stride)
    }

    /// Whether rows were thinned out to keep the table within its limit.
    pub fn thinned(&self) -> bool {
        self.stride > 1
    }

    /// Bytes of one row in memory, for a state of `dim` components.
    pub const fn row_bytes(dim: usize) -> usize {
        std::mem::size_of::<super::chunk::Meta>()
            + std::mem::size_of::<crate::sim::Telemetry>()
            + dim * std::mem::size_of::<f64>()
    }

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.rows
    }

    /// Whether it has no rows.
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    /// The rows in order, a chunk at a time.
    pub(crate) fn chunks(&self) -> &[Chunk] {
        &self.chunks
    }

    /// The rows in order, with each one's vehicle index.
    pub fn rows(&self) -> impl Iterator<Item = (usize, Row<'_>)> + '_ {
        self.chunks
            .iter()
            .flat_map(move |c| (0..c.len()).map(move |i| (c.vehicle(i), c.row(i, &self.names))))
    }

    /// The values of `column`, row by row.
    pub fn values<'a>(&'a self, column: &'a Column) -> impl Iterator<Item = Value<'a>> + 'a {
        self.rows().map(move |(_, r)| column.value(&r))
    }

    /// The values of the column named `name` as reals (see
    /// [`Value::as_f64`]), row by row; None when the run has no such column.
    pub fn reals(&self, name: &str) -> Option<Vec<f64>> {
        let c = *self.schema.column(name)?;
        Some(self.rows().map(|(_, r)| c.value(&r).as_f64()).collect())
    }

    /// The detections, in time order.
    pub fn detections(&self) -> &[DetectionRow] {
        &self.detections
    }

    /// Whether recorded step `step` is one the table keeps.
    fn keeps(&self, step: u64) -> bool {
        (step / self.every).is_multiple_of(self.stride)
    }

    /// Doubles the stride while the rows are over the limit.
    fn thin(&mut self) {
        while self.rows > self.max_rows {
            self.stride = self.stride.saturating_mul(2);
            let (every, stride) = (self.every, self.stride);
            let keep = |step: u64| (step / every).is_multiple_of(stride);
            for c in &mut self.chunks {
                c.retain(|m| keep(m.step));
            }
            self.chunks.retain(|c| !c.is_empty());
            self.detections.retain(|d| keep(d.step));
            self.rows = self.chunks.iter().map(Chunk::len).sum();
        }
    }
}

impl Sink for Table {
    fn trace(&mut self, chunk: &Chunk) -> Result<(), SinkError> {
        let mut kept = chunk.clone();
        if self.stride > 1 {
            let (every, stride) = (self.every, self.stride);
            kept.retain(|m| (m.step / every).is_multiple_of(stride));
        }
        self.rows += kept.len();
        // Small chunks join the last one, so that a table fed step by step
        // does not hold a chunk per step.
        match self.chunks.last_mut() {
            Some(last) if last.len() + kept.len() <= CHUNK_ROWS => {
                last.meta.extend_from_slice(&kept.meta);
                last.telemetry.extend_from_slice(&kept.telemetry);
                last.states.extend_from_slice(&kept.states);
            }
            _ => self.chunks.push(kept),
        }
        self.thin();
        Ok(())
    }

    fn detections(&mut self, rows: &[DetectionRow]) -> Result<(), SinkError> {
        for d in rows {
            if self.keeps(d.step) {
                self.detections.push(*d);
            }
        }
        Ok(())
    }
}
