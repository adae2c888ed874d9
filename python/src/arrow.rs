//! `shoal.Table`: a table in Arrow memory, handed to pyarrow, polars or
//! pandas without copying through the Arrow PyCapsule interface
//! (`__arrow_c_stream__`).
//!
//! The trace and detections keep the columns (names, order, empty cells as
//! nulls) of `trace.csv` and `detections.csv`; a sweep's table those of
//! `runs.csv`, typed as `runs.parquet` types them.

use std::collections::HashMap;
use std::sync::Arc;

use arrow_array::ffi_stream::FFI_ArrowArrayStream;
use arrow_array::{
    Array, ArrayRef, BooleanArray, Float64Array, Int64Array, RecordBatch, RecordBatchIterator,
    StringArray,
};
use arrow_schema::ffi::FFI_ArrowSchema;
use arrow_schema::{DataType, Field, Schema};
use numpy::PyArray1;
use pyo3::exceptions::{PyKeyError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyCapsule, PyList};
use shoal::record as rec;
use shoal::sweep::{Cell, Column, Kind, SEED_KEY, Status, Table as SweepTable};

use crate::errors::guard;

/// A table in Arrow memory: a run's trace or detections, a sweep's runs, or
/// their statistics across seeds.
///
/// Read it with any Arrow library, without a copy: `pyarrow.table(t)`,
/// `polars.from_arrow(t)` (or `t.to_pyarrow()`, `t.to_polars()`,
/// `t.to_pandas()`); `t.column(name)` gives one column as a NumPy array.
#[pyclass(name = "Table", module = "shoal", frozen)]
pub struct PyTable {
    batch: RecordBatch,
    /// A sweep's table, kept for its statistics across seeds.
    sweep: Option<Arc<SweepTable>>,
    /// What it is, for its repr.
    what: String,
}

impl PyTable {
    /// A table of these columns.
    pub fn new(batch: RecordBatch, what: impl Into<String>) -> PyTable {
        PyTable {
            batch,
            sweep: None,
            what: what.into(),
        }
    }

    /// A sweep's table.
    pub fn of_sweep(table: SweepTable) -> PyTable {
        PyTable {
            batch: columns_batch(&table.columns),
            sweep: Some(Arc::new(table)),
            what: "sweep runs".into(),
        }
    }

    /// The sweep table, if this is one.
    pub fn sweep_table(&self) -> Option<&SweepTable> {
        self.sweep.as_deref()
    }
}

fn batch(columns: Vec<(&str, ArrayRef)>) -> RecordBatch {
    let fields: Vec<Field> = columns
        .iter()
        .map(|(n, a)| {
            Field::new(
                *n,
                a.data_type().clone(),
                a.null_count() > 0 || a.is_nullable(),
            )
        })
        .collect();
    let arrays: Vec<ArrayRef> = columns.into_iter().map(|(_, a)| a).collect();
    RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays).expect("columns of one length")
}

/// The trace, with the columns of the run's record (those `trace.csv` has,
/// from the same declaration): reals as float64 with nulls where the CSV
/// leaves a cell empty, counts and indices as int64, names and words as
/// strings.
pub fn trace_batch(t: &rec::Table) -> RecordBatch {
    let columns = t
        .schema()
        .columns()
        .iter()
        .map(|c| (c.name, array_of(c.kind, t.values(c))))
        .collect();
    batch(columns)
}

/// One column's values as an Arrow array of its kind.
fn array_of<'a>(kind: rec::Kind, values: impl Iterator<Item = rec::Value<'a>>) -> ArrayRef {
    use rec::Value as V;
    match kind {
        rec::Kind::Real => Arc::new(Float64Array::from_iter(values.map(|v| match v {
            V::Real(x) if !x.is_nan() => Some(x),
            _ => None,
        }))),
        rec::Kind::Count | rec::Kind::Index => {
            Arc::new(Int64Array::from_iter(values.map(|v| match v {
                V::Count(n) => Some(n as i64),
                V::Index(0) => None,
                V::Index(n) => Some(n as i64),
                _ => None,
            })))
        }
        rec::Kind::Vehicle | rec::Kind::Word => {
            Arc::new(StringArray::from_iter(values.map(|v| match v {
                V::Vehicle(s) => Some(s),
                V::Word(s) => Some(s),
                _ => None,
            })))
        }
        rec::Kind::Flag => Arc::new(BooleanArray::from_iter(values.map(|v| match v {
            V::Flag(b) => Some(b),
            _ => None,
        }))),
    }
}

