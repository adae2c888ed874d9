//! Runs that go wrong say so, and nothing hangs: the cases of the issue
//! "Reliability", item 2 (a step past the integrator's stability limit, a
//! three-second RK4 step), and the memory of a long time limit (item 3).

mod common;

use std::time::{Duration, Instant};

use shoal::model::Breach;
use shoal::run::RunError;
use shoal::sim::SimError;

fn diverged(sets: &[&str]) -> (f64, String, Breach) {
    let sc = common::preset("thesis", sets);
    match shoal::run::run_metrics_only(&sc) {
        Err(RunError::Sim(SimError::Diverged {
            t_s,
            vehicle,
            breach,
            ..
        })) => (t_s, vehicle, breach),
        other => panic!("{sets:?}: expected a divergence, got {other:?}"),
    }
}

/// With `dt_s = 0.75` the lagged Euler scheme blows up (its limit for the
/// follower's closed loop is 0.084 s), yaw rates reaching 1e4 rad/s while
/// waypoints were "reached" in seconds and the run reported MissionComplete.
/// Now the run stops as diverged within a few seconds, at the envelope.
#[test]
fn a_step_past_the_stability_limit_stops_as_diverged_not_mission_complete() {
    for dt in ["0.75", "1", "2", "3"] {
        let (t_s, vehicle, breach) = diverged(&[&format!("simulation.dt_s={dt}")]);
        assert!(t_s < 60.0, "dt {dt}: {t_s}");
        assert_eq!(vehicle, "follower");
        assert!(
            matches!(
                breach,
                Breach::Beyond {
                    quantity: "r_radps" | "v_mps",
                    ..
                }
            ),
            "dt {dt}: {breach:?}"
        );
    }
}

/// Prestero's horizontal set is open-loop unstable (a yaw pole at +1.02
/// rad/s), so it has no steady turn to bound its envelope. Flown by the
/// thesis's leader it holds its heading until the first 90 degree turn at
/// t = 125 s, where its rudder saturates and the yaw runs away: the run stops
/// there, at a full turn a second, instead of spinning to 1e4 rad/s while
/// "reaching" its waypoints.
#[test]
fn an_open_loop_unstable_model_is_stopped_when_it_spins() {
    let (t_s, vehicle, breach) = diverged(&["vehicles.leader.model.coefficients=\"prestero\""]);
    assert_eq!(vehicle, "leader");
    assert!((125.0..135.0).contains(&t_s), "{t_s}");
    match breach {
        Breach::Beyond {
            quantity, limit, ..
        } => {
            assert_eq!(quantity, "r_radps");
            assert_eq!(limit, 2.0 * std::f64::consts::PI);
        }
        other => panic!("{other:?}"),
    }
}

/// `dt_s = 3` with RK4 hung at 100 % CPU (headings near 1e85 made the
/// appendix's heading de-wrap loop endless). Now it stops at once.
#[test]
fn rk4_with_a_three_second_step_stops_instead_of_hanging() {
    let started = Instant::now();
    let (t_s, _, _) = diverged(&["simulation.dt_s=3", "simulation.integrator=rk4"]);
    assert!(t_s <= 30.0, "{t_s}");
    assert!(started.elapsed() < Duration::from_secs(5));
    // And a heading wound far past any turn count comes back within +/- 2 pi.
    assert!(shoal::angle::dewrap_2pi(1e85).abs() <= 2.0 * std::f64::consts::PI);
}

/// The envelope keeps every preset's states: none of them diverges.
#[test]
fn the_envelope_admits_every_preset() {
    for p in [
        "thesis",
        "thesis-current",
        "thesis-corrected",
        "thesis-corrected-ideal",
        "thesis-sonar",
        "lost-contact",
    ] {
        let sc = common::preset(p, &[]);
        assert!(shoal::run::run_metrics_only(&sc).is_ok(), "{p}");
    }
}

/// `duration_s = 1e7` aborted with "memory allocation of 48640000304 bytes
/// failed": the recorder allocated for the whole time limit up front. It
/// records a chunk at a time, whatever the limit (the thesis mission still
/// ends at 543 s).
#[test]
fn a_long_time_limit_does_not_allocate_for_the_whole_limit() {
    let sc = common::preset("thesis", &["simulation.duration_s=1e7"]);
    let out = shoal::run::run(&sc, None).expect("runs");
    assert_eq!(out.summary.steps, 8690);
    assert_eq!(out.trace.len(), 2 * 8690);
}

/// `shoal check` computes the stability limit from the vehicles' closed-loop
/// poles and warns (exit 0: the scenario is valid) when the step is past it.
#[test]
fn check_warns_when_the_step_is_past_the_stability_limit() {
    let check = |dt: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_shoal"))
            .args(["check", "thesis", "--set", &format!("simulation.dt_s={dt}")])
            .output()
            .expect("shoal runs")
    };
    let o = check("0.25");
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("warning: a step of 0.25 s is beyond the lagged-euler scheme's stability limit of 0.084 s for vehicle 'follower'"),
        "{err}"
    );
    let o = check("0.0625");
    assert!(o.status.success() && !String::from_utf8_lossy(&o.stderr).contains("warning"));
}

/// A seed above i64::MAX loads from `--set`; a sweep over seeds from it ran
/// its first run as "invalid" and wrote the seed column as -1.
#[test]
fn a_sweep_from_a_seed_above_i64_max_runs_and_writes_the_seeds_whole() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sw");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args(["sweep", "thesis-sonar", "--out"])
        .arg(&out)
        .args([
            "--vary",
            "current.north=0",
            "--seeds",
            "2",
            "--set",
            "simulation.seed=18446744073709551614",
            "--set",
            "simulation.duration_s=5",
            "--no-plots",
        ])
        .output()
        .expect("shoal runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let csv = common::Csv::parse(&table);
    let (seed, status) = (csv.col("seed"), csv.col("status"));
    let seeds: Vec<&str> = csv.rows.iter().map(|r| r[seed].as_str()).collect();
    assert_eq!(seeds, ["18446744073709551614", "18446744073709551615"]);
    assert!(csv.rows.iter().all(|r| r[status] != "invalid"));
}

/// The appendix's follower commands its rudder unsaturated (its first command
/// is 225 degrees); on a speed-scaled model at 2 m/s that drives its yaw rate
/// to 35 rad/s within 3 s, five turns a second, which the run used to take
/// in its stride. It is now stopped there.
#[test]
fn an_unsaturated_rudder_on_a_speed_scaled_model_is_stopped_at_the_envelope() {
    let (t_s, vehicle, breach) = diverged(&[
        "vehicles.follower.model.speed_dependence=scaled",
        "vehicles.leader.model.speed_dependence=scaled",
    ]);
    assert!(t_s < 5.0 && vehicle == "follower", "{t_s} {vehicle}");
    assert!(matches!(
        breach,
        Breach::Beyond {
            quantity: "r_radps",
            ..
        }
    ));
}
