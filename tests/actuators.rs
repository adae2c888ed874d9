//! Physical actuators through the whole stepping loop, against independent
//! figures: surge's step response against Prestero's time constant and the
//! closed form of its equation, an energy balance over a straight leg, the
//! speed a step can change by, and the effort the physical presets report
//! against the ideal ones.

mod common;

use common::TraceRow;
use common::{preset, rows_of, run};

/// Prestero's surge: m = W / g of the steering model (299 N), X_udot, X_u|u|.
const M_KG: f64 = 299.0 / 9.81 + 0.93;
const C_KG_PER_M: f64 = 1.62;

/// The first time the speed reaches `level`, linearly between rows.
fn time_to_reach(rows: &[TraceRow], level: f64) -> f64 {
    let w = rows
        .windows(2)
        .find(|w| w[1].telemetry.speed_mps >= level)
        .expect("reaches the level");
    let (u0, u1) = (w[0].telemetry.speed_mps, w[1].telemetry.speed_mps);
    w[0].t_s + (level - u0) / (u1 - u0) * (w[1].t_s - w[0].t_s)
}

/// The leader of thesis-corrected on its first, straight leg, starting at
/// `u0` with the mission speed `uc`, its speed controller's gain `k`.
fn leader_leg(u0: f64, uc: f64, k: f64) -> Vec<TraceRow> {
    let sets = [
        format!("vehicles.leader.start.u_mps={u0}"),
        format!("vehicles.leader.mission.speed_mps={uc}"),
        format!("vehicles.leader.propulsion.speed_gain_n_per_mps={k}"),
        "simulation.duration_s=40".to_string(),
    ];
    let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
    rows_of(&run(&preset("thesis-corrected", &sets)), 0)
}

#[test]
fn surge_under_constant_thrust_follows_the_closed_form_and_prestero_s_time_constant() {
    // With no feedback the thrust is the drag at the commanded speed a:
    // (m - X_udot) du/dt = c (a^2 - u^2), whose solution from u0 is
    // u(t) = a tanh(a c t / M + atanh(u0 / a)).
    let (u0, a) = (1.5, 1.51);
    let rows = leader_leg(u0, a, 0.0);
    let thrust = C_KG_PER_M * a * a;
    for r in &rows {
        let want = a * (a * C_KG_PER_M * r.t_s / M_KG + (u0 / a).atanh()).tanh();
        assert!(
            (r.telemetry.speed_mps - want).abs() < 1e-9,
            "t = {}: {} against {want}",
            r.t_s,
            r.telemetry.speed_mps
        );
        assert!((r.telemetry.thrust_n - thrust).abs() < 1e-12);
    }
    // The small step's time constant is (m - X_udot) / (2 |X_u|u|| u0):
    // 31.41 / (2 * 1.62 * 1.5) = 6.46 s.
    let tau = M_KG / (2.0 * C_KG_PER_M * u0);
    assert!((tau - 6.4628).abs() < 1e-3);
    let t63 = time_to_reach(&rows, u0 + (1.0 - (-1.0f64).exp()) * (a - u0));
    assert!((t63 - tau).abs() < 0.05, "{t63} s against {tau} s");
}

#[test]
fn the_speed_controller_closes_the_step_with_its_own_time_constant() {
    // T = drag(u_c) + k (u_c - u): linearised about u_c, with e = u - u_c,
    // M de/dt = -2 c u_c e - k e. Continuous, its time constant is
    // M / (k + 2 c u_c) = 31.41 / (20 + 4.89) = 1.262 s. The controller's
    // thrust is held over each step h (from the speed at the step's start),
    // so over a step e <- z e with z = exp(-a h) - (k / (2 c u_c)) (1 - exp(-a h)),
    // a = 2 c u_c / M: a time constant of -h / ln z = 1.236 s at h = 1/16 s.
    let (u0, uc, k) = (1.5, 1.51, 20.0);
    let rows = leader_leg(u0, uc, k);
    let h = rows[1].t_s - rows[0].t_s;
    let a = 2.0 * C_KG_PER_M * uc / M_KG;
    let z = (-a * h).exp() - k / (2.0 * C_KG_PER_M * uc) * (1.0 - (-a * h).exp());
    let tau = -h / z.ln();
    assert!((tau - 1.236).abs() < 1e-3, "{tau}");
    assert!((M_KG / (k + 2.0 * C_KG_PER_M * uc) - 1.262).abs() < 1e-3);
    let t63 = time_to_reach(&rows, u0 + (1.0 - (-1.0f64).exp()) * (uc - u0));
    assert!((t63 - tau).abs() < 0.005, "{t63} s against {tau} s");
    let last = rows.last().unwrap().telemetry.speed_mps;
    assert!((last - uc).abs() < 1e-9, "{last}");
}

