//! The tidy trace, `trace.csv` (one row per vehicle per recorded step), and
//! `detections.csv`, written from the record's declaration
//! ([`Schema`](crate::record::Schema)): the columns of the run's features,
//! in order. Reals are written in their shortest round-trip form (`zmij`),
//! so each reads back to the same bits; a missing value (NaN, an index of 0)
//! is an empty cell; a flag is `1` or `0`.
//!
//! [`CsvSink`] writes them as the run goes, a chunk at a time, so the run's
//! memory does not grow with its length.

use std::io::Write;

use crate::record::{
    Chunk, DETECTION_COLUMNS, DetectionRow, Schema, Sink, SinkError, Source, Table, Value,
    detection_values,
};

/// Writes a run's record as CSV into `trace` (and its detections into
/// `detections`, when it has an fls sonar) as the chunks come.
pub struct CsvSink<W: Write + Send> {
    schema: Schema,
    names: Vec<String>,
    trace: W,
    detections: Option<W>,
    buf: Vec<u8>,
    bytes: u64,
}

impl<W: Write + Send> CsvSink<W> {
    /// A sink for the trace of `schema` (vehicles `names`, arena order);
    /// writes both headers now.
    pub fn new(
        schema: Schema,
        names: Vec<String>,
        mut trace: W,
        mut detections: Option<W>,
    ) -> std::io::Result<CsvSink<W>> {
        let mut head = Vec::with_capacity(512);
        trace_header(&schema, &mut head);
        trace.write_all(&head)?;
        let mut bytes = head.len() as u64;
        if let Some(d) = &mut detections {
            head.clear();
            detections_header(&mut head);
            d.write_all(&head)?;
            bytes += head.len() as u64;
        }
        Ok(CsvSink {
            schema,
            names,
            trace,
            detections,
            buf: Vec::with_capacity(1 << 20),
            bytes,
        })
    }

    /// The columns it writes.
    pub fn schema(&self) -> &Schema {
        &self.schema
    }

    /// The vehicles' names, in arena order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Bytes written so far.
    pub fn bytes(&self) -> u64 {
        self.bytes
    }

    /// Flushes and returns the writers.
    pub fn finish(mut self) -> std::io::Result<(W, Option<W>)> {
        self.trace.flush()?;
        if let Some(d) = &mut self.detections {
            d.flush()?;
        }
        Ok((self.trace, self.detections))
    }
}

impl<W: Write + Send> Sink for CsvSink<W> {
    fn trace(&mut self, chunk: &Chunk) -> Result<(), SinkError> {
        self.buf.clear();
        trace_rows(&self.schema, &self.names, chunk, &mut self.buf);
        self.bytes += self.buf.len() as u64;
        self.trace
            .write_all(&self.buf)
            .map_err(|e| SinkError(format!("trace.csv: {e}")))
    }

    fn detections(&mut self, rows: &[DetectionRow]) -> Result<(), SinkError> {
        let Some(d) = &mut self.detections else {
            return Ok(());
        };
        self.buf.clear();
        detection_rows(&self.names, rows, &mut self.buf);
        self.bytes += self.buf.len() as u64;
        d.write_all(&self.buf)
            .map_err(|e| SinkError(format!("detections.csv: {e}")))
    }
}

/// `trace.csv` of a table in memory.
pub fn trace_csv(table: &Table) -> String {
    let mut out = Vec::with_capacity(table.len() * 160 + 512);
    trace_header(table.schema(), &mut out);
    for chunk in table.chunks() {
        trace_rows(table.schema(), table.names(), chunk, &mut out);
    }
    String::from_utf8(out).expect("CSV is UTF-8")
}

/// `detections.csv` of a table in memory.
pub fn detections_csv(table: &Table) -> String {
    let mut out = Vec::with_capacity(table.detections().len() * 64 + 64);
    detections_header(&mut out);
    detection_rows(table.names(), table.detections(), &mut out);
    String::from_utf8(out).expect("CSV is UTF-8")
}

fn trace_header(schema: &Schema, out: &mut Vec<u8>) {
    let names: Vec<&str> = schema.columns().iter().map(|c| c.name).collect();
    out.extend_from_slice(names.join(",").as_bytes());
    out.push(b'\n');
}

fn detections_header(out: &mut Vec<u8>) {
    let names: Vec<&str> = DETECTION_COLUMNS.iter().map(|c| c.0).collect();
    out.extend_from_slice(names.join(",").as_bytes());
    out.push(b'\n');
}

