//! The `shoal` command line, end to end, as a user runs it.

mod common;

use std::path::Path;
use std::process::Command;

use common::{Csv, shoal, stderr, stdout};

#[test]
fn no_arguments_runs_the_thesis_into_out_thesis() {
    let tmp = tempfile::tempdir().unwrap();
    let o = shoal(&[], tmp.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let dir = tmp.path().join("out/thesis");
    for f in [
        "trace.csv",
        "summary.json",
        "scenario.toml",
        "tracks.png",
        "tracks.svg",
        "rendezvous.png",
        "range.png",
        "bearing.svg",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let trace = Csv::parse(&std::fs::read_to_string(dir.join("trace.csv")).unwrap());
    let expect = "t_s,vehicle,x_m,y_m,psi_rad,v_mps,r_radps,rudder_rad,speed_mps,waypoint,range_m,bearing_rad";
    for c in expect.split(',') {
        trace.col(c);
    }
    assert_eq!(trace.rows.len(), 2 * 8690);
    let v = trace.col("vehicle");
    assert_eq!(trace.rows[0][v], "leader");
    assert_eq!(trace.rows[1][v], "follower");
    // Range is empty for the leader; waypoint is empty for the follower.
    assert_eq!(trace.rows[0][trace.col("range_m")], "");
    assert_eq!(trace.rows[1][trace.col("waypoint")], "");
    assert!((trace.f(1, "range_m") - 35.35533905932738).abs() < 1e-12);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["steps"], 8690);
    assert_eq!(
        summary["waypoints"][0]["reached_s"]
            .as_array()
            .unwrap()
            .len(),
        7
    );
    assert!(summary["timing"]["real_time_factor"].as_f64().unwrap() > 1.0);
    assert!(
        summary["followers"][0]["after_convergence"]["range_rms_error_m"]
            .as_f64()
            .unwrap()
            < 0.1
    );
    // The resolved scenario in the run directory runs again to the same trace.
    let o = shoal(
        &[
            "run",
            "out/thesis/scenario.toml",
            "--out",
            "again",
            "--no-plots",
        ],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(dir.join("trace.csv")).unwrap(),
        std::fs::read_to_string(tmp.path().join("again/trace.csv")).unwrap()
    );
}

#[test]
fn current_is_set_from_the_command_line() {
    let tmp = tempfile::tempdir().unwrap();
    let o = shoal(
        &[
            "run",
            "--set",
            "current.north=0.2",
            "--set",
            "current.east=-0.1",
            "--out",
            "c",
            "--no-plots",
        ],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let sc = std::fs::read_to_string(tmp.path().join("c/scenario.toml")).unwrap();
    let t: toml::Table = toml::from_str(&sc).unwrap();
    assert_eq!(t["current"]["north"].as_float(), Some(0.2));
    assert_eq!(t["current"]["east"].as_float(), Some(-0.1));
    let trace = Csv::parse(&std::fs::read_to_string(tmp.path().join("c/trace.csv")).unwrap());
    // First leader step: heading north at 1.543 m/s plus the current.
    assert!((trace.f(2, "x_m") - (1.543 + 0.2) * 0.0625).abs() < 1e-12);
    assert!((trace.f(2, "y_m") - (100.0 - 0.1 * 0.0625)).abs() < 1e-12);
}

#[test]
fn every_nth_step_is_recorded_when_asked() {
    let tmp = tempfile::tempdir().unwrap();
    let o = shoal(
        &["run", "thesis", "--every", "10", "--out", "d", "--no-plots"],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let trace = Csv::parse(&std::fs::read_to_string(tmp.path().join("d/trace.csv")).unwrap());
    assert_eq!(trace.rows.len(), 2 * 869);
    assert_eq!(trace.f(2, "t_s"), 0.625);
}

#[test]
fn presets_show_check_and_model() {
    let tmp = tempfile::tempdir().unwrap();
    let o = shoal(&["presets"], tmp.path());
    let list = String::from_utf8(o.stdout).unwrap();
    for p in [
        "thesis",
        "thesis-current",
        "thesis-corrected",
        "thesis-corrected-ideal",
    ] {
        assert!(list.lines().any(|l| l.starts_with(p)), "{list}");
    }
    let o = shoal(&["show", "thesis"], tmp.path());
    assert!(o.status.success());
    std::fs::write(tmp.path().join("mine.toml"), &o.stdout).unwrap();
    let o = shoal(&["check", "mine.toml"], tmp.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8(o.stdout).unwrap().contains("ok"));
    let o = shoal(&["model"], tmp.path());
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("k = [0.76897, -0.60003, 0.00000]")
            || text.contains("k = [0.76897, -0.60003, -0.00000]"),
        "{text}"
    );
    assert!(
        text.contains("S = [0.044194, 0.500421, 0.864653]"),
        "{text}"
    );
    assert!(
        text.contains("-0.26887") && text.contains("-1.75209"),
        "{text}"
    );
    let o = shoal(&["show", "nope"], tmp.path());
    assert_eq!(o.status.code(), Some(2));
}

/// Bad input: one line naming the key (and line), exit code 2, nothing written.
#[test]
fn bad_scenarios_are_refused_with_the_key_and_line() {
    let tmp = tempfile::tempdir().unwrap();
    let good = String::from_utf8(shoal(&["show", "thesis"], tmp.path()).stdout).unwrap();
    let line_of = |needle: &str| good.lines().position(|l| l.starts_with(needle)).unwrap() + 1;
    let cases: Vec<(String, String, String)> = vec![
        (
            "[simulation\ndt_s = 1\n".into(),
            "bad.toml:1".into(),
            "".into(),
        ),
        (
            good.replace("dt_s = 0.0625 ", "dt_s = 0.0 "),
            format!("bad.toml:{}", line_of("dt_s")),
            "simulation.dt_s".into(),
        ),
        (
            good.replace("dt_s = 0.0625 ", "dt_s = -1.0 "),
            format!("bad.toml:{}", line_of("dt_s")),
            "simulation.dt_s".into(),
        ),
        (
            good.replace("range_m = 10.0 ", "rang_m = 10.0 "),
            format!("bad.toml:{}", line_of("range_m")),
            "vehicles.follower.follow.rang_m".into(),
        ),
        (
            good.replace("eta = 0.5", "eta = \"big\""),
            format!("bad.toml:{}", line_of("eta")),
            "vehicles.leader.autopilot.eta".into(),
        ),
        (
            good.replace("phi = 0.1", "phi = nan"),
            format!("bad.toml:{}", line_of("phi")),
            "vehicles.leader.autopilot.phi".into(),
        ),
        (
            good.replace("max_range_m = 110.0", "max_range_m = inf"),
            format!("bad.toml:{}", line_of("max_range_m")),
            "vehicles.follower.sonar.max_range_m".into(),
        ),
        (
            good.replace("target = \"leader\"", "target = \"boss\""),
            format!("bad.toml:{}", line_of("target")),
            "vehicles.follower.follow.target".into(),
        ),
        (
            {
                let a = good.find("waypoints = [").unwrap();
                let b = a + good[a..].find("]\n\n").unwrap() + 1;
                format!("{}waypoints = []{}", &good[..a], &good[b..])
            },
            "bad.toml:".into(),
            "vehicles.leader.mission.waypoints".into(),
        ),
    ];
    for (text, place, key) in cases {
        std::fs::write(tmp.path().join("bad.toml"), &text).unwrap();
        let o = shoal(&["run", "bad.toml", "--out", "never"], tmp.path());
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
        assert!(
            err.starts_with(&format!("error: {place}")),
            "{place} in {err}"
        );
        assert!(err.contains(&key), "{key} in {err}");
        assert!(!tmp.path().join("never").exists());
    }
    // Overrides are named as such.
    for (set, key) in [
        ("simulation.dt_s=0", "--set simulation.dt_s"),
        (
            "vehicles.follower.follow.rang_m=3",
            "--set vehicles.follower.follow.rang_m",
        ),
        ("simulation.integrator=rk5", "--set simulation.integrator"),
        ("current.north=nan", "--set current.north"),
        ("current", "KEY=VALUE"),
    ] {
        let o = shoal(&["run", "--set", set, "--out", "never"], tmp.path());
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(key), "{key} in {err}");
        assert!(!tmp.path().join("never").exists());
    }
    let o = shoal(&["run", "no-such-preset-or-file"], tmp.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("presets: thesis"));
    // Nothing at all was left in the directory (no staging leftovers either).
    let left: Vec<_> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, vec![std::ffi::OsString::from("bad.toml")]);
}