#[test]
fn the_thrust_s_work_over_a_straight_leg_is_the_drag_s_work_plus_the_kinetic_energy() {
    // From 1.0 to 1.543 m/s, the thrust at its 10 N limit at first:
    // sum(T dx) = integral(c u^3 dt) + (m - X_udot) (u1^2 - u0^2) / 2.
    let rows = leader_leg(1.0, 1.543, 20.0);
    let dt = rows[1].t_s - rows[0].t_s;
    // The rows' speeds are at the start of each step; the last row's step
    // ends at the speed its work brought it to, which is not recorded, so
    // the balance runs over every step but the last.
    let steps = &rows[..rows.len() - 1];
    let work: f64 = steps.iter().map(|r| r.telemetry.thrust_work_j).sum();
    let drag: f64 = rows
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0].telemetry.speed_mps, w[1].telemetry.speed_mps);
            C_KG_PER_M * 0.5 * (a.powi(3) + b.powi(3)) * dt
        })
        .sum();
    let (ua, ub) = (
        rows[0].telemetry.speed_mps,
        rows.last().unwrap().telemetry.speed_mps,
    );
    let kinetic = 0.5 * M_KG * (ub * ub - ua * ua);
    assert!(rows.iter().any(|r| r.telemetry.thrust_n == 10.0));
    assert!(kinetic > 15.0, "{kinetic}");
    let gap = work - (drag + kinetic);
    assert!(
        gap.abs() < 1e-4 * work,
        "{work} J against {drag} + {kinetic} J"
    );
}

/// The largest |du/dt| any thrust within the limits gives at speeds up to
/// `u_max`: braking at full reverse thrust with the drag, M^-1 (10 + c u^2).
fn surge_bound_mps2(u_max: f64) -> f64 {
    (10.0 + C_KG_PER_M * u_max * u_max) / M_KG
}

#[test]
fn thesis_corrected_changes_speed_no_faster_than_surge_allows() {
    let out = run(&preset("thesis-corrected", &[]));
    let before = run(&preset("thesis-corrected-ideal", &[]));
    let rows = rows_of(&out, 1);
    let dt = rows[1].t_s - rows[0].t_s;
    let u_max = rows
        .iter()
        .map(|r| r.telemetry.speed_mps)
        .fold(0.0, f64::max);
    let bound = surge_bound_mps2(u_max) * dt;
    let worst = rows
        .windows(2)
        .map(|w| (w[1].telemetry.speed_mps - w[0].telemetry.speed_mps).abs())
        .fold(0.0, f64::max);
    assert!(worst <= bound, "{worst} m/s in a step against {bound}");
    // The ideal follower's speed jumps by up to the whole 1 m/s range in a
    // step, more than ten times a second; the physical one never jumps.
    let e = &out.summary.effort[1].all;
    let ideal = &before.summary.effort[1].all;
    assert_eq!(e.speed_jumps_per_s, 0.0);
    assert!(e.speed_change_max_mps <= bound + 1e-12);
    assert!(
        ideal.speed_jumps_per_s > 10.0,
        "{}",
        ideal.speed_jumps_per_s
    );
    assert!((ideal.speed_change_max_mps - 1.0).abs() < 1e-9);
    // And it holds its range and slot about as well.
    let f = out.summary.followers[0].after_convergence.as_ref().unwrap();
    assert!(f.range_rms_error_m < 0.5, "{}", f.range_rms_error_m);
    assert!(f.slot_error_rms_straight_m.unwrap() < 0.05);
}

#[test]
fn wedge_5_keeps_its_rudders_off_the_limit_and_steady_on_straight_legs() {
    let out = run(&preset("wedge-5", &[]));
    let before = run(&preset("wedge-5-ideal", &[]));
    for (k, (e, ideal)) in out
        .summary
        .effort
        .iter()
        .zip(&before.summary.effort)
        .enumerate()
        .skip(1)
    {
        let (s, i) = (&e.straight, &ideal.straight);
        assert_eq!((e.actuators, e.propulsion), ("servo", "thrust"));
        assert!(s.seconds > 300.0, "{}", s.seconds);
        assert!(s.rudder_at_limit_percent < 5.0, "{}: {s:?}", e.name);
        assert!(s.rudder_reversals_per_s < 0.5, "{}: {s:?}", e.name);
        // Today's: a third of the time at the limit, near 3 reversals a second.
        assert!(i.rudder_at_limit_percent > 25.0 && i.rudder_reversals_per_s > 2.5);
        // And it holds its slot on straight legs no worse than today's
        // ideal follower does.
        let slot = |o: &shoal::run::RunOutput| {
            o.summary.followers[k - 1]
                .after_convergence
                .as_ref()
                .unwrap()
                .slot_error_rms_straight_m
                .unwrap()
        };
        assert!(
            slot(&out) <= slot(&before),
            "{}: {} m against {} m",
            e.name,
            slot(&out),
            slot(&before)
        );
    }
}