// Out of line (called once a chunk), so that profiles name the CSV's share of a run.
#[inline(never)]
fn trace_rows(schema: &Schema, names: &[String], chunk: &Chunk, out: &mut Vec<u8>) {
    let cols = schema.columns();
    let mut reals = zmij::Buffer::new();
    let mut counts = itoa::Buffer::new();
    // The rows of a step share its time, formatted once.
    let mut time: (Option<u64>, Vec<u8>) = (None, Vec::with_capacity(32));
    for i in 0..chunk.len() {
        let row = chunk.row(i, names);
        // Each cell straight from its source, then its comma; the row's last
        // comma becomes its newline.
        for c in cols {
            match c.source {
                Source::Time => {
                    if time.0 != Some(row.step) {
                        time.1.clear();
                        real(row.t_s, &mut reals, &mut time.1);
                        time.0 = Some(row.step);
                    }
                    out.extend_from_slice(&time.1);
                }
                Source::Vehicle => out.extend_from_slice(row.vehicle.as_bytes()),
                Source::Step => out.extend_from_slice(counts.format(row.step).as_bytes()),
                Source::State(k) => real(row.state[k], &mut reals, out),
                Source::Real(get) => real(get(row.telemetry), &mut reals, out),
                Source::Index(get) => match get(row.telemetry) {
                    0 => {}
                    n => out.extend_from_slice(counts.format(n).as_bytes()),
                },
                Source::Count(get) => {
                    out.extend_from_slice(counts.format(get(row.telemetry)).as_bytes())
                }
                Source::Word(get) => out.extend_from_slice(get(row.telemetry).as_bytes()),
            }
            out.push(b',');
        }
        if let Some(end) = out.last_mut() {
            *end = b'\n';
        }
    }
}

/// A real number's cell: empty for NaN.
#[inline(always)]
fn real(x: f64, buf: &mut zmij::Buffer, out: &mut Vec<u8>) {
    if !x.is_nan() {
        out.extend_from_slice(buf.format(x).as_bytes());
    }
}

#[inline(never)]
fn detection_rows(names: &[String], rows: &[DetectionRow], out: &mut Vec<u8>) {
    for r in rows {
        write_row(detection_values(r, names).into_iter(), out);
    }
}

/// One row of cells, comma-separated, ended by a newline.
#[inline]
fn write_row<'a>(cells: impl Iterator<Item = Value<'a>>, out: &mut Vec<u8>) {
    let mut reals = zmij::Buffer::new();
    let mut counts = itoa::Buffer::new();
    for (k, v) in cells.enumerate() {
        if k > 0 {
            out.push(b',');
        }
        match v {
            Value::Real(x) if x.is_nan() => {}
            Value::Real(x) => out.extend_from_slice(reals.format(x).as_bytes()),
            Value::Index(0) => {}
            Value::Count(n) | Value::Index(n) => out.extend_from_slice(counts.format(n).as_bytes()),
            Value::Vehicle(s) => out.extend_from_slice(s.as_bytes()),
            Value::Word(s) => out.extend_from_slice(s.as_bytes()),
            Value::Flag(b) => out.push(if b { b'1' } else { b'0' }),
        }
    }
    out.push(b'\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_real_reads_back_to_its_bits() {
        let xs = [
            0.0,
            -0.0,
            0.0625,
            1.543,
            -1.0 / 3.0,
            1e-300,
            f64::MIN_POSITIVE / 4.0,
            123_456_789.123_456_78,
            1e300,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        let mut out = Vec::new();
        write_row(xs.iter().map(|&x| Value::Real(x)), &mut out);
        let text = String::from_utf8(out).unwrap();
        let back: Vec<f64> = text
            .trim_end()
            .split(',')
            .map(|c| c.parse().unwrap())
            .collect();
        for (x, y) in xs.iter().zip(&back) {
            assert_eq!(x.to_bits(), y.to_bits(), "{x} came back as {y} ({text})");
        }
    }

    #[test]
    fn a_missing_value_is_an_empty_cell() {
        let mut out = Vec::new();
        write_row(
            [
                Value::Real(f64::NAN),
                Value::Index(0),
                Value::Index(3),
                Value::Count(0),
                Value::Flag(true),
                Value::Word("lost"),
            ]
            .into_iter(),
            &mut out,
        );
        assert_eq!(String::from_utf8(out).unwrap(), ",,3,0,1,lost\n");
    }
}