#[test]
fn a_diverging_run_stops_with_the_time_and_the_vehicle() {
    let tmp = tempfile::tempdir().unwrap();
    // Positive yaw-rate feedback through B2 < 0 makes the follower's yaw unstable.
    let o = shoal(
        &[
            "run",
            "--set",
            "vehicles.follower.follow.yaw_rate_gain=-1000",
            "--out",
            "never",
        ],
        tmp.path(),
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("diverged at t = ") && err.contains("vehicle 'follower'"),
        "{err}"
    );
    assert_eq!(err.trim_end().lines().count(), 1);
    assert!(!tmp.path().join("never").exists());
}

/// The slot law's keep-in-view keys are checked like every other number.
#[test]
fn bad_keep_in_view_values_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    for (set, key) in [
        (
            "keep_in_view_ahead_s=nan",
            "follow.slot_law.keep_in_view_ahead_s",
        ),
        (
            "keep_in_view_ahead_s=-1",
            "follow.slot_law.keep_in_view_ahead_s",
        ),
        ("keep_in_view_deg=200", "follow.slot_law.keep_in_view_deg"),
        (
            "integrate_within_m=inf",
            "follow.slot_law.integrate_within_m",
        ),
    ] {
        let set = format!("formation.follow.slot_law.{set}");
        let o = shoal(
            &["run", "wedge-5-ideal", "--set", &set, "--out", "never"],
            tmp.path(),
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
        assert!(err.contains(key), "{key} in {err}");
        assert!(!tmp.path().join("never").exists());
    }
}

