//! The core's seams hold: a vehicle flown from outside, a second dynamics
//! model and a second sensor each run through the unchanged pipeline.

mod common;
#[path = "common/mcap_check.rs"]
mod mcap_check;

use nalgebra::{Matrix3, Vector3};
use shoal::control::{Command, SlidingModeHeading, SlidingModeParams};
use shoal::formation::{RangeBearingFollower, SlotGeometry};
use shoal::guidance::{LosGuidance, MissionParams};
use shoal::model::{
    ActuatorInfo, Applied, Model, Pose, PropulsionParams, Start, State, SteeringModel,
    SteeringParams, Surge,
};
use shoal::output::html::{Budgets, report_html};
use shoal::output::mcap::write_mcap;
use shoal::output::run_dir::RunDir;
use shoal::output::trace_csv;
use shoal::record::{Recorder, Schema, Table};
use shoal::scenario::Override;
use shoal::sensor::{Contact, ContactState, Fix, Look, Measurements, Sensor};
use shoal::sim::Sensors;
use shoal::sim::{
    Follow, FollowLaw, MeasurementView, Mission, Observer, Role, Settings, StepView, Vehicle, World,
};
use shoal::sonar::Gate;
use shoal::tracking::{Estimators, PassThrough};

/// A recorder of every step of `world` into a table.
fn recorder(world: &World) -> Recorder<Table> {
    let schema = Schema::of(world);
    let dim = schema.state_dim();
    let names = shoal::run::names(world);
    Recorder::new(1, dim, Table::new(schema, names, 1, usize::MAX))
}

/// Steps a world to its end, recording every step.
fn record(world: &mut World) -> Table {
    let mut rec = recorder(world);
    world.run(&mut rec).expect("the run ends normally");
    rec.finish().unwrap()
}

/// The thesis follower flown through the outside-command pilot: before each
/// step the caller reads the world's own measurement of the leader (the gate
/// sensor's fix) and computes the thesis law (Eqs. 45, 49) itself. Same trace,
/// bit for bit, as the built-in follower.
/// The slot error now (`World::slot_error_m`, what the learning
/// environments reward) is the one the record keeps at the next step's
/// start and the summary averages, bit for bit; the nearest vehicle is the
/// separation statistics' distance.
#[test]
fn the_slot_error_now_is_the_records_at_the_next_step() {
    for preset in ["thesis", "wedge-5", "chain-10"] {
        let sc = common::preset(preset, &[]);
        let mut world = shoal::scenario::build(&sc).unwrap().world;
        let followers: Vec<usize> = (0..world.vehicles().len())
            .filter(|&i| world.vehicles()[i].role.is_some())
            .collect();
        assert!(!followers.is_empty(), "{preset}");
        for _ in 0..400 {
            world.step(&mut shoal::sim::NoObserver).unwrap();
            let now: Vec<(Pose, f64)> = followers
                .iter()
                .map(|&f| (world.poses()[f], world.slot_error_m(f)))
                .collect();
            world.step(&mut shoal::sim::NoObserver).unwrap();
            for (&f, (p, e)) in followers.iter().zip(now) {
                let recorded = world.telemetry()[f].slot_error_m(p.x_m, p.y_m);
                assert_eq!(recorded.to_bits(), e.to_bits(), "{preset} vehicle {f}");
            }
        }
        let leader = (0..world.vehicles().len())
            .find(|&i| world.vehicles()[i].role.is_none())
            .unwrap();
        assert!(world.slot_error_m(leader).is_nan());
        let poses = world.poses();
        let nearest = (0..poses.len())
            .filter(|&j| j != leader)
            .map(|j| {
                let (dx, dy) = (
                    poses[j].x_m - poses[leader].x_m,
                    poses[j].y_m - poses[leader].y_m,
                );
                dx.hypot(dy)
            })
            .fold(f64::INFINITY, f64::min);
        assert!((world.nearest_other_m(leader) - nearest).abs() <= 1e-12 * nearest);
    }
}

