//! Loading and validating scenarios: typed errors that carry the key, the
//! place and the numbers, and the cases that used to get through.
#![allow(
    clippy::result_large_err,
    reason = "test helpers pass load's result on"
)]

mod common;

use std::time::Instant;

use common::{shoal, stderr};

use shoal::scenario::{
    self, ErrorKind, Loaded, NameProblem, Origin, Override, OverrideErrorKind, ScenarioError,
};

const THESIS: &str = include_str!("../scenarios/thesis.toml");

fn load(text: &str, sets: &[&str]) -> Result<Loaded, ScenarioError> {
    let o: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    scenario::load(text, "test.toml", "test", &o)
}

fn preset(name: &str, sets: &[&str]) -> Result<Loaded, ScenarioError> {
    let p = scenario::preset(name).unwrap();
    let o: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    scenario::load(p.toml, &format!("preset {name}"), name, &o)
}

/// The thesis with its follower's table renamed.
fn thesis_with_follower_named(name: &str) -> String {
    THESIS
        .replace("[vehicles.follower]", &format!("[vehicles.\"{name}\"]"))
        .replace("[vehicles.follower.", &format!("[vehicles.\"{name}\"."))
}

/// Two vehicles that follow each other, and a third that follows them.
const LOOP: &str = r#"
[vehicles.a.follow]
target = "b"
[vehicles.b.follow]
target = "a"
[vehicles.c.follow]
target = "a"
"#;

// ---- A. Typed errors; the library names no flag ----

#[test]
fn a_library_error_from_an_override_names_no_command_line_flag() {
    let e = preset("thesis", &["simulation.dt_s=0"]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::NotPositive { value: 0.0 });
    assert_eq!(e.key.as_deref(), Some("simulation.dt_s"));
    assert!(matches!(e.origin, Origin::Override { index: 0, .. }));
    assert!(e.is_from_override("simulation.dt_s"));
    assert_eq!(e.message(), "must be greater than 0, got 0");
    let text = e.to_string();
    assert!(!text.contains("--"), "{text}");
    assert_eq!(
        text,
        "preset thesis: override 'simulation.dt_s': must be greater than 0, got 0"
    );
}

#[test]
fn an_override_that_does_not_parse_is_a_typed_error_naming_no_flag() {
    for (text, kind) in [
        ("current", OverrideErrorKind::NoEquals),
        (
            "a..b=1",
            OverrideErrorKind::EmptyKeyPart { key: "a..b".into() },
        ),
        ("a=", OverrideErrorKind::NoValue),
    ] {
        let e = Override::parse(text).unwrap_err();
        assert_eq!(e.kind, kind);
        assert_eq!(e.text, text);
        assert!(!e.to_string().contains("--set"), "{e}");
    }
    assert_eq!(
        Override::parse("current").unwrap_err().to_string(),
        "'current': expected KEY=VALUE, e.g. current.north=0.2"
    );
}

#[test]
fn validation_errors_carry_the_numbers_involved() {
    let e = preset("thesis", &["vehicles.follower.follow.max_speed_mps=0.5"]).unwrap_err();
    assert_eq!(
        e.kind,
        ErrorKind::MinAboveMax {
            min: 1.0,
            max: 0.5,
            max_key: "max_speed_mps"
        }
    );
    assert_eq!(
        e.key.as_deref(),
        Some("vehicles.follower.follow.min_speed_mps")
    );
    let e = preset("thesis", &["vehicles.follower.follow.target=boss"]).unwrap_err();
    assert_eq!(
        e.kind,
        ErrorKind::UnknownVehicle {
            name: "boss".into(),
            known: vec!["leader".into(), "follower".into()]
        }
    );
    // From the text: its line, and no override.
    let e = load(&THESIS.replace("dt_s = 0.0625", "dt_s = -1.0"), &[]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::NotPositive { value: -1.0 });
    assert_eq!(e.origin, Origin::Text);
    assert_eq!(e.line, Some(11));
    assert_eq!(
        e.to_string(),
        "test.toml:11: key 'simulation.dt_s': must be greater than 0, got -1"
    );
}

