//! Writing a run directory: the mirror of the reader [`RunDir`](super::run_dir::RunDir).
//!
//! ```text
//! DIR/.shoal-run          marker: shoal wrote this directory (its format version)
//! DIR/trace.csv           the recorded steps
//! DIR/detections.csv      every detection of every recorded ping (when a vehicle has an fls sonar)
//! DIR/summary.json        the run's summary
//! DIR/scenario.toml       the scenario as run (`output.record_every` the interval used)
//! DIR/<plot>.png, .svg    the plots, chosen by the scenario (see `choice`)
//! DIR/report.html         the replay, when asked
//! DIR/run.mcap, foxglove-layout.json   the Foxglove recording, when asked
//! ```
//!
//! Everything is written into a staging directory beside `DIR`, which replaces
//! `DIR` in one rename once every file is complete. `DIR` itself is replaced
//! only when nothing of the user's can be lost: it does not exist, it is an
//! empty directory, or it holds the marker ([`check_target`]); a file, the
//! working directory, a symbolic link or a directory of other files is
//! refused ([`Refusal`]) and left as it was.
//!
//! ```
//! use shoal::output::run_writer::{RunWriter, WriteOptions};
//! let p = shoal::scenario::preset("thesis").unwrap();
//! let sc = shoal::scenario::load(p.toml, "preset thesis", "thesis", &[]).unwrap().scenario;
//! let tmp = tempfile::tempdir().unwrap();
//! let dir = tmp.path().join("thesis");
//! let writer = RunWriter::prepare(&dir).unwrap(); // refuses before running, not after
//! let built = shoal::scenario::build(&sc).unwrap();
//! // The trace streams into the staging directory as the run goes.
//! let mut staged = writer.start(&sc, &built.world, 100, WriteOptions::data_only()).unwrap();
//! let done = shoal::run::execute(&sc, built, Some(staged.recording()), None).unwrap();
//! let written = staged.finish(&sc, done).unwrap();
//! assert_eq!(written.files, ["trace.csv", "summary.json", "scenario.toml"]);
//! let back = shoal::output::run_dir::RunDir::load(&dir).unwrap();
//! assert_eq!(back.frames(), 87);
//! ```

mod choice;
mod size;
mod target;

pub use choice::{SONAR_PLOTS_MAX, has_fls, plot_input, sonar_plot_inputs, write_plots};
pub use size::{TraceSize, human_bytes, trace_size};
pub use target::{MARKER, MARKER_FORMAT, Refusal, check_target, is_marked};

use std::fs::File;
use std::io;
use std::path::{Path, PathBuf};

use super::OutputDir;
use super::csv::{CsvSink, detections_csv, trace_csv};
use super::run_dir::RunDirError;
use super::viewers::{self, ViewerError, Viewers};
use crate::record::{Chunk, DetectionRow, Schema, Sink, SinkError, Table};
use crate::run::{Finished, Recording, RunOutput};
use crate::scenario::Scenario;
use crate::sim::World;

/// Rows of the trace a run directory's plots are drawn from at most (the
/// trace in memory beside `trace.csv`, thinned evenly past it).
pub const PLOT_ROWS: usize = 1 << 18;

/// What to write besides the data files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WriteOptions {
    /// Draw the plots (when the scenario's `output.plots` is on too).
    pub plots: bool,
    /// Write `report.html`.
    pub html: bool,
    /// Write `run.mcap` and `foxglove-layout.json`.
    pub mcap: bool,
}

impl WriteOptions {
    /// The data files only: trace, detections, summary, scenario.
    pub fn data_only() -> Self {
        WriteOptions {
            plots: false,
            html: false,
            mcap: false,
        }
    }
}

/// What was written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Written {
    /// The run directory.
    pub dir: PathBuf,
    /// The data files, in the order written (the marker not listed).
    pub files: Vec<String>,
    /// The plots (each as `.png` and `.svg`).
    pub plots: Vec<String>,
    /// The viewer files.
    pub viewers: Vec<String>,
}

/// Why a run directory was not written. Nothing of the target was changed.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The target is not something shoal may replace.
    #[error(transparent)]
    Refused(#[from] Refusal),
    /// A file could not be written.
    #[error("{}: cannot write: {source}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The error.
        source: io::Error,
    },
    /// A plot could not be drawn.
    #[error("{}: plotting: {message}", dir.display())]
    Plot {
        /// The run directory.
        dir: PathBuf,
        /// What the plotting library said.
        message: String,
    },
    /// The staged run could not be read back for the viewers.
    #[error(transparent)]
    ReadBack(RunDirError),
}

