//! `shoal sweep` and `shoal merge`: many runs in parallel, committed in batches,
//! resumable, shardable.

use std::collections::HashMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use rayon::prelude::*;
use shoal::output::run_writer::{RunWriter, WriteOptions};
use shoal::output::sweep::{SweepDir, SweepDirError, read_sweep_file};
use shoal::output::sweep_plots;
use shoal::sweep::{
    Difference, Field, MAX_RUNS, Options, Outcome, Plan, PlanError, Point, Record, Row, SEED_KEY,
    SeedsUnused, Shard, Status, Sweep, SweepError, Table, Vary,
};

use shoal::scenario::Override;

use super::ScenarioArgs;
use super::commands::{Failure, bad_input, io_failure, overrides, source_text, write_failure};

/// A batch is committed when it holds this many runs or is this old.
const BATCH_RUNS: usize = 4096;
const BATCH_AGE: Duration = Duration::from_millis(500);
/// Plans of more runs than this say what they are before their values are
/// checked (about 25 microseconds a value).
const CHECK_QUIETLY: usize = 10_000;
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
    /// Keep every run as a run directory, its trace recording every Nth step,
    /// in DIR/traces/<run_id>/ (part of the sweep: a rerun must give the same N).
    #[arg(long, value_name = "N")]
    pub traces: Option<u64>,
    /// Run a sweep of more runs than the limit (100000).
    #[arg(long)]
    pub allow_large: bool,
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
    let args = parse(a)?;
    let sw = make(a, &args)?;
    // Everything is checked: from here on the directory exists.
    let (mut dir, done) =
        SweepDir::open(&a.out, &sw.record, args.shard).map_err(|e| dir_failure(e, "--out"))?;
    let (jobs, shard) = (args.jobs, args.shard);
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
    tell!(
        "sweep: {} runs{what}; {} done before, running {} on {jobs} thread{}",
        share.len(),
        share.len() - todo.len(),
        todo.len(),
        if jobs == 1 { "" } else { "s" }
    );
    super::signals::catch();
    let started = Instant::now();
    run_all(&sw, &todo, jobs, &mut dir, &mut rows, share.len())?;
    let wall = started.elapsed().as_secs_f64();
    if !todo.is_empty() {
        tell!(
            "sweep: ran {} runs in {wall:.2} s ({:.0} runs/s)",
            todo.len(),
            todo.len() as f64 / wall.max(1e-9)
        );
    }
    finish(&dir, &sw.plan.keys, &sw.plan.random, rows, &a.plots)
}

/// The flags read: overrides, specs, share, threads; the plan's size.
struct Parsed {
    sets: Vec<Override>,
    varies: Vec<Vary>,
    shard: Option<Shard>,
    jobs: usize,
    runs: Option<usize>,
}

/// Reads the flags and sizes the plan, at once, before anything is checked
/// or made (a plan above the limit is refused in [`make`], saying how large
/// it is).
fn parse(a: &SweepArgs) -> Result<Parsed, Failure> {
    let sets = overrides(&a.scenario)?;
    let varies = a
        .vary
        .iter()
        .map(|v| Vary::parse(v))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| bad_input(format!("--vary {e}")))?;
    let shard = a
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()
        .map_err(|e| bad_input(format!("--shard {e}")))?;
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
    let runs = Plan::size(&varies, a.seeds).map_err(|e| bad_input(plan_message(&e)))?;
    Ok(Parsed {
        sets,
        varies,
        shard,
        jobs,
        runs,
    })
}

/// The sweep, every value and plotted metric checked; says what it is, what
/// it leaves out, and whether its seeds matter.
fn make(a: &SweepArgs, p: &Parsed) -> Result<Sweep, Failure> {
    let plan = plan_line(&p.varies, a.seeds, p.runs);
    // Checking the values of a large plan takes a while: say what it is first.
    let early = p
        .runs
        .is_some_and(|n| n > CHECK_QUIETLY && (a.allow_large || n <= MAX_RUNS));
    if early {
        tell!("sweep: {plan}; checking the values");
    }
    let (text, source, name) = source_text(&a.scenario.scenario)?;
    let opts = Options {
        seeds: a.seeds,
        draw_seed: a.draw_seed,
        traces: a.traces,
        max_runs: if a.allow_large { usize::MAX } else { MAX_RUNS },
    };
    let sw = Sweep::new(&text, &source, &name, &p.sets, p.varies.clone(), opts).map_err(|e| match e {
        SweepError::Plan(PlanError::TooLarge { limit, .. }) => bad_input(format!(
            "the sweep has {plan}, more than the limit of {limit} (each run's row is kept in memory, about 10 kB, and each run takes a millisecond of a core or more): pass --allow-large to run it anyway"
        )),
        e => bad_input(sweep_message(&e)),
    })?;
    if !a.plots.no_plots
        && !a.plots.plot_metric.is_empty()
        && let Some(columns) = sw.columns()
    {
        sweep_plots::check_metric_names(&columns, &a.plots.plot_metric)
            .map_err(|e| bad_input(format!("--plot-metric {e}")))?;
    }
    if !early {
        tell!("sweep: {plan}");
    }
    for d in &sw.dropped {
        tell!("note: {}", d.note());
    }
    if let Some(w) = seed_warning(&sw, &name) {
        tell!("{w}");
    }
    Ok(sw)
}

