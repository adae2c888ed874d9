//! `shoal sweep` and `shoal merge` as a user runs them: the same table whatever
//! the thread count or sharding, resume after a kill, clear errors.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn shoal(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args(args)
        .output()
        .expect("shoal runs")
}

fn ok(args: &[&str]) -> Output {
    let o = shoal(args);
    assert!(
        o.status.success(),
        "shoal {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn path(d: &Path) -> &str {
    d.to_str().unwrap()
}

/// A small grid with a Monte Carlo axis and seeds: 3 x 4 x 2 = 24 runs.
const GRID: [&str; 8] = [
    "--vary",
    "current.north=0,0.1,0.2",
    "--vary",
    "vehicles.follower.follow.range_m=uniform(6,14)*4",
    "--seeds",
    "2",
    "--no-plots",
    "thesis",
];

fn sweep(out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["sweep", "--out", path(out)];
    args.extend(GRID);
    args.extend(extra);
    ok(&args)
}

#[test]
fn same_table_from_one_thread_two_threads_and_two_merged_shards() {
    let tmp = tempfile::tempdir().unwrap();
    let one = tmp.path().join("one");
    let two = tmp.path().join("two");
    sweep(&one, &["--jobs", "1"]);
    sweep(&two, &["--jobs", "2"]);
    let csv = read(&one.join("runs.csv"));
    assert_eq!(csv, read(&two.join("runs.csv")));
    assert_eq!(
        std::fs::read(one.join("runs.parquet")).unwrap(),
        std::fs::read(two.join("runs.parquet")).unwrap()
    );
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 24);
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(
        &header[..7],
        &[
            "run",
            "run_id",
            "current.north",
            "vehicles.follower.follow.range_m",
            "seed",
            "status",
            "error"
        ]
    );
    assert!(header.contains(&"followers.follower.after_convergence.range_rms_error_m"));
    // Shards: each holds its share; merged they are the whole table.
    let s1 = tmp.path().join("s1");
    let s2 = tmp.path().join("s2");
    sweep(&s1, &["--shard", "1/2", "--jobs", "1"]);
    sweep(&s2, &["--shard", "2/2", "--jobs", "2"]);
    assert_eq!(read(&s1.join("runs.csv")).lines().count(), 1 + 12);
    let merged = tmp.path().join("merged");
    let o = ok(&[
        "merge",
        path(&s2),
        path(&s1),
        "--out",
        path(&merged),
        "--no-plots",
    ]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("24 of 24 runs"));
    assert_eq!(read(&merged.join("runs.csv")), csv);
    assert_eq!(
        std::fs::read(merged.join("runs.parquet")).unwrap(),
        std::fs::read(one.join("runs.parquet")).unwrap()
    );
    // One shard alone merges only when a partial table is asked for.
    let half = tmp.path().join("half");
    let o = ok(&[
        "merge",
        path(&s1),
        "--out",
        path(&half),
        "--no-plots",
        "--allow-partial",
    ]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("12 runs missing"));
}

#[test]
fn a_rerun_skips_finished_runs_and_a_different_sweep_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sw");
    sweep(&out, &[]);
    let before = read(&out.join("runs.csv"));
    let o = sweep(&out, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("24 done before, running 0"), "{err}");
    assert_eq!(read(&out.join("runs.csv")), before);
    let o = shoal(&[
        "sweep",
        "--out",
        path(&out),
        "--vary",
        "current.north=0,0.3",
        "thesis",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("holds a different sweep"), "{err}");
}

/// Runs of the sweep that have been committed so far.
fn committed(out: &Path) -> usize {
    let Ok(dir) = std::fs::read_dir(out.join("parts")) else {
        return 0;
    };
    dir.filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "jsonl"))
        .map(|p| read(&p).lines().count())
        .sum()
}

