//! The behaviour the thesis publishes (Ch. V, Figures 7-10), checked on the
//! `thesis` preset, with the figures of the thesis notes as independent numbers.

mod common;

use common::{preset, rows_of, run};
use shoal::scenario;
use shoal::sim::{Mission, NoObserver, StopReason};

#[test]
fn initial_geometry_is_35_4_m_at_minus_45_degrees() {
    let out = run(&preset("thesis", &[]));
    let f = &out.summary.followers[0];
    assert!(
        (f.initial_range_m - 35.355).abs() < 1e-3,
        "{}",
        f.initial_range_m
    );
    assert!((f.initial_bearing_deg + 45.0).abs() < 1e-9);
    // The follower's first rudder command is -5 * (-45 deg) = 3.93 rad, unsaturated.
    let first = rows_of(&out, 1)[0].telemetry.rudder_rad;
    assert!((first - 3.92699).abs() < 1e-5, "{first}");
}

#[test]
fn all_seven_waypoints_are_reached_at_the_published_times() {
    let out = run(&preset("thesis", &[]));
    assert_eq!(out.summary.steps, 8690);
    assert_eq!(out.summary.stop_reason, StopReason::MissionComplete);
    let t = &out.summary.waypoints[0].reached_s;
    let expect = [60.31, 125.13, 221.69, 285.81, 382.38, 446.50, 543.06];
    assert_eq!(t.len(), 7);
    for (a, b) in t.iter().zip(expect) {
        assert!((a - b).abs() < 0.01, "{t:?}");
    }
    assert_eq!(out.summary.last_step_start_s, 543.0625);
}

#[test]
fn range_converges_to_10_m_and_dips_five_times_at_the_turns() {
    let out = run(&preset("thesis", &[]));
    let f = rows_of(&out, 1);
    let range: Vec<(f64, f64)> = f.iter().map(|r| (r.t_s, r.telemetry.range_m)).collect();
    // Within 10 +/- 0.1 m from t = 46 s.
    let first = range
        .iter()
        .find(|(_, r)| (r - 10.0).abs() <= 0.1)
        .unwrap()
        .0;
    assert!((first - 46.0).abs() < 0.07, "{first}");
    assert_eq!(out.summary.followers[0].time_to_converge_s, Some(first));
    // After 60 s: between 9.53 and 10.035 m.
    let late: Vec<f64> = range
        .iter()
        .filter(|(t, _)| *t > 60.0)
        .map(|p| p.1)
        .collect();
    let (lo, hi) = late
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &r| (a.min(r), b.max(r)));
    assert!(lo > 9.53 && lo < 9.54, "{lo}");
    assert!(hi > 10.03 && hi < 10.036, "{hi}");
    // Exactly five excursions below 9.9 m, each about 9 s after a turn at
    // waypoints 2-6 (the thesis's "five locations").
    let mut dips = Vec::new();
    let mut below = false;
    let mut deepest = (0.0, f64::MAX);
    for &(t, r) in range.iter().filter(|(t, _)| *t > 60.0) {
        if r < 9.9 {
            below = true;
            if r < deepest.1 {
                deepest = (t, r);
            }
        } else if below {
            dips.push(deepest.0);
            below = false;
            deepest = (0.0, f64::MAX);
        }
    }
    assert_eq!(dips.len(), 5, "{dips:?}");
    let wp = &out.summary.waypoints[0].reached_s;
    for (d, w) in dips.iter().zip(&wp[1..6]) {
        assert!(
            d - w > 5.0 && d - w < 13.0,
            "dip at {d} s after waypoint at {w} s"
        );
    }
    for (d, expect) in dips.iter().zip([134.0, 231.0, 295.0, 391.0, 455.0]) {
        assert!((d - expect).abs() < 1.0, "{dips:?}");
    }
}

