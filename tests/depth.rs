//! The vertical plane: a depth step through the world's stages against the
//! linear closed loop the autopilot was designed for, the thesis-depth
//! mission, the scenario keys' errors, and the horizontal plane left as it was.

use nalgebra::{Matrix4, Vector4};
use shoal::control::{DepthParams, SlidingModeDepth};
use shoal::guidance::{DepthPilot, DepthTarget};
use shoal::model::{
    DepthState, SteeringDepth, SteeringModel, SteeringParams, Surface, VerticalModel,
    VerticalParams,
};
use shoal::ocean::CurrentField;
use shoal::record::{Recorder, Schema, Table};
use shoal::sim::{Integrator, Mission, Settings, Vehicle, World};

mod common;

/// Rise time (10 % to 90 % of the step) and overshoot (fraction of the
/// step) of a depth series `z(t)` from `z0` to `z1`.
fn rise_and_overshoot(t: &[f64], z: &[f64], z0: f64, z1: f64) -> (f64, f64) {
    let f = |v: f64| (v - z0) / (z1 - z0);
    let at = |frac: f64| t[z.iter().position(|&v| f(v) >= frac).expect("reaches it")];
    let peak = z.iter().map(|&v| f(v)).fold(f64::NEG_INFINITY, f64::max);
    (at(0.9) - at(0.1), (peak - 1.0).max(0.0))
}

/// The linear closed loop's depth step, `x' = Acl x + b z_cmd`, by RK4 at a
/// fine step: the response the placed poles (and the switching pole) give.
fn linear_step(acl: &Matrix4<f64>, bz: &Vector4<f64>, dz: f64, dt: f64, n: usize) -> Vec<f64> {
    let f = |x: &Vector4<f64>| acl * x + bz * dz;
    let mut x = Vector4::zeros();
    let mut z = Vec::with_capacity(n);
    for _ in 0..n {
        z.push(x[3]);
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (dt / 2.0)));
        let k3 = f(&(x + k2 * (dt / 2.0)));
        let k4 = f(&(x + k3 * dt));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
    }
    z
}

/// A lone mission vehicle on a straight leg north, commanded from 0 to
/// `dz` m, stepped by the world (RK4) with its trace recorded.
fn depth_step(vertical: VerticalParams, dz: f64, dt: f64, t_end: f64) -> (Vec<f64>, Vec<f64>) {
    let steering = SteeringModel::new(SteeringParams::REMUS100).unwrap();
    let vertical = VerticalModel::new(vertical).unwrap();
    let autopilot =
        SlidingModeDepth::design(&vertical.a, &vertical.b, &DepthParams::default()).unwrap();
    let heading =
        shoal::control::SlidingModeHeading::design(&steering.a, &steering.b, &Default::default())
            .unwrap();
    let mission: shoal::guidance::MissionParams =
        toml::from_str("waypoints = [[10000.0, 0.0]]").unwrap();
    let pilot = Box::new(Mission {
        guidance: shoal::guidance::LosGuidance::new(&mission, [0.0, 0.0], Default::default()),
        autopilot: heading,
        speed_mps: 1.543,
        depth: Some(DepthPilot {
            target: DepthTarget::Absolute(dz),
            autopilot,
        }),
    });
    let v = Vehicle::new("auv", pilot);
    let model = SteeringDepth {
        steering,
        vertical,
        rudder: Surface::ideal(f64::INFINITY),
        stern: Surface::ideal(f64::INFINITY),
    };
    let steps = (t_end / dt).round() as u64;
    let mut world = World::new(
        vec![(v, model, DepthState::default())],
        Settings {
            integrator: Integrator::Rk4,
            current: CurrentField::default(),
            dt_s: dt,
            max_steps: steps,
        },
    );
    let schema = Schema::of(&world);
    let table = Table::new(schema.clone(), vec!["auv".into()], 1, usize::MAX);
    let mut rec = Recorder::new(1, schema.state_dim(), table);
    world.run(&mut rec).unwrap();
    let table = rec.finish().unwrap();
    (table.reals("t_s").unwrap(), table.reals("z_m").unwrap())
}