#[test]
fn a_killed_sweep_resumes_and_completes_the_same_table() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("killed");
    let args: Vec<String> = [
        "sweep",
        "--out",
        path(&out),
        "--vary",
        "current.north=0:0.3:3000",
        "--jobs",
        "1",
        "--no-plots",
        "thesis",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let mut child = Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Kill it once a first batch is committed.
    let t0 = Instant::now();
    while committed(&out) == 0 {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no batch committed"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "finished before a kill"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let kept = committed(&out);
    assert!(
        kept > 0 && kept < 3000,
        "interrupted mid-way, {kept} runs kept"
    );
    assert!(
        !out.join("runs.csv").exists(),
        "no table from a killed sweep"
    );
    let argv: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = ok(&argv);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(&format!("{kept} done before, running {}", 3000 - kept)),
        "{err}"
    );
    let resumed = read(&out.join("runs.csv"));
    // The same sweep run without a break.
    let whole: PathBuf = tmp.path().join("whole");
    let mut a = argv.clone();
    a[2] = path(&whole);
    a[6] = "2";
    ok(&a);
    assert_eq!(resumed, read(&whole.join("runs.csv")));
    assert_eq!(resumed.lines().count(), 3001);
}

#[test]
fn bad_specs_fail_with_one_line_and_leave_no_directory() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("never");
    let cases: [(&[&str], &str); 8] = [
        (
            &["--vary", "current.north=0:1"],
            "a range is start:stop:count",
        ),
        (
            &["--vary", "current.north=uniform(1,0)*5"],
            "needs low < high",
        ),
        (
            &["--vary", "current.north=gauss(0,1)*5"],
            "unknown draw 'gauss(...)'",
        ),
        (&["--vary", "current.nort=0,1"], "--vary current.nort"),
        (
            &["--vary", "simulation.dt_s=0.1,-0.1"],
            "--vary simulation.dt_s (value -0.1)",
        ),
        (
            &[
                "--vary",
                "current.north=uniform(0,1)*3",
                "--vary",
                "current.east=normal(0,1)*4",
            ],
            "must draw the same number",
        ),
        (
            &["--vary", "current.north=0,1", "--set", "current.north=1"],
            "also given with --set",
        ),
        (&["--shard", "3/2"], "--shard '3/2': need 1 <= K <= N"),
    ];
    for (extra, want) in cases {
        let mut args = vec!["sweep", "thesis", "--out", path(&out)];
        args.extend(extra);
        let o = shoal(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(!out.exists(), "{args:?} left a directory");
    }
}

#[test]
fn traces_are_opt_in_and_decimated() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("tr");
    ok(&[
        "sweep",
        "thesis",
        "--out",
        path(&out),
        "--vary",
        "current.north=0,0.1",
        "--traces",
        "100",
    ]);
    let csv = read(&out.join("runs.csv"));
    let id = csv.lines().nth(1).unwrap().split(',').nth(1).unwrap();
    let trace = read(&out.join("traces").join(id).join("trace.csv"));
    // 8690 steps recorded every 100th: steps 0, 100, ..., 8600, two vehicles.
    assert_eq!(trace.lines().count(), 1 + 87 * 2);
    assert!(out.join("plots/vs_current_north.png").exists());
    let plain = tmp.path().join("plain");
    ok(&[
        "sweep",
        "thesis",
        "--out",
        path(&plain),
        "--vary",
        "current.north=0",
        "--no-plots",
    ]);
    assert!(!plain.join("traces").exists());
}

#[test]
fn monte_carlo_draws_are_reproducible_from_the_draw_seed() {
    let tmp = tempfile::tempdir().unwrap();
    let column = |out: &Path| -> Vec<f64> {
        read(&out.join("runs.csv"))
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
            .collect()
    };
    let mc = |name: &str, extra: &[&str]| -> PathBuf {
        let out = tmp.path().join(name);
        let mut args = vec![
            "sweep",
            "thesis",
            "--out",
            path(&out),
            "--vary",
            "current.north=uniform(0,0.3)*5",
            "--vary",
            "vehicles.follower.follow.range_m=normal(10,1)*5",
        ];
        args.extend(extra);
        ok(&args);
        out
    };
    let a = mc("a", &[]);
    let b = mc("b", &["--no-plots"]);
    let c = mc("c", &["--draw-seed", "9", "--no-plots"]);
    let d = mc("d", &["--set", "simulation.seed=9", "--no-plots"]);
    assert_eq!(column(&a), column(&b));
    assert_ne!(column(&a), column(&c));
    assert_eq!(
        column(&c),
        column(&d),
        "the draw seed defaults to simulation.seed"
    );
    assert!(column(&a).iter().all(|x| (0.0..0.3).contains(x)));
    assert!(a.join("plots/scatter.png").exists());
    assert!(a.join("plots/vs_current_north.png").exists());
}

