//! Fleets: templates, slot keeping, separation safety, determinism across threads.

mod common;

use common::{Csv, preset, rows_of, run};
use shoal::run::RunOutput;

/// Worst distance from the slot of each follower on the settled part of the
/// straight legs (from `settle_s` after a waypoint switch to the next switch).
fn worst_on_legs(out: &RunOutput, settle_s: f64) -> Vec<(String, f64)> {
    let wp = &out.summary.waypoints[0].reached_s;
    let mut legs = vec![(0.0, wp[0])];
    legs.extend(wp.windows(2).map(|w| (w[0], w[1])));
    (1..out.summary.vehicles.len() as u32)
        .map(|v| {
            let worst = rows_of(out, v)
                .iter()
                .filter(|r| legs.iter().any(|(a, b)| r.t_s > a + settle_s && r.t_s < *b))
                .map(|r| r.telemetry.slot_error_m(r.state.x_m, r.state.y_m))
                .fold(0.0, f64::max);
            (out.summary.vehicles[v as usize].clone(), worst)
        })
        .collect()
}

#[test]
fn wedge_5_expands_into_four_followers_in_their_slots() {
    let sc = preset("wedge-5-ideal", &[]);
    let names: Vec<&str> = sc.vehicles.keys().map(String::as_str).collect();
    assert_eq!(names, ["leader", "f1", "f2", "f3", "f4"]);
    let h = 10.0 / 2f64.sqrt();
    // Leader at (0, 100) heading north: starboard is east.
    let expect = [
        (-h, 100.0 + h),
        (-h, 100.0 - h),
        (-2.0 * h, 100.0 + 2.0 * h),
        (-2.0 * h, 100.0 - 2.0 * h),
    ];
    let targets = ["leader", "leader", "f1", "f2"];
    for ((name, (x, y)), target) in ["f1", "f2", "f3", "f4"].iter().zip(expect).zip(targets) {
        let v = &sc.vehicles[*name];
        assert!(
            (v.start.x_m - x).abs() < 1e-9 && (v.start.y_m - y).abs() < 1e-9,
            "{name}"
        );
        assert_eq!(v.follow.as_ref().unwrap().target, target);
    }
}

#[test]
fn with_the_ideal_sensor_every_wedge_follower_settles_within_1_m_on_straight_legs() {
    // The ideal sensor needs no keep-in-view constraint.
    let out = run(&preset(
        "wedge-5-ideal",
        &[
            "formation.sonar.kind=ideal",
            "formation.follow.slot_law.keep_in_view_deg=0",
        ],
    ));
    assert_eq!(out.summary.waypoints[0].reached_s.len(), 7);
    for (name, worst) in worst_on_legs(&out, 40.0) {
        assert!(worst < 1.0, "{name}: {worst} m from its slot");
    }
}

#[test]
fn chain_10_reports_the_error_of_every_link() {
    let out = run(&preset("chain-10", &["formation.sonar.kind=ideal"]));
    let f = &out.summary.followers;
    assert_eq!(f.len(), 9);
    for (k, f) in f.iter().enumerate() {
        let expect = if k == 0 {
            "leader".to_string()
        } else {
            format!("f{k}")
        };
        assert_eq!(f.target, expect);
        let a = f.after_convergence.as_ref().expect("converged");
        assert!(
            a.slot_error_rms_m.is_finite() && a.slot_error_rms_m < 5.0,
            "{}: {}",
            f.name,
            a.slot_error_rms_m
        );
    }
    // Disturbances from the turns pass down the chain: each link settles later
    // than the one ahead. 80 s after a turn all are within 1 m of their slots,
    // the last link the furthest out.
    let worst = worst_on_legs(&out, 80.0);
    for (name, w) in &worst {
        assert!(*w < 1.0, "{name}: {w} m");
    }
    assert!(worst[8].1 > 3.0 * worst[0].1, "{worst:?}");
    let at_60 = worst_on_legs(&out, 60.0);
    assert!(at_60[8].1 > 1.0 && at_60[0].1 < 0.5, "{at_60:?}");
}