#[test]
fn the_thesis_follower_flown_from_outside_gives_the_same_trace_bit_for_bit() {
    let sc = common::preset("thesis", &[]);
    let mut reference = shoal::scenario::build(&sc).unwrap().world;
    let want = trace_csv(&record(&mut reference));

    let mut world = shoal::scenario::build(&sc).unwrap().world;
    let (leader, follower) = (world.id("leader").unwrap(), world.id("follower").unwrap());
    let spec = sc.vehicles["follower"].follow.clone().unwrap();
    let mut law = RangeBearingFollower::new(&spec, sc.simulation.angle_wrap);
    world.set_command(follower, Command::default());
    assert_eq!(
        world.vehicles()[follower].pilot.held(),
        Some(Command::default())
    );
    let mut rec = recorder(&world);
    loop {
        world.sense();
        let fix = world.vehicles()[follower]
            .measurements()
            .fixes
            .first()
            .map(|f| f.contact);
        let own = world.poses()[follower];
        // The appendix's speed law reads the leader's true heading.
        let leader_trig = world.poses()[leader].trig();
        let command = law.command(&own, own.trig(), leader_trig, fix.as_ref());
        world.set_command(follower, command);
        if world.step(&mut rec).unwrap().is_some() {
            break;
        }
    }
    let got = trace_csv(&rec.finish().unwrap());
    assert_eq!(world.steps(), 8690);
    assert!(
        got == want,
        "the outside-flown trace differs from the built-in follower's"
    );
}

/// An FLS follower flown from outside keeps its tracker but not its search:
/// its contact is `no-track` while it has no track, and the run directory of
/// its trace reads back, with its replay and recording (`write_mcap`, and
/// `shoal report --html --mcap DIR` writing both), every message of the
/// recording valid against the schema it embeds (and Foxglove's, for
/// `foxglove.*`), the follower's `no-track` among them (code 10).
#[test]
fn an_fls_follower_flown_from_outside_writes_a_trace_its_viewers_read() {
    let p = shoal::scenario::preset("thesis-sonar").unwrap();
    let sets = [Override::parse("simulation.duration_s=20").unwrap()];
    let loaded =
        shoal::scenario::load(p.toml, "preset thesis-sonar", "thesis-sonar", &sets).unwrap();
    let mut world = shoal::scenario::build(&loaded.scenario).unwrap().world;
    let follower = world.id("follower").unwrap();
    // Away from the leader: the sonar never sees it.
    world.set_command(
        follower,
        Command {
            rudder_rad: 0.1,
            speed_mps: 1.0,
            stern_rad: 0.0,
        },
    );
    let trace = trace_csv(&record(&mut world));
    assert!(trace.contains(",no-track,"), "no no-track row");
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("trace.csv"), trace).unwrap();
    std::fs::write(
        tmp.path().join("summary.json"),
        r#"{"scenario": "thesis-sonar", "vehicles": ["leader", "follower"]}"#,
    )
    .unwrap();
    std::fs::write(tmp.path().join("scenario.toml"), &loaded.resolved_toml).unwrap();
    let run = RunDir::load(tmp.path()).unwrap();
    assert!(
        run.tracks[follower]
            .contact
            .contains(&ContactState::NoTrack)
    );
    assert!(report_html(&run, Budgets::default()).contains("\"no-track\""));
    let check = |bytes: &[u8]| {
        let mut no_track = 0;
        let checked = mcap_check::check_mcap(bytes, &mcap_check::foxglove_schemas(), |topic, m| {
            if topic == "/followers/follower/sonar" && m["contact_state"] == "no-track" {
                assert_eq!(m["contact"], 10, "{m}");
                no_track += 1;
            }
        });
        assert!(checked.messages() > 0);
        let failures = checked.failures("no-track run");
        assert!(failures.is_empty(), "{}", failures.join("\n"));
        assert!(no_track > 0, "no no-track sonar message");
    };
    check(&write_mcap(&run, 1000).unwrap());
    // The command line: the page and the recording of the same directory.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args(["report", "--html", "--mcap"])
        .arg(tmp.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "shoal report: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let html = std::fs::read_to_string(tmp.path().join("report.html")).unwrap();
    assert!(html.contains("\"no-track\""));
    check(&std::fs::read(tmp.path().join("run.mcap")).unwrap());
}

