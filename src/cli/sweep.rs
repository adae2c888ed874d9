//! `shoal sweep` and `shoal merge`: many runs in parallel, committed in batches,
//! resumable, shardable.

use std::collections::HashMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use rayon::prelude::*;
use shoal::output::sweep::{SweepDir, read_sweep_file};
use shoal::output::{self, sweep_plots, write_atomic};
use shoal::sweep::{Outcome, Point, Record, Row, Shard, Status, Sweep, Table, Vary};

use super::ScenarioArgs;
use super::commands::{Failure, bad_input, failed, overrides, source_text};

/// A batch is committed when it holds this many runs or is this old.
const BATCH_RUNS: usize = 4096;
const BATCH_AGE: Duration = Duration::from_millis(500);
/// Plain progress lines (not on a terminal) every this often.
const PLAIN_EVERY: Duration = Duration::from_secs(5);

/// The `sweep` flags.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Directory for runs.csv, runs.parquet, plots (rerun to resume).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Vary a key: a list `a,b,c`, a range `start:stop:count`, or random draws
    /// `uniform(low,high)*N` / `normal(mean,std_dev)*N`. Several form a grid.
    #[arg(long, value_name = "KEY=SPEC")]
    pub vary: Vec<String>,
    /// Runs per point, with seeds simulation.seed, simulation.seed + 1, ...
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seeds: usize,
    /// Seed of the random draws (default: the scenario's simulation.seed).
    #[arg(long, value_name = "S")]
    pub draw_seed: Option<u64>,
    /// Parallel runs (default: all cores).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Run only the K-th of N shares of the runs (1 <= K <= N).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Keep a trace of every run, recording every Nth step, in DIR/traces/<run_id>.csv.
    #[arg(long, value_name = "N")]
    pub traces: Option<u64>,
    #[command(flatten)]
    pub plots: PlotArgs,
}

/// Plot choices shared by `sweep` and `merge`.
#[derive(Debug, clap::Args)]
pub struct PlotArgs {
    /// A metric (column of runs.csv) to plot; repeat for several (default: those that vary).
    #[arg(long, value_name = "COLUMN")]
    pub plot_metric: Vec<String>,
    /// Do not draw plots.
    #[arg(long)]
    pub no_plots: bool,
}

