//! Navigation drift: its statistics over many runs against the configured
//! errors, the exact drift of a constant bias and scale in a whole run, the
//! truth beside the estimate in the trace, and which followers it touches.

mod common;

use shoal::model::{Pose, State, VehicleState};
use shoal::navigation::{Navigation, NavigationParams};
use shoal::output::trace_csv;

fn at(x_m: f64, y_m: f64) -> Pose {
    VehicleState {
        x_m,
        y_m,
        ..Default::default()
    }
    .pose()
}

/// The errors after `steps` steps of `dt_s` north at `speed_mps`, one
/// vehicle per seed.
fn straight(
    p: &NavigationParams,
    runs: u64,
    steps: u64,
    dt_s: f64,
    speed_mps: f64,
) -> Vec<(f64, f64)> {
    (0..runs)
        .map(|seed| {
            let mut n = Navigation::new(p, seed, 3);
            let mut from = at(0.0, 0.0);
            for k in 1..=steps {
                let to = at(k as f64 * dt_s * speed_mps, 0.0);
                n.advance(&from, &to, dt_s);
                from = to;
            }
            n.error_m()
        })
        .collect()
}

fn mean(v: impl Iterator<Item = f64>) -> (f64, usize) {
    let (mut s, mut n) = (0.0, 0);
    for x in v {
        s += x;
        n += 1;
    }
    (s / n as f64, n)
}

/// A bias of sd 0.3 degrees and a scale error of sd 0.3 %: on 1 km north the
/// error is about s D along track and b D across, so over 4000 vehicles the
/// mean squares of error / D are sd^2 each and the mean square drift share
/// is 0.003^2 + (0.3 deg)^2 (a drift of 0.60 % of distance), each within four
/// standard errors (the variance of a squared normal is 2 sd^4).
#[test]
fn bias_and_scale_drift_matches_their_configuration_over_many_runs() {
    let p = NavigationParams {
        heading_bias_sd_deg: 0.3,
        speed_scale_sd: 0.003,
        ..Default::default()
    };
    let d = 1000.0;
    let runs = 4000;
    let e = straight(&p, runs, 1000, 1.0, 1.0);
    let sb = 0.3f64.to_radians();
    let (along, n) = mean(e.iter().map(|&(x, _)| (x / d).powi(2)));
    let (across, _) = mean(e.iter().map(|&(_, y)| (y / d).powi(2)));
    let se = |sd: f64| 4.0 * (2.0f64).sqrt() * sd * sd / (n as f64).sqrt();
    // (1 + s) cos b - 1 = s - b^2 / 2 + ...: the b^2 term is 1e-5 of s.
    assert!((along - 0.003f64.powi(2)).abs() < se(0.003), "{along}");
    assert!((across - sb.powi(2)).abs() < se(sb), "{across}");
    let (share2, _) = mean(e.iter().map(|&(x, y)| (x * x + y * y) / (d * d)));
    assert!((share2.sqrt() - p.drift_share()).abs() / p.drift_share() < 0.05);
    assert!((p.drift_share() - 0.006).abs() < 2e-4);
    // The errors are zero-mean: the mean along-track share within 4 sd / sqrt(n).
    let (m, _) = mean(e.iter().map(|&(x, _)| x / d));
    assert!(m.abs() < 4.0 * 0.003 / (n as f64).sqrt(), "{m}");
}

/// A position walk of 0.05 m/sqrt(s): after 400 s each axis has a variance
/// of 0.05^2 x 400 = 1 m^2, within four standard errors of a sample variance
/// (sqrt(2 / n) of it).
#[test]
fn the_position_walk_grows_as_configured() {
    let p = NavigationParams {
        position_walk_m_per_sqrt_s: 0.05,
        ..Default::default()
    };
    let runs = 2000;
    let e = straight(&p, runs, 6400, 0.0625, 1.5);
    let want = 0.05f64.powi(2) * 400.0;
    let tol = 4.0 * (2.0 / runs as f64).sqrt() * want;
    let (vx, _) = mean(e.iter().map(|&(x, _)| x * x));
    let (vy, _) = mean(e.iter().map(|&(_, y)| y * y));
    assert!((vx - want).abs() < tol, "{vx} vs {want}");
    assert!((vy - want).abs() < tol, "{vy} vs {want}");
}

/// A heading walk of 0.01 deg/sqrt(s) at 1.5 m/s: after T = 400 s the
/// heading error's variance is sigma^2 T and the cross-track error's
/// sigma^2 U^2 T^3 / 3 (the integral of a Wiener process), each within four
/// standard errors.
#[test]
fn the_heading_walk_grows_as_configured() {
    let p = NavigationParams {
        heading_walk_deg_per_sqrt_s: 0.01,
        ..Default::default()
    };
    let runs = 2000u64;
    let s = 0.01f64.to_radians();
    let (t, u, dt) = (400.0, 1.5, 0.0625);
    let mut headings = Vec::new();
    let mut across = Vec::new();
    for seed in 0..runs {
        let mut n = Navigation::new(&p, seed, 0);
        let mut from = at(0.0, 0.0);
        for k in 1..=6400u64 {
            let to = at(k as f64 * dt * u, 0.0);
            n.advance(&from, &to, dt);
            from = to;
        }
        headings.push(n.heading_error_rad());
        across.push(n.error_m().1);
    }
    let tol = 4.0 * (2.0 / runs as f64).sqrt();
    let (vh, _) = mean(headings.iter().map(|h| h * h));
    // The last step's walk is not yet in the position: T minus one step.
    let want_h = s * s * t;
    assert!((vh / want_h - 1.0).abs() < tol, "{vh} vs {want_h}");
    let (vy, _) = mean(across.iter().map(|y| y * y));
    let want_y = s * s * u * u * t.powi(3) / 3.0;
    assert!((vy / want_y - 1.0).abs() < tol, "{vy} vs {want_y}");
}

