//! A vehicle model added as one file in `src/model/` and one line in the
//! `models!` list runs everywhere a world runs, with nothing else changed:
//! the recipe of docs/core.md ("Adding a vehicle model"), followed for the
//! first-order Nomoto model (`kind = "nomoto"`, `src/model/nomoto.rs`).
//!
//! Each step of the recipe's checklist is a test here: the kind is listed;
//! `shoal run` records its state by its declared names, and the trace obeys
//! `T r' + r = K delta`; `shoal report` (the page and the MCAP recording)
//! reads that run directory; `shoal sweep` varies one of its parameters; a
//! formation template's followers take it; and a rudder step answers with
//! the gain K and the time constant T of a hand calculation. The Python
//! side is `python/tests/test_toy_model.py`.

mod common;

use std::collections::HashMap;
use std::path::Path;

use common::shoal;

use shoal::model::nomoto::{NomotoParams, NomotoState};
use shoal::model::{self, Vector};
use shoal::output::run_dir::RunDir;
use shoal::scenario::{self, Override};
use shoal::sim::NoObserver;

/// The thesis preset with both vehicles of the new kind.
const KIND: [&str; 4] = [
    "--set",
    "vehicles.leader.model.kind=nomoto",
    "--set",
    "vehicles.follower.model.kind=nomoto",
];

/// The leader's parameters, not the defaults: the run shows they arrive.
const LEADER: (f64, f64) = (2.5, -2.0);

fn ok(args: &[&str], cwd: &Path) -> String {
    let o = shoal(args, cwd);
    assert!(
        o.status.success(),
        "shoal {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// A CSV as its header and its rows, cells by column name.
fn csv(text: &str) -> (Vec<String>, Vec<HashMap<String, String>>) {
    let mut lines = text.lines();
    let head: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            head.iter()
                .cloned()
                .zip(l.split(',').map(str::to_string))
                .collect()
        })
        .collect();
    (head, rows)
}

fn num(row: &HashMap<String, String>, c: &str) -> f64 {
    row[c]
        .parse()
        .unwrap_or_else(|_| panic!("{c} = {:?} is not a number", row[c]))
}

/// The state's components as the model declares them.
fn declared() -> Vec<&'static str> {
    NomotoState::declared().iter().map(|c| c.name).collect()
}

#[test]
fn the_kind_is_listed_once_and_the_default_stays_linear() {
    let names: Vec<&str> = model::KINDS.iter().map(|(n, _)| *n).collect();
    assert_eq!(names, ["linear", "nomoto"]);
    assert_eq!(model::DEFAULT_KIND, "linear");
    // Its state: position, heading and yaw rate; no sway.
    assert_eq!(declared(), ["x_m", "y_m", "psi_rad", "r_radps"]);
    // `shoal check` accepts a scenario of it; an unknown kind is named.
    let tmp = tempfile::tempdir().unwrap();
    let mut args = vec!["check", "thesis"];
    args.extend(KIND);
    ok(&args, tmp.path());
    let o = shoal(
        &[
            "check",
            "thesis",
            "--set",
            "vehicles.leader.model.kind=nomotto",
        ],
        tmp.path(),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("vehicles.leader.model.kind")
            && err.contains("expected one of: linear, nomoto"),
        "{err}"
    );
    // The step-length check finds the closed loops' poles on [r, psi], no
    // pole of an absent sway: the follower's law `delta = -k_b B_err + k_r r`
    // (k_b = 5, k_r = 10) on `T r' + r = K delta` has, by hand,
    // `s^2 + (1 - K k_r) / T s - K k_b / T`.
    let mut args = vec!["check", "thesis"];
    args.extend(KIND);
    args.extend(["--set", "simulation.dt_s=0.5"]);
    let o = shoal(&args, tmp.path());
    let err = String::from_utf8_lossy(&o.stderr);
    let p = NomotoParams::default();
    let (b, c) = ((1.0 - p.k_per_s * 10.0) / p.t_s, -p.k_per_s * 5.0 / p.t_s);
    let root = (b * b / 4.0 - c).sqrt();
    let poles = format!(
        "(poles {:.3}, {:.3} rad/s)",
        -b / 2.0 - root,
        -b / 2.0 + root
    );
    assert!(
        err.contains("vehicle 'follower'") && err.contains(&poles),
        "{poles}: {err}"
    );
    // Its parameters are checked by key.
    let mut args = vec!["check", "thesis"];
    args.extend(KIND);
    args.extend(["--set", "vehicles.follower.model.T_s=0"]);
    let o = shoal(&args, tmp.path());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("vehicles.follower.model.T_s"),
        "{err}"
    );
}