/// Two followers given the same slot: without avoidance they end up on top of
/// each other; with it they never come within the collision distance.
#[test]
fn avoidance_keeps_two_followers_with_one_slot_apart() {
    let base = r#"
        [simulation]
        integrator = "rk4"
        duration_s = 300.0
        [vehicles.leader]
        start = { x_m = 0.0, y_m = 0.0 }
        [vehicles.leader.mission]
        waypoints = [[2000.0, 0.0]]
        [vehicles.a]
        start = { x_m = -10.0, y_m = -4.0 }
        [vehicles.a.follow]
        target = "leader"
        frame = "target"
        min_speed_mps = 0.5
        [vehicles.b]
        start = { x_m = -10.0, y_m = 4.0 }
        [vehicles.b.follow]
        target = "leader"
        frame = "target"
        min_speed_mps = 0.5
    "#;
    let load = |sets: &[&str]| {
        let o: Vec<_> = sets
            .iter()
            .map(|s| shoal::scenario::Override::parse(s).unwrap())
            .collect();
        shoal::scenario::load(base, "test", "avoid", &o)
            .unwrap()
            .scenario
    };
    let off = run(&load(&[]));
    let sep_off = off.summary.separation.as_ref().unwrap();
    assert!(sep_off.collisions >= 1, "{sep_off:?}");
    let on = run(&load(&[
        "vehicles.a.follow.avoidance.enabled=true",
        "vehicles.b.follow.avoidance.enabled=true",
    ]));
    let sep_on = on.summary.separation.as_ref().unwrap();
    assert_eq!(sep_on.collisions, 0, "{sep_on:?}");
    assert!(sep_on.min_separation_m.unwrap() > sep_on.collision_m);
}

#[test]
fn separation_of_the_thesis_pair_is_its_minimum_range() {
    let out = run(&preset("thesis", &[]));
    let sep = out.summary.separation.as_ref().unwrap();
    let min_range = rows_of(&out, 1)
        .iter()
        .map(|r| r.telemetry.range_m)
        .fold(f64::MAX, f64::min);
    assert!((sep.min_separation_m.unwrap() - min_range).abs() < 1e-12);
    assert_eq!(sep.near_misses + sep.collisions, 0);
}

/// Large fleets compute their commands on all cores; the bits must not depend
/// on how many.
#[test]
fn fleet_output_does_not_depend_on_the_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    let run_with = |threads: &str, out: &str| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_shoal"))
            .args([
                "run",
                "fleet-1000",
                "--set",
                "formation.count=299",
                "--set",
                "formation.columns=15",
                "--set",
                "simulation.duration_s=60",
                "--no-plots",
                "--every",
                "4",
                "--out",
                out,
            ])
            .env("RAYON_NUM_THREADS", threads)
            .current_dir(tmp.path())
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(tmp.path().join(out).join("trace.csv")).unwrap()
    };
    let one = run_with("1", "one");
    let two = run_with("2", "two");
    assert!(one == two, "traces differ between 1 and 2 threads");
    let csv = Csv::parse(&one);
    assert_eq!(csv.rows.len(), 300 * (960 / 4));
}

/// wedge-5-ideal on its FLS, over several seeds: every follower, the rank-2 ones
/// included, keeps its track on its own target the whole mission (no ping's
/// associated echo comes from another vehicle or clutter, by the pings' ground
/// truth), never loses it, keeps it inside the fan, and holds its slot on the
/// straight legs.
#[test]
fn wedge_5_on_fls_every_follower_keeps_its_own_target_and_its_slot() {
    for seed in [1, 2, 3, 4] {
        let out = run(&preset(
            "wedge-5-ideal",
            &[&format!("simulation.seed={seed}")],
        ));
        assert_eq!(out.summary.waypoints[0].reached_s.len(), 7, "seed {seed}");
        for f in &out.summary.followers {
            let s = f.sonar.as_ref().expect("fls follower");
            assert_eq!(s.false_associations, 0, "seed {seed} {}: {s:?}", f.name);
            assert!(s.track_losses.is_empty(), "seed {seed} {}: {s:?}", f.name);
            assert!(
                s.target_in_fov_percent > 99.9,
                "seed {seed} {}: {s:?}",
                f.name
            );
            assert!(
                s.range_est_rms_error_m.unwrap() < 0.2,
                "seed {seed} {}: {s:?}",
                f.name
            );
        }
        for (name, worst) in worst_on_legs(&out, 40.0) {
            assert!(worst < 2.0, "seed {seed} {name}: {worst} m from its slot");
        }
    }
}
