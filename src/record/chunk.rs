//! Recorded rows, a chunk at a time: what the recorder hands its sink.

use crate::sensor::Detection;
use crate::sim::Telemetry;

use super::column::Row;

/// Where and when a recorded row is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Meta {
    pub step: u64,
    pub t_s: f64,
    pub vehicle: u32,
}

/// Recorded rows: each one's step, time and vehicle, its telemetry and its
/// state's recorded components.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Chunk {
    pub(crate) meta: Vec<Meta>,
    pub(crate) telemetry: Vec<Telemetry>,
    pub(crate) states: Vec<f64>,
    pub(crate) dim: usize,
}

impl Chunk {
    /// An empty chunk for rows of `dim` state components, with room for `rows`.
    pub fn with_capacity(dim: usize, rows: usize) -> Chunk {
        Chunk {
            meta: Vec::with_capacity(rows),
            telemetry: Vec::with_capacity(rows),
            states: Vec::with_capacity(rows * dim),
            dim,
        }
    }

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.meta.len()
    }

    /// Whether it has no rows.
    pub fn is_empty(&self) -> bool {
        self.meta.is_empty()
    }

    /// Row `i`, its vehicle named from `names` (in arena order).
    #[inline]
    pub fn row<'a>(&'a self, i: usize, names: &'a [String]) -> Row<'a> {
        let m = &self.meta[i];
        Row {
            step: m.step,
            t_s: m.t_s,
            vehicle: &names[m.vehicle as usize],
            state: &self.states[i * self.dim..(i + 1) * self.dim],
            telemetry: &self.telemetry[i],
        }
    }

    /// Row `i`'s vehicle (arena index).
    pub fn vehicle(&self, i: usize) -> usize {
        self.meta[i].vehicle as usize
    }

    /// Row `i`'s step.
    pub fn step(&self, i: usize) -> u64 {
        self.meta[i].step
    }

    /// Empties it, keeping its room.
    pub(crate) fn clear(&mut self) {
        self.meta.clear();
        self.telemetry.clear();
        self.states.clear();
    }

    /// Keeps the rows `keep` says yes to, in order.
    pub(crate) fn retain(&mut self, keep: impl Fn(&Meta) -> bool) {
        let mut k = 0;
        for i in 0..self.meta.len() {
            if keep(&self.meta[i]) {
                self.meta[k] = self.meta[i];
                self.telemetry[k] = self.telemetry[i];
                self.states
                    .copy_within(i * self.dim..(i + 1) * self.dim, k * self.dim);
                k += 1;
            }
        }
        self.meta.truncate(k);
        self.telemetry.truncate(k);
        self.states.truncate(k * self.dim);
    }
}

/// One detection of one ping (a row of `detections.csv`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectionRow {
    /// Time of the ping, s.
    pub t_s: f64,
    /// The step of the ping.
    pub step: u64,
    /// Arena index of the observer.
    pub vehicle: u32,
    /// The detection.
    pub detection: Detection,
    /// Whether the tracker used it for its target.
    pub associated: bool,
}