/// SIGTERM (what a batch scheduler sends at its time limit) stops a sweep with
/// every finished run committed, and the rerun completes the same table.
#[cfg(unix)]
#[test]
fn a_terminated_sweep_commits_what_finished_and_resumes() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("term");
    let argv = [
        "sweep",
        "--out",
        path(&out),
        "--vary",
        "current.north=0:0.3:3000",
        "--jobs",
        "1",
        "--no-plots",
        "thesis",
    ];
    let child = Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args(argv)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while committed(&out) == 0 {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no batch committed"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    // SAFETY: sends a signal to our own child.
    assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGTERM) }, 0);
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(128 + libc::SIGTERM), "{err}");
    let kept = committed(&out);
    assert!(kept > 0 && kept < 3000, "{kept}");
    assert!(
        err.contains(&format!("every finished run is committed ({kept} of 3000")),
        "{err}"
    );
    let o = ok(&argv);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains(&format!("{kept} done before")), "{err}");
    let whole = tmp.path().join("whole");
    let mut a = argv;
    a[2] = path(&whole);
    ok(&a);
    assert_eq!(read(&out.join("runs.csv")), read(&whole.join("runs.csv")));
}

fn err_of(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `formation.*` keys vary the template before it is expanded.
#[test]
fn sweep_varies_a_formation_key() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("f");
    let o = ok(&[
        "sweep",
        "wedge-5-ideal",
        "--out",
        path(&out),
        "--vary",
        "formation.spacing_m=8,12",
        "--set",
        "simulation.duration_s=20",
        "--no-plots",
    ]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("2 runs (2 ok)"));
    let csv = read(&out.join("runs.csv"));
    let lines: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    let col = |name: &str| lines[0].iter().position(|c| *c == name).unwrap();
    let range = col("followers.f1.initial_range_m");
    let r: Vec<f64> = lines[1..]
        .iter()
        .map(|l| l[range].parse().unwrap())
        .collect();
    assert!(
        (r[0] - 8.0).abs() < 1e-9 && (r[1] - 12.0).abs() < 1e-9,
        "{r:?}"
    );
}

/// A gate run of a scenario written for the fls leaves out its tracker, and
/// says so.
#[test]
fn sweep_varies_the_sonar_kind_of_a_scenario_written_for_the_fls() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("k");
    let o = ok(&[
        "sweep",
        "thesis-sonar",
        "--out",
        path(&out),
        "--vary",
        "vehicles.follower.sonar.kind=gate,fls",
        "--no-plots",
    ]);
    let err = err_of(&o);
    assert!(
        err.contains("note: vehicles.follower.tracker applies only to sonar.kind = \"fls\": left out of the runs where vehicles.follower.sonar.kind is \"gate\""),
        "{err}"
    );
    let csv = read(&out.join("runs.csv"));
    assert!(
        csv.contains(",gate,2005,ok,") && csv.contains(",fls,2005,ok,"),
        "{csv}"
    );
}

/// A follower that never converges: status `not-converged`, `converged`
/// false; track losses are a count.
#[test]
fn a_never_converging_follower_is_a_not_converged_run() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("nc");
    let o = ok(&[
        "sweep",
        "thesis-sonar",
        "--out",
        path(&out),
        "--vary",
        "metrics.converge_tol_m=0.1,0",
        "--no-plots",
    ]);
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("2 runs (1 ok, 1 not-converged)"),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    let csv = read(&out.join("runs.csv"));
    let lines: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    let col = |name: &str| {
        lines[0]
            .iter()
            .position(|c| *c == name)
            .unwrap_or_else(|| panic!("no {name} in {:?}", lines[0]))
    };
    let (status, conv) = (col("status"), col("followers.follower.converged"));
    assert_eq!((lines[1][status], lines[1][conv]), ("ok", "true"));
    assert_eq!(
        (lines[2][status], lines[2][conv]),
        ("not-converged", "false")
    );
    let losses = col("followers.follower.sonar.track_loss_count");
    assert!(lines[1][losses].parse::<u64>().is_ok());
}

