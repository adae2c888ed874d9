//! The steering coefficient set as a scenario key:
//! `[vehicles.NAME.model] coefficients = "thesis" | "prestero"`.

use std::process::Command;

use shoal::model::{SteeringParams, SteeringSet};
use shoal::scenario::{self, ErrorKind, Origin, Override};

const THESIS_DEPTH: &str = include_str!("../scenarios/thesis-depth.toml");

fn preset(sets: &[&str]) -> Result<scenario::Loaded, Box<scenario::ScenarioError>> {
    let o: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    scenario::load(THESIS_DEPTH, "preset thesis-depth", "thesis-depth", &o).map_err(Box::new)
}

#[test]
fn the_key_gives_prestero_linearised_at_the_model_speed() {
    let l = preset(&["vehicles.leader.model.coefficients=prestero"]).unwrap();
    let sc = &l.scenario;
    assert_eq!(
        sc.vehicles["leader"].steering_params().unwrap(),
        SteeringParams::prestero_at(1.543)
    );
    assert_eq!(
        sc.vehicles["follower"].steering_params().unwrap(),
        SteeringParams::REMUS100
    );
    let l = preset(&[
        "vehicles.follower.model.coefficients=prestero",
        "vehicles.follower.model.speed_mps=1.8",
    ])
    .unwrap();
    assert_eq!(
        l.scenario.vehicles["follower"].steering_params().unwrap(),
        SteeringParams::prestero_at(1.8)
    );
    // A coefficient given replaces the set's value, whichever comes first.
    let l = preset(&[
        "vehicles.leader.model.n_r=-6.87",
        "vehicles.leader.model.coefficients=prestero",
    ])
    .unwrap();
    let m = l.scenario.vehicles["leader"].steering_params().unwrap();
    assert_eq!(
        m,
        SteeringParams {
            n_r: -6.87,
            ..SteeringParams::prestero_at(1.543)
        }
    );
    // The run directory's scenario.toml reads back to the same model.
    let again = scenario::load(&l.resolved_toml, "resolved", "thesis-depth", &[]).unwrap();
    assert_eq!(
        again.scenario.vehicles["leader"].steering_params().unwrap(),
        m
    );
}

#[test]
fn the_default_is_the_thesis_set() {
    let l = preset(&[]).unwrap();
    for v in l.scenario.vehicles.values() {
        let m = v.steering_params().unwrap();
        assert_eq!(m, SteeringParams::REMUS100);
        assert_eq!(m.coefficients, SteeringSet::Thesis);
    }
}

#[test]
fn an_unknown_set_is_refused_with_its_key_and_line() {
    let text = THESIS_DEPTH.replace(
        "[vehicles.leader.autopilot]",
        "[vehicles.leader.model]\ncoefficients = \"fossen\"\n\n[vehicles.leader.autopilot]",
    );
    let line = text
        .lines()
        .position(|l| l.starts_with("coefficients = \"fossen\""))
        .unwrap()
        + 1;
    let e = scenario::load(&text, "my.toml", "my", &[]).unwrap_err();
    assert_eq!(e.line, Some(line));
    assert_eq!(e.origin, Origin::Text);
    assert_eq!(e.key.as_deref(), Some("vehicles.leader.model.coefficients"));
    let ErrorKind::Parse { message } = &e.kind else {
        panic!("{e:?}")
    };
    assert_eq!(
        message,
        "unknown variant `fossen`, expected `thesis` or `prestero`"
    );
    // On the command line: one line, exit code 2.
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("my.toml"), &text).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args(["check", "my.toml"])
        .current_dir(tmp.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        format!(
            "error: my.toml:{line}: key 'vehicles.leader.model.coefficients': unknown variant `fossen`, expected `thesis` or `prestero`\n"
        )
    );
}

#[test]
fn check_and_model_name_the_set() {
    let out = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_shoal"))
            .args(args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout).unwrap()
    };
    let c = out(&["check", "thesis-depth"]);
    assert!(
        c.contains("  steering coefficients: thesis (leader, follower)\n"),
        "{c}"
    );
    let c = out(&[
        "check",
        "thesis-depth",
        "--set",
        "vehicles.leader.model.coefficients=prestero",
        "--set",
        "vehicles.leader.model.y_r=3",
    ]);
    assert!(
        c.contains(
            "  steering coefficients: prestero at 1.543 m/s, y_r replaced (leader); thesis (follower)\n"
        ),
        "{c}"
    );
    let m = out(&[
        "model",
        "thesis-depth",
        "--set",
        "vehicles.follower.model.coefficients=prestero",
    ]);
    let follower = &m[m.find("vehicle follower").unwrap()..];
    assert!(
        follower.contains("  steering coefficients: prestero at 1.543 m/s\n"),
        "{follower}"
    );
    // His set's unstable yaw pole (docs/fidelity.md: +1.024 rad/s).
    assert!(
        follower.contains("open-loop sway/yaw poles: 1.02378, -2.33891 rad/s"),
        "{follower}"
    );
}