/// What the plan is: its runs and how they come about.
fn plan_line(varies: &[Vary], seeds: usize, runs: Option<usize>) -> String {
    let mut parts: Vec<String> = varies
        .iter()
        .filter(|v| !v.is_random())
        .map(|v| format!("{} {} value{}", v.key, v.count(), plural(v.count())))
        .collect();
    let random: Vec<&str> = varies
        .iter()
        .filter(|v| v.is_random())
        .map(|v| v.key.as_str())
        .collect();
    if let Some(first) = varies.iter().find(|v| v.is_random()) {
        parts.push(format!(
            "{} {} draw{}",
            random.join(", "),
            first.count(),
            plural(first.count())
        ));
    }
    parts.push(format!("{seeds} seed{}", plural(seeds)));
    let runs = runs.map_or("more than 2^64".to_string(), |r| r.to_string());
    format!("{runs} runs ({})", parts.join(" x "))
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

/// A plan that cannot be made, in the words of the flags.
fn plan_message(e: &PlanError) -> String {
    match e {
        PlanError::Duplicate(k) => format!("--vary {k}: the key is varied twice"),
        PlanError::SeedTwice => {
            format!("--vary {SEED_KEY} and --seeds both set the seed; use one")
        }
        PlanError::DrawCounts(a, n, b, m) => format!(
            "random draws form one Monte Carlo axis and must draw the same number: --vary {a} draws {n}, --vary {b} draws {m}"
        ),
        PlanError::NoSeeds => "--seeds must be at least 1".to_string(),
        PlanError::TooLarge { runs, limit } => format!(
            "the sweep has {} runs, more than the limit of {limit} (each run's row is kept in memory, about 10 kB, and each run takes a millisecond of a core or more): pass --allow-large to run it anyway",
            runs.map_or("more than 2^64".to_string(), |r| r.to_string())
        ),
    }
}

/// A sweep that cannot be made, in the words of the flags.
fn sweep_message(e: &SweepError) -> String {
    match e {
        SweepError::Base(e) => super::commands::scenario_failure(e).message,
        SweepError::AlsoSet { key } => {
            format!("--vary {key}: the key is also given with --set; drop one")
        }
        SweepError::Plan(p) => plan_message(p),
        SweepError::Value {
            key,
            value,
            problem,
        } => format!("--vary {key} (value {value}): {}", problem.shown_for(key)),
    }
}

/// Seeds that change nothing: said once, before running, in the flags' words.
fn seed_warning(sw: &Sweep, name: &str) -> Option<String> {
    let why = shoal::sweep::seed_unused(name);
    Some(match sw.seeds_unused()? {
        SeedsUnused::Repeated { seeds } => format!(
            "warning: --seeds {seeds}: {why}, so the {seeds} seeds of each point are identical runs (--seeds 1 gives the same results)"
        ),
        SeedsUnused::Varied => format!(
            "warning: --vary {SEED_KEY}: {why}, so runs that differ only in their seed are identical"
        ),
    })
}

/// A sweep directory that cannot be used, in the words of the flags.
fn dir_failure(e: SweepDirError, flag: &str) -> Failure {
    match e {
        SweepDirError::Different { dir, difference } => bad_input(format!(
            "{} holds a different sweep: {}; rerun the earlier command to resume it, or choose another {flag}",
            dir.display(),
            changed(&difference)
        )),
        SweepDirError::NotASweep { dir } => bad_input(format!(
            "{} exists and is not a sweep directory; choose another {flag}",
            dir.display()
        )),
        e @ SweepDirError::Io { .. } => io_failure(e.to_string()),
        e @ (SweepDirError::BadRecord { .. } | SweepDirError::BadRow { .. }) => {
            bad_input(e.to_string())
        }
    }
}

/// The flag (or part of the scenario) a difference is in.
fn field_name(f: &Field) -> String {
    match f {
        Field::Scenario { key } => format!("the scenario's {key} (from the scenario or --set)"),
        Field::Vary => "--vary".into(),
        Field::Seeds => "--seeds".into(),
        Field::DrawSeed => "--draw-seed".into(),
        Field::Traces => "--traces".into(),
        Field::Shard => "--shard".into(),
        Field::Format => "the record's format (written by another version of shoal)".into(),
    }
}

/// `--vary was a=1,2, now a=1,3`.
fn changed(d: &Difference) -> String {
    format!("{} was {}, now {}", field_name(&d.field), d.old, d.new)
}

/// Runs the points in parallel, committing finished rows in batches.
fn run_all(
    sw: &Sweep,
    todo: &[&Point],
    jobs: usize,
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
        .map_err(|e| io_failure(format!("cannot start {jobs} threads: {e}")))?;
    let stop = AtomicBool::new(false);
    let root = dir.root().to_path_buf();
    let traces = dir.trace_dir("");
    let (tx, rx) = mpsc::channel::<Result<Row, Failure>>();
    let mut progress = Progress::new(share as u64, (share - todo.len()) as u64);
    let mut error: Option<Failure> = None;
    std::thread::scope(|s| {
        let stop = &stop;
        let traces = &traces;
        s.spawn(move || {
            pool.install(|| {
                todo.par_iter().for_each_with(tx, |tx, p| {
                    if stop.load(Ordering::Relaxed) || super::signals::caught().is_some() {
                        return;
                    }
                    let Outcome { row, trace } = sw.run(p);
                    // A kept run is a run directory, written as `shoal run` writes one.
                    let sent = match trace {
                        Some(t) => RunWriter::prepare(&traces.join(&row.id))
                            .and_then(|w| {
                                w.write(&t.output, &t.scenario, WriteOptions::data_only())
                            })
                            .map(|_| row)
                            .map_err(|e| write_failure(e, "--out")),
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
                    error.get_or_insert(io_failure(format!("{}: {e}", root.display())));
                }
                rows.append(&mut batch);
                since = Instant::now();
            }
            progress.tick();
        }
        if let Err(e) = dir.commit(&batch) {
            error.get_or_insert(io_failure(format!("{}: {e}", root.display())));
        }
        rows.append(&mut batch);
    });
    progress.finish();
    if let Some(e) = error {
        return Err(e);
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
    let status: Vec<String> = [
        Status::Ok,
        Status::NotConverged,
        Status::Diverged,
        Status::Invalid,
        Status::Failed,
    ]
    .into_iter()
    .map(|s| (s, count(s)))
    .filter(|&(s, n)| n > 0 || s == Status::Ok)
    .map(|(s, n)| format!("{n} {}", s.as_str()))
    .collect();
    let status = status.join(", ");
    let table = Table::new(keys, rows);
    dir.write_table(&table)
        .map_err(|e| dir_failure(e, "--out"))?;
    let mut plotted = Vec::new();
    if !plots.no_plots {
        let metrics = sweep_plots::select_metrics(&table, &plots.plot_metric)
            .map_err(|e| bad_input(format!("--plot-metric {e}")))?;
        plotted = sweep_plots::write_all(&dir.root().join("plots"), &table, random, &metrics)
            .map_err(|e| io_failure(format!("{}: plotting: {e}", dir.root().display())))?;
    }
    let plots = if plotted.is_empty() {
        String::new()
    } else {
        format!(", plots/{}", plotted.join(", plots/"))
    };
    say!(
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
        if bar.is_none() {
            // Plain lines from the start: a log shows the sweep began.
            tell!(
                "sweep: {before}/{total} runs ({:.0}%) at the start",
                100.0 * before as f64 / total.max(1) as f64
            );
        }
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
        tell!(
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

/// `shoal merge`: the rows of several sweep directories (shards) as one
/// table; refused when runs are missing unless `allow_partial`.
pub fn merge(
    dirs: &[PathBuf],
    out: &Path,
    allow_partial: bool,
    plots: &PlotArgs,
) -> Result<(), Failure> {
    let (record, inputs) = read_records(dirs)?;
    let varies = record
        .vary
        .iter()
        .map(|v| Vary::parse(v))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| bad_input(format!("sweep.json: vary {e}")))?;
    let keys: Vec<String> = varies.iter().map(|v| v.key.clone()).collect();
    let random: Vec<bool> = varies.iter().map(Vary::is_random).collect();
    let mut rows = collect_rows(&record, &inputs)?;
    // An earlier merge into `out` counts; nothing is made before the check.
    let earlier: std::collections::HashSet<usize> = if read_sweep_file(out)
        .map_err(|e| dir_failure(e, "--out"))?
        .is_some()
    {
        let (_, have) = SweepDir::open(out, &record, None).map_err(|e| dir_failure(e, "--out"))?;
        have.iter().map(|r| r.run).collect()
    } else {
        Default::default()
    };
    let whole = rows
        .iter()
        .map(|r| r.run)
        .chain(earlier.iter().copied())
        .collect::<std::collections::HashSet<_>>()
        .len();
    let missing = record.runs.saturating_sub(whole);
    if missing > 0 && !allow_partial {
        return Err(bad_input(format!(
            "merge: {whole} of {} runs, {missing} missing (a shard not run or not finished?): run the missing shards, or pass --allow-partial to write the partial table",
            record.runs
        )));
    }
    let (mut target, _) =
        SweepDir::open(out, &record, None).map_err(|e| dir_failure(e, "--out"))?;
    rows.retain(|r| !earlier.contains(&r.run));
    target
        .commit(&rows)
        .map_err(|e| io_failure(format!("{}: {e}", out.display())))?;
    let (_, rows) = SweepDir::open(out, &record, None).map_err(|e| dir_failure(e, "--out"))?;
    tell!(
        "merge: {} of {} runs from {} director{}{}",
        rows.len(),
        record.runs,
        dirs.len(),
        if dirs.len() == 1 { "y" } else { "ies" },
        if missing > 0 {
            format!("; {missing} runs missing (written as a partial table)")
        } else {
            String::new()
        }
    );
    finish(&target, &keys, &random, rows, plots)
}

/// A directory to merge and the share it ran.
type Input<'a> = (&'a Path, Option<Shard>);

/// The directories' common sweep record, and each directory's share.
fn read_records(dirs: &[PathBuf]) -> Result<(Record, Vec<Input<'_>>), Failure> {
    let mut record: Option<(Record, &Path)> = None;
    let mut inputs = Vec::new();
    for d in dirs {
        let f = read_sweep_file(d)
            .map_err(|e| dir_failure(e, "directory"))?
            .ok_or_else(|| {
                bad_input(format!(
                    "{}: not a sweep directory (no sweep.json)",
                    d.display()
                ))
            })?;
        match &record {
            None => record = Some((f.record.clone(), d)),
            Some((r, first)) => {
                if let Some(diff) = r.difference(&f.record) {
                    return Err(bad_input(format!(
                        "{} and {} are different sweeps: {} is {} in the first, {} in the second",
                        first.display(),
                        d.display(),
                        field_name(&diff.field),
                        diff.old,
                        diff.new
                    )));
                }
            }
        }
        let shard = f
            .shard
            .as_deref()
            .map(Shard::parse)
            .transpose()
            .map_err(|e| bad_input(format!("{}/sweep.json: shard {e}", d.display())))?;
        inputs.push((d.as_path(), shard));
    }
    let (record, _) = record.ok_or_else(|| bad_input("merge needs at least one directory"))?;
    Ok((record, inputs))
}

/// Every run of the directories once, in run order (a run found twice must
/// be the same row).
fn collect_rows(record: &Record, inputs: &[Input<'_>]) -> Result<Vec<Row>, Failure> {
    let mut by_run: HashMap<usize, (Row, &Path)> = HashMap::new();
    for (d, shard) in inputs {
        let (_, rows) =
            SweepDir::open(d, record, *shard).map_err(|e| dir_failure(e, "directory"))?;
        for r in rows {
            match by_run.get(&r.run) {
                Some((have, from)) if *have != r => {
                    return Err(bad_input(format!(
                        "run {} differs between {} and {}",
                        r.run,
                        from.display(),
                        d.display()
                    )));
                }
                Some(_) => {}
                None => {
                    by_run.insert(r.run, (r, d));
                }
            }
        }
    }
    let mut rows: Vec<Row> = by_run.into_values().map(|(r, _)| r).collect();
    rows.sort_by_key(|r| r.run);
    Ok(rows)
}
