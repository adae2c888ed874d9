//! Command-line parsing (clap) and the subcommands.

#[macro_use]
mod out;
mod commands;
mod model_depth;
mod report;
mod signals;
mod steering_set;
mod summary;
mod sweep;
mod trace_size;

use clap::{Parser, Subcommand};
use shoal::output::viewers::Viewers;

/// shoal: formations of AUVs that keep station with forward-looking sonar.
///
/// With no command, runs the thesis scenario (`shoal run thesis`).
#[derive(Debug, Parser)]
#[command(name = "shoal", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

/// Scenario selection shared by the commands.
#[derive(Debug, clap::Args, Clone)]
pub struct ScenarioArgs {
    /// A scenario TOML file or a preset name (see `shoal presets`).
    #[arg(default_value = "thesis")]
    pub scenario: String,
    /// Override a scenario key by its dotted path, e.g. `--set current.north=0.2`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// What `shoal run` takes.
#[derive(Debug, clap::Args, Clone)]
pub struct RunArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Output directory (default: out/<scenario name>).
    #[arg(long, value_name = "DIR")]
    pub out: Option<std::path::PathBuf>,
    /// Record every Nth step in the trace (overrides output.record_every).
    #[arg(long, value_name = "N")]
    pub every: Option<u64>,
    /// Do not draw plots.
    #[arg(long)]
    pub no_plots: bool,
    /// Also write report.html: an interactive replay with linked plots.
    #[arg(long)]
    pub html: bool,
    /// Also write run.mcap for Foxglove.
    #[arg(long)]
    pub mcap: bool,
    /// Refuse the run when its trace files could grow past SIZE (e.g. 500MB, 2GiB).
    #[arg(long, value_name = "SIZE", value_parser = parse_bytes)]
    pub max_output: Option<u64>,
    /// Run even when the trace files could outgrow the free disk space (the
    /// estimate assumes the run goes on to its time limit).
    #[arg(long)]
    pub allow_large: bool,
}

impl RunArgs {
    /// `shoal run SCENARIO` with every flag at its default.
    fn of(scenario: &str) -> RunArgs {
        RunArgs {
            scenario: ScenarioArgs {
                scenario: scenario.into(),
                set: vec![],
            },
            out: None,
            every: None,
            no_plots: false,
            html: false,
            mcap: false,
            max_output: None,
            allow_large: false,
        }
    }

    /// The viewers asked for.
    fn viewers(&self) -> Viewers {
        Viewers {
            html: self.html,
            mcap: self.mcap,
        }
    }
}

/// A size in bytes as people type it: `500MB`, `2 GiB`, `1e9`.
fn parse_bytes(s: &str) -> Result<u64, String> {
    parse_size::parse_size(s).map_err(|e| format!("{e} (a size such as 500MB or 2GiB)"))
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scenario and write trace.csv, summary.json and plots.
    Run(RunArgs),
    /// Write the viewers for a finished run directory (report.html unless --mcap alone).
    Report {
        /// A run directory written by `shoal run`.
        dir: std::path::PathBuf,
        /// Write report.html.
        #[arg(long)]
        html: bool,
        /// Write run.mcap.
        #[arg(long)]
        mcap: bool,
    },
    /// Print each vehicle's model: A, B, open-loop poles, gains k, sliding surface S, steady turns.
    Model {
        #[command(flatten)]
        scenario: ScenarioArgs,
    },
    /// Validate a scenario without running it.
    Check {
        #[command(flatten)]
        scenario: ScenarioArgs,
    },
    /// Run a scenario many times: a grid of values, Monte Carlo draws, seeds;
    /// in parallel, resumable, shardable. Writes DIR/runs.csv and runs.parquet.
    Sweep(sweep::SweepArgs),
    /// Combine sweep directories (shards) into one table.
    Merge {
        /// The sweep directories.
        #[arg(required = true, value_name = "DIR")]
        dirs: Vec<std::path::PathBuf>,
        /// Where the merged table goes (a new directory, or an earlier merge of the same sweep).
        #[arg(long, value_name = "DIR")]
        out: std::path::PathBuf,
        /// Write the table even when runs are missing (a shard not run or not finished).
        #[arg(long)]
        allow_partial: bool,
        #[command(flatten)]
        plots: sweep::PlotArgs,
    },
    /// List the built-in scenarios.
    Presets,
    /// Print a built-in scenario as TOML, to copy and edit.
    Show {
        /// Preset name.
        preset: String,
    },
}

/// Parses the command line and runs; returns the process exit code: 0
/// success, 1 the simulation failed (diverged), 2 bad input or usage, 3 the
/// output could not be written, 128 + N interrupted by signal N (a sweep).
/// A closed standard output is not a failure.
pub fn main() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return code;
        }
    };
    let result = match cli.command {
        None => commands::run(&RunArgs::of("thesis")),
        Some(Command::Run(a)) => commands::run(&a),
        Some(Command::Report { dir, html, mcap }) => report::report(&dir, html, mcap),
        Some(Command::Model { scenario }) => commands::model(&scenario),
        Some(Command::Check { scenario }) => commands::check(&scenario),
        Some(Command::Sweep(a)) => sweep::sweep(&a),
        Some(Command::Merge {
            dirs,
            out,
            allow_partial,
            plots,
        }) => sweep::merge(&dirs, &out, allow_partial, &plots),
        Some(Command::Presets) => commands::presets(),
        Some(Command::Show { preset }) => commands::show(&preset),
    };
    match (result, out::failure()) {
        (Err(e), _) => {
            tell!("error: {}", e.message);
            e.code
        }
        (Ok(()), Some(why)) => {
            tell!("error: cannot write to standard output: {why}");
            commands::EXIT_IO
        }
        (Ok(()), None) => 0,
    }
}