/// A second dynamics model: a kinematic unicycle steered through a
/// first-order Nomoto model (Fossen, *Handbook of Marine Craft Hydrodynamics
/// and Motion Control*, 2011, Sec. 7.2: `T r' + r = K delta`), state
/// `[X, Y, psi, r]`, its rudder the command, its speed the command.
#[derive(Debug, Clone)]
struct Nomoto {
    /// Gain K, 1/s (negative: a positive rudder turns to port, as REMUS's).
    k_per_s: f64,
    /// Time constant T, s.
    t_s: f64,
}

shoal::state_vector! {
    /// The Nomoto vehicle's state.
    pub struct NomotoState {
        /// North, m.
        x: now "m",
        /// East, m.
        y: now "m",
        /// Heading, rad.
        psi: lag "rad",
        /// Yaw rate, rad/s.
        r: lag "rad/s",
    }
}

impl State for NomotoState {
    fn pose(&self) -> Pose {
        Pose {
            x_m: self.x,
            y_m: self.y,
            psi_rad: self.psi,
            cos_psi: self.psi.cos(),
            sin_psi: self.psi.sin(),
            r_radps: self.r,
            ..Pose::default()
        }
    }
}

impl Model for Nomoto {
    type State = NomotoState;
    type Input = Command;
    fn initial_state(&self, s: &Start) -> NomotoState {
        NomotoState {
            x: s.x_m,
            y: s.y_m,
            psi: s.psi_rad,
            r: s.r_radps,
        }
    }
    fn actuate(&mut self, c: &Command, _s: &NomotoState) -> Command {
        *c
    }
    fn derivative(&self, s: &NomotoState, pose: &Pose, u: &Command, c: (f64, f64)) -> NomotoState {
        let (xd, yd) = self.velocity_over_ground(s, pose, u, c);
        NomotoState {
            x: xd,
            y: yd,
            psi: s.r,
            r: (self.k_per_s * u.rudder_rad - s.r) / self.t_s,
        }
    }
    fn velocity_over_ground(
        &self,
        _s: &NomotoState,
        p: &Pose,
        u: &Command,
        c: (f64, f64),
    ) -> (f64, f64) {
        (c.0 + u.speed_mps * p.cos_psi, c.1 + u.speed_mps * p.sin_psi)
    }
    fn applied(&self, u: &Command, _s: &NomotoState) -> Applied {
        Applied {
            rudder_rad: u.rudder_rad,
            speed_mps: u.speed_mps,
            ..Applied::default()
        }
    }
    fn actuators(&self) -> ActuatorInfo {
        ActuatorInfo {
            rudder_limit_rad: f64::INFINITY,
            servo_limit_rad: None,
            propulsion: false,
            surge: Surge::new(&PropulsionParams::default(), 30.0),
        }
    }
    fn is_physical(&self) -> bool {
        false
    }
    fn heading_plant(&self) -> (Matrix3<f64>, Vector3<f64>) {
        let remus = SteeringModel::new(SteeringParams::REMUS100).unwrap();
        (remus.a, remus.b)
    }
}