/// A small step (inside the depth error's clip and the boundary layer, the
/// planes unsaturated): the world's response has the rise time and the
/// overshoot of the linear closed loop with the placed poles.
#[test]
fn a_small_depth_step_rises_as_the_placed_poles_say() {
    for params in [VerticalParams::PRESTERO, VerticalParams::thesis_mirrored()] {
        let m = VerticalModel::new(params).unwrap();
        let c = SlidingModeDepth::design(&m.a, &m.b, &DepthParams::default()).unwrap();
        let dz = 0.2;
        assert!(dz < c.depth_error_limit_m);
        let (dt, t_end) = (0.01, 40.0);
        let (t, z) = depth_step(params, dz, dt, t_end);
        let acl = c.linear_closed_loop(&m.a, &m.b);
        // The command enters through the depth error's gains.
        let gain = c.k + c.s.transpose() * (0.5 / 0.1);
        let bz = m.b * gain[3];
        let zl = linear_step(&acl, &bz, dz, dt, t.len());
        let (rise, over) = rise_and_overshoot(&t, &z, 0.0, dz);
        let (rise_l, over_l) = rise_and_overshoot(&t, &zl, 0.0, dz);
        assert!(
            (rise - rise_l).abs() < 0.02 * rise_l,
            "rise {rise} vs {rise_l}"
        );
        assert!((over - over_l).abs() < 0.01, "overshoot {over} vs {over_l}");
        // The placed poles are real and slow against the switching pole: no
        // overshoot, and a rise time near a third-order real-pole system's
        // (dominant -0.5 rad/s: of the order of 2.2 / 0.5 = 4.4 s or more).
        assert!(over < 0.01, "{over}");
        assert!(rise > 4.4 && rise < 12.0, "{rise}");
        let settled = z.last().unwrap();
        assert!((settled - dz).abs() < 1e-3 * dz, "{settled}");
    }
}

/// A 30 m step (MSS's SIMremus100 manoeuvre): the planes saturate, the dive
/// is held near the pitch limit, and it arrives without overshoot.
#[test]
fn a_thirty_metre_step_dives_at_the_pitch_limit_and_arrives() {
    let (t, z) = depth_step(VerticalParams::PRESTERO, 30.0, 0.0625, 150.0);
    let (rise, over) = rise_and_overshoot(&t, &z, 0.0, 30.0);
    // At about 20 degrees of pitch the descent is near U sin(20 deg) = 0.53
    // m/s: 24 m (10 % to 90 %) in about 45 s.
    let at_pitch = 24.0 / (1.543 * 20f64.to_radians().sin());
    assert!(
        (rise - at_pitch).abs() < 0.2 * at_pitch,
        "rise {rise} s vs {at_pitch} s"
    );
    assert!(over < 0.01, "overshoot {over}");
    assert!((z.last().unwrap() - 30.0).abs() < 0.05);
}

#[test]
fn thesis_depth_follower_holds_two_metres_above_its_leader() {
    let sc = common::preset("thesis-depth", &[]);
    let out = common::run(&sc);
    assert!(out.trace.schema().column("z_m").is_some());
    let depth = out.summary.depth.as_ref().expect("a vertical plane");
    // Each leg's depth reached and held: the last error is nil.
    for d in depth {
        assert!(d.final_error_m.abs() < 0.01, "{d:?}");
        assert!(d.max_abs_stern_deg <= 15.0 + 1e-9, "{d:?}");
        assert!(d.max_abs_pitch_deg < 25.0, "{d:?}");
    }
    // Once both have settled on a leg (the leader's fourth, 20 m), the
    // follower is 2 m above.
    let at = |vehicle: u32, t: f64| {
        common::rows(&out)
            .into_iter()
            .find(|r| r.vehicle == vehicle && r.t_s >= t)
            .map(|r| r.state.z_m)
            .unwrap()
    };
    let (lead, follow) = (at(0, 280.0), at(1, 280.0));
    // Its fan, tilted 12 degrees down, keeps the leader 2 m below in view.
    let rows = common::rows_of(&out, 1);
    let seen = rows.iter().filter(|r| r.telemetry.target_in_fov).count();
    assert!(
        seen as f64 > 0.99 * rows.len() as f64,
        "{seen} of {}",
        rows.len()
    );
    assert!((lead - 20.0).abs() < 0.05, "{lead}");
    assert!((lead - follow - 2.0).abs() < 0.05, "{lead} {follow}");
    // The horizontal formation holds as in the thesis.
    let after = out.summary.followers[0]
        .after_convergence
        .as_ref()
        .expect("converges");
    let rms = after.range_rms_error_m;
    assert!(rms < 0.5, "{rms}");
}