/// An FLS fleet's summary on the terminal says, per follower and for the
/// fleet, what the tracker got wrong: the counts agree with summary.json.
#[test]
fn a_sonar_fleet_prints_its_false_associations_and_track_losses() {
    let tmp = tempfile::tempdir().unwrap();
    let o = shoal(
        &[
            "run",
            "chain-10",
            "--set",
            "formation.sonar.kind=fls",
            "--set",
            "simulation.duration_s=60",
            "--no-plots",
            "--out",
            "c",
        ],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("c/summary.json")).unwrap())
            .unwrap();
    let followers = summary["followers"].as_array().unwrap();
    let count = |key: &str| -> u64 {
        followers
            .iter()
            .map(|f| match &f["sonar"][key] {
                serde_json::Value::Array(a) => a.len() as u64,
                v => v.as_u64().unwrap(),
            })
            .sum()
    };
    // Each listed follower's track line names its false associations.
    let first = followers[0]["sonar"]["false_associations"]
        .as_u64()
        .unwrap();
    assert!(
        text.contains(&format!("losses; {first} false associations")),
        "{text}"
    );
    let fleet = format!("on sonar: {} track losses", count("track_losses"));
    assert!(text.contains(&fleet), "{fleet} in {text}");
    assert!(
        text.contains(&format!(
            "{} false associations; target in view",
            count("false_associations")
        )),
        "{text}"
    );
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    v.sort();
    v
}

/// A directory of the user's own files is not replaced: exit 2, the files
/// kept, and the message says how to choose another.
#[test]
fn run_refuses_an_out_dir_holding_the_users_files() {
    let tmp = tempfile::tempdir().unwrap();
    let mine = tmp.path().join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("notes.md"), "my notes").unwrap();
    // Files that look like a run's do not make it shoal's.
    std::fs::write(mine.join("summary.json"), "{}").unwrap();
    let o = shoal(
        &["run", "thesis", "--out", "mine", "--no-plots"],
        tmp.path(),
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("choose another --out, or remove mine"),
        "{err}"
    );
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert_eq!(entries(&mine), ["notes.md", "summary.json"]);
    assert_eq!(
        std::fs::read_to_string(mine.join("notes.md")).unwrap(),
        "my notes"
    );
    assert_eq!(entries(tmp.path()), ["mine"], "nothing else left behind");
}

