//! Small runs for the figures' tests: a leader and a follower.

use crate::metrics::{FollowerSummary, WaypointLog};
use crate::run::Summary;
use crate::sim::StopReason;

use super::{PlotInput, Series};

/// A follower of `target`, converged at `converged_at` s.
pub(super) fn follower(name: &str, target: &str, converged_at: Option<f64>) -> FollowerSummary {
    FollowerSummary {
        name: name.into(),
        target: target.into(),
        range_cmd_m: 10.0,
        bearing_cmd_deg: 0.0,
        initial_range_m: 10.0,
        initial_bearing_deg: 0.0,
        converge_tol_m: 0.5,
        time_to_converge_s: converged_at,
        after_convergence: None,
        contact_fraction: 1.0,
        sonar: None,
        modem: None,
    }
}

/// The summary of a 100 s run with these followers.
pub(super) fn summary(followers: Vec<FollowerSummary>) -> Summary {
    Summary {
        scenario: "test".into(),
        steps: 100,
        dt_s: 1.0,
        last_step_start_s: 99.0,
        end_time_s: 100.0,
        stop_reason: StopReason::TimeLimit,
        vehicles: Vec::new(),
        waypoints: vec![WaypointLog {
            vehicle: "leader".into(),
            reached_s: vec![],
        }],
        followers,
        separation: None,
        modem: None,
        final_states: Vec::new(),
        effort: Vec::new(),
        depth: None,
        timing: None,
        obstacles: None,
    }
}

/// A leader and one follower whose range is `range(t)`.
pub(super) fn input<'a>(s: &'a Summary, range: impl Fn(f64) -> f64) -> PlotInput<'a> {
    let t: Vec<f64> = (0..100).map(|k| k as f64).collect();
    let leader = Series {
        name: "leader".into(),
        t: t.clone(),
        x: t.clone(),
        y: vec![0.0; 100],
        psi: vec![0.0; 100],
        range: vec![f64::NAN; 100],
        bearing: vec![f64::NAN; 100],
        rudder: vec![0.0; 100],
        rudder_cmd: vec![0.0; 100],
        speed: vec![1.5; 100],
        speed_cmd: vec![1.5; 100],
        ..Series::default()
    };
    let follower = Series {
        name: "follower".into(),
        range: t.iter().map(|&t| range(t)).collect(),
        bearing: vec![0.0; 100],
        ..leader.clone()
    };
    PlotInput {
        title: "test",
        series: vec![leader, follower],
        waypoints: vec![],
        commands: vec![None, Some((10.0, 0.0))],
        current: (0.0, 0.0),
        summary: s,
        fleet: &[],
        obstacles: vec![],
    }
}