/// `shoal run`, then `shoal report` on its directory.
#[test]
fn shoal_run_and_report_carry_the_models_state() {
    let tmp = tempfile::tempdir().unwrap();
    let t = format!("vehicles.leader.model.T_s={}", LEADER.0);
    let k = format!("vehicles.leader.model.K_per_s={}", LEADER.1);
    let mut args = vec!["run", "thesis", "--out", "d", "--no-plots"];
    args.extend(KIND);
    // Euler, so that each traced step is one evaluation of the derivative.
    args.extend([
        "--set",
        "simulation.integrator=euler",
        "--set",
        &t,
        "--set",
        &k,
    ]);
    ok(&args, tmp.path());
    let d = tmp.path().join("d");

    // The trace: its state columns are the model's, by their declared names.
    let (head, rows) = csv(&read(&d.join("trace.csv")));
    let mut want = vec!["t_s", "vehicle"];
    want.extend(declared());
    want.extend(["rudder_rad", "speed_mps"]);
    assert_eq!(head[..want.len()], want, "{head:?}");
    assert!(!head.iter().any(|h| h == "v_mps"), "{head:?}");

    // The run directory says what ran: the kind and every parameter.
    let resolved: toml::Table = toml::from_str(&read(&d.join("scenario.toml"))).unwrap();
    let model_of = |v: &str| resolved["vehicles"][v]["model"].clone();
    assert_eq!(model_of("leader")["kind"].as_str(), Some("nomoto"));
    assert_eq!(model_of("leader")["T_s"].as_float(), Some(LEADER.0));
    assert_eq!(model_of("leader")["K_per_s"].as_float(), Some(LEADER.1));
    let default = NomotoParams::default();
    assert_eq!(model_of("follower")["T_s"].as_float(), Some(default.t_s));
    assert_eq!(
        model_of("follower")["K_per_s"].as_float(),
        Some(default.k_per_s)
    );

    // The mission flies and the follower holds its station.
    let summary: serde_json::Value = serde_json::from_str(&read(&d.join("summary.json"))).unwrap();
    assert_eq!(summary["stop_reason"], "mission-complete", "{summary}");
    assert_eq!(
        summary["waypoints"][0]["reached_s"]
            .as_array()
            .unwrap()
            .len(),
        7
    );
    let after = &summary["followers"][0]["after_convergence"];
    assert!(
        after["range_rms_error_m"].as_f64().unwrap() < 0.5,
        "{after}"
    );
    let finals = summary["final_states"][0].as_object().unwrap();
    let mut keys: Vec<&str> = finals
        .keys()
        .map(String::as_str)
        .filter(|k| *k != "name")
        .collect();
    keys.sort();
    let mut names = declared();
    names.sort();
    assert_eq!(keys, names);

    // Every step obeys the model under Euler: r' = (K delta - r) / T,
    // psi' = r, and the position moves at the speed along the heading.
    let h: f64 = 0.0625;
    for (vehicle, (t_s, k_per_s)) in [
        ("leader", LEADER),
        ("follower", (default.t_s, default.k_per_s)),
    ] {
        let mine: Vec<&HashMap<String, String>> =
            rows.iter().filter(|r| r["vehicle"] == vehicle).collect();
        assert!(mine.len() > 8000, "{}", mine.len());
        let mut turned = 0.0_f64;
        for w in mine.windows(2) {
            let (a, b) = (w[0], w[1]);
            let (r, psi, delta, u) = (
                num(a, "r_radps"),
                num(a, "psi_rad"),
                num(a, "rudder_rad"),
                num(a, "speed_mps"),
            );
            let r_next = r + h * (k_per_s * delta - r) / t_s;
            assert!(
                (num(b, "r_radps") - r_next).abs() < 1e-12,
                "{vehicle} at t = {}: r {} against {r_next}",
                a["t_s"],
                b["r_radps"]
            );
            assert!((num(b, "psi_rad") - (psi + h * r)).abs() < 1e-12);
            assert!((num(b, "x_m") - (num(a, "x_m") + h * u * psi.cos())).abs() < 1e-9);
            assert!((num(b, "y_m") - (num(a, "y_m") + h * u * psi.sin())).abs() < 1e-9);
            turned = turned.max(r.abs());
        }
        // It turns, within what its rudder can do: |r| <= |K| delta_max.
        assert!(turned > 0.05, "{vehicle}: {turned}");
    }

    // `shoal report`: the page, then the recording.
    ok(&["report", "d"], tmp.path());
    let html = read(&d.join("report.html"));
    assert!(html.len() > 100_000 && html.contains("\"leader\""));
    ok(&["report", "d", "--mcap"], tmp.path());
    let bytes = std::fs::read(d.join("run.mcap")).unwrap();

    // What the viewers read: the run directory's tracks, which take the
    // pose and the yaw rate from the trace by name.
    let run = RunDir::load(&d).unwrap();
    let leader_rows: Vec<_> = rows.iter().filter(|r| r["vehicle"] == "leader").collect();
    let track = &run.tracks[0];
    assert_eq!(track.r_radps.len(), leader_rows.len());
    for (i, r) in leader_rows.iter().enumerate().step_by(97) {
        assert_eq!(track.r_radps[i], num(r, "r_radps"));
        assert_eq!(track.x_m[i], num(r, "x_m"));
    }
    // The recording's vehicle state carries the yaw rate of the trace.
    let by_t: HashMap<String, f64> = leader_rows
        .iter()
        .map(|r| (r["t_s"].clone(), num(r, "r_radps")))
        .collect();
    let mut states = 0;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        if m.channel.topic != "/vehicles/leader/state" {
            continue;
        }
        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        let t = v["t_s"].as_f64().unwrap();
        let r = by_t[&format!("{t:?}")];
        let got = v["yaw_rate_degps"].as_f64().unwrap();
        assert!((got - r.to_degrees()).abs() < 1e-9, "t = {t}: {got}");
        states += 1;
    }
    assert!(states > 100, "{states} state messages");
}