#[test]
fn a_parse_error_keeps_the_parsers_own_words_on_one_line() {
    let e = load(&THESIS.replace("range_m = 10.0", "rang_m = 10.0"), &[]).unwrap_err();
    let ErrorKind::Parse { message } = &e.kind else {
        panic!("{e:?}")
    };
    assert!(message.starts_with("unknown field `rang_m`"), "{message}");
    assert_eq!(e.key.as_deref(), Some("vehicles.follower.follow.rang_m"));
    assert_eq!(e.to_string().lines().count(), 1);
}

#[test]
fn the_command_line_names_the_override_flag_in_its_one_line_message() {
    let tmp = tempfile::tempdir().unwrap();
    let o = shoal(&["check", "--set", "simulation.dt_s=0"], tmp.path());
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        stderr(&o),
        "error: preset thesis: --set simulation.dt_s: must be greater than 0, got 0\n"
    );
    let o = shoal(&["check", "--set", "current"], tmp.path());
    assert_eq!(
        stderr(&o),
        "error: --set 'current': expected KEY=VALUE, e.g. current.north=0.2\n"
    );
}

/// A control design that fails while the world is built is bad input, placed
/// like any other: the line of the key, exit code 2, for `check` and `run`.
#[test]
fn a_build_error_is_placed_at_its_line_and_is_bad_input() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = THESIS.replace("poles = [-1.4, -1.45, 0.0]", "poles = [-1.4, -1.45, -1.5]");
    std::fs::write(tmp.path().join("bad.toml"), bad).unwrap();
    for args in [
        &["check", "bad.toml"][..],
        &["run", "bad.toml", "--out", "never"],
    ] {
        let o = shoal(args, tmp.path());
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.starts_with("error: bad.toml:32: key 'vehicles.leader.autopilot.poles': "),
            "{err}"
        );
        assert_eq!(err.lines().count(), 1);
    }
    assert!(!tmp.path().join("never").exists());
}

#[test]
fn the_compatible_text_functions_still_work() {
    let mut t: toml::Table = toml::from_str("[current]\nnorth = 0.0").unwrap();
    let e = Override::parse("current.north.x=1")
        .unwrap()
        .apply(&mut t)
        .unwrap_err();
    assert_eq!(e, "'current.north' is a float, not a table");
    let resolved: toml::Table =
        toml::from_str(&preset("thesis", &[]).unwrap().resolved_toml).unwrap();
    let mut bad = resolved.clone();
    Override::parse("simulation.dt_s=-1")
        .unwrap()
        .apply(&mut bad)
        .unwrap();
    assert_eq!(
        scenario::from_table(bad.clone(), "x").unwrap_err(),
        "key 'simulation.dt_s': must be greater than 0, got -1"
    );
    let e = scenario::Scenario::from_table(bad, "x").unwrap_err();
    assert_eq!(e.key, "simulation.dt_s");
    assert!(scenario::from_table(resolved, "x").is_ok());
}

// ---- B1. Names ----

#[test]
fn a_scenario_name_with_a_path_separator_is_refused() {
    let e = preset("thesis", &["name=../../victim"]).unwrap_err();
    assert_eq!(
        e.kind,
        ErrorKind::BadName {
            name: "../../victim".into(),
            problem: NameProblem::Character('/'),
            vehicle: false
        }
    );
    assert_eq!(e.key.as_deref(), Some("name"));
    // And from the command line nothing is written, inside out/ or outside it.
    let tmp = tempfile::tempdir().unwrap();
    let work = tmp.path().join("a/b");
    std::fs::create_dir_all(&work).unwrap();
    std::fs::create_dir_all(tmp.path().join("victim")).unwrap();
    std::fs::write(tmp.path().join("victim/keep"), "x").unwrap();
    let o = shoal(&["run", "--set", "name=../../victim", "--no-plots"], &work);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--set name: '../../victim' cannot be a name"));
    assert!(tmp.path().join("victim/keep").exists());
    assert!(!work.join("out").exists());
}

