//! The `thesis` presets against independent runs of the thesis's MATLAB appendix.
//!
//! Golden traces in tests/data/appendix/ were produced by GNU Octave running the
//! appendix script as written (reference/follow_the_leader.m, with only the fixes
//! listed in reference/README.md); reference/appendix.py is a separate plain-Python
//! port that agrees with the Octave run to 6e-14 m. Neither uses shoal's code.
//! The issue asks for 1e-6 m at every step; the bound here is 1e-9 m, so the
//! trig-free algebra in the loop is checked too.

mod common;

use common::{Csv, preset, rows_of, run};

const TOL_M: f64 = 1e-9;

fn compare(sc_name: &str, sets: &[&str], reference: &Csv) {
    let out = run(&preset(sc_name, sets));
    let leader = rows_of(&out, 0);
    let follower = rows_of(&out, 1);
    assert_eq!(
        leader.len(),
        reference.rows.len(),
        "{sc_name} {sets:?}: step count"
    );
    assert_eq!(out.summary.steps as usize, reference.rows.len());
    let mut worst = 0.0f64;
    for (i, (l, f)) in leader.iter().zip(&follower).enumerate() {
        let d = [
            (l.state.x_m - reference.f(i, "x_leader_m")).abs(),
            (l.state.y_m - reference.f(i, "y_leader_m")).abs(),
            (f.state.x_m - reference.f(i, "x_follower_m")).abs(),
            (f.state.y_m - reference.f(i, "y_follower_m")).abs(),
        ];
        let m = d.iter().copied().fold(0.0, f64::max);
        assert!(
            m < TOL_M,
            "{sc_name} {sets:?}: step {} (t = {} s) differs by {m} m",
            i + 1,
            l.t_s
        );
        worst = worst.max(m);
        assert_eq!(
            l.telemetry.waypoint as f64,
            reference.f(i, "waypoint"),
            "waypoint at step {}",
            i + 1
        );
        assert_eq!(
            f.telemetry.speed_mps,
            reference.f(i, "speed_follower_mps"),
            "speed at step {}",
            i + 1
        );
        assert!((l.telemetry.rudder_rad - reference.f(i, "rudder_leader_rad")).abs() < 1e-9);
        assert!((f.telemetry.rudder_rad - reference.f(i, "rudder_follower_rad")).abs() < 1e-9);
        assert!((f.telemetry.range_m - reference.f(i, "range_m")).abs() < 1e-9);
        assert!((f.telemetry.bearing_rad - reference.f(i, "bearing_rad")).abs() < 1e-9);
    }
    eprintln!(
        "{sc_name} {sets:?}: {} steps, worst position difference {worst:e} m",
        leader.len()
    );
}

#[test]
fn thesis_matches_the_octave_run_of_the_appendix_at_every_step() {
    let reference = Csv::parse(include_str!("data/appendix/no_current.csv"));
    assert_eq!(reference.rows.len(), 8690);
    compare("thesis", &[], &reference);
}

#[test]
fn thesis_current_matches_the_octave_run_with_a_north_current() {
    let reference = Csv::parse(include_str!("data/appendix/current_0.2_north.csv"));
    compare("thesis-current", &[], &reference);
}

/// Currents shoal has never been tuned on, against the Python port run now.
#[test]
fn thesis_matches_the_python_port_of_the_appendix_for_other_currents() {
    let root = env!("CARGO_MANIFEST_DIR");
    for (uc, vc) in [(0.137, -0.071), (-0.25, 0.18), (0.05, 0.3), (0.0, -0.22)] {
        let out = std::process::Command::new("python3")
            .arg(format!("{root}/reference/appendix.py"))
            .args(["--uc", &uc.to_string(), "--vc", &vc.to_string()])
            .output()
            .expect("python3 runs (the README's setup installs nothing else for it)");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let reference = Csv::parse(&String::from_utf8(out.stdout).unwrap());
        compare(
            "thesis",
            &[
                &format!("current.north={uc}"),
                &format!("current.east={vc}"),
            ],
            &reference,
        );
    }
}