#[test]
fn shoal_sweep_varies_a_parameter_of_the_model() {
    let tmp = tempfile::tempdir().unwrap();
    let mut args = vec![
        "sweep",
        "thesis",
        "--out",
        "s",
        "--no-plots",
        "--jobs",
        "2",
        "--vary",
        "vehicles.leader.model.T_s=2.0,3.426",
        "--vary",
        "vehicles.follower.model.K_per_s=-2.812,-1.5",
    ];
    args.extend(KIND);
    ok(&args, tmp.path());
    let (head, rows) = csv(&read(&tmp.path().join("s").join("runs.csv")));
    assert_eq!(rows.len(), 4);
    assert!(rows.iter().all(|r| r["status"] == "ok"), "{rows:?}");
    assert!(head.iter().any(|h| h == "final_states.leader.r_radps"));
    assert!(!head.iter().any(|h| h.ends_with(".v_mps")), "{head:?}");
    // The grid, the first --vary outermost; each value changes the run.
    let values: Vec<(String, String)> = rows
        .iter()
        .map(|r| {
            (
                r["vehicles.leader.model.T_s"].clone(),
                r["vehicles.follower.model.K_per_s"].clone(),
            )
        })
        .collect();
    assert_eq!(
        values,
        [
            ("2.0".into(), "-2.812".into()),
            ("2.0".into(), "-1.5".into()),
            ("3.426".into(), "-2.812".into()),
            ("3.426".into(), "-1.5".into()),
        ]
    );
    let leader = |r: &HashMap<String, String>| r["effort.leader.all.rudder_rms_deg"].clone();
    let follower = |r: &HashMap<String, String>| r["effort.follower.all.rudder_rms_deg"].clone();
    assert_ne!(leader(&rows[0]), leader(&rows[2]));
    assert_eq!(leader(&rows[0]), leader(&rows[1]));
    assert_ne!(follower(&rows[0]), follower(&rows[1]));
}