impl From<ViewerError> for WriteError {
    fn from(e: ViewerError) -> Self {
        match e {
            ViewerError::Read(e) => WriteError::ReadBack(e),
            ViewerError::Io { path, source } => WriteError::Io { path, source },
            ViewerError::Mcap { path, source } => WriteError::Io {
                path,
                source: io::Error::other(source.to_string()),
            },
        }
    }
}

/// A checked target for one run directory.
#[derive(Debug, Clone)]
pub struct RunWriter {
    target: PathBuf,
}

impl RunWriter {
    /// Checks that `dir` may receive a run ([`check_target`]): call it before
    /// running, so that a refusal costs nothing.
    pub fn prepare(dir: &Path) -> Result<RunWriter, WriteError> {
        check_target(dir)?;
        Ok(RunWriter {
            target: dir.to_path_buf(),
        })
    }

    /// The directory this writes.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Opens the staging directory for a run of `sc` in `world`, recorded
    /// every `every` steps, to be written with `opts`: `trace.csv` (and
    /// `detections.csv` with an fls sonar) are written into it as the run
    /// goes ([`Staged::recording`]); the trace is kept in memory as well
    /// only when there are plots to draw from it.
    pub fn start(
        &self,
        sc: &Scenario,
        world: &World,
        every: u64,
        opts: WriteOptions,
    ) -> Result<Staged, WriteError> {
        let dir = OutputDir::create(&self.target).map_err(|source| WriteError::Io {
            path: self.target.clone(),
            source,
        })?;
        // Unbuffered: the CSV sink writes a chunk's rows at a time.
        let open = |name: &str| {
            File::create(dir.path(name)).map_err(|source| WriteError::Io {
                path: self.target.join(name),
                source,
            })
        };
        let trace = open("trace.csv")?;
        let detections = has_fls(sc).then(|| open("detections.csv")).transpose()?;
        let schema = Schema::of(world);
        let names = crate::run::names(world);
        let csv =
            CsvSink::new(schema.clone(), names.clone(), trace, detections).map_err(|source| {
                WriteError::Io {
                    path: self.target.join("trace.csv"),
                    source,
                }
            })?;
        let plots =
            (opts.plots && sc.output.plots).then(|| Table::new(schema, names, every, PLOT_ROWS));
        Ok(Staged {
            target: self.target.clone(),
            dir,
            every,
            opts,
            files: Files { csv, plots },
        })
    }

    /// Writes the finished run of `sc` (the scenario exactly as run) with its
    /// plots and viewers as asked, staged, then moved into place: the trace
    /// from the run's table in memory.
    pub fn write(
        &self,
        run: &RunOutput,
        sc: &Scenario,
        opts: WriteOptions,
    ) -> Result<Written, WriteError> {
        let staged = OutputDir::create(&self.target).map_err(|source| WriteError::Io {
            path: self.target.clone(),
            source,
        })?;
        let put = Put {
            dir: &staged,
            target: &self.target,
        };
        put.file("trace.csv", trace_csv(&run.trace).as_bytes())?;
        let mut files = vec!["trace.csv".to_string()];
        if has_fls(sc) {
            put.file("detections.csv", detections_csv(&run.trace).as_bytes())?;
            files.push("detections.csv".to_string());
        }
        finish(&self.target, staged, files, run, sc, opts)
    }
}

/// A run directory being written: its staging directory, the trace's files
/// streaming into it, and the trace kept in memory for the plots.
pub struct Staged {
    target: PathBuf,
    dir: OutputDir,
    every: u64,
    opts: WriteOptions,
    files: Files,
}

/// The sinks a run's record goes to: the CSV files, and the table the plots
/// are drawn from when there are plots.
struct Files {
    csv: CsvSink<File>,
    plots: Option<Table>,
}

impl Sink for Files {
    fn trace(&mut self, chunk: &Chunk) -> Result<(), SinkError> {
        self.csv.trace(chunk)?;
        match &mut self.plots {
            Some(t) => Sink::trace(t, chunk),
            None => Ok(()),
        }
    }
    fn detections(&mut self, rows: &[DetectionRow]) -> Result<(), SinkError> {
        self.csv.detections(rows)?;
        match &mut self.plots {
            Some(t) => Sink::detections(t, rows),
            None => Ok(()),
        }
    }
}