/// A sweep of a billion runs is refused at once, before anything is made,
/// and says how many runs it has.
#[test]
fn a_huge_sweep_is_refused_at_once_unless_allowed() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("huge");
    let t0 = Instant::now();
    let o = shoal(&[
        "sweep",
        "thesis",
        "--out",
        path(&out),
        "--vary",
        "current.north=0:1:1000000000",
    ]);
    assert!(t0.elapsed() < Duration::from_secs(10));
    let err = err_of(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.starts_with(
            "error: the sweep has 1000000000 runs (current.north 1000000000 values x 1 seed), more than the limit of 100000"
        ),
        "{err}"
    );
    assert!(err.contains("pass --allow-large"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(!out.exists());
    // The flag itself is accepted.
    let o = ok(&[
        "sweep",
        "thesis",
        "--out",
        path(&out),
        "--allow-large",
        "--no-plots",
    ]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("1 runs (1 ok)"));
}

/// Progress shows from the start: the plan's size first, then a line at the
/// start of the runs (a log file shows the sweep began).
#[test]
fn sweep_progress_starts_with_the_plan_size() {
    let tmp = tempfile::tempdir().unwrap();
    let o = sweep(&tmp.path().join("p"), &[]);
    let err = err_of(&o);
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(
        lines[0],
        "sweep: 24 runs (current.north 3 values x vehicles.follower.follow.range_m 4 draws x 2 seeds)"
    );
    let start = lines
        .iter()
        .position(|l| *l == "sweep: 0/24 runs (0%) at the start");
    let done = lines
        .iter()
        .position(|l| l.starts_with("sweep: 24/24 runs (100%)"));
    assert!(start.is_some() && start < done, "{err}");
}

/// A misspelt `--plot-metric` is refused before anything runs.
#[test]
fn plot_metric_is_checked_before_running() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("pm");
    let o = shoal(&[
        "sweep",
        "thesis",
        "--out",
        path(&out),
        "--vary",
        "current.north=0,0.1",
        "--plot-metric",
        "nosuchcolumn",
    ]);
    let err = err_of(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--plot-metric nosuchcolumn: no numeric column"),
        "{err}"
    );
    assert!(!err.contains("running"), "nothing ran: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(!out.exists());
    // A metric only runs that converge have is known before running too.
    ok(&[
        "sweep",
        "thesis",
        "--out",
        path(&out),
        "--vary",
        "current.north=0,0.1",
        "--plot-metric",
        "followers.follower.after_convergence.range_rms_error_m",
    ]);
}

/// `--traces` is part of the sweep: resuming with it added would trace only
/// the new runs, so it is refused as a changed command.
#[test]
fn resuming_with_traces_added_is_refused_as_a_changed_command() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("t");
    let base = [
        "sweep",
        "thesis",
        "--out",
        path(&out),
        "--vary",
        "current.north=0,0.1",
        "--no-plots",
    ];
    ok(&base);
    let mut traced = base.to_vec();
    traced.extend(["--traces", "100"]);
    let o = shoal(&traced);
    let err = err_of(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--traces was off, now 100"), "{err}");
    assert!(!out.join("traces").exists());
}

/// A changed command into the same directory says what it was and what it is.
#[test]
fn a_changed_sweep_says_the_old_value_beside_the_new() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("c");
    ok(&[
        "sweep",
        "thesis",
        "--out",
        path(&out),
        "--vary",
        "current.north=0,0.1",
        "--no-plots",
    ]);
    let o = shoal(&[
        "sweep",
        "thesis",
        "--out",
        path(&out),
        "--vary",
        "current.north=0,0.3",
        "--no-plots",
    ]);
    let err = err_of(&o);
    assert!(
        err.contains("--vary was current.north=0,0.1, now current.north=0,0.3"),
        "{err}"
    );
    let o = shoal(&[
        "sweep",
        "thesis",
        "--out",
        path(&out),
        "--vary",
        "current.north=0,0.1",
        "--no-plots",
        "--set",
        "vehicles.follower.follow.range_m=12",
    ]);
    let err = err_of(&o);
    assert!(
        err.contains("the scenario's vehicles.follower.follow.range_m (from the scenario or --set) was 10.0, now 12"),
        "{err}"
    );
    let o = shoal(&[
        "sweep",
        "thesis",
        "--out",
        path(&out),
        "--vary",
        "current.north=0,0.1",
        "--no-plots",
        "--seeds",
        "2",
    ]);
    assert!(
        err_of(&o).contains("--seeds was 1, now 2"),
        "{}",
        err_of(&o)
    );
}