/// The detections, with `detections.csv`'s columns (`associated` a bool).
pub fn detections_batch(t: &rec::Table) -> RecordBatch {
    let names = t.names();
    let rows = t.detections();
    let columns = rec::DETECTION_COLUMNS
        .iter()
        .enumerate()
        .map(|(k, &(name, _, kind, _))| {
            let values = rows.iter().map(move |r| rec::detection_values(r, names)[k]);
            (name, array_of(kind, values))
        })
        .collect();
    batch(columns)
}

/// Columns of cells, typed as `runs.parquet` types them (a column of whole
/// and real numbers is real; empty cells are nulls).
pub fn columns_batch(columns: &[Column]) -> RecordBatch {
    let arrays: Vec<(&str, ArrayRef)> = columns
        .iter()
        .map(|c| {
            let a: ArrayRef = match c.kind {
                Kind::Int => Arc::new(Int64Array::from_iter(c.cells.iter().map(|x| match x {
                    Cell::Int(i) => Some(*i),
                    _ => None,
                }))),
                Kind::Float => Arc::new(Float64Array::from_iter(c.cells.iter().map(Cell::as_f64))),
                Kind::Bool => Arc::new(BooleanArray::from_iter(c.cells.iter().map(|x| match x {
                    Cell::Bool(b) => Some(*b),
                    _ => None,
                }))),
                Kind::Text => Arc::new(StringArray::from_iter(c.cells.iter().map(|x| match x {
                    Cell::Empty => None,
                    Cell::Text(s) => Some(s.clone()),
                    Cell::Int(i) => Some(i.to_string()),
                    Cell::Float(v) => Some(format!("{v:?}")),
                    Cell::Bool(b) => Some(b.to_string()),
                }))),
            };
            (c.name.as_str(), a)
        })
        .collect();
    batch(arrays)
}

/// A column's text for grouping: equal cells, equal keys.
fn cell_key(c: &Cell) -> String {
    match c {
        Cell::Empty => "\u{0}".into(),
        Cell::Int(i) => format!("i{i}"),
        Cell::Float(v) => format!("f{}", v.to_bits()),
        Cell::Bool(b) => format!("b{b}"),
        Cell::Text(s) => format!("t{s}"),
    }
}