impl Staged {
    /// The recording the run is given.
    pub fn recording(&mut self) -> Recording<'_> {
        Recording {
            every: self.every,
            sink: &mut self.files,
        }
    }

    /// Bytes of `trace.csv` and `detections.csv` written so far.
    pub fn bytes(&self) -> u64 {
        self.files.csv.bytes()
    }

    /// Closes the trace's files, writes the rest of the run directory for the
    /// finished run `done` of `sc` (summary, scenario, and the plots and
    /// viewers asked for at the start) and moves it into place.
    pub fn finish(self, sc: &Scenario, done: Finished) -> Result<Written, WriteError> {
        let Files { csv, plots } = self.files;
        let table =
            plots.unwrap_or_else(|| Table::empty(csv.schema().clone(), csv.names().to_vec()));
        let io = |name: &str| {
            let path = self.target.join(name);
            move |source| WriteError::Io { path, source }
        };
        let (trace, detections) = csv.finish().map_err(io("trace.csv"))?;
        sync(trace).map_err(io("trace.csv"))?;
        let mut files = vec!["trace.csv".to_string()];
        if let Some(d) = detections {
            sync(d).map_err(io("detections.csv"))?;
            files.push("detections.csv".to_string());
        }
        let run = RunOutput {
            trace: table,
            fleet: done.fleet,
            summary: done.summary,
        };
        finish(&self.target, self.dir, files, &run, sc, self.opts)
    }
}

/// Syncs a file to disk.
fn sync(f: File) -> io::Result<()> {
    f.sync_all()
}

/// The rest of a staged run directory after its trace files: the marker,
/// summary, scenario, plots and viewers; then it is moved into place.
fn finish(
    target: &Path,
    staged: OutputDir,
    mut files: Vec<String>,
    run: &RunOutput,
    sc: &Scenario,
    opts: WriteOptions,
) -> Result<Written, WriteError> {
    let put = Put {
        dir: &staged,
        target,
    };
    put.file(MARKER, target::marker_text().as_bytes())?;
    let json = serde_json::to_string_pretty(&run.summary).expect("a summary serialises");
    put.file("summary.json", json.as_bytes())?;
    files.push("summary.json".to_string());
    let toml = toml::to_string(sc).expect("a scenario serialises");
    put.file("scenario.toml", toml.as_bytes())?;
    files.push("scenario.toml".to_string());
    let mut plots = Vec::new();
    if opts.plots && sc.output.plots {
        plots = write_plots(&staged.path(""), sc, run).map_err(|e| WriteError::Plot {
            dir: target.to_path_buf(),
            message: e.to_string(),
        })?;
    }
    let viewers = viewers::write_viewers(
        &staged.path(""),
        Viewers {
            html: opts.html,
            mcap: opts.mcap,
        },
    )
    .map_err(|e| relocate(e.into(), &staged.path(""), target))?;
    // The target may have changed while the run went on: check it again.
    check_target(target)?;
    let dir = staged.commit().map_err(|source| WriteError::Io {
        path: target.to_path_buf(),
        source,
    })?;
    Ok(Written {
        dir,
        files,
        plots,
        viewers,
    })
}

/// Writes the run directory `dir` in one go: [`RunWriter::prepare`] then
/// [`RunWriter::write`].
pub fn write_run(
    dir: &Path,
    run: &RunOutput,
    sc: &Scenario,
    opts: WriteOptions,
) -> Result<Written, WriteError> {
    RunWriter::prepare(dir)?.write(run, sc, opts)
}

/// The staging directory, its errors naming the files where they were going.
struct Put<'a> {
    dir: &'a OutputDir,
    target: &'a Path,
}

impl Put<'_> {
    fn file(&self, name: &str, bytes: &[u8]) -> Result<(), WriteError> {
        self.dir
            .write(name, bytes)
            .map_err(|source| WriteError::Io {
                path: self.target.join(name),
                source,
            })
    }
}

/// Names a file of the staging directory by where it was going.
fn relocate(e: WriteError, staging: &Path, target: &Path) -> WriteError {
    let moved = |p: PathBuf| match p.strip_prefix(staging) {
        Ok(rest) => target.join(rest),
        Err(_) => p,
    };
    match e {
        WriteError::Io { path, source } => WriteError::Io {
            path: moved(path),
            source,
        },
        WriteError::ReadBack(mut r) => {
            r.file = moved(r.file);
            WriteError::ReadBack(r)
        }
        other => other,
    }
}

#[cfg(test)]
mod tests;