/// A directory shoal wrote carries its marker and is replaced by the next run.
#[test]
fn run_replaces_only_a_directory_it_marked_as_its_own() {
    let tmp = tempfile::tempdir().unwrap();
    let run = |every: &str| {
        shoal(
            &["run", "--out", "r", "--no-plots", "--every", every],
            tmp.path(),
        )
    };
    assert!(run("10").status.success());
    let marker = std::fs::read_to_string(tmp.path().join("r/.shoal-run")).unwrap();
    assert!(marker.contains("format = 1"), "{marker}");
    let o = run("20");
    assert!(o.status.success(), "{}", stderr(&o));
    let trace = Csv::parse(&std::fs::read_to_string(tmp.path().join("r/trace.csv")).unwrap());
    assert_eq!(
        trace.rows.len(),
        2 * 435,
        "the second run replaced the first"
    );
    // Without the marker the same directory is the user's.
    std::fs::remove_file(tmp.path().join("r/.shoal-run")).unwrap();
    assert_eq!(run("10").status.code(), Some(2));
    // An empty directory holds nothing to lose.
    std::fs::create_dir(tmp.path().join("empty")).unwrap();
    let o = shoal(
        &["run", "--out", "empty", "--no-plots", "--every", "50"],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

/// `--out notes.txt`, an existing file: refused, and the file is untouched
/// (no hidden copy, no run directory in its place).
#[test]
fn run_refuses_an_existing_file_as_out_and_leaves_it_alone() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("notes.txt"), "keep me").unwrap();
    let o = shoal(&["run", "--out", "notes.txt", "--no-plots"], tmp.path());
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("notes.txt is a file, not a directory"),
        "{err}"
    );
    assert_eq!(entries(tmp.path()), ["notes.txt"]);
    assert_eq!(
        std::fs::read_to_string(tmp.path().join("notes.txt")).unwrap(),
        "keep me"
    );
}

/// `--out .` is the working directory: the error says so, not "Device or
/// resource busy".
#[test]
fn run_out_dot_says_what_is_wrong() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("mine.txt"), "x").unwrap();
    for dot in [".", "./", ".."] {
        let o = shoal(&["run", "--out", dot, "--no-plots"], tmp.path());
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(
            err.contains("is the working directory or holds it"),
            "{err}"
        );
        assert!(!err.contains("busy"), "{err}");
    }
    assert_eq!(entries(tmp.path()), ["mine.txt"]);
}

/// An `--out` that cannot be created is an IO failure, exit code 3, not the
/// diverged simulation's 1.
#[cfg(target_os = "linux")]
#[test]
fn an_unwritable_out_exits_3_not_1() {
    let tmp = tempfile::tempdir().unwrap();
    // No directory can be made in /proc, whoever runs the test.
    let o = shoal(
        &["run", "--out", "/proc/shoal-test-out", "--no-plots"],
        tmp.path(),
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(
        err.starts_with("error: /proc/shoal-test-out: cannot write"),
        "{err}"
    );
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
}

/// The README's exit codes are the codes the command line exits with.
#[test]
fn readme_documents_every_exit_code() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let table: Vec<&str> = readme
        .lines()
        .map(str::trim)
        .skip_while(|l| !l.starts_with("| exit code |"))
        .take_while(|l| l.starts_with('|'))
        .collect();
    let documented: Vec<String> = table
        .iter()
        .skip(2)
        .map(|l| {
            l.split('|')
                .nth(1)
                .unwrap()
                .trim()
                .trim_matches('`')
                .to_string()
        })
        .collect();
    assert_eq!(documented, ["0", "1", "2", "3", "128 + N"], "{table:?}");
    let tmp = tempfile::tempdir().unwrap();
    let code = |args: &[&str]| shoal(args, tmp.path()).status.code();
    assert_eq!(code(&["check", "thesis"]), Some(0));
    assert_eq!(
        code(&[
            "run",
            "--set",
            "vehicles.follower.follow.yaw_rate_gain=-1000",
            "--no-plots"
        ]),
        Some(1)
    );
    assert_eq!(code(&["run", "--set", "current.nort=1"]), Some(2));
    #[cfg(target_os = "linux")]
    assert_eq!(code(&["run", "--out", "/proc/x", "--no-plots"]), Some(3));
}