/// A constant bias and scale move the estimate by `((1 + s) R(b) - I)` times
/// the net displacement, whatever the path: the leader's last believed
/// position in a whole run of the thesis mission, from the trace's own
/// estimate columns, against that figure with its drawn s and b.
#[test]
fn a_whole_run_drifts_by_the_drawn_bias_and_scale_and_the_trace_has_both() {
    let sc = common::preset(
        "thesis-modem",
        &[
            "navigation.heading_bias_sd_deg=0.5",
            "navigation.speed_scale_sd=0.005",
            "navigation.position_walk_m_per_sqrt_s=0",
            "simulation.duration_s=400",
        ],
    );
    let nav = Navigation::new(&sc.navigation.unwrap(), sc.simulation.seed, 0);
    let (k, b) = (1.0 + nav.speed_scale(), nav.heading_bias_rad());
    let out = common::run(&sc);
    let rows = common::rows_of(&out, 0);
    let (first, last) = (rows[0], *rows.last().unwrap());
    assert_eq!(
        (first.telemetry.x_est_m, first.telemetry.y_est_m),
        (first.state.x_m, first.state.y_m)
    );
    let (dx, dy) = (
        last.state.x_m - first.state.x_m,
        last.state.y_m - first.state.y_m,
    );
    let (sin, cos) = b.sin_cos();
    let want = (
        k * (cos * dx - sin * dy) - dx,
        k * (sin * dx + cos * dy) - dy,
    );
    let got = (
        last.telemetry.x_est_m - last.state.x_m,
        last.telemetry.y_est_m - last.state.y_m,
    );
    assert!(want.0.hypot(want.1) > 0.1, "{want:?}");
    assert!(
        (got.0 - want.0).abs() < 1e-9 && (got.1 - want.1).abs() < 1e-9,
        "{got:?} vs {want:?}"
    );
    // The trace: truth and estimate side by side, and the reports column.
    let csv = trace_csv(&out.trace);
    let t = common::Csv::parse(&csv);
    for key in ["x_m", "x_est_m", "y_est_m", "reports"] {
        assert!(t.header.contains_key(key), "{key}");
    }
    let reports: u64 = t
        .rows
        .iter()
        .map(|r| r[t.header["reports"]].parse::<u64>().unwrap())
        .sum();
    let summary = out.summary.followers[0].modem.as_ref().unwrap();
    assert_eq!(reports, summary.target_reports);
    assert!(reports > 40);
}

/// The gate follower steers by the relative geometry and its true heading:
/// its own drifting position changes nothing (bit for bit); a modem
/// follower, which subtracts its own estimate from the leader's, drifts.
#[test]
fn a_gate_follower_ignores_its_own_drift_and_a_modem_follower_does_not() {
    let nav = "vehicles.follower.navigation={heading_bias_sd_deg=1.0, speed_scale_sd=0.01, position_walk_m_per_sqrt_s=0.05}";
    let truth = |out: &shoal::run::RunOutput| {
        common::rows_of(out, 1)
            .iter()
            .map(|r| (r.state.x_m, r.state.y_m))
            .collect::<Vec<_>>()
    };
    let gate = common::run(&common::preset("thesis", &["simulation.duration_s=300"]));
    let gate_nav = common::run(&common::preset(
        "thesis",
        &["simulation.duration_s=300", nav],
    ));
    assert_eq!(truth(&gate), truth(&gate_nav));
    let last = *common::rows_of(&gate_nav, 1).last().unwrap();
    assert!((last.telemetry.x_est_m - last.state.x_m).abs() > 0.01);
    let modem = common::run(&common::preset(
        "thesis-modem",
        &["simulation.duration_s=300"],
    ));
    let modem_nav = common::run(&common::preset(
        "thesis-modem",
        &["simulation.duration_s=300", nav],
    ));
    assert_ne!(truth(&modem), truth(&modem_nav));
}

/// Bad navigation numbers name their key.
#[test]
fn navigation_keys_are_checked_with_their_key() {
    let p = shoal::scenario::preset("thesis-modem").unwrap();
    for (set, key) in [
        (
            "navigation.speed_scale_sd=-0.1",
            "navigation.speed_scale_sd",
        ),
        (
            "navigation.heading_bias_sd_deg=120",
            "navigation.heading_bias_sd_deg",
        ),
        (
            "vehicles.leader.navigation.position_walk_m_per_sqrt_s=-1",
            "vehicles.leader.navigation.position_walk_m_per_sqrt_s",
        ),
    ] {
        let o = [shoal::scenario::Override::parse(set).unwrap()];
        let e = shoal::scenario::load(p.toml, "preset", "thesis-modem", &o).unwrap_err();
        assert_eq!(e.key.as_deref(), Some(key), "{set}");
    }
}
