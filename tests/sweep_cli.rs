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
    // One shard alone merges with a warning about what is missing.
    let half = tmp.path().join("half");
    let o = ok(&["merge", path(&s1), "--out", path(&half), "--no-plots"]);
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
    let trace = read(&out.join("traces").join(format!("{id}.csv")));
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
