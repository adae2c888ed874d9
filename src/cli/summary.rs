//! What `shoal run` prints: the run's summary in a few lines, and where it
//! was written.

use shoal::metrics::{FollowerSummary, SonarSummary};
use shoal::output::run_writer::Written;
use shoal::run::Summary;

use super::out::num;

/// Followers listed one by one; the rest are totalled.
const LISTED: usize = 8;

/// Prints the summary of a finished run and what was written.
pub fn print_summary(s: &Summary, written: &Written) {
    print_run(s);
    for f in s.followers.iter().take(LISTED) {
        print_follower(f);
        if let Some(so) = &f.sonar {
            print_sonar(so);
        }
    }
    if s.followers.len() > LISTED {
        print_fleet(&s.followers);
    }
    print_separation(s);
    print_obstacles(s);
    print_depth(s);
    print_effort(s);
    print_timing(s);
    print_written(written);
}

/// Says how many of `n` per-vehicle lines were left out.
fn more(n: usize) {
    if n > LISTED + 1 {
        say!(
            "    ... and {} more vehicles in summary.json",
            n - LISTED - 1
        );
    }
}

/// Obstacle collisions and each vehicle's closest clearance.
fn print_obstacles(s: &Summary) {
    let Some(o) = &s.obstacles else {
        return;
    };
    say!(
        "  obstacles: {}, {} collisions (clearance < {} m)",
        o.count,
        o.collisions.len(),
        num(o.collision_m, 3)
    );
    for v in o.vehicles.iter().take(LISTED + 1) {
        let out = v.time_out_of_formation_s.map_or(String::new(), |t| {
            format!(
                ", {} s beyond {} m of its slot",
                num(t, 1),
                num(o.out_of_formation_m, 2)
            )
        });
        say!(
            "    {}: closest clearance {:.2} m at t = {} s, {} collisions{out}",
            v.name,
            v.closest_clearance_m,
            num(v.closest_at_s, 2),
            v.collisions
        );
    }
    more(o.vehicles.len());
}

/// Each vehicle's depth keeping, in a run with a vertical plane.
fn print_depth(s: &Summary) {
    let Some(depth) = &s.depth else {
        return;
    };
    for d in depth.iter().take(LISTED + 1) {
        let bottom = match (d.min_altitude_m, d.bottom_hit_s) {
            (_, Some(t)) => format!(", hit the bottom at t = {} s", num(t, 2)),
            (Some(a), None) => format!(", lowest altitude {a:.2} m"),
            (None, None) => String::new(),
        };
        say!(
            "  {} depth: {:.1}-{:.1} m, error RMS {:.3} m (largest {:.3} m), pitch within {:.1} deg, stern within {:.1} deg{bottom}",
            d.name,
            d.depth_range_m[0],
            d.depth_range_m[1],
            d.rms_error_m,
            d.max_abs_error_m,
            d.max_abs_pitch_deg,
            d.max_abs_stern_deg
        );
    }
    more(depth.len());
}

/// Each vehicle's control effort over the whole run.
fn print_effort(s: &Summary) {
    for e in s.effort.iter().take(LISTED + 1) {
        let a = &e.all;
        say!(
            "  {} effort ({}, {}): rudder RMS {:.2} deg, {:.1} % at the limit, {:.2} reversals/s; {:.2} kJ",
            e.name,
            e.actuators,
            e.propulsion,
            a.rudder_rms_deg,
            a.rudder_at_limit_percent,
            a.rudder_reversals_per_s,
            a.propulsive_energy_j / 1e3
        );
    }
    more(s.effort.len());
}

/// Steps, end, stop reason; the waypoint arrivals.
fn print_run(s: &Summary) {
    say!(
        "{}: {} steps of {} s, ended at t = {} s ({:?})",
        s.scenario,
        s.steps,
        num(s.dt_s, 6),
        num(s.end_time_s, 4),
        s.stop_reason
    );
    for w in &s.waypoints {
        let t: Vec<String> = w.reached_s.iter().map(|t| format!("{t:.2}")).collect();
        say!(
            "  {} reached waypoints at t = {} s",
            w.vehicle,
            t.join(", ")
        );
    }
}

/// A follower's start, convergence and formation error.
fn print_follower(f: &FollowerSummary) {
    let start = format!(
        "  {} -> {}: initial range {:.3} m, bearing {:.1} deg; ",
        f.name, f.target, f.initial_range_m, f.initial_bearing_deg
    );
    let (tol, cmd) = (num(f.converge_tol_m, 3), num(f.range_cmd_m, 3));
    match (f.time_to_converge_s, &f.after_convergence) {
        (Some(t), Some(a)) => say!(
            "{start}within {tol} m of {cmd} m from t = {} s; then range {:.3}-{:.3} m (RMS error {:.3} m), bearing RMS {:.2} deg, slot error RMS {:.3} m",
            num(t, 4),
            a.range_min_m,
            a.range_max_m,
            a.range_rms_error_m,
            a.bearing_rms_error_deg,
            a.slot_error_rms_m
        ),
        _ => say!("{start}never within {tol} m of {cmd} m"),
    }
}