#[test]
fn an_absolute_scenario_name_is_refused() {
    let text = THESIS.replace("name = \"thesis\"", "name = \"/tmp/victim\"");
    let e = load(&text, &[]).unwrap_err();
    assert!(matches!(e.kind, ErrorKind::BadName { .. }), "{e}");
    assert_eq!(e.line, Some(7));
    for bad in [".", "..", "", "a b", &"x".repeat(65)] {
        let e = preset("thesis", &[&format!("name=\"{bad}\"")]).unwrap_err();
        assert!(matches!(e.kind, ErrorKind::BadName { .. }), "{bad:?}: {e}");
    }
    assert!(preset("thesis", &["name=run-0.2_b"]).is_ok());
}

#[test]
fn an_empty_vehicle_name_is_refused_at_load() {
    let e = load(&thesis_with_follower_named(""), &[]).unwrap_err();
    let ErrorKind::BadName { problem, .. } = &e.kind else {
        panic!("{e}")
    };
    assert_eq!(*problem, NameProblem::Empty);
    assert_eq!(e.line, Some(53));
}

#[test]
fn a_vehicle_name_with_a_slash_is_refused_at_check() {
    for name in ["a/b", "a.b", "../x"] {
        let e = load(&thesis_with_follower_named(name), &[]).unwrap_err();
        assert!(
            matches!(&e.kind, ErrorKind::BadName { name: n, vehicle: true, .. } if n == name),
            "{name}: {e}"
        );
    }
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("s.toml"), thesis_with_follower_named("a/b")).unwrap();
    let o = shoal(&["check", "s.toml"], tmp.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).starts_with("error: s.toml:53: key 'vehicles.a/b': 'a/b' cannot be a name"));
}

#[test]
fn a_formation_name_prefix_must_make_usable_names() {
    let e = preset("wedge-5-ideal", &["formation.name_prefix=a/"]).unwrap_err();
    assert!(matches!(e.kind, ErrorKind::BadName { .. }), "{e}");
    assert!(e.is_from_override("formation.name_prefix"));
}

#[test]
fn a_file_whose_stem_breaks_the_name_rule_runs_under_a_usable_name() {
    let tmp = tempfile::tempdir().unwrap();
    let text = THESIS
        .replace("name = \"thesis\"\n", "")
        .replace("duration_s = 1800.0", "duration_s = 2.0");
    std::fs::write(tmp.path().join("my run.toml"), text).unwrap();
    let o = shoal(&["run", "my run.toml", "--no-plots"], tmp.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(tmp.path().join("out/my_run/summary.json").exists());
}

// ---- B2. Follow cycles ----

#[test]
fn a_follow_cycle_is_refused_naming_the_cycle() {
    let e = load(LOOP, &[]).unwrap_err();
    assert_eq!(
        e.kind,
        ErrorKind::FollowCycle {
            cycle: vec!["a".into(), "b".into()]
        }
    );
    assert_eq!(e.key.as_deref(), Some("vehicles.a.follow.target"));
    assert_eq!(e.line, Some(3));
    assert!(
        e.message()
            .starts_with("vehicles a -> b -> a follow one another")
    );
}

#[test]
fn a_longer_follow_cycle_is_refused_naming_the_cycle() {
    // The thesis's follower now follows the end of a loop of three.
    let text = format!(
        "{}\n[vehicles.x.follow]\ntarget = \"y\"\n[vehicles.y.follow]\ntarget = \"z\"\n[vehicles.z.follow]\ntarget = \"x\"\n",
        THESIS.replace("target = \"leader\"", "target = \"z\"")
    );
    let e = load(&text, &[]).unwrap_err();
    assert_eq!(
        e.kind,
        ErrorKind::FollowCycle {
            cycle: vec!["x".into(), "y".into(), "z".into()]
        }
    );
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("loop.toml"), LOOP).unwrap();
    let o = shoal(&["run", "loop.toml", "--out", "never"], tmp.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("vehicles a -> b -> a"),
        "{}",
        stderr(&o)
    );
    assert!(!tmp.path().join("never").exists());
}

