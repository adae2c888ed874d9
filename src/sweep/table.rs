//! The result table: one row per run, columns the same for every run.

use serde::{Deserialize, Serialize};

/// One cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// No value (a metric the run did not produce, or null).
    Empty,
    /// A whole number.
    Int(i64),
    /// A real number.
    Float(f64),
    /// True or false.
    Bool(bool),
    /// Text.
    Text(String),
}

impl Cell {
    /// From a JSON leaf (arrays and objects become their JSON text).
    pub fn from_json(v: &serde_json::Value) -> Cell {
        use serde_json::Value as J;
        match v {
            J::Null => Cell::Empty,
            J::Bool(b) => Cell::Bool(*b),
            J::Number(n) => match n.as_i64() {
                Some(i) if !n.is_f64() => Cell::Int(i),
                _ => n.as_f64().map_or(Cell::Empty, Cell::Float),
            },
            J::String(s) => Cell::Text(s.clone()),
            other => Cell::Text(other.to_string()),
        }
    }

    /// From a TOML value (arrays and tables become their TOML text).
    pub fn from_toml(v: &toml::Value) -> Cell {
        match v {
            toml::Value::Integer(i) => Cell::Int(*i),
            toml::Value::Float(x) => Cell::Float(*x),
            toml::Value::Boolean(b) => Cell::Bool(*b),
            toml::Value::String(s) => Cell::Text(s.clone()),
            other => Cell::Text(other.to_string()),
        }
    }

    fn to_json(&self) -> serde_json::Value {
        use serde_json::Value as J;
        match self {
            Cell::Empty => J::Null,
            Cell::Int(i) => J::from(*i),
            Cell::Float(x) => serde_json::Number::from_f64(*x).map_or(J::Null, J::Number),
            Cell::Bool(b) => J::Bool(*b),
            Cell::Text(s) => J::String(s.clone()),
        }
    }

    /// The value as a real number, if it is a number.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Cell::Int(i) => Some(*i as f64),
            Cell::Float(x) => Some(*x),
            _ => None,
        }
    }
}

impl Serialize for Cell {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.to_json().serialize(s)
    }
}

impl<'de> Deserialize<'de> for Cell {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Cell, D::Error> {
        Ok(Cell::from_json(&serde_json::Value::deserialize(d)?))
    }
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Ran to its stop rule; the metrics are filled in.
    Ok,
    /// Ran to its stop rule, but a follower never came within
    /// `metrics.converge_tol_m` of its commanded range: its
    /// `after_convergence` metrics are empty (`followers.<name>.converged` is
    /// false), so an average over the column leaves the run out.
    NotConverged,
    /// The simulation diverged (a non-finite state); metrics empty.
    Diverged,
    /// This point's scenario is invalid; metrics empty.
    Invalid,
    /// A controller of the caller's failed (Python's, which raised); metrics
    /// empty.
    Failed,
}

impl Status {
    /// As written in the table.
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::NotConverged => "not-converged",
            Status::Diverged => "diverged",
            Status::Invalid => "invalid",
            Status::Failed => "failed",
        }
    }
}

/// One finished run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Position in the sweep.
    pub run: usize,
    /// Stable id.
    pub id: String,
    /// The varied values, in `--vary` order.
    pub values: Vec<(String, Cell)>,
    /// The run's seed.
    pub seed: u64,
    /// How it ended.
    pub status: Status,
    /// Why it failed, if it did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// The flattened summary (empty for a failed run).
    pub metrics: Vec<(String, Cell)>,
}

/// The type of a column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Whole numbers.
    Int,
    /// Real numbers (a mix of whole and real numbers too).
    Float,
    /// True/false.
    Bool,
    /// Anything else.
    Text,
}

/// A column: name, type, a cell per row.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Name, with units (`followers.follower.after_convergence.range_rms_error_m`).
    pub name: String,
    /// Type of its non-empty cells.
    pub kind: Kind,
    /// One cell per row.
    pub cells: Vec<Cell>,
}

/// Columns that name the run, before the metrics.
pub const FIXED_COLUMNS: [&str; 2] = ["run", "run_id"];

/// The table of a sweep, rows in run order.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// `run`, `run_id`, the varied keys, `seed`, `status`, `error`, then the
    /// metrics in order of first appearance (in run order).
    pub columns: Vec<Column>,
    /// Names of the varied keys.
    pub varied: Vec<String>,
}