#[test]
fn the_trace_gains_the_vertical_columns_only_with_a_vertical_plane() {
    let flat = common::preset("thesis", &["simulation.duration_s=5"]);
    let out = common::run(&flat);
    assert!(out.trace.schema().column("z_m").is_none() && out.summary.depth.is_none());
    let deep = common::preset("thesis-depth", &["simulation.duration_s=5"]);
    let out = shoal::run::run(&deep, Some(1)).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("d");
    shoal::output::run_writer::write_run(
        &dir,
        &out,
        &deep,
        shoal::output::run_writer::WriteOptions::data_only(),
    )
    .unwrap();
    let csv = std::fs::read_to_string(dir.join("trace.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header
            .starts_with("t_s,vehicle,x_m,y_m,z_m,psi_rad,theta_rad,v_mps,r_radps,w_mps,q_radps,"),
        "{header}"
    );
    assert!(header.ends_with(",stern_rad,depth_cmd_m"), "{header}");
    let first = csv.lines().nth(1).unwrap();
    assert_eq!(first.split(',').count(), header.split(',').count());
}

fn load_err(text: &str) -> shoal::scenario::ScenarioError {
    shoal::scenario::load(text, "test.toml", "test", &[]).unwrap_err()
}

#[test]
fn depth_keys_are_checked_with_their_key_and_line() {
    let base = include_str!("../scenarios/thesis-depth.toml");
    // A leg too few.
    let e = load_err(&base.replace(
        "legs_m = [5.0, 15.0, 10.0, 20.0, 10.0, 25.0, 15.0]",
        "legs_m = [5.0, 15.0]",
    ));
    assert_eq!(e.key(), Some("vehicles.leader.depth.legs_m"));
    let line = base.lines().position(|l| l.starts_with("legs_m")).unwrap() + 1;
    assert_eq!(e.line, Some(line));
    assert!(e.to_string().contains("one depth per waypoint"), "{e}");
    // A negative depth.
    let e = load_err(&base.replace("start_m = 3.0", "start_m = -3.0"));
    assert_eq!(e.key(), Some("vehicles.follower.depth.start_m"));
    assert!(e.line.is_some());
    // A follower key on the leader.
    let e = load_err(&base.replace("start_m = 5.0", "start_m = 5.0\nhold_m = 4.0"));
    assert_eq!(e.key(), Some("vehicles.leader.depth.hold_m"));
    // A vehicle without a depth table in a scenario with a vertical plane.
    let cut = base.replace(
        "[vehicles.follower.depth]\ncoefficients = \"prestero\"\nstart_m = 3.0\nbelow_target_m = -2.0        # 2 m above the leader\n",
        "",
    );
    assert_ne!(cut, base);
    let e = load_err(&cut);
    assert_eq!(e.key(), Some("vehicles.follower.depth"));
    // No zero pole.
    let e = load_err(&base.replace(
        "poles = [-0.5, -0.6, -0.7, 0.0]",
        "poles = [-0.5, -0.6, -0.7, -0.8]",
    ));
    assert_eq!(e.key(), Some("vehicles.leader.depth.autopilot.poles"));
    // An unknown key.
    let e = load_err(&base.replace("start_m = 5.0", "start_m = 5.0\ndepht = 1"));
    assert!(e.to_string().contains("depht"), "{e}");
    // A coefficient.
    let e = load_err(&base.replace(
        "[vehicles.leader.depth.autopilot]",
        "[vehicles.leader.depth.model]\nzg_m = -0.02\n\n[vehicles.leader.depth.autopilot]",
    ));
    assert_eq!(e.key(), Some("vehicles.leader.depth.model.zg_m"));
}

/// Every 2D preset still builds the horizontal world (no vertical plane).
#[test]
fn presets_without_depth_tables_have_no_vertical_plane() {
    for p in shoal::scenario::PRESETS {
        let sc = shoal::scenario::load(p.toml, p.name, p.name, &[])
            .unwrap()
            .scenario;
        assert_eq!(
            sc.has_depth(),
            matches!(p.name, "thesis-depth" | "dive-wedge"),
            "{}",
            p.name
        );
    }
}

/// The fraction of a follower's steps after `from_s` with its target in the
/// sonar's fan, for the thesis-depth mission flown at a constant 10 m by the
/// leader and its follower 40 m behind, starting level with it and holding
/// 5 m below, with a fan `vertical_deg` tall mounted level (tilt 0).
fn in_view_five_metres_below(vertical_deg: f64, from_s: f64) -> f64 {
    let vert = format!("vehicles.follower.sonar.vertical_fov_deg={vertical_deg}");
    let sc = common::preset(
        "thesis-depth",
        &[
            "simulation.duration_s=400",
            "vehicles.leader.depth.start_m=10",
            "vehicles.leader.depth.legs_m=[10,10,10,10,10,10,10]",
            "vehicles.follower.depth.start_m=10",
            "vehicles.follower.depth.below_target_m=5",
            "vehicles.follower.follow.range_m=40",
            "vehicles.follower.sonar.tilt_deg=0",
            &vert,
        ],
    );
    let out = common::run(&sc);
    let rows: Vec<_> = common::rows_of(&out, 1)
        .into_iter()
        .filter(|r| r.t_s >= from_s)
        .collect();
    assert!(rows.len() > 1000);
    rows.iter().filter(|r| r.telemetry.target_in_fov).count() as f64 / rows.len() as f64
}

/// A follower 5 m below its leader at 40 m sees it at atan(5/40) = 7.1
/// degrees up. A level 20 degree fan spans -10 to +10 degrees and keeps it;
/// a 10 degree fan spans -5 to +5 and loses it. (With the whole sphere as
/// aperture it is in view all the time after 100 s, so the losses are the
/// aperture's alone.)
#[test]
fn a_follower_five_metres_below_keeps_its_leader_only_in_a_tall_fan() {
    let all = in_view_five_metres_below(180.0, 100.0);
    assert_eq!(all, 1.0);
    let tall = in_view_five_metres_below(20.0, 100.0);
    let short = in_view_five_metres_below(10.0, 100.0);
    assert!(tall > 0.99, "20 degrees: in view {tall}");
    assert!(short < 0.01, "10 degrees: in view {short}");
}

/// dive-wedge: the leader holds 10 m over a bottom sloping from 20 to 60 m,
/// the followers its depth; the fans meet the bottom and return its echoes,
/// which no tracker takes for its leader, and no vehicle touches the bottom.
#[test]
fn dive_wedge_descends_and_its_trackers_reject_the_bottom() {
    let sc = common::preset("dive-wedge", &[]);
    let out = common::run(&sc);
    let depth = out.summary.depth.as_ref().expect("a vertical plane");
    for d in depth {
        assert!(
            d.bottom_hit_s.is_none() && d.bottom_steps == Some(0),
            "{d:?}"
        );
        let low = d.min_altitude_m.unwrap();
        assert!(low > 5.0, "{d:?}");
        // It went down with the bottom: from 10 m to near 50 m.
        assert!(
            d.depth_range_m[0] < 11.0 && d.depth_range_m[1] > 45.0,
            "{d:?}"
        );
    }
    let mut bottom = 0;
    for f in &out.summary.followers {
        let s = f.sonar.as_ref().expect("an fls follower");
        bottom += s.bottom_detections.unwrap_or(0);
        assert_eq!(s.bottom_associations.unwrap_or(0), 0, "{}: {s:?}", f.name);
        assert!(f.time_to_converge_s.is_some(), "{}", f.name);
    }
    assert!(bottom > 1000, "bottom echoes {bottom}");
    // The trace has the altitude.
    let last = *common::rows(&out).last().unwrap();
    assert!(last.telemetry.altitude_m.is_finite());
}

/// A vehicle told to hold a depth below a flat bottom hits it: the event is
/// in the summary with its time, and the altitude goes negative.
#[test]
fn hitting_the_bottom_is_an_event() {
    let base = include_str!("../scenarios/thesis-depth.toml");
    let text = format!("{base}\n[seabed]\ndepth_m = 18.0\n");
    let sc = shoal::scenario::load(&text, "t.toml", "t", &[])
        .unwrap()
        .scenario;
    let out = common::run(&sc);
    let depth = out.summary.depth.as_ref().unwrap();
    // The leader's fourth leg is at 20 m, under an 18 m bottom.
    let leader = &depth[0];
    let hit = leader.bottom_hit_s.expect("the leader hits the bottom");
    assert!(leader.min_altitude_m.unwrap() < 0.0 && leader.bottom_steps.unwrap() > 0);
    let first = common::rows(&out)
        .into_iter()
        .find(|r| r.vehicle == 0 && r.telemetry.altitude_m <= 0.0)
        .map(|r| r.t_s)
        .unwrap();
    assert_eq!(hit, first);
    // A seabed without a vertical plane, and an altitude without a seabed.
    let flat = include_str!("../scenarios/thesis.toml");
    let e = load_err(&format!("{flat}\n[seabed]\ndepth_m = 18.0\n"));
    assert_eq!(e.key(), Some("seabed"));
    let e = load_err(
        &base
            .replace("start_m = 5.0", "start_m = 5.0\naltitude_m = 3.0")
            .replace("legs_m = [5.0, 15.0, 10.0, 20.0, 10.0, 25.0, 15.0]", ""),
    );
    assert_eq!(e.key(), Some("vehicles.leader.depth.altitude_m"));
    let e = load_err(&format!("{base}\n[seabed]\ndepth_m = -4.0\n"));
    assert_eq!(e.key(), Some("seabed.depth_m"));
}

/// A follower holds its depth against its own estimate of its target's
/// depth, not the truth: a gate follower's fixes give the leader's depth (its
/// command is the leader's depth less 2 m in every step it sees it) and it
/// holds the last one while the leader is outside its fan (8 degrees tall
/// here, so the leader's dives take it out); an FLS follower measures no
/// elevation and holds the depth it started at.
#[test]
fn a_follower_holds_its_depth_against_its_estimate_of_the_target() {
    use shoal::tracking::ContactState;
    let sc = common::preset(
        "thesis-depth",
        &["vehicles.follower.sonar.vertical_fov_deg=14"],
    );
    let out = common::run(&sc);
    let z = |vehicle: u32| -> Vec<f64> {
        common::rows_of(&out, vehicle)
            .into_iter()
            .map(|r| r.state.z_m)
            .collect()
    };
    let lead = z(0);
    let rows = common::rows_of(&out, 1);
    assert_eq!(rows.len(), lead.len());
    let (mut seen, mut unseen) = (0, 0);
    for k in 1..rows.len() {
        let cmd = rows[k].telemetry.depth_cmd_m;
        match rows[k].telemetry.contact {
            ContactState::Direct => {
                seen += 1;
                assert!(
                    (cmd - (lead[k] - 2.0)).abs() < 1e-9,
                    "step {k}: {cmd} against {}",
                    lead[k]
                );
            }
            _ => {
                unseen += 1;
                assert_eq!(cmd, rows[k - 1].telemetry.depth_cmd_m, "step {k}");
            }
        }
    }
    assert!(seen > 1000 && unseen > 100, "seen {seen}, unseen {unseen}");

    let sc = common::preset(
        "thesis-depth",
        &[
            "vehicles.follower.sonar.kind=fls",
            "vehicles.follower.follow.speed_heading=track",
            "simulation.duration_s=300",
        ],
    );
    let out = common::run(&sc);
    let rows = common::rows_of(&out, 1);
    assert!(rows.iter().all(|r| r.telemetry.depth_cmd_m == 3.0));
}

/// With fin servos the stern planes are servoed as the rudder is: the leader
/// of thesis-depth still flies its depth legs, and its planes never move
/// faster than the rate limit allows in a step, nor past the autopilot's
/// 15 degree limit; with ideal actuators the same planes jump further in a
/// step than the servo would let them.
#[test]
fn stern_planes_follow_their_servo() {
    let rate_degps = 30.0;
    let servo = [
        "vehicles.leader.actuators.time_constant_s=0.1",
        "vehicles.leader.actuators.rate_limit_degps=30",
    ];
    let out = common::run(&common::preset("thesis-depth", &servo));
    let ideal = common::run(&common::preset("thesis-depth", &[]));
    let dt = 0.0625;
    let largest_step = |out: &shoal::run::RunOutput| {
        let stern: Vec<f64> = common::rows_of(out, 0)
            .iter()
            .map(|r| r.telemetry.stern_rad)
            .collect();
        let step = stern
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        let most = stern.iter().map(|s| s.abs()).fold(0.0, f64::max);
        (step.to_degrees(), most.to_degrees())
    };
    let (step, most) = largest_step(&out);
    assert!(
        step <= rate_degps * dt + 1e-9,
        "stern moved {step} deg in a step"
    );
    assert!(
        step > 0.5 * rate_degps * dt,
        "the rate limit was reached: {step}"
    );
    assert!(most <= 15.0 + 1e-9, "stern at {most} deg");
    let (ideal_step, _) = largest_step(&ideal);
    assert!(
        ideal_step > rate_degps * dt,
        "ideal stern step {ideal_step} deg"
    );
    // The leader still dives to its legs' depths (5 to 25 m).
    let d = &out.summary.depth.as_ref().unwrap()[0];
    assert!(
        d.depth_range_m[0] < 5.5 && d.depth_range_m[1] > 24.0,
        "{d:?}"
    );
}

/// Waypoints `[x, y, z]` give each leg's depth; a waypoint `[x, y]` among them
/// holds the leg before's (the start depth for the first). thesis-depth
/// written that way flies the same trace as with its `legs_m`, bit for bit,
/// and with a leg left at `[x, y]` as with that leg's depth repeated.
#[test]
fn waypoints_with_a_depth_are_the_legs() {
    let base = include_str!("../scenarios/thesis-depth.toml");
    let legs = "legs_m = [5.0, 15.0, 10.0, 20.0, 10.0, 25.0, 15.0]";
    assert!(base.contains(legs));
    let xyz = base.replace(legs, "").replace(
        "  [100.0, 100.0],\n  [200.0, 100.0],\n  [200.0, 250.0],\n  [300.0, 250.0],",
        "  [100.0, 100.0, 5.0],\n  [200.0, 100.0, 15.0],\n  [200.0, 250.0, 10.0],\n  [300.0, 250.0, 20.0],",
    );
    let xyz = xyz.replace(
        "  [300.0, 100.0],\n  [400.0, 100.0],\n  [400.0, 250.0],",
        "  [300.0, 100.0, 10.0],\n  [400.0, 100.0, 25.0],\n  [400.0, 250.0, 15.0],",
    );
    assert_ne!(xyz, base);
    let run = |text: &str| {
        let sc = shoal::scenario::load(text, "t.toml", "t", &[])
            .unwrap()
            .scenario;
        common::run(&sc)
    };
    // Bit for bit (the rows' Debug text; NaN fields make `==` false).
    let same_run = |a: &shoal::run::RunOutput, b: &shoal::run::RunOutput| {
        format!("{:?}", common::rows(a)) == format!("{:?}", common::rows(b))
    };
    let a = run(base);
    assert!(
        same_run(&a, &run(&xyz)),
        "waypoints [x, y, z] differ from legs_m"
    );
    // The second waypoint without a depth holds the first leg's 5 m.
    let held = xyz.replace("[200.0, 100.0, 15.0]", "[200.0, 100.0]");
    let same = base.replace(legs, "legs_m = [5.0, 5.0, 10.0, 20.0, 10.0, 25.0, 15.0]");
    let (h, s5) = (run(&held), run(&same));
    assert!(
        same_run(&h, &s5),
        "a waypoint [x, y] does not hold the leg before's depth"
    );
    assert!(!same_run(&a, &h));
    // A depth without a depth table, and both ways at once.
    let flat =
        include_str!("../scenarios/thesis.toml").replace("[100.0, 100.0],", "[100.0, 100.0, 5.0],");
    let e = load_err(&flat);
    assert_eq!(e.key(), Some("vehicles.leader.mission.waypoints"));
    assert!(e.to_string().contains("with a depth table"), "{e}");
    let both = base.replace("[100.0, 100.0],", "[100.0, 100.0, 5.0],");
    assert_eq!(load_err(&both).key(), Some("vehicles.leader.depth.legs_m"));
    // Four numbers are still not a waypoint.
    let four = xyz.replace("[100.0, 100.0, 5.0]", "[100.0, 100.0, 5.0, 1.0]");
    assert_eq!(
        load_err(&four).key(),
        Some("vehicles.leader.mission.waypoints")
    );
}