pub fn sweep(a: &SweepArgs) -> Result<(), Failure> {
    let sets = overrides(&a.scenario)?;
    let varies = a
        .vary
        .iter()
        .map(|v| Vary::parse(v))
        .collect::<Result<Vec<_>, _>>()
        .map_err(bad_input)?;
    let shard = a
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()
        .map_err(bad_input)?;
    let jobs = match a.jobs {
        Some(0) => return Err(bad_input("--jobs must be at least 1")),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    if a.traces == Some(0) {
        return Err(bad_input(
            "--traces must be at least 1 (record every Nth step)",
        ));
    }
    let (text, source, name) = source_text(&a.scenario.scenario)?;
    let sw = Sweep::new(&text, &source, &name, &sets, varies, a.seeds, a.draw_seed)
        .map_err(bad_input)?;
    // Everything is checked: from here on the directory exists.
    let (mut dir, done) = SweepDir::open(&a.out, &sw.record, shard).map_err(bad_input)?;
    let ids: HashMap<&str, usize> = sw
        .plan
        .points
        .iter()
        .map(|p| (p.id.as_str(), p.index))
        .collect();
    let mut rows: Vec<Row> = done
        .into_iter()
        .filter(|r| ids.get(r.id.as_str()) == Some(&r.run))
        .collect();
    let finished: std::collections::HashSet<usize> = rows.iter().map(|r| r.run).collect();
    let share: Vec<&Point> = sw.plan.share(shard).collect();
    let todo: Vec<&Point> = share
        .iter()
        .copied()
        .filter(|p| !finished.contains(&p.index))
        .collect();
    let what = shard.map_or(String::new(), |s| {
        format!(" (shard {s}: {} of {})", share.len(), sw.plan.points.len())
    });
    eprintln!(
        "sweep: {} runs{what}; {} done before, running {} on {jobs} thread{}",
        share.len(),
        share.len() - todo.len(),
        todo.len(),
        if jobs == 1 { "" } else { "s" }
    );
    super::signals::catch();
    let started = Instant::now();
    run_all(&sw, &todo, jobs, a.traces, &mut dir, &mut rows, share.len())?;
    let wall = started.elapsed().as_secs_f64();
    if !todo.is_empty() {
        eprintln!(
            "sweep: ran {} runs in {wall:.2} s ({:.0} runs/s)",
            todo.len(),
            todo.len() as f64 / wall.max(1e-9)
        );
    }
    finish(&dir, &sw.plan.keys, &sw.plan.random, rows, &a.plots)
}

/// Runs the points in parallel, committing finished rows in batches.
fn run_all(
    sw: &Sweep,
    todo: &[&Point],
    jobs: usize,
    traces: Option<u64>,
    dir: &mut SweepDir,
    rows: &mut Vec<Row>,
    share: usize,
) -> Result<(), Failure> {
    if todo.is_empty() {
        return Ok(());
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| failed(format!("cannot start {jobs} threads: {e}")))?;
    let stop = AtomicBool::new(false);
    let root = dir.root().to_path_buf();
    let (tx, rx) = mpsc::channel::<Result<Row, String>>();
    let mut progress = Progress::new(share as u64, (share - todo.len()) as u64);
    let mut error: Option<String> = None;
    std::thread::scope(|s| {
        let stop = &stop;
        let root = &root;
        s.spawn(move || {
            pool.install(|| {
                todo.par_iter().for_each_with(tx, |tx, p| {
                    if stop.load(Ordering::Relaxed) || super::signals::caught().is_some() {
                        return;
                    }
                    let Outcome { row, trace } = sw.run(p, traces);
                    let sent = match trace {
                        Some((t, names)) => {
                            let csv = output::write_trace_csv(&t, &names);
                            let path = root.join("traces").join(format!("{}.csv", row.id));
                            std::fs::create_dir_all(root.join("traces"))
                                .and_then(|_| write_atomic(&path, csv.as_bytes()))
                                .map(|_| row)
                                .map_err(|e| format!("{}: {e}", path.display()))
                        }
                        None => Ok(row),
                    };
                    let _ = tx.send(sent);
                })
            })
        });
        let mut batch: Vec<Row> = Vec::new();
        let mut since = Instant::now();
        loop {
            match rx.recv_timeout(Duration::from_millis(100)) {
                Ok(Ok(row)) => {
                    batch.push(row);
                    progress.inc();
                }
                Ok(Err(e)) => {
                    stop.store(true, Ordering::Relaxed);
                    error.get_or_insert(e);
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {}
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            }
            if !batch.is_empty() && (batch.len() >= BATCH_RUNS || since.elapsed() >= BATCH_AGE) {
                if let Err(e) = dir.commit(&batch) {
                    stop.store(true, Ordering::Relaxed);
                    error.get_or_insert(format!("{}: {e}", root.display()));
                }
                rows.append(&mut batch);
                since = Instant::now();
            }
            progress.tick();
        }
        if let Err(e) = dir.commit(&batch) {
            error.get_or_insert(format!("{}: {e}", root.display()));
        }
        rows.append(&mut batch);
    });
    progress.finish();
    if let Some(e) = error {
        return Err(failed(e));
    }
    if let Some(sig) = super::signals::caught() {
        let left = share - rows.len();
        return Err(Failure {
            message: format!(
                "interrupted: every finished run is committed ({} of {share}, {left} left); rerun the same command to resume",
                rows.len()
            ),
            code: 128 + sig,
        });
    }
    Ok(())
}

/// Writes the table and plots and prints what was done.
fn finish(
    dir: &SweepDir,
    keys: &[String],
    random: &[bool],
    rows: Vec<Row>,
    plots: &PlotArgs,
) -> Result<(), Failure> {
    let count = |s: Status| rows.iter().filter(|r| r.status == s).count();
    let (ok, diverged, invalid) = (
        count(Status::Ok),
        count(Status::Diverged),
        count(Status::Invalid),
    );
    let table = Table::new(keys, rows);
    dir.write_table(&table).map_err(failed)?;
    let mut plotted = Vec::new();
    if !plots.no_plots {
        let metrics = sweep_plots::select_metrics(&table, &plots.plot_metric).map_err(bad_input)?;
        plotted = sweep_plots::write_all(&dir.root().join("plots"), &table, random, &metrics)
            .map_err(|e| failed(format!("plotting: {e}")))?;
    }
    let mut status = format!("{ok} ok");
    if diverged > 0 {
        status.push_str(&format!(", {diverged} diverged"));
    }
    if invalid > 0 {
        status.push_str(&format!(", {invalid} invalid"));
    }
    let plots = if plotted.is_empty() {
        String::new()
    } else {
        format!(", plots/{}", plotted.join(", plots/"))
    };
    println!(
        "{} runs ({status}), {} columns; wrote {}/: runs.csv, runs.parquet{plots}",
        table.len(),
        table.columns.len(),
        dir.root().display()
    );
    Ok(())
}

/// Progress: a bar on a terminal, plain lines otherwise.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
    total: u64,
    before: u64,
    done: u64,
    started: Instant,
    last_line: Instant,
}

impl Progress {
    fn new(total: u64, before: u64) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::new(total);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:40.cyan/blue} {pos}/{len} runs  {rate}  {elapsed} elapsed, {eta} left",
                )
                .expect("a valid template")
                .with_key(
                    "rate",
                    |s: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                        let _ = write!(w, "{:.0} runs/s", s.per_sec());
                    },
                ),
            );
            b.set_position(before);
            b.reset_eta();
            b
        });
        Progress {
            bar,
            total,
            before,
            done: 0,
            started: Instant::now(),
            last_line: Instant::now(),
        }
    }

    fn inc(&mut self) {
        self.done += 1;
        if let Some(b) = &self.bar {
            b.inc(1);
        }
    }

    fn tick(&mut self) {
        if self.bar.is_none() && self.last_line.elapsed() >= PLAIN_EVERY {
            self.line();
            self.last_line = Instant::now();
        }
    }

    fn line(&self) {
        let pos = self.before + self.done;
        let t = self.started.elapsed().as_secs_f64();
        let rate = self.done as f64 / t.max(1e-9);
        let left = (self.total - pos) as f64 / rate.max(1e-9);
        eprintln!(
            "sweep: {pos}/{} runs ({:.0}%), {rate:.0} runs/s, about {left:.0} s left",
            self.total,
            100.0 * pos as f64 / self.total.max(1) as f64
        );
    }

    fn finish(&self) {
        match &self.bar {
            Some(b) => b.finish(),
            None => self.line(),
        }
    }
}

