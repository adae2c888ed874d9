//! The follower flying on its FLS and tracker alone: the thesis mission with
//! `thesis-sonar` against the ideal-sensor run, `lost-contact` finding its
//! leader, a lost-and-found track, and reproducibility from the seed.

mod common;

use shoal::output::{detections_csv, trace_csv};
use shoal::run::{RunOutput, run};
use shoal::scenario::{self, Override};
use shoal::tracking::ContactState;

fn run_preset(name: &str, sets: &[&str]) -> RunOutput {
    let p = scenario::preset(name).unwrap();
    let o: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    let sc = scenario::load(p.toml, name, name, &o).unwrap().scenario;
    run(&sc, Some(1)).unwrap()
}

#[test]
fn thesis_sonar_converges_and_keeps_the_commanded_range() {
    let ideal = run_preset("thesis", &[]);
    let sonar = run_preset("thesis-sonar", &[]);
    let (fi, fs) = (&ideal.summary.followers[0], &sonar.summary.followers[0]);
    let (ai, as_) = (
        fi.after_convergence.as_ref().unwrap(),
        fs.after_convergence.as_ref().unwrap(),
    );
    eprintln!(
        "ideal: converged {:?} s, RMS {:.4} m; thesis-sonar: converged {:?} s, RMS {:.4} m, range {:.3}-{:.3} m",
        fi.time_to_converge_s,
        ai.range_rms_error_m,
        fs.time_to_converge_s,
        as_.range_rms_error_m,
        as_.range_min_m,
        as_.range_max_m
    );
    // Converges within a few seconds of the ideal run and keeps 10 m within 1 m.
    assert!((fs.time_to_converge_s.unwrap() - fi.time_to_converge_s.unwrap()).abs() < 5.0);
    assert!(as_.range_rms_error_m < 0.2, "{}", as_.range_rms_error_m);
    assert!(as_.range_min_m > 9.0 && as_.range_max_m < 11.0);
    assert!(as_.range_rms_error_m < 3.0 * ai.range_rms_error_m);
    let so = fs.sonar.as_ref().unwrap();
    assert!(so.track_losses.is_empty());
    assert_eq!(so.false_associations, 0);
    assert!(so.first_track_at_s.unwrap() < 1.0);
    assert!(so.range_est_rms_error_m.unwrap() < so.range_meas_rms_error_m.unwrap());
    // The trace's measured and estimated columns are there on the follower's rows.
    let f_rows: Vec<_> = common::rows(&sonar)
        .into_iter()
        .filter(|r| r.vehicle == 1)
        .collect();
    let with_meas = f_rows
        .iter()
        .filter(|r| r.telemetry.range_meas_m.is_finite())
        .count();
    let associated = sonar
        .trace
        .detections()
        .iter()
        .filter(|d| d.associated)
        .count();
    assert_eq!(with_meas, associated);
    assert!(associated as f64 > 0.99 * so.target_detections as f64);
    assert!(
        f_rows[100..]
            .iter()
            .all(|r| r.telemetry.contact == ContactState::Tracking
                || r.telemetry.contact == ContactState::Coasting)
    );
}

#[test]
fn lost_contact_finds_the_leader_then_holds_formation() {
    let out = run_preset("lost-contact", &[]);
    let f = &out.summary.followers[0];
    let so = f.sonar.as_ref().unwrap();
    let rows: Vec<_> = common::rows(&out)
        .into_iter()
        .filter(|r| r.vehicle == 1)
        .collect();
    // At the start the leader is behind, out of view, and the follower searches.
    assert!(!rows[0].telemetry.target_in_fov);
    assert_ne!(rows[1].telemetry.contact, ContactState::Tracking);
    let found = so.first_track_at_s.expect("acquires the leader");
    eprintln!(
        "lost-contact: first track at {found} s, converged at {:?}",
        f.time_to_converge_s
    );
    assert!(found > 1.0 && found < 60.0);
    let conv = f.time_to_converge_s.unwrap();
    assert!(conv > found);
    let a = f.after_convergence.as_ref().unwrap();
    assert!(a.range_rms_error_m < 0.3 && a.range_max_m < 12.0, "{a:?}");
    // Never far (the leader flies away at 1.5 m/s while the follower turns
    // around: at most about 41 m), never NaN.
    for r in &rows {
        assert!(r.state.is_finite() && r.telemetry.range_m < 60.0);
    }
}

#[test]
fn a_lost_track_is_coasted_searched_for_and_reacquired() {
    // A 30 degree fan loses the leader in the mission's turns.
    let out = run_preset("thesis-sonar", &["vehicles.follower.sonar.fov_deg=30"]);
    let so = out.summary.followers[0].sonar.as_ref().unwrap();
    assert!(!so.track_losses.is_empty());
    let states: Vec<ContactState> = common::rows(&out)
        .into_iter()
        .filter(|r| r.vehicle == 1)
        .map(|r| r.telemetry.contact)
        .collect();
    for l in &so.track_losses {
        let back = l.reacquired_at_s.expect("reacquired");
        assert!(back > l.lost_at_s);
    }
    // Coasting precedes every loss; lost precedes searching.
    for w in states.windows(2) {
        if w[0].has_target() && !w[1].has_target() {
            assert_eq!(w[0], ContactState::Coasting);
        }
        if w[1] == ContactState::Searching && w[0] != ContactState::Searching {
            assert!(matches!(w[0], ContactState::Lost | ContactState::Tentative));
        }
    }
    assert!(states.contains(&ContactState::Lost));
    for r in &common::rows(&out) {
        assert!(r.state.is_finite());
    }
    // Clutter does not capture the coasting track: the follower stays close.
    let a = out.summary.followers[0].after_convergence.as_ref().unwrap();
    assert!(a.range_max_m < 20.0, "{a:?}");
}

