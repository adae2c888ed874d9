//! The `shoal` command line, end to end, as a user runs it.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::Csv;

fn shoal(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("shoal runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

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
    for p in ["thesis", "thesis-current", "thesis-corrected"] {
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
            &["run", "wedge-5", "--set", &set, "--out", "never"],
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
