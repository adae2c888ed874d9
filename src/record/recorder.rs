//! The recorder: an [`Observer`] that keeps every Nth step's rows, and every
//! detection of those steps' pings, and hands them on to its [`Sink`] a chunk
//! at a time.

use crate::sim::{MeasurementView, Observer, StepView};

use super::chunk::{Chunk, DetectionRow, Meta};

/// Rows a chunk holds before it goes to the sink.
pub const CHUNK_ROWS: usize = 4096;

/// Why a sink could not take a chunk (an IO error at the edge, in its words).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct SinkError(pub String);

/// Where a recorder's rows go: a file writer, a table in memory.
pub trait Sink: Send {
    /// Takes a chunk of trace rows, in step order.
    fn trace(&mut self, chunk: &Chunk) -> Result<(), SinkError>;
    /// Takes detections, in time order.
    fn detections(&mut self, rows: &[DetectionRow]) -> Result<(), SinkError>;
}

impl<S: Sink + ?Sized> Sink for &mut S {
    fn trace(&mut self, chunk: &Chunk) -> Result<(), SinkError> {
        (**self).trace(chunk)
    }
    fn detections(&mut self, rows: &[DetectionRow]) -> Result<(), SinkError> {
        (**self).detections(rows)
    }
}

/// Two sinks, each given every chunk.
pub struct Tee<'a>(pub &'a mut dyn Sink, pub &'a mut dyn Sink);

impl Sink for Tee<'_> {
    fn trace(&mut self, chunk: &Chunk) -> Result<(), SinkError> {
        self.0.trace(chunk)?;
        self.1.trace(chunk)
    }
    fn detections(&mut self, rows: &[DetectionRow]) -> Result<(), SinkError> {
        self.0.detections(rows)?;
        self.1.detections(rows)
    }
}

/// Keeps every `every`-th step (1 = all) and the detections of its pings.
pub struct Recorder<S: Sink> {
    every: u64,
    chunk: Chunk,
    detections: Vec<DetectionRow>,
    state: Vec<f64>,
    sink: S,
    error: Option<SinkError>,
}

impl<S: Sink> Recorder<S> {
    /// A recorder of rows of `dim` state components every `every` steps,
    /// into `sink`.
    pub fn new(every: u64, dim: usize, sink: S) -> Recorder<S> {
        Recorder {
            every: every.max(1),
            chunk: Chunk::with_capacity(dim, CHUNK_ROWS),
            detections: Vec::with_capacity(CHUNK_ROWS),
            state: vec![0.0; dim],
            sink,
            error: None,
        }
    }

    /// Whether a sink has failed (the rows after it are dropped).
    pub fn failed(&self) -> bool {
        self.error.is_some()
    }

    /// Hands the rows held to the sink; returns the sink, or its first
    /// error.
    pub fn finish(mut self) -> Result<S, SinkError> {
        self.flush_trace();
        self.flush_detections();
        match self.error {
            Some(e) => Err(e),
            None => Ok(self.sink),
        }
    }

    /// The sink.
    pub fn sink(&self) -> &S {
        &self.sink
    }

    fn flush_trace(&mut self) {
        if self.error.is_none() && !self.chunk.is_empty() {
            self.error = self.sink.trace(&self.chunk).err();
        }
        self.chunk.clear();
    }

    fn flush_detections(&mut self) {
        if self.error.is_none() && !self.detections.is_empty() {
            self.error = self.sink.detections(&self.detections).err();
        }
        self.detections.clear();
    }
}

impl<S: Sink> Observer for Recorder<S> {
    fn on_step(&mut self, view: &StepView<'_>) {
        if !view.step.is_multiple_of(self.every) || self.error.is_some() {
            return;
        }
        let dim = self.chunk.dim;
        for (i, t) in view.telemetry.iter().enumerate() {
            self.chunk.meta.push(Meta {
                step: view.step,
                t_s: view.t_s,
                vehicle: i as u32,
            });
            self.chunk.telemetry.push(*t);
            view.states.write(i, &mut self.state[..dim]);
            self.chunk.states.extend_from_slice(&self.state[..dim]);
        }
        if self.chunk.len() >= CHUNK_ROWS {
            self.flush_trace();
        }
    }

    fn on_measurement(&mut self, m: &MeasurementView<'_>) {
        // Detections are kept at the trace's own sampling: those of recorded steps.
        if !m.step.is_multiple_of(self.every) || self.error.is_some() {
            return;
        }
        for (k, d) in m.measurements.detections.iter().enumerate() {
            self.detections.push(DetectionRow {
                t_s: m.t_s,
                step: m.step,
                vehicle: m.vehicle as u32,
                detection: *d,
                associated: m.used == Some(k),
            });
        }
        if self.detections.len() >= CHUNK_ROWS {
            self.flush_detections();
        }
    }
}