#[test]
fn same_seed_same_bits_other_seed_other_noise() {
    let csv = |o: &RunOutput| (trace_csv(&o.trace), detections_csv(&o.trace));
    let short = "simulation.duration_s=60";
    let a = csv(&run_preset("thesis-sonar", &[short]));
    let b = csv(&run_preset("thesis-sonar", &[short]));
    assert_eq!(a, b);
    let c = csv(&run_preset(
        "thesis-sonar",
        &[short, "simulation.seed=2006"],
    ));
    assert_ne!(a.1, c.1);
    assert_ne!(a.0, c.0);
}

#[test]
fn a_column_of_twenty_sees_each_other_through_the_grid() {
    // A leader and 19 fls followers in a column, each following the one ahead:
    // more vehicles than the direct-test threshold, so pings go through the
    // grid; every other vehicle is a target, nearer ones occlude farther ones.
    let mut toml = String::from(
        "name = \"column\"\n[simulation]\nduration_s = 120.0\nseed = 3\n\
         [output]\nplots = false\n\
         [vehicles.v0]\nstart = { x_m = 0.0, y_m = 0.0 }\n\
         [vehicles.v0.mission]\nspeed_mps = 1.543\nwaypoints = [[400.0, 0.0]]\n",
    );
    for i in 1..20 {
        toml.push_str(&format!(
            "[vehicles.v{i}]\nstart = {{ x_m = {}, y_m = {} }}\n\
             [vehicles.v{i}.follow]\ntarget = \"v{}\"\nspeed_heading = \"own\"\nrudder_limit_deg = 9.0\n\
             [vehicles.v{i}.sonar]\nkind = \"fls\"\nmin_range_m = 1.0\n",
            -10.0 * i as f64,
            if i % 2 == 0 { 1.0 } else { -1.0 },
            i - 1
        ));
    }
    let sc = scenario::load(&toml, "column", "column", &[])
        .unwrap()
        .scenario;
    let out = run(&sc, Some(1)).unwrap();
    let mut others = 0;
    for f in &out.summary.followers {
        let so = f.sonar.as_ref().unwrap();
        others += so.other_vehicle_detections;
        assert!(so.first_track_at_s.unwrap() < 2.0, "{}", f.name);
        let a = f.after_convergence.as_ref().expect("converges");
        assert!(a.range_rms_error_m < 0.5, "{}: {a:?}", f.name);
    }
    assert!(others > 0);
    for r in &common::rows(&out) {
        assert!(r.state.is_finite());
    }
}

#[test]
fn a_weak_sonar_misses_and_the_counts_add_up() {
    // 40 dB less source level and a 25 m formation: SE = 80 - 2 TL(25) - 10 =
    // 8.8 dB, Pd = 0.94 at 25 m (sonar equation); an all-round fan keeps the
    // leader in view.
    let out = run_preset(
        "thesis-sonar",
        &[
            "vehicles.follower.sonar.source_level_db=155",
            "vehicles.follower.sonar.fov_deg=360",
            "vehicles.follower.follow.range_m=25",
            "simulation.duration_s=120",
        ],
    );
    let so = out.summary.followers[0].sonar.as_ref().unwrap();
    assert_eq!(so.target_in_fov_percent, 100.0);
    // Every ping either detects the leader or misses it (nothing occludes it).
    assert_eq!(so.target_detections + so.missed_detections, so.pings);
    let miss = so.missed_detections as f64 / so.pings as f64;
    assert!(miss > 0.03 && miss < 0.2, "{miss}");
    assert_eq!(
        so.detections,
        so.target_detections + so.false_detections + so.other_vehicle_detections
    );
    assert_eq!(out.trace.detections().len() as u64, so.detections);
    assert!(so.first_track_at_s.is_some());
    for r in &common::rows(&out) {
        assert!(r.state.is_finite());
    }
}

#[test]
fn the_estimated_heading_speed_law_holds_formation_too() {
    // docs/sonar.md: with the thesis's always-saturated speed law, own and
    // estimated heading give the same commands while the leader is ahead.
    let own = run_preset("thesis-sonar", &["simulation.duration_s=200"]);
    let track = run_preset(
        "thesis-sonar",
        &[
            "simulation.duration_s=200",
            "vehicles.follower.follow.speed_heading=\"track\"",
        ],
    );
    let f = &track.summary.followers[0];
    assert!(f.after_convergence.as_ref().unwrap().range_rms_error_m < 0.2);
    let speeds = |o: &RunOutput| -> Vec<f64> {
        common::rows(o)
            .into_iter()
            .filter(|r| r.vehicle == 1)
            .map(|r| r.telemetry.speed_mps)
            .collect()
    };
    assert_eq!(speeds(&own), speeds(&track));
}