/// Mean, sample standard deviation (None below two values) and count.
fn mean_sd(values: &[f64]) -> (Option<f64>, Option<f64>, usize) {
    let n = values.len();
    if n == 0 {
        return (None, None, 0);
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    let sd = (n > 1).then(|| {
        let ss: f64 = values.iter().map(|v| (v - mean) * (v - mean)).sum();
        (ss / (n - 1) as f64).sqrt()
    });
    (Some(mean), sd, n)
}

/// The statistics across seeds of a sweep's table: one row per point of the
/// grid (the varied keys but the seed), `runs` (rows at the point), `ok`
/// (of them, runs that ran to their end: `ok` or `not-converged`), and for
/// each metric its `.mean`, `.sd` (sample standard deviation, empty below
/// two values) and `.n` (runs that have it).
pub fn seed_stats(table: &SweepTable, metrics: Option<&[String]>) -> Result<Vec<Column>, String> {
    let keys: Vec<&Column> = table
        .varied
        .iter()
        .filter(|k| k.as_str() != SEED_KEY)
        .filter_map(|k| table.column(k))
        .collect();
    let numeric = |c: &&Column| matches!(c.kind, Kind::Int | Kind::Float);
    let chosen: Vec<&Column> = match metrics {
        None => table.metrics().iter().filter(numeric).collect(),
        Some(names) => names
            .iter()
            .map(|n| {
                let c = table
                    .column(n)
                    .ok_or_else(|| format!("no column '{n}' in the table"))?;
                if numeric(&c) {
                    Ok(c)
                } else {
                    Err(format!("column '{n}' is not numeric"))
                }
            })
            .collect::<Result<_, _>>()?,
    };
    let status = table.column("status");
    let mut order: Vec<Vec<usize>> = Vec::new();
    let mut index: HashMap<Vec<String>, usize> = HashMap::new();
    for row in 0..table.len() {
        let key: Vec<String> = keys.iter().map(|c| cell_key(&c.cells[row])).collect();
        let g = *index.entry(key).or_insert_with(|| {
            order.push(Vec::new());
            order.len() - 1
        });
        order[g].push(row);
    }
    let mut out: Vec<Column> = keys
        .iter()
        .map(|c| Column {
            name: c.name.clone(),
            kind: c.kind,
            cells: order.iter().map(|g| c.cells[g[0]].clone()).collect(),
        })
        .collect();
    out.push(Column {
        name: "runs".into(),
        kind: Kind::Int,
        cells: order.iter().map(|g| Cell::Int(g.len() as i64)).collect(),
    });
    let ran = |row: usize| {
        status.is_none_or(|s| {
            matches!(&s.cells[row], Cell::Text(t)
                if t == Status::Ok.as_str() || t == Status::NotConverged.as_str())
        })
    };
    out.push(Column {
        name: "ok".into(),
        kind: Kind::Int,
        cells: order
            .iter()
            .map(|g| Cell::Int(g.iter().filter(|&&r| ran(r)).count() as i64))
            .collect(),
    });
    for c in chosen {
        let stats: Vec<_> = order
            .iter()
            .map(|g| {
                let values: Vec<f64> = g
                    .iter()
                    .filter_map(|&r| c.cells[r].as_f64())
                    .filter(|v| !v.is_nan())
                    .collect();
                mean_sd(&values)
            })
            .collect();
        let real = |v: Option<f64>| v.map_or(Cell::Empty, Cell::Float);
        out.push(Column {
            name: format!("{}.mean", c.name),
            kind: Kind::Float,
            cells: stats.iter().map(|s| real(s.0)).collect(),
        });
        out.push(Column {
            name: format!("{}.sd", c.name),
            kind: Kind::Float,
            cells: stats.iter().map(|s| real(s.1)).collect(),
        });
        out.push(Column {
            name: format!("{}.n", c.name),
            kind: Kind::Int,
            cells: stats.iter().map(|s| Cell::Int(s.2 as i64)).collect(),
        });
    }
    Ok(out)
}

#[pymethods]
impl PyTable {
    /// The Arrow PyCapsule stream of the table (its buffers, not a copy):
    /// what `pyarrow.table()`, `polars.from_arrow()` and other Arrow readers
    /// call. `requested_schema` is not supported and ignored.
    #[pyo3(signature = (requested_schema = None))]
    fn __arrow_c_stream__<'py>(
        &self,
        py: Python<'py>,
        requested_schema: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyCapsule>> {
        let _ = requested_schema;
        guard(|| {
            let reader =
                RecordBatchIterator::new(vec![Ok(self.batch.clone())], self.batch.schema());
            let stream = FFI_ArrowArrayStream::new(Box::new(reader));
            PyCapsule::new_with_value(py, stream, c"arrow_array_stream")
        })
    }

    /// The Arrow PyCapsule schema of the table.
    fn __arrow_c_schema__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyCapsule>> {
        guard(|| {
            let schema = FFI_ArrowSchema::try_from(self.batch.schema().as_ref())
                .map_err(|e| PyTypeError::new_err(e.to_string()))?;
            PyCapsule::new_with_value(py, schema, c"arrow_schema")
        })
    }

    /// The column names, in order.
    #[getter]
    fn column_names(&self) -> Vec<String> {
        self.batch
            .schema()
            .fields()
            .iter()
            .map(|f| f.name().clone())
            .collect()
    }

    /// The number of rows.
    #[getter]
    fn num_rows(&self) -> usize {
        self.batch.num_rows()
    }

    fn __len__(&self) -> usize {
        self.batch.num_rows()
    }

    /// One column as a NumPy array (a copy): numbers as `float64` with nulls
    /// as NaN (whole numbers as `int64` when none is null), bools as `bool`,
    /// text as a list of `str` (None for nulls).
    fn column<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let a = self
                .batch
                .column_by_name(name)
                .ok_or_else(|| PyKeyError::new_err(format!("no column '{name}' in the table")))?;
            column_to_py(py, a.as_ref())
        })
    }

    /// The table as a `pyarrow.Table` (no copy).
    fn to_pyarrow<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        slf.py().import("pyarrow")?.call_method1("table", (slf,))
    }

    /// The table as a `polars.DataFrame` (`polars.DataFrame(table)`; no
    /// copy where polars can help it).
    fn to_polars<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        slf.py()
            .import("polars")?
            .getattr("DataFrame")?
            .call1((slf,))
    }

    /// The table as a `pandas.DataFrame` (`pandas.DataFrame.from_arrow`
    /// where pandas has it, else through pyarrow).
    fn to_pandas<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let frame = slf.py().import("pandas")?.getattr("DataFrame")?;
        if frame.hasattr("from_arrow")? {
            return frame.call_method1("from_arrow", (slf,));
        }
        Self::to_pyarrow(slf)?.call_method0("to_pandas")
    }

    /// For a sweep's table: the mean and spread across seeds at each point of
    /// the grid, as a `Table` with the varied keys (the seed left out),
    /// `runs`, `ok` (runs that ran to their end), and per metric
    /// `<metric>.mean`, `<metric>.sd` (sample standard deviation; null below
    /// two values) and `<metric>.n`. `metrics` names the columns (default:
    /// every numeric metric).
    #[pyo3(signature = (metrics = None))]
    fn seed_stats(&self, metrics: Option<Vec<String>>) -> PyResult<PyTable> {
        guard(|| {
            let table = self.sweep.as_deref().ok_or_else(|| {
                PyTypeError::new_err(
                    "seed_stats is for a sweep's table (from shoal.sweep or Plan.table)",
                )
            })?;
            let cols = seed_stats(table, metrics.as_deref()).map_err(PyKeyError::new_err)?;
            Ok(PyTable::new(
                columns_batch(&cols),
                "statistics across seeds",
            ))
        })
    }

    fn __repr__(&self) -> String {
        let names = self.column_names();
        let shown: Vec<&str> = names.iter().take(8).map(String::as_str).collect();
        let more = if names.len() > 8 {
            format!(", ... {} in all", names.len())
        } else {
            String::new()
        };
        format!(
            "shoal.Table({}: {} rows; {}{more})",
            self.what,
            self.batch.num_rows(),
            shown.join(", ")
        )
    }
}