/// A leader on a square mission and the thesis follower behind it, both of
/// them Nomoto vehicles, built by hand.
fn nomoto_world(integrator: shoal::sim::Integrator) -> World {
    let remus = SteeringModel::new(SteeringParams::REMUS100).unwrap();
    let autopilot =
        SlidingModeHeading::design(&remus.a, &remus.b, &SlidingModeParams::default()).unwrap();
    let mission: MissionParams =
        toml::from_str("waypoints = [[100.0, 0.0], [100.0, 100.0], [0.0, 100.0], [0.0, 0.0]]")
            .unwrap();
    let model = || Nomoto {
        k_per_s: -0.5,
        t_s: 1.0,
    };
    let leader = Vehicle::new(
        "leader",
        Box::new(Mission {
            guidance: LosGuidance::new(&mission, [0.0, 0.0], Default::default()),
            autopilot,
            speed_mps: 1.5,
            depth: None,
        }),
    );
    let follow: shoal::formation::FollowParams =
        toml::from_str("target = \"leader\"\nrudder_limit_deg = 30.0").unwrap();
    let follower = Vehicle::new(
        "follower",
        Box::new(Follow {
            target: 0,
            law: FollowLaw::RangeBearing(RangeBearingFollower::new(&follow, Default::default())),
            search: None,
            depth: None,
            target_depth_m: None,
        }),
    )
    .with_role(Role {
        target: 0,
        slot: SlotGeometry::follower_frame(10.0, 0.0),
    })
    .with_sensor(Sensors::Gate(Gate::new(&Default::default())))
    .with_estimator(Estimators::PassThrough(PassThrough::default()));
    let start = |x: f64| NomotoState {
        x,
        ..Default::default()
    };
    World::new(
        vec![
            (leader, model(), start(0.0)),
            (follower, model(), start(-15.0)),
        ],
        Settings {
            integrator,
            current: Default::default(),
            dt_s: 0.0625,
            max_steps: 10_000,
        },
    )
}

#[test]
fn a_second_dynamics_model_flies_the_unchanged_pipeline() {
    for integrator in [
        shoal::sim::Integrator::LaggedEuler,
        shoal::sim::Integrator::Euler,
        shoal::sim::Integrator::Rk4,
    ] {
        let mut world = nomoto_world(integrator);
        let mut metrics = shoal::metrics::Metrics::new(
            2,
            vec![shoal::metrics::FollowerSpec {
                vehicle: 1,
                name: "follower".into(),
                target: "leader".into(),
                range_cmd_m: 10.0,
                bearing_cmd_rad: 0.0,
                fls: None,
                modem: None,
            }],
            vec![(0, "leader".into(), 4)],
            0.1,
            None,
            (1, 10_000),
        );
        let mut rec = recorder(&world);
        let stop = world.run(&mut (&mut rec, &mut metrics)).unwrap();
        assert_eq!(
            stop,
            shoal::sim::StopReason::MissionComplete,
            "{integrator:?}"
        );
        // The first waypoint counts as reached within the 7 m look-ahead:
        // 93 m at 1.5 m/s is 62 s; four legs of 100 m take about 267 s.
        let arrivals = &metrics.waypoints()[0].reached_s;
        assert_eq!(arrivals.len(), 4, "{integrator:?}");
        assert!((arrivals[0] - 62.0).abs() < 1.0, "{arrivals:?}");
        assert!(arrivals[3] > 267.0 && arrivals[3] < 300.0, "{arrivals:?}");
        // The recorder keeps the model's own state, named as it declares it.
        let table = rec.finish().unwrap();
        let names: Vec<&str> = table.schema().columns().iter().map(|c| c.name).collect();
        assert_eq!(&names[..6], ["t_s", "vehicle", "x", "y", "psi", "r"]);
        let (_, last) = table.rows().filter(|(v, _)| *v == 0).last().unwrap();
        assert!(last.state.iter().all(|v| v.is_finite()));
        assert!(last.state[0].abs() < 10.0 && last.state[1].abs() < 10.0);
        // The follower keeps its range within a few metres on the straight legs.
        let f = &metrics.followers()[0];
        let after = f
            .after_convergence
            .as_ref()
            .expect("the follower converges");
        assert!(after.range_rms_error_m < 2.0, "{integrator:?}: {after:?}");
        assert_eq!(f.contact_fraction, 1.0);
    }
}