// ---- B3. Waypoints ----

#[test]
fn a_waypoint_with_three_values_is_refused() {
    let e = preset(
        "thesis",
        &["vehicles.leader.mission.waypoints=[[1.0, 2.0], [1.0, 2.0, 3.0]]"],
    )
    .unwrap_err();
    assert_eq!(e.kind, ErrorKind::WaypointArity { index: 2, len: 3 });
    assert_eq!(e.key.as_deref(), Some("vehicles.leader.mission.waypoints"));
    assert!(e.is_from_override("vehicles.leader.mission.waypoints"));
    // In the text, at its line.
    let text = THESIS.replace("[200.0, 100.0],", "[200.0, 100.0, 5.0],");
    let e = load(&text, &[]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::WaypointArity { index: 2, len: 3 });
    assert_eq!(e.line, Some(43));
    // And on the sweep's path, from a table.
    let mut t: toml::Table = toml::from_str(&preset("thesis", &[]).unwrap().resolved_toml).unwrap();
    Override::parse("vehicles.leader.mission.waypoints=[[1.0]]")
        .unwrap()
        .set_in(&mut t)
        .unwrap();
    let e = scenario::Scenario::from_table(t, "x").unwrap_err();
    assert_eq!(e.kind, ErrorKind::WaypointArity { index: 1, len: 1 });
}

// ---- B4. The number of vehicles ----

#[test]
fn a_formation_over_the_vehicle_limit_is_refused_at_once() {
    let started = Instant::now();
    let e = preset("fleet-1000", &["formation.count=10000000"]).unwrap_err();
    assert_eq!(
        e.kind,
        ErrorKind::TooManyVehicles {
            count: 10_000_001,
            max: 100_000
        }
    );
    assert!(e.is_from_override("formation.count"));
    assert!(e.message().contains("10000001") && e.message().contains("100000"));
    assert!(started.elapsed().as_secs_f64() < 1.0);
    // The limit itself is allowed.
    let n = scenario::MAX_VEHICLES - 1;
    assert!(preset("fleet-1000", &[&format!("formation.count={}", n + 1)]).is_err());
    let loaded = preset("wedge-5-ideal", &[&format!("formation.count={n}")]);
    assert_eq!(
        loaded.unwrap().scenario.vehicles.len(),
        scenario::MAX_VEHICLES
    );
}