fn column_to_py<'py>(py: Python<'py>, a: &dyn Array) -> PyResult<Bound<'py, PyAny>> {
    let any = a.as_any();
    if let Some(f) = any.downcast_ref::<Float64Array>() {
        let v: Vec<f64> = f.iter().map(|x| x.unwrap_or(f64::NAN)).collect();
        return Ok(PyArray1::from_vec(py, v).into_any());
    }
    if let Some(i) = any.downcast_ref::<Int64Array>() {
        if i.null_count() == 0 {
            return Ok(PyArray1::from_slice(py, i.values()).into_any());
        }
        let v: Vec<f64> = i.iter().map(|x| x.map_or(f64::NAN, |x| x as f64)).collect();
        return Ok(PyArray1::from_vec(py, v).into_any());
    }
    if let Some(b) = any.downcast_ref::<BooleanArray>() {
        if b.null_count() > 0 {
            let floats: Vec<f64> = b
                .iter()
                .map(|x| x.map_or(f64::NAN, |x| f64::from(u8::from(x))))
                .collect();
            return Ok(PyArray1::from_vec(py, floats).into_any());
        }
        let v: Vec<bool> = b.iter().map(|x| x.unwrap_or(false)).collect();
        return Ok(PyArray1::from_vec(py, v).into_any());
    }
    if let Some(s) = any.downcast_ref::<StringArray>() {
        let v: Vec<Option<&str>> = s.iter().collect();
        return Ok(PyList::new(py, v)?.into_any());
    }
    Err(PyTypeError::new_err(format!(
        "column of type {} is not supported",
        match a.data_type() {
            DataType::Null => "null".to_string(),
            t => t.to_string(),
        }
    )))
}