/// `shoal merge`: the rows of several sweep directories (shards) as one table.
pub fn merge(dirs: &[PathBuf], out: &Path, plots: &PlotArgs) -> Result<(), Failure> {
    let mut record: Option<(Record, &Path)> = None;
    let mut inputs = Vec::new();
    for d in dirs {
        let f = read_sweep_file(d).map_err(bad_input)?.ok_or_else(|| {
            bad_input(format!(
                "{}: not a sweep directory (no sweep.json)",
                d.display()
            ))
        })?;
        match &record {
            None => record = Some((f.record.clone(), d)),
            Some((r, first)) if *r != f.record => {
                return Err(bad_input(format!(
                    "{} and {} are different sweeps (scenario, --vary, --seeds or --draw-seed differ)",
                    first.display(),
                    d.display()
                )));
            }
            Some(_) => {}
        }
        let shard = f
            .shard
            .as_deref()
            .map(Shard::parse)
            .transpose()
            .map_err(bad_input)?;
        inputs.push((d, shard));
    }
    let (record, _) = record.ok_or_else(|| bad_input("merge needs at least one directory"))?;
    let varies = record
        .vary
        .iter()
        .map(|v| Vary::parse(v))
        .collect::<Result<Vec<_>, _>>()
        .map_err(bad_input)?;
    let keys: Vec<String> = varies.iter().map(|v| v.key.clone()).collect();
    let random: Vec<bool> = varies.iter().map(Vary::is_random).collect();
    let mut by_run: HashMap<usize, (Row, &Path)> = HashMap::new();
    for (d, shard) in &inputs {
        let (_, rows) = SweepDir::open(d, &record, *shard).map_err(bad_input)?;
        for r in rows {
            if let Some((have, from)) = by_run.get(&r.run) {
                if *have != r {
                    return Err(failed(format!(
                        "run {} differs between {} and {}",
                        r.run,
                        from.display(),
                        d.display()
                    )));
                }
                continue;
            }
            by_run.insert(r.run, (r, d));
        }
    }
    let (mut target, have) = SweepDir::open(out, &record, None).map_err(bad_input)?;
    let have: std::collections::HashSet<usize> = have.iter().map(|r| r.run).collect();
    let mut rows: Vec<Row> = by_run.into_values().map(|(r, _)| r).collect();
    rows.sort_by_key(|r| r.run);
    let new: Vec<Row> = rows
        .iter()
        .filter(|r| !have.contains(&r.run))
        .cloned()
        .collect();
    target
        .commit(&new)
        .map_err(|e| failed(format!("{}: {e}", out.display())))?;
    let (_, rows) = SweepDir::open(out, &record, None).map_err(bad_input)?;
    let missing = record.runs.saturating_sub(rows.len());
    eprintln!(
        "merge: {} of {} runs from {} director{}{}",
        rows.len(),
        record.runs,
        dirs.len(),
        if dirs.len() == 1 { "y" } else { "ies" },
        if missing > 0 {
            format!("; {missing} runs missing (a shard not run or not finished?)")
        } else {
            String::new()
        }
    );
    finish(&target, &keys, &random, rows, plots)
}
