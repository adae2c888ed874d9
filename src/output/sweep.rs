//! A sweep's directory: its record, committed batches of rows, the merged
//! table as CSV and Parquet, optional per-run traces.
//!
//! ```text
//! DIR/sweep.json         what the sweep is (checked on rerun and merge)
//! DIR/parts/*.jsonl      finished runs, one JSON row a line, one file a batch
//! DIR/runs.csv           the table, rows in run order
//! DIR/runs.parquet       the same table
//! DIR/traces/<id>.csv    per-run traces, when asked for
//! DIR/plots/*.png        summary plots
//! ```
//!
//! Every file is written atomically (temporary file, fsync, rename), so a killed
//! sweep leaves whole batches only; a rerun reads them and runs the rest.

use std::fmt::Write as _;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::write_atomic;
use crate::sweep::{Cell, Record, Row, Shard, Table};

/// What `sweep.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepFile {
    /// The sweep.
    #[serde(flatten)]
    pub record: Record,
    /// Which share this directory runs (`K/N`), if sharded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<String>,
}

/// An open sweep directory.
#[derive(Debug)]
pub struct SweepDir {
    root: PathBuf,
    tag: String,
    next: usize,
}

/// Reads a directory's `sweep.json`, if it has one.
pub fn read_sweep_file(root: &Path) -> Result<Option<SweepFile>, String> {
    let path = root.join("sweep.json");
    match fs::read_to_string(&path) {
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| format!("{}: not a sweep record: {e}", path.display())),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(format!("{}: {e}", path.display())),
    }
}

impl SweepDir {
    /// Opens `root` for this sweep: creates it, or checks that it holds the same
    /// sweep and share. Returns the directory and the rows already finished.
    pub fn open(
        root: &Path,
        record: &Record,
        shard: Option<Shard>,
    ) -> Result<(SweepDir, Vec<Row>), String> {
        let want = SweepFile {
            record: record.clone(),
            shard: shard.map(|s| s.to_string()),
        };
        let shown = root.display();
        match read_sweep_file(root)? {
            Some(have) if have == want => {}
            Some(have) => {
                let what = if have.record.base_toml != want.record.base_toml {
                    "the scenario or its --set values".to_string()
                } else if have.record.vary != want.record.vary {
                    format!("--vary ({})", have.record.vary.join(" "))
                } else if have.record.seeds != want.record.seeds {
                    format!("--seeds ({})", have.record.seeds)
                } else if have.record.draw_seed != want.record.draw_seed {
                    format!("--draw-seed ({})", have.record.draw_seed)
                } else if have.shard != want.shard {
                    format!("--shard ({})", have.shard.as_deref().unwrap_or("none"))
                } else {
                    format!("the record format ({})", have.record.format)
                };
                return Err(format!(
                    "{shown} holds a different sweep (it differs in {what}); rerun the same command to resume it, or choose another --out"
                ));
            }
            None => {
                if root.exists()
                    && fs::read_dir(root)
                        .map_err(|e| format!("{shown}: {e}"))?
                        .next()
                        .is_some()
                {
                    return Err(format!(
                        "{shown} exists and is not a sweep directory; choose another --out"
                    ));
                }
                fs::create_dir_all(root.join("parts")).map_err(|e| format!("{shown}: {e}"))?;
                let json = serde_json::to_string_pretty(&want).expect("a record serialises");
                write_atomic(&root.join("sweep.json"), json.as_bytes())
                    .map_err(|e| format!("{shown}: {e}"))?;
            }
        }
        fs::create_dir_all(root.join("parts")).map_err(|e| format!("{shown}: {e}"))?;
        let (rows, next) = read_parts(&root.join("parts"))?;
        let tag = shard.map_or("all".to_string(), |s| format!("{}of{}", s.index, s.count));
        Ok((
            SweepDir {
                root: root.to_path_buf(),
                tag,
                next,
            },
            rows,
        ))
    }

    /// The directory.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// Commits a batch of finished rows as one file.
    pub fn commit(&mut self, rows: &[Row]) -> io::Result<()> {
        if rows.is_empty() {
            return Ok(());
        }
        let mut text = String::with_capacity(rows.len() * 2048);
        for r in rows {
            text.push_str(&serde_json::to_string(r).expect("a row serialises"));
            text.push('\n');
        }
        let name = format!("{}-{:06}.jsonl", self.tag, self.next);
        self.next += 1;
        write_atomic(&self.root.join("parts").join(name), text.as_bytes())
    }

    /// Writes a run's trace CSV.
    pub fn write_trace(&self, id: &str, csv: &str) -> io::Result<()> {
        let dir = self.root.join("traces");
        fs::create_dir_all(&dir)?;
        write_atomic(&dir.join(format!("{id}.csv")), csv.as_bytes())
    }

    /// Writes `runs.csv` and `runs.parquet`.
    pub fn write_table(&self, table: &Table) -> Result<(), String> {
        let io = |e: io::Error| format!("{}: {e}", self.root.display());
        write_atomic(&self.root.join("runs.csv"), table_csv(table).as_bytes()).map_err(io)?;
        let bytes = super::parquet::table_parquet(table)
            .map_err(|e| format!("{}: parquet: {e}", self.root.display()))?;
        write_atomic(&self.root.join("runs.parquet"), &bytes).map_err(io)
    }
}