/// A second sensor: the target's true fix, delivered `delay` steps late (as
/// an acoustic modem's report arrives), stamped with the time it was taken.
#[derive(Debug)]
struct LateFix {
    delay: usize,
    past: std::collections::VecDeque<(f64, Fix)>,
}

impl Sensor for LateFix {
    fn sense(&mut self, look: &Look<'_>, out: &mut Measurements) {
        let Some(t) = look.target else {
            return;
        };
        let fix = Fix {
            target: t.id,
            contact: t.contact,
        };
        self.past.push_back((look.scene.t_s, fix));
        if self.past.len() > self.delay {
            let (t_s, fix) = self.past.pop_front().unwrap();
            out.delivered = true;
            out.t_s = t_s;
            out.fixes.push(fix);
        }
    }
    fn reach_m(&self) -> f64 {
        0.0
    }
    fn in_view(&self, _truth: &Contact, _own: &Pose) -> bool {
        true
    }
    fn prepare(&mut self, _others: usize, out: &mut Measurements) {
        self.past.reserve(self.delay + 1);
        out.fixes.reserve(1);
    }
}

/// Counts deliveries and checks their time stamps against the step's.
#[derive(Default)]
struct Deliveries {
    count: u64,
    lag_s: f64,
}

impl Observer for Deliveries {
    fn on_step(&mut self, _view: &StepView<'_>) {}
    fn on_measurement(&mut self, m: &MeasurementView<'_>) {
        self.count += 1;
        self.lag_s = self.lag_s.max(m.t_s - m.measurements.t_s);
    }
}

/// The thesis world with its follower's sensor replaced.
fn thesis_with_sensor(sensor: Sensors) -> World {
    let sc = common::preset("thesis", &["vehicles.follower.sonar.kind=ideal"]);
    let mut world = shoal::scenario::build(&sc).unwrap().world;
    world.vehicle_mut(1).sensor = Some(sensor);
    world
}

#[test]
fn a_second_sensor_runs_through_the_unchanged_pipeline() {
    // Delivered at once, it is the ideal sensor: the same trace, bit for bit.
    let sc = common::preset("thesis", &["vehicles.follower.sonar.kind=ideal"]);
    let mut ideal = shoal::scenario::build(&sc).unwrap().world;
    let want = trace_csv(&record(&mut ideal));
    let late = |delay| {
        Sensors::Custom(Box::new(LateFix {
            delay,
            past: Default::default(),
        }))
    };
    let mut now = thesis_with_sensor(late(0));
    let got = trace_csv(&record(&mut now));
    assert!(
        got == want,
        "a custom sensor with no delay differs from the ideal sensor"
    );

    // A second late: every delivery is stamped 1 s before its step, and the
    // follower still holds its range at 10 m, within 1.5 m through the turns
    // (the same law on exact fixes keeps it within 0.5 m).
    let mut world = thesis_with_sensor(late(16));
    let mut seen = Deliveries::default();
    let mut rec = recorder(&world);
    world.run(&mut (&mut seen, &mut rec)).unwrap();
    assert_eq!(seen.count, world.steps() - 16);
    assert!((seen.lag_s - 1.0).abs() < 1e-9, "{}", seen.lag_s);
    let table = rec.finish().unwrap();
    let late_ranges: Vec<f64> = table
        .rows()
        .filter(|(v, r)| *v == 1 && r.t_s > 100.0)
        .map(|(_, r)| r.telemetry.range_m)
        .collect();
    let worst = late_ranges
        .iter()
        .map(|r| (r - 10.0).abs())
        .fold(0.0, f64::max);
    assert!(worst > 0.5 && worst < 1.5, "{worst}");
}