/// `merge` with a shard missing fails (exit 2, nothing written) unless a
/// partial table is asked for.
#[test]
fn merge_with_a_shard_missing_fails_unless_allow_partial() {
    let tmp = tempfile::tempdir().unwrap();
    let s1 = tmp.path().join("s1");
    ok(&[
        "sweep",
        "thesis",
        "--out",
        path(&s1),
        "--vary",
        "current.north=0:0.3:4",
        "--shard",
        "1/2",
        "--no-plots",
    ]);
    let merged = tmp.path().join("m");
    let o = shoal(&["merge", path(&s1), "--out", path(&merged), "--no-plots"]);
    let err = err_of(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("2 of 4 runs, 2 missing") && err.contains("--allow-partial"),
        "{err}"
    );
    assert!(!merged.exists());
    ok(&[
        "merge",
        path(&s1),
        "--out",
        path(&merged),
        "--no-plots",
        "--allow-partial",
    ]);
    assert_eq!(read(&merged.join("runs.csv")).lines().count(), 1 + 2);
}

/// Seeds of a scenario that draws nothing from them are said to be identical.
#[test]
fn seeds_without_randomness_are_warned_about() {
    let tmp = tempfile::tempdir().unwrap();
    let o = ok(&[
        "sweep",
        "thesis",
        "--out",
        path(&tmp.path().join("a")),
        "--seeds",
        "3",
        "--no-plots",
    ]);
    let err = err_of(&o);
    assert!(
        err.contains("warning: --seeds 3: nothing in thesis draws from simulation.seed"),
        "{err}"
    );
    let o = ok(&[
        "sweep",
        "thesis-sonar",
        "--out",
        path(&tmp.path().join("b")),
        "--seeds",
        "2",
        "--no-plots",
    ]);
    assert!(!err_of(&o).contains("warning"), "{}", err_of(&o));
}

/// `--traces` keeps each run as a run directory, written as `shoal run`
/// writes one: `shoal report` reads it.
#[test]
fn sweep_traces_are_run_directories_that_report_reads() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("tr");
    ok(&[
        "sweep",
        "thesis-sonar",
        "--out",
        path(&out),
        "--vary",
        "current.north=0,0.1",
        "--traces",
        "50",
        "--no-plots",
    ]);
    let csv = read(&out.join("runs.csv"));
    for line in csv.lines().skip(1) {
        let id = line.split(',').nth(1).unwrap();
        let run = out.join("traces").join(id);
        for f in [
            ".shoal-run",
            "trace.csv",
            "detections.csv",
            "summary.json",
            "scenario.toml",
        ] {
            assert!(run.join(f).is_file(), "{id}: {f}");
        }
        let sc: toml::Table = toml::from_str(&read(&run.join("scenario.toml"))).unwrap();
        assert_eq!(sc["output"]["record_every"].as_integer(), Some(50));
        ok(&["report", path(&run)]);
        assert!(run.join("report.html").is_file());
    }
}

/// The actuators' parameters are keys a sweep varies, and the control effort
/// is among the columns of runs.csv: a fin servo ten times slower needs a
/// larger rudder to steer the same mission.
#[test]
fn sweep_varies_the_actuators_and_tabulates_the_effort() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("a");
    ok(&[
        "sweep",
        "thesis-corrected",
        "--out",
        path(&out),
        "--vary",
        "vehicles.follower.actuators.rate_limit_degps=3,30",
        "--no-plots",
    ]);
    let csv = read(&out.join("runs.csv"));
    let lines: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    let col = |name: &str| {
        lines[0]
            .iter()
            .position(|c| *c == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let value = |row: usize, name: &str| -> f64 { lines[row][col(name)].parse().unwrap() };
    for c in [
        "effort.follower.all.rudder_rms_deg",
        "effort.follower.all.rudder_mean_abs_deg",
        "effort.follower.all.fin_travel_degps",
        "effort.follower.all.rudder_at_limit_percent",
        "effort.follower.all.rudder_reversals_per_s",
        "effort.follower.all.speed_change_max_mps",
        "effort.follower.all.propulsive_energy_j",
        "effort.follower.straight.rudder_reversals_per_s",
        "effort.follower.all.command.rudder_rms_deg",
    ] {
        assert!(value(1, c).is_finite() && value(2, c).is_finite(), "{c}");
    }
    let rate = "vehicles.follower.actuators.rate_limit_degps";
    assert_eq!((value(1, rate), value(2, rate)), (3.0, 30.0));
    let rms = "effort.follower.all.rudder_rms_deg";
    assert!(
        value(1, rms) > value(2, rms),
        "{} {}",
        value(1, rms),
        value(2, rms)
    );
}
