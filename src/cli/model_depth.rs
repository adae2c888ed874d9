//! `shoal model`'s vertical plane: each vehicle's vertical matrices, poles,
//! steady dive and depth autopilot, and the coefficient sets side by side.

use shoal::angle::{deg_to_rad, rad_to_deg};
use shoal::control::SlidingModeDepth;
use shoal::model::{SteeringModel, SteeringParams, VerticalModel, VerticalParams};
use shoal::scenario::DepthSpec;

use super::out::num;

fn pole((re, im): (f64, f64)) -> String {
    if im == 0.0 {
        format!("{re:.5}")
    } else {
        format!("{re:.5}{im:+.5}i")
    }
}

fn poles(p: &[(f64, f64)]) -> String {
    p.iter().map(|&p| pole(p)).collect::<Vec<_>>().join(", ")
}

fn unstable(p: &[(f64, f64)]) -> &'static str {
    if p.iter().any(|p| p.0 > 0.0) {
        " (unstable: the steady state is not reached open loop)"
    } else {
        ""
    }
}

/// A vehicle's vertical plane, as built from its `depth` table.
pub fn print_vehicle(depth: &DepthSpec, steering: &SteeringParams) -> Result<(), String> {
    let m = VerticalModel::new(depth.choice().params(steering))?;
    let p = &m.params;
    say!(
        "  vertical plane ({:?}): Iyy = {} kg m^2, zG = {} m, U = {} m/s, M_theta = -zG W = {:.4} N m/rad",
        depth.coefficients,
        num(p.inertia_y_kgm2, 6),
        num(p.zg_m, 6),
        num(p.speed_mps, 6),
        -p.zg_m * p.weight_n
    );
    say!("  A = inv(MM) AA, state [w, q, theta, z]:");
    for i in 0..4 {
        say!(
            "    [{:>12.6} {:>12.6} {:>12.6} {:>12.6}]",
            m.a[(i, 0)],
            m.a[(i, 1)],
            m.a[(i, 2)],
            m.a[(i, 3)]
        );
    }
    say!("  B = inv(MM) BB = [{:.6}, {:.6}, 0, 0]", m.b[0], m.b[1]);
    let op = m.open_loop_poles();
    say!(
        "  open-loop heave/pitch poles: {} rad/s (and 0, depth){}",
        poles(&op),
        unstable(&op)
    );
    let a = &depth.autopilot;
    let c = SlidingModeDepth::design(&m.a, &m.b, a).map_err(|e| e.to_string())?;
    say!(
        "  depth autopilot: poles {:?}, k = [{:.5}, {:.5}, {:.5}, {:.5}]",
        a.poles,
        c.k[0],
        c.k[1],
        c.k[2],
        c.k[3]
    );
    say!(
        "  sliding surface S = [{:.5}, {:.5}, {:.5}, {:.5}] (S.B = {:.5} > 0), eta = {}, phi = {}",
        c.s[0],
        c.s[1],
        c.s[2],
        c.s[3],
        c.s.dot(&m.b),
        num(a.eta, 6),
        num(a.phi, 6)
    );
    say!(
        "  stern limit {} deg, pitch limit {} deg: depth error clipped at {:.3} m",
        num(a.stern_limit_deg, 3),
        num(a.pitch_limit_deg, 3),
        c.depth_error_limit_m
    );
    print_dive(&m, deg_to_rad(5.0), "  ");
    Ok(())
}

fn print_dive(m: &VerticalModel, ds: f64, indent: &str) {
    if let Some(d) = m.steady_dive(ds) {
        say!(
            "{indent}steady dive at {} deg stern plane: pitch {:.3} deg (static gain {:.4}), heave {:.4} m/s, descending at {:.4} m/s",
            num(rad_to_deg(ds), 3),
            rad_to_deg(d.theta_rad),
            m.static_pitch_gain(),
            d.w_mps,
            d.z_rate_mps
        );
    }
}

/// The coefficient sets side by side: each steering set's poles and steady
/// turn at 9 degrees, each vertical set's poles and steady dive at 5 degrees.
pub fn print_sets() {
    say!("coefficient sets at 1.543 m/s");
    for (name, p) in [
        (
            "thesis steering (Table 2, the default)",
            SteeringParams::REMUS100,
        ),
        ("Prestero steering", SteeringParams::PRESTERO),
    ] {
        let m = SteeringModel::new(p).expect("a set's mass matrix is regular");
        let op = m.open_loop_poles();
        say!("  {name}: sway/yaw poles {}{}", poles(&op), unstable(&op));
        if let Some(t) = m.steady_turn(deg_to_rad(9.0)) {
            say!(
                "    steady turn at 9 deg rudder: {:.3} deg/s, radius {:.2} m",
                rad_to_deg(t.r_radps).abs(),
                t.radius_m
            );
        }
    }
    for (name, p) in [
        ("Prestero vertical", VerticalParams::PRESTERO),
        (
            "thesis steering mirrored",
            VerticalParams::thesis_mirrored(),
        ),
    ] {
        let m = VerticalModel::new(p).expect("a set's mass matrix is regular");
        let op = m.open_loop_poles();
        say!(
            "  {name}: heave/pitch poles {}{}",
            poles(&op),
            unstable(&op)
        );
        print_dive(&m, deg_to_rad(5.0), "    ");
    }
}