impl Table {
    /// Builds the table from rows in any order (duplicates of a run are kept once).
    pub fn new(varied: &[String], mut rows: Vec<Row>) -> Table {
        rows.sort_by_key(|r| r.run);
        rows.dedup_by_key(|r| r.run);
        let mut names: indexmap::IndexSet<String> = indexmap::IndexSet::new();
        for r in &rows {
            for (k, _) in &r.metrics {
                names.insert(k.clone());
            }
        }
        let mut cols: Vec<(String, Vec<Cell>)> = vec![
            (
                "run".into(),
                rows.iter().map(|r| Cell::Int(r.run as i64)).collect(),
            ),
            (
                "run_id".into(),
                rows.iter().map(|r| Cell::Text(r.id.clone())).collect(),
            ),
        ];
        for (i, k) in varied.iter().enumerate() {
            cols.push((
                k.clone(),
                rows.iter()
                    .map(|r| r.values.get(i).map_or(Cell::Empty, |v| v.1.clone()))
                    .collect(),
            ));
        }
        // Seeds are whole numbers while they fit a signed 64-bit column (what
        // CSV readers and Parquet take); a sweep with a larger one writes the
        // column as decimal text.
        let wide = rows.iter().any(|r| i64::try_from(r.seed).is_err());
        cols.push((
            "seed".into(),
            rows.iter()
                .map(|r| match i64::try_from(r.seed) {
                    Ok(s) if !wide => Cell::Int(s),
                    _ => Cell::Text(r.seed.to_string()),
                })
                .collect(),
        ));
        cols.push((
            "status".into(),
            rows.iter()
                .map(|r| Cell::Text(r.status.as_str().into()))
                .collect(),
        ));
        cols.push((
            "error".into(),
            rows.iter()
                .map(|r| r.error.clone().map_or(Cell::Empty, Cell::Text))
                .collect(),
        ));
        let mut metric_cols: Vec<Vec<Cell>> = vec![vec![Cell::Empty; rows.len()]; names.len()];
        for (j, r) in rows.iter().enumerate() {
            for (k, v) in &r.metrics {
                let c = names.get_index_of(k).expect("collected above");
                metric_cols[c][j] = v.clone();
            }
        }
        for (name, cells) in names.iter().zip(metric_cols) {
            // A null that other runs fill with sub-fields (an object absent in
            // some runs) is not a column of its own.
            let prefix = format!("{name}.");
            if cells.iter().all(|c| *c == Cell::Empty)
                && names.iter().any(|n| n.starts_with(&prefix))
            {
                continue;
            }
            cols.push((name.clone(), cells));
        }
        Table {
            columns: cols
                .into_iter()
                .map(|(name, cells)| Column {
                    kind: kind_of(&cells),
                    name,
                    cells,
                })
                .collect(),
            varied: varied.to_vec(),
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, |c| c.cells.len())
    }

    /// True with no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// A column by name.
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    /// The metric columns (after `error`).
    pub fn metrics(&self) -> &[Column] {
        let at = self
            .columns
            .iter()
            .position(|c| c.name == "error")
            .map_or(self.columns.len(), |i| i + 1);
        &self.columns[at..]
    }
}

fn kind_of(cells: &[Cell]) -> Kind {
    let mut kind = None;
    for c in cells {
        let k = match c {
            Cell::Empty => continue,
            Cell::Int(_) => Kind::Int,
            Cell::Float(_) => Kind::Float,
            Cell::Bool(_) => Kind::Bool,
            Cell::Text(_) => Kind::Text,
        };
        kind = Some(match (kind, k) {
            (None, k) => k,
            (Some(a), b) if a == b => a,
            (Some(Kind::Int | Kind::Float), Kind::Int | Kind::Float) => Kind::Float,
            _ => Kind::Text,
        });
    }
    kind.unwrap_or(Kind::Text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(run: usize, metrics: Vec<(&str, Cell)>, status: Status) -> Row {
        Row {
            run,
            id: format!("id{run}"),
            values: vec![("a".into(), Cell::Float(run as f64))],
            seed: 1,
            status,
            error: None,
            metrics: metrics
                .into_iter()
                .map(|(k, v)| (k.to_string(), v))
                .collect(),
        }
    }

    #[test]
    fn schema_is_the_union_and_failed_runs_are_empty() {
        let rows = vec![
            row(2, vec![], Status::Diverged),
            row(
                0,
                vec![("m", Cell::Int(1)), ("obj", Cell::Empty)],
                Status::Ok,
            ),
            row(
                1,
                vec![("m", Cell::Float(1.5)), ("obj.x", Cell::Int(3))],
                Status::Ok,
            ),
        ];
        let t = Table::new(&["a".into()], rows);
        let names: Vec<&str> = t.columns.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(
            names,
            vec![
                "run", "run_id", "a", "seed", "status", "error", "m", "obj.x"
            ]
        );
        assert_eq!(t.len(), 3);
        let m = t.column("m").unwrap();
        assert_eq!(m.kind, Kind::Float);
        assert_eq!(m.cells, vec![Cell::Int(1), Cell::Float(1.5), Cell::Empty]);
        assert_eq!(
            t.column("status").unwrap().cells[2],
            Cell::Text("diverged".into())
        );
        assert_eq!(t.metrics().len(), 2);
    }

    #[test]
    fn cells_round_trip_through_json() {
        for c in [
            Cell::Empty,
            Cell::Int(-3),
            Cell::Float(10.0),
            Cell::Float(0.1 + 0.2),
            Cell::Float(1e-300),
            Cell::Bool(true),
            Cell::Text("a,b".into()),
        ] {
            let s = serde_json::to_string(&c).unwrap();
            assert_eq!(serde_json::from_str::<Cell>(&s).unwrap(), c, "{s}");
        }
    }
}