/// Loading twice the vehicles takes about twice as long (a quadratic step
/// would take four times as long).
#[test]
fn loading_is_linear_in_the_number_of_vehicles() {
    let time = |n: usize| {
        let sets = [format!("formation.count={n}"), "output.plots=false".into()];
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        (0..3)
            .map(|_| {
                let t = Instant::now();
                preset("fleet-1000", &sets).unwrap();
                t.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let small = time(5_000);
    let large = time(20_000);
    let ratio = large / small;
    assert!(ratio < 8.0, "4x the vehicles took {ratio:.1}x as long");
}

// ---- B5. Seeds ----

#[test]
fn a_seed_above_i64_max_is_accepted_from_an_override() {
    let l = preset("thesis-sonar", &["simulation.seed=18446744073709551615"]).unwrap();
    assert_eq!(l.scenario.simulation.seed, u64::MAX);
    // Written back as a string, which loads again.
    assert!(l.resolved_toml.contains("seed = \"18446744073709551615\""));
    let again = load(&l.resolved_toml, &[]).unwrap();
    assert_eq!(again.scenario.simulation.seed, u64::MAX);
    // Small seeds stay integers.
    let l = preset("thesis-sonar", &["simulation.seed=9223372036854775807"]).unwrap();
    assert_eq!(l.scenario.simulation.seed, i64::MAX as u64);
    assert!(l.resolved_toml.contains("seed = 9223372036854775807\n"));
}

#[test]
fn a_seed_out_of_u64_range_is_a_clear_error() {
    for (v, got) in [
        (
            "18446744073709551616",
            "got 18446744073709551616 (too large)",
        ),
        ("-1", "got -1"),
    ] {
        let e = preset("thesis", &[&format!("simulation.seed={v}")]).unwrap_err();
        assert!(e.is_from_override("simulation.seed"));
        assert!(
            e.message()
                .starts_with("a seed is a whole number from 0 to 18446744073709551615"),
            "{e}"
        );
        assert!(e.message().contains(got), "{e}");
    }
    // A TOML integer cannot hold it: the file is told to write a string.
    let text = THESIS.replace(
        "[simulation]\n",
        "[simulation]\nseed = 18446744073709551615\n",
    );
    let e = load(&text, &[]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::IntegerTooLarge);
    assert_eq!(e.key.as_deref(), Some("simulation.seed"));
    assert_eq!(e.line, Some(11));
}

// ---- B6. Errors blamed on the override that caused them ----

#[test]
fn an_override_that_creates_a_vehicle_is_blamed_not_a_preset_line() {
    let e = preset("thesis", &["vehicles.ghost.follow.range_m=3"]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::NoTarget);
    assert_eq!(e.line, None);
    assert_eq!(e.key.as_deref(), Some("vehicles.ghost.follow.target"));
    let Origin::Override {
        index,
        key,
        creates_vehicle,
    } = &e.origin
    else {
        panic!("{e:?}")
    };
    assert_eq!(
        (*index, key.as_str(), creates_vehicle.as_deref()),
        (0, "vehicles.ghost.follow.range_m", Some("ghost"))
    );
    assert!(e.message().contains("there is no vehicle 'ghost'"), "{e}");
    let e = preset("thesis", &["vehicles.ghost.start.x_m=3"]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::NoRole);
    assert!(e.is_from_override("vehicles.ghost.start.x_m"));
    // On the command line.
    let tmp = tempfile::tempdir().unwrap();
    let o = shoal(
        &["check", "--set", "vehicles.ghost.follow.range_m=3"],
        tmp.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).starts_with(
            "error: preset thesis: --set vehicles.ghost.follow.range_m: key 'vehicles.ghost.follow.target': is missing"
        ),
        "{}",
        stderr(&o)
    );
}

#[test]
fn an_override_of_a_formation_key_is_blamed_not_the_vehicles_table() {
    let e = preset(
        "wedge-5-ideal",
        &["formation.follow.slot_law.keep_in_view_deg=200"],
    )
    .unwrap_err();
    assert_eq!(
        e.kind,
        ErrorKind::AboveMax {
            value: 200.0,
            max: 180.0
        }
    );
    assert!(e.is_from_override("formation.follow.slot_law.keep_in_view_deg"));
    assert_eq!(e.line, None);
    // Written in the text: that line.
    let p = scenario::preset("wedge-5-ideal").unwrap();
    let text = p.toml.replace(
        "[formation.follow]\n",
        "[formation.follow]\nbearing_gain = nan\n",
    );
    let e = load(&text, &[]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("formation.follow.bearing_gain"));
    let line = text
        .lines()
        .position(|l| l == "bearing_gain = nan")
        .unwrap()
        + 1;
    assert_eq!(e.line, Some(line));
}

/// A key written twice is refused naming it (the TOML parser gives a place but
/// no key for that).
#[test]
fn a_key_written_twice_is_named() {
    let e = load(&THESIS.replace("eta = 0.5", "eta = 0.5\neta = 0.6"), &[]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("vehicles.leader.autopilot.eta"));
    assert_eq!(e.line, Some(34));
}