#[test]
fn bearing_stays_small_on_the_straight_legs_and_moderate_in_turns() {
    let out = run(&preset("thesis", &[]));
    let f = rows_of(&out, 1);
    let wp = &out.summary.waypoints[0].reached_s;
    let deg = |b: f64| shoal::angle::rad_to_deg(shoal::angle::ssa(b));
    let max_after_48 = f
        .iter()
        .filter(|r| r.t_s > 48.5)
        .map(|r| deg(r.telemetry.bearing_rad).abs())
        .fold(0.0, f64::max);
    assert!(max_after_48 < 19.5 && max_after_48 > 18.0, "{max_after_48}");
    // The settled part of each leg: from 40 s after a waypoint switch to the next.
    for w in wp.windows(2) {
        for r in f.iter().filter(|r| r.t_s > w[0] + 40.0 && r.t_s < w[1]) {
            assert!(
                deg(r.telemetry.bearing_rad).abs() < 0.1,
                "t = {} s: {}",
                r.t_s,
                deg(r.telemetry.bearing_rad)
            );
        }
    }
    // Before the first switch, after settling at 48.5 s.
    for r in f.iter().filter(|r| r.t_s > 48.5 && r.t_s < wp[0]) {
        assert!(deg(r.telemetry.bearing_rad).abs() < 0.1);
    }
}

#[test]
fn follower_speed_is_bang_bang_between_its_limits() {
    let out = run(&preset("thesis", &[]));
    for r in rows_of(&out, 1) {
        assert!(r.telemetry.speed_mps == 1.0 || r.telemetry.speed_mps == 2.0);
    }
}

/// Turns the leader's sliding surface S the wrong way (S . B > 0).
fn flip_sliding_surface(world: &mut shoal::sim::World, b: &nalgebra::Vector3<f64>) {
    let mut leader = world.vehicle_mut(0);
    let Some(mission) = leader.pilot.as_any_mut().downcast_mut::<Mission>() else {
        panic!("leader")
    };
    assert!(mission.autopilot.s.dot(b) < 0.0);
    mission.autopilot.s = -mission.autopilot.s;
}

/// The sign of S taken the other way makes the leader turn away from every
/// waypoint (thesis notes): the sign rule S.B < 0 is what makes the mission fly.
#[test]
fn sliding_surface_with_the_wrong_sign_turns_the_leader_away() {
    let sc = preset("thesis", &[]);
    let mut built = scenario::build(&sc).unwrap();
    let (_, b) = sc.vehicles["leader"].heading_plant().unwrap();
    flip_sliding_surface(&mut built.world, &b);
    let mut metrics = built.metrics;
    built.world.run(&mut metrics).unwrap();
    let t = &metrics.waypoints()[0].reached_s;
    // Waypoint 2 still comes (it lies straight ahead); the turn towards waypoint 3
    // goes the long way round, far later than the correct 221.69 s.
    assert!(t.len() >= 3, "{t:?}");
    assert!(t[2] > 300.0, "{t:?}");
    // And the leader's heading went west (negative) first after waypoint 2.
    let mut world = scenario::build(&sc).unwrap().world;
    flip_sliding_surface(&mut world, &b);
    while world.time_s() < t[1] + 5.0 {
        world.step(&mut NoObserver).unwrap();
    }
    assert!(
        world.poses()[0].r_radps < 0.0,
        "turning west toward... {}",
        world.poses()[0].r_radps
    );
}

#[test]
fn the_corrected_variant_runs_and_differs() {
    let a = run(&preset("thesis", &[]));
    let b = run(&preset("thesis-corrected", &[]));
    assert_eq!(b.summary.stop_reason, StopReason::MissionComplete);
    assert_eq!(b.summary.waypoints[0].reached_s.len(), 7);
    assert_ne!(a.summary.steps, b.summary.steps);
    let f = &b.summary.followers[0];
    let after = f
        .after_convergence
        .as_ref()
        .expect("the corrected follower converges");
    assert!(after.range_rms_error_m < 0.5, "{}", after.range_rms_error_m);
    // Its rudder is saturated at 9 degrees.
    for r in rows_of(&b, 1) {
        assert!(r.telemetry.rudder_rad.abs() <= 9f64.to_radians() + 1e-12);
    }
}

#[test]
fn same_scenario_same_bits() {
    let a = run(&preset("thesis-current", &[]));
    let b = run(&preset("thesis-current", &[]));
    // NaN cells (range for the leader) compare unequal, so compare the CSV text.
    let csv = |o: &shoal::run::RunOutput| shoal::output::trace_csv(&o.trace);
    assert!(csv(&a) == csv(&b), "two runs of one scenario differ");
}