/// `--every 16` is written into scenario.toml, so the directory's scenario
/// runs again to the same trace.
#[test]
fn run_every_writes_the_interval_used_into_scenario_toml() {
    let tmp = tempfile::tempdir().unwrap();
    let o = shoal(
        &["run", "--every", "16", "--out", "a", "--no-plots"],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let sc: toml::Table =
        toml::from_str(&std::fs::read_to_string(tmp.path().join("a/scenario.toml")).unwrap())
            .unwrap();
    assert_eq!(sc["output"]["record_every"].as_integer(), Some(16));
    let o = shoal(
        &["run", "a/scenario.toml", "--out", "b", "--no-plots"],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(tmp.path().join("a/trace.csv")).unwrap(),
        std::fs::read(tmp.path().join("b/trace.csv")).unwrap()
    );
}

/// `--every` beyond the run's length records the first step, and the plots
/// and viewers still draw; `--every 1` records every step.
#[test]
fn run_every_larger_than_the_run_records_the_first_step() {
    let tmp = tempfile::tempdir().unwrap();
    let o = shoal(
        &[
            "run", "--every", "1000000", "--out", "big", "--html", "--mcap",
        ],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let trace = Csv::parse(&std::fs::read_to_string(tmp.path().join("big/trace.csv")).unwrap());
    assert_eq!(trace.rows.len(), 2);
    for f in ["tracks.png", "range.png", "report.html", "run.mcap"] {
        assert!(tmp.path().join("big").join(f).is_file(), "{f}");
    }
    let o = shoal(
        &[
            "run",
            "thesis-sonar",
            "--every",
            "1",
            "--out",
            "all",
            "--no-plots",
        ],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

/// `shoal check` states how large the trace can grow: rows, memory, disk.
#[test]
fn check_states_the_expected_trace_size() {
    let tmp = tempfile::tempdir().unwrap();
    let o = shoal(
        &["check", "thesis", "--set", "simulation.duration_s=1e7"],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("trace: at most 320000000 rows (160000000 of 160000000 steps recorded, every step, x 2 vehicles): about 68.3 GB as trace.csv; 74.2 GB in memory for Python's shoal.run; record fewer steps"),
        "{text}"
    );
    let o = shoal(
        &["check", "thesis", "--set", "output.record_every=16"],
        tmp.path(),
    );
    let text = stdout(&o);
    assert!(
        text.contains("at most 3600 rows (1800 of 28800 steps recorded, one in 16, x 2 vehicles)"),
        "{text}"
    );
}

/// A reader that stops early (`| head -1`) ends the output quietly: no panic,
/// exit 0, and `run` still writes its directory.
#[test]
fn printing_commands_stop_quietly_when_stdout_is_closed() {
    let tmp = tempfile::tempdir().unwrap();
    for args in [
        &["model", "fleet-1000"][..],
        &["show", "thesis"],
        &["presets"],
        &["check", "thesis"],
        &["run", "--out", "piped", "--no-plots", "--every", "100"],
        &[
            "sweep",
            "thesis",
            "--out",
            "swept",
            "--vary",
            "current.north=0,0.1",
            "--no-plots",
        ],
        &["report", "piped"],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_shoal"))
            .args(args)
            .current_dir(tmp.path())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // Close the reading end before the command prints anything.
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    assert!(tmp.path().join("piped/trace.csv").is_file());
}

/// Printed numbers are rounded for people: a commanded range of 10 sqrt(2) m
/// is 14.142 m, not 14.142135623730951 m.
#[test]
fn printed_numbers_have_sensible_precision() {
    let tmp = tempfile::tempdir().unwrap();
    let o = shoal(
        &[
            "run",
            "--set",
            "vehicles.follower.follow.range_m=14.142135623730951",
            "--set",
            "metrics.converge_tol_m=0.30000000000000004",
            "--no-plots",
            "--out",
            "p",
        ],
        tmp.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("within 0.3 m of 14.142 m from t = "),
        "{text}"
    );
    // No number anywhere with more than four decimals.
    let longest = text
        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .filter_map(|w| w.split_once('.').map(|(_, d)| d.len()))
        .max()
        .unwrap();
    assert!(longest <= 4, "{text}");
}

/// A scenario that cannot be built (no zero pole for the autopilot) is bad
/// input, exit 2, not a diverged simulation.
#[test]
fn a_scenario_that_cannot_be_built_is_bad_input() {
    let tmp = tempfile::tempdir().unwrap();
    let o = shoal(
        &[
            "run",
            "--set",
            "vehicles.leader.autopilot.poles=[-1.0, -2.0, -3.0]",
            "--out",
            "never",
        ],
        tmp.path(),
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("one of the poles must be 0"), "{err}");
    assert!(!tmp.path().join("never").exists());
}
