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
//! let run = shoal::run::run(&sc, Some(100)).unwrap();
//! let written = writer.write(&run, &sc, WriteOptions::data_only()).unwrap();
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

use std::io;
use std::path::{Path, PathBuf};

use super::csv::write_trace_csv_vertical;
use super::run_dir::RunDirError;
use super::viewers::{self, ViewerError, Viewers};
use super::{OutputDir, write_detections_csv, write_trace_csv};
use crate::run::RunOutput;
use crate::scenario::Scenario;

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

    /// Writes the finished run of `sc` (the scenario exactly as run) with its
    /// plots and viewers as asked, staged, then moved into place.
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
        let put = Staged {
            dir: &staged,
            target: &self.target,
        };
        put.file(MARKER, target::marker_text().as_bytes())?;
        let files = write_data(run, sc, &put)?;
        let mut plots = Vec::new();
        if opts.plots && sc.output.plots {
            plots = write_plots(&staged.path(""), sc, run).map_err(|e| WriteError::Plot {
                dir: self.target.clone(),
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
        .map_err(|e| relocate(e.into(), &staged.path(""), &self.target))?;
        // The target may have changed while the run went on: check it again.
        check_target(&self.target)?;
        let dir = staged.commit().map_err(|source| WriteError::Io {
            path: self.target.clone(),
            source,
        })?;
        Ok(Written {
            dir,
            files,
            plots,
            viewers,
        })
    }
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
struct Staged<'a> {
    dir: &'a OutputDir,
    target: &'a Path,
}

impl Staged<'_> {
    fn file(&self, name: &str, bytes: &[u8]) -> Result<(), WriteError> {
        self.dir
            .write(name, bytes)
            .map_err(|source| WriteError::Io {
                path: self.target.join(name),
                source,
            })
    }
}

/// The data files: trace, detections (with an fls sonar), summary, scenario.
fn write_data(run: &RunOutput, sc: &Scenario, put: &Staged) -> Result<Vec<String>, WriteError> {
    let names = &run.summary.vehicles;
    let mut files = Vec::new();
    let trace = if run.vertical.is_empty() {
        write_trace_csv(&run.trace.rows, names)
    } else {
        write_trace_csv_vertical(&run.trace.rows, &run.vertical, names)
    };
    put.file("trace.csv", trace.as_bytes())?;
    files.push("trace.csv".to_string());
    if has_fls(sc) {
        let csv = write_detections_csv(&run.trace.detections, names);
        put.file("detections.csv", csv.as_bytes())?;
        files.push("detections.csv".to_string());
    }
    let json = serde_json::to_string_pretty(&run.summary).expect("a summary serialises");
    put.file("summary.json", json.as_bytes())?;
    files.push("summary.json".to_string());
    let toml = toml::to_string(sc).expect("a scenario serialises");
    put.file("scenario.toml", toml.as_bytes())?;
    files.push("scenario.toml".to_string());
    Ok(files)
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