/// A template's followers are of the leader's kind (a scenario has one): the
/// wedge's slot law, sliding-mode autopilots, fin servos and propulsion fly
/// the Nomoto vehicles.
#[test]
fn a_formation_of_the_kind_flies() {
    let tmp = tempfile::tempdir().unwrap();
    ok(
        &[
            "run",
            "wedge-5",
            "--out",
            "w",
            "--no-plots",
            "--set",
            "vehicles.leader.model.kind=nomoto",
            "--set",
            "simulation.duration_s=200",
        ],
        tmp.path(),
    );
    let (head, _) = csv(&read(&tmp.path().join("w").join("trace.csv")));
    assert_eq!(head[2..6], declared());
    assert!(head.iter().any(|h| h == "thrust_n"), "{head:?}");
    let summary: serde_json::Value =
        serde_json::from_str(&read(&tmp.path().join("w").join("summary.json"))).unwrap();
    let followers = summary["followers"].as_array().unwrap();
    assert_eq!(followers.len(), 4);
    for f in followers {
        let slot = f["after_convergence"]["slot_error_rms_m"].as_f64().unwrap();
        assert!(slot < 5.0, "{f}");
    }
    assert_eq!(summary["separation"]["collisions"], 0, "{summary}");
}

/// A rudder step held from rest through the one builder and a world:
/// `r(t) = K delta (1 - e^(-t/T))`, `psi(t) = K delta (t - T (1 - e^(-t/T)))`
/// (the solution of `T r' + r = K delta`, `psi' = r`, by hand), with T and K
/// set in the scenario.
#[test]
fn a_rudder_step_answers_with_the_gain_and_the_time_constant() {
    let (t_s, k_per_s, delta, u) = (2.0, -0.5, 0.1, 1.5);
    let sets: Vec<Override> = [
        "vehicles.leader.model.kind=nomoto",
        "vehicles.follower.model.kind=nomoto",
        "vehicles.leader.model.T_s=2.0",
        "vehicles.leader.model.K_per_s=-0.5",
        "simulation.integrator=rk4",
    ]
    .iter()
    .map(|s| Override::parse(s).unwrap())
    .collect();
    let p = scenario::preset("thesis").unwrap();
    let sc = scenario::load(p.toml, "preset thesis", "thesis", &sets)
        .unwrap()
        .scenario;
    let mut world = scenario::build(&sc).unwrap().world;
    let leader = world.id("leader").unwrap();
    world.set_command(
        leader,
        shoal::model::Command {
            rudder_rad: delta,
            speed_mps: u,
            stern_rad: 0.0,
        },
    );
    let h = world.dt_s();
    let steady = k_per_s * delta;
    let mut at_t = None;
    for n in 1..=640 {
        world.step(&mut NoObserver).unwrap();
        let t = n as f64 * h;
        let mut s = [0.0; 4];
        world.states().write(leader, &mut s);
        let [_, _, psi, r] = s;
        let rise = 1.0 - (-t / t_s).exp();
        assert!((r - steady * rise).abs() < 1e-8, "t = {t}: r = {r}");
        let heading = steady * (t - t_s * rise);
        assert!((psi - heading).abs() < 1e-7, "t = {t}: psi = {psi}");
        if t == t_s {
            at_t = Some(r);
        }
    }
    // At t = T the turn has risen to 1 - 1/e of K delta; by 20 T it is K delta
    // (within e^-20).
    let at_t = at_t.unwrap();
    assert!((at_t / steady - (1.0 - (-1.0f64).exp())).abs() < 1e-8);
    let mut s = [0.0; 4];
    world.states().write(leader, &mut s);
    assert!((s[3] - steady).abs() < 1e-8 * steady.abs());
    // A positive rudder turns to port (K < 0), as REMUS's does.
    assert!(s[3] < 0.0);
    // The pose the stages see is the state's.
    assert_eq!(world.poses()[leader].r_radps, s[3]);
}