/// Reads every committed batch; returns the rows and the next batch number.
/// Temporary files left by a killed writer are removed.
fn read_parts(dir: &Path) -> Result<(Vec<Row>, usize), String> {
    let mut rows = Vec::new();
    let mut next = 0usize;
    let mut names: Vec<PathBuf> = Vec::new();
    for e in fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))? {
        let p = e.map_err(|e| format!("{}: {e}", dir.display()))?.path();
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if name.starts_with('.') {
            let _ = fs::remove_file(&p);
        } else if name.ends_with(".jsonl") {
            names.push(p);
        }
    }
    names.sort();
    for p in names {
        let stem = p.file_stem().and_then(|n| n.to_str()).unwrap_or("");
        if let Some(n) = stem
            .rsplit('-')
            .next()
            .and_then(|n| n.parse::<usize>().ok())
        {
            next = next.max(n + 1);
        }
        let text = fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))?;
        for (i, line) in text.lines().enumerate() {
            let row: Row = serde_json::from_str(line)
                .map_err(|e| format!("{}:{}: not a run row: {e}", p.display(), i + 1))?;
            rows.push(row);
        }
    }
    Ok((rows, next))
}

/// Renders the table as CSV: floats in Rust's shortest round-trip form, empty
/// cells empty, text quoted when it holds a comma, quote or line break.
pub fn table_csv(table: &Table) -> String {
    let mut out = String::with_capacity(table.len() * table.columns.len() * 12 + 256);
    let names: Vec<String> = table.columns.iter().map(|c| quote(&c.name)).collect();
    out.push_str(&names.join(","));
    out.push('\n');
    for i in 0..table.len() {
        for (j, c) in table.columns.iter().enumerate() {
            if j > 0 {
                out.push(',');
            }
            match &c.cells[i] {
                Cell::Empty => {}
                Cell::Int(v) => write!(out, "{v}").expect("writing to a string"),
                Cell::Float(v) => write!(out, "{v:?}").expect("writing to a string"),
                Cell::Bool(v) => write!(out, "{v}").expect("writing to a string"),
                Cell::Text(s) => out.push_str(&quote(s)),
            }
        }
        out.push('\n');
    }
    out
}

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::Status;

    fn record() -> Record {
        Record {
            format: crate::sweep::FORMAT,
            base_toml: "x = 1".into(),
            vary: vec!["a=1,2".into()],
            seeds: 1,
            draw_seed: 1,
            runs: 2,
        }
    }

    fn row(run: usize) -> Row {
        Row {
            run,
            id: format!("{run:016x}"),
            values: vec![("a".into(), Cell::Float(run as f64 + 0.1))],
            seed: 1,
            status: Status::Ok,
            error: None,
            metrics: vec![("m_s".into(), Cell::Float(1.0 / 3.0))],
        }
    }

    #[test]
    fn batches_are_read_back_and_a_different_sweep_is_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let root = tmp.path().join("sw");
        let (mut d, rows) = SweepDir::open(&root, &record(), None).unwrap();
        assert!(rows.is_empty());
        d.commit(&[row(0)]).unwrap();
        // A killed writer's temporary file is ignored and removed.
        fs::write(root.join("parts/.all-000001.jsonl.tmp9"), "{\"half").unwrap();
        let (mut d, rows) = SweepDir::open(&root, &record(), None).unwrap();
        assert_eq!(rows, vec![row(0)]);
        d.commit(&[row(1)]).unwrap();
        let (_, rows) = SweepDir::open(&root, &record(), None).unwrap();
        assert_eq!(rows, vec![row(0), row(1)]);
        assert_eq!(fs::read_dir(root.join("parts")).unwrap().count(), 2);
        let mut other = record();
        other.vary = vec!["a=1,3".into()];
        let e = SweepDir::open(&root, &other, None).unwrap_err();
        assert!(e.contains("differs in --vary (a=1,2)"), "{e}");
        let s = Shard::parse("1/2").unwrap();
        let e = SweepDir::open(&root, &record(), Some(s)).unwrap_err();
        assert!(e.contains("--shard (none)"), "{e}");
        fs::write(tmp.path().join("plain.txt"), "x").unwrap();
        let e = SweepDir::open(tmp.path(), &record(), None).unwrap_err();
        assert!(e.contains("not a sweep directory"), "{e}");
    }

    #[test]
    fn csv_quotes_text_and_keeps_full_precision() {
        let mut r = row(0);
        r.error = Some("bad, \"very\"".into());
        let t = Table::new(&["a".into()], vec![r]);
        let csv = table_csv(&t);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "run,run_id,a,seed,status,error,m_s");
        assert_eq!(
            lines[1],
            "0,0000000000000000,0.1,1,ok,\"bad, \"\"very\"\"\",0.3333333333333333"
        );
    }
}
