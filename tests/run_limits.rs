//! A run's memory is bounded whatever its duration, and a run whose files
//! could not fit is refused before it starts, naming the size.

mod common;

use std::path::Path;
use std::process::Command;

use common::{shoal, stderr};

/// The thesis flown to a waypoint 1e9 m away for 1e9 s: 1.6e10 steps, about
/// 7 TB of trace.csv, more than any disk here.
const HUGE: [&str; 6] = [
    "run",
    "thesis",
    "--set",
    "simulation.duration_s=1e9",
    "--set",
    "vehicles.leader.mission.waypoints=[[1e9,100.0]]",
];

#[test]
fn a_run_that_cannot_fit_on_the_disk_is_refused_up_front_naming_its_size() {
    let tmp = tempfile::tempdir().unwrap();
    let o = shoal(&[&HUGE[..], &["--no-plots"]].concat(), tmp.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("the run would write up to "), "{e}");
    assert!(e.contains(" TB ("), "{e}");
    assert!(
        e.contains("32000000000 trace rows, a row every step for 16000000000 steps x 2 vehicles"),
        "{e}"
    );
    assert!(e.contains("free on the disk of out/thesis"), "{e}");
    assert!(e.contains("--allow-large"), "{e}");
    assert!(!tmp.path().join("out").exists(), "nothing is written");
}

#[test]
fn a_stated_cap_refuses_a_run_that_could_pass_it_and_admits_one_that_cannot() {
    let tmp = tempfile::tempdir().unwrap();
    // The thesis's trace to its time limit is about 12 MB.
    let o = shoal(&["run", "--max-output", "1MB", "--no-plots"], tmp.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("more than the cap of 1.0 MB"), "{e}");
    assert!(e.contains("raise --max-output"), "{e}");
    let o = shoal(&["run", "--max-output", "1GB", "--no-plots"], tmp.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let o = shoal(&["run", "--max-output", "lots"], tmp.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--max-output"), "{}", stderr(&o));
}

/// The estimate assumes the run goes on to its time limit; a mission that
/// ends long before it runs when the user says so, and writes what it flew.
#[test]
fn allow_large_runs_a_mission_that_ends_before_its_huge_time_limit() {
    let tmp = tempfile::tempdir().unwrap();
    let args = ["run", "--set", "simulation.duration_s=1e9", "--no-plots"];
    let o = shoal(&args, tmp.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = shoal(&[&args[..], &["--allow-large"]].concat(), tmp.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = std::fs::read_to_string(tmp.path().join("out/thesis/summary.json")).unwrap();
    assert!(
        summary.contains("\"stop_reason\": \"mission-complete\""),
        "{summary}"
    );
    assert!(summary.contains("\"steps\": 8690"), "{summary}");
}

/// Peak resident memory of the child `shoal args` (wait4's rusage), bytes.
#[cfg(target_os = "linux")]
#[allow(clippy::zombie_processes, reason = "wait4 reaps the child")]
fn peak_rss_bytes(args: &[&str], cwd: &Path) -> (i32, u64) {
    let child = Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args(args)
        .current_dir(cwd)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("shoal starts");
    let pid = child.id() as libc::pid_t;
    let mut status = 0;
    // SAFETY: a zeroed rusage is a valid value, and wait4 writes only into
    // the two places it is given, for a child of this process.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let r = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(r, pid, "wait4: {}", std::io::Error::last_os_error());
    let code = if libc::WIFEXITED(status) {
        libc::WEXITSTATUS(status)
    } else {
        -1
    };
    // ru_maxrss is in kilobytes on Linux.
    (code, usage.ru_maxrss as u64 * 1024)
}

/// 10^7 steps of the thesis (625,000 s at 0.0625 s), the leader sent 1e6 m
/// north so that the run goes to its time limit, a row every 100 steps:
/// 200,000 rows streamed to trace.csv. The trace in memory is bounded by
/// the plots' table, so the process stays far below 1 GB. Release only: the
/// debug build takes minutes.
#[cfg(target_os = "linux")]
#[cfg_attr(debug_assertions, ignore = "10^7 steps: run with --release")]
#[test]
fn a_ten_million_step_run_goes_to_its_end_in_under_a_gigabyte() {
    let tmp = tempfile::tempdir().unwrap();
    let (code, rss) = peak_rss_bytes(
        &[
            "run",
            "thesis",
            "--set",
            "simulation.duration_s=625000",
            "--set",
            "vehicles.leader.mission.waypoints=[[1e6,100.0]]",
            "--every",
            "100",
            "--out",
            "long",
        ],
        tmp.path(),
    );
    assert_eq!(code, 0);
    let summary = std::fs::read_to_string(tmp.path().join("long/summary.json")).unwrap();
    assert!(summary.contains("\"steps\": 10000000"), "{summary}");
    assert!(
        summary.contains("\"stop_reason\": \"time-limit\""),
        "{summary}"
    );
    let trace = std::fs::read_to_string(tmp.path().join("long/trace.csv")).unwrap();
    assert_eq!(trace.lines().count(), 1 + 2 * 100_000);
    assert!(rss < 1 << 30, "peak resident memory {rss} bytes");
}