/// An fls follower's pings, detections and track.
fn print_sonar(so: &SonarSummary) {
    let opt = |v: Option<f64>, p: usize| v.map_or("-".to_string(), |v| format!("{v:.p$}"));
    say!(
        "    sonar: {} pings at {:.2} Hz, {} detections ({} of the target, {} of other vehicles, {} clutter), {} missed; target in view {:.1}% of the time",
        so.pings,
        so.ping_rate_hz,
        so.detections,
        so.target_detections,
        so.other_vehicle_detections,
        so.false_detections,
        so.missed_detections,
        so.target_in_fov_percent
    );
    let losses: Vec<String> = so
        .track_losses
        .iter()
        .map(|l| match l.reacquired_at_s {
            Some(r) => format!("lost {:.2} s, back {r:.2} s", l.lost_at_s),
            None => format!("lost {:.2} s, never back", l.lost_at_s),
        })
        .collect();
    say!(
        "    track: first at t = {} s; {} losses{}; {} false associations; estimate RMS error {} m, {} deg (measurements {} m, {} deg)",
        opt(so.first_track_at_s, 2),
        so.track_losses.len(),
        if losses.is_empty() {
            String::new()
        } else {
            format!(" ({})", losses.join("; "))
        },
        so.false_associations,
        opt(so.range_est_rms_error_m, 3),
        opt(so.bearing_est_rms_error_deg, 2),
        opt(so.range_meas_rms_error_m, 3),
        opt(so.bearing_meas_rms_error_deg, 2)
    );
}

/// Totals over a fleet too large to list.
fn print_fleet(followers: &[FollowerSummary]) {
    let rms: Vec<(f64, &str)> = followers
        .iter()
        .filter_map(|f| {
            f.after_convergence
                .as_ref()
                .map(|a| (a.slot_error_rms_m, f.name.as_str()))
        })
        .collect();
    let mean = rms.iter().map(|r| r.0).sum::<f64>() / rms.len().max(1) as f64;
    let worst = rms
        .iter()
        .copied()
        .fold((0.0, ""), |a, b| if b.0 > a.0 { b } else { a });
    say!(
        "  ... {} followers in all: slot error RMS {mean:.3} m on average, worst {:.3} m ({}); {} never converged",
        followers.len(),
        worst.0,
        worst.1,
        followers.len() - rms.len()
    );
    let sonars: Vec<&SonarSummary> = followers.iter().filter_map(|f| f.sonar.as_ref()).collect();
    if sonars.is_empty() {
        return;
    }
    let losses: usize = sonars.iter().map(|so| so.track_losses.len()).sum();
    let never_back = sonars
        .iter()
        .flat_map(|so| &so.track_losses)
        .filter(|l| l.reacquired_at_s.is_none())
        .count();
    let false_assoc: u64 = sonars.iter().map(|so| so.false_associations).sum();
    let in_view = sonars
        .iter()
        .map(|so| so.target_in_fov_percent)
        .sum::<f64>()
        / sonars.len() as f64;
    say!(
        "      on sonar: {losses} track losses ({never_back} never back), {false_assoc} false associations; target in view {in_view:.1}% of the time on average"
    );
}

/// The closest approach and the near misses.
fn print_separation(s: &Summary) {
    let Some(sep) = &s.separation else {
        return;
    };
    match (&sep.min_separation_m, &sep.min_pair, &sep.min_at_s) {
        (Some(d), Some(p), Some(t)) => say!(
            "  closest approach {d:.2} m ({} and {} at t = {} s); {} near misses (< {} m), {} collisions (< {} m)",
            p[0],
            p[1],
            num(*t, 4),
            sep.near_misses,
            num(sep.near_miss_m, 3),
            sep.collisions,
            num(sep.collision_m, 3)
        ),
        _ => say!(
            "  no two vehicles came within {} m of each other",
            num(sep.search_radius_m, 3)
        ),
    }
}

/// How fast it ran.
fn print_timing(s: &Summary) {
    if let Some(t) = &s.timing {
        say!(
            "  simulated in {:.3} ms: {:.0}x real time, {:.2e} vehicle-steps/s",
            t.wall_time_s * 1e3,
            t.real_time_factor,
            t.vehicle_steps_per_s
        );
    }
}

/// Where the run went.
fn print_written(w: &Written) {
    let plots = if w.plots.is_empty() {
        String::new()
    } else {
        format!(", plots: {}", w.plots.join(", "))
    };
    say!(
        "  wrote {}/: {}{plots}",
        w.dir.display(),
        w.files.join(", ")
    );
    if !w.viewers.is_empty() {
        say!("  and {}", w.viewers.join(", "));
    }
}
