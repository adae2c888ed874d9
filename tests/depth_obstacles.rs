//! The vertical plane with obstacles and a seabed: a depth run of the
//! obstacle field sees and avoids the rocks as the horizontal-plane run does,
//! seed by seed, and the forward-looking sonar inside a fused sensor sees the
//! seabed as the plain one does.
//!
//! The rocks of `[obstacle_field]` are circles in the horizontal plane: their
//! `height_m` (5 m, the default, in the preset) is the height of the face a
//! beam insonifies, which enters the echo's target strength only. Neither the
//! echo geometry nor the clearance and collisions look at depth, so a rock is a
//! column at every depth, and the preset has no seabed for a rock's top to be
//! measured from. What a depth run can show, then, is that it has the rocks:
//! its sonars see them and its vehicles go round them as in the plane.

use std::collections::BTreeSet;

use rayon::prelude::*;
use shoal::run::Summary;
use shoal::scenario::{self, Built, Scenario};
use shoal::sensor::Origin;
use shoal::sim::{MeasurementView, Observer, StepView};

mod common;

/// What each vehicle's sonar detected over a run, by origin.
#[derive(Debug, Clone, Default, PartialEq)]
struct Seen {
    /// Detections of obstacle faces, per vehicle.
    faces: Vec<u64>,
    /// Which obstacles those were, per vehicle.
    rocks: Vec<BTreeSet<u32>>,
    /// Echoes of the seabed, per vehicle.
    bottom: Vec<u64>,
}

impl Observer for Seen {
    fn on_step(&mut self, _view: &StepView<'_>) {}

    fn on_measurement(&mut self, m: &MeasurementView<'_>) {
        let v = m.vehicle;
        for o in &m.measurements.origins {
            match *o {
                Origin::Obstacle(k) => {
                    self.faces[v] += 1;
                    self.rocks[v].insert(k);
                }
                Origin::Bottom => self.bottom[v] += 1,
                _ => {}
            }
        }
    }
}

/// Runs `sc` keeping its statistics and what every sonar saw.
fn run_seen(sc: &Scenario) -> (Summary, Seen) {
    let Built {
        mut world,
        mut metrics,
    } = scenario::build(sc).expect("builds");
    let n = world.vehicles().len();
    let mut seen = Seen {
        faces: vec![0; n],
        rocks: vec![BTreeSet::new(); n],
        bottom: vec![0; n],
    };
    let stop = world
        .run(&mut (&mut metrics, &mut seen))
        .expect("the run succeeds");
    (shoal::run::summarize(sc, &world, stop, &metrics), seen)
}

/// Collisions with obstacles over a run.
fn collisions(s: &Summary) -> usize {
    s.obstacles.as_ref().expect("obstacles").collisions.len()
}

/// Every vehicle of the obstacle field at 5 m (the followers keep the
/// leader's depth) against the same seed in the plane, seeds 1 to 20: the
/// depth run has the 16 rocks, every sonar sees their faces, and it collides
/// no more than the plane's run. At one depth for every vehicle the vertical
/// plane changes nothing the sonar sees (the rocks are columns) and the runs
/// agree in every horizontal figure. (When the vertical plane's builder
/// dropped the obstacles, the depth run saw no rock: its followers kept their
/// slots within 0.07 m RMS through the field and the blind leader hit a rock
/// twice at seed 6, and it collided more than the plane's run on 10 of these
/// seeds.)
#[test]
fn a_depth_run_of_the_field_sees_and_avoids_the_rocks_as_the_plane_run_does() {
    let runs: Vec<_> = (1..=20u64)
        .into_par_iter()
        .map(|seed| {
            let seed_set = format!("simulation.seed={seed}");
            let plane = common::preset("obstacle-field", &[&seed_set]);
            let depth = common::preset(
                "obstacle-field",
                &[&seed_set, "vehicles.leader.depth.start_m=5"],
            );
            let (p, d) = (run_seen(&plane), run_seen(&depth));
            (seed, depth, p, d)
        })
        .collect();
    for (seed, sc, (plane, plane_seen), (depth, seen)) in &runs {
        // What the depth means: no seabed, rocks 5 m tall (their echo's
        // height), every vehicle with a vertical plane.
        assert!(sc.seabed().is_none() && sc.has_depth(), "seed {seed}");
        let rocks = sc.obstacles();
        assert_eq!(rocks.len(), 16, "seed {seed}");
        assert!(
            rocks.obstacles().iter().all(|o| o.height_m == 5.0),
            "seed {seed}"
        );
        let o = depth
            .obstacles
            .as_ref()
            .expect("the depth run has obstacles");
        assert_eq!(o.count, 16, "seed {seed}");
        // At 5 m throughout, every vehicle.
        let d = depth.depth.as_ref().expect("a vertical plane");
        assert_eq!(d.len(), 5);
        for v in d {
            assert!(
                (v.depth_range_m[0] - 5.0).abs() < 1e-6 && (v.depth_range_m[1] - 5.0).abs() < 1e-6,
                "seed {seed}: {v:?}"
            );
        }
        // Every sonar, the leader's and the followers', sees rocks; the
        // followers' statistics count the same faces.
        for (v, name) in depth.vehicles.iter().enumerate() {
            assert!(
                seen.faces[v] > 100 && !seen.rocks[v].is_empty(),
                "seed {seed}, {name}: {} faces of {:?}",
                seen.faces[v],
                seen.rocks[v]
            );
        }
        for f in &depth.followers {
            let v = depth.vehicles.iter().position(|n| *n == f.name).unwrap();
            let s = f.sonar.as_ref().expect("an fls follower");
            assert_eq!(s.obstacle_detections, Some(seen.faces[v]), "seed {seed}");
        }
        let fleet: BTreeSet<u32> = seen.rocks.iter().flatten().copied().collect();
        assert_eq!(fleet.len(), 16, "seed {seed}: the fleet saw {fleet:?}");
        // No more collisions than in the plane.
        assert!(
            collisions(depth) <= collisions(plane),
            "seed {seed}: {} collisions at 5 m, {} in the plane",
            collisions(depth),
            collisions(plane)
        );
        // And, the rocks being columns, the same run in the horizontal plane:
        // the same echoes, clearances, collisions and slot errors.
        assert_eq!(seen, plane_seen, "seed {seed}");
        assert_eq!(depth.obstacles, plane.obstacles, "seed {seed}");
        assert_eq!(depth.followers, plane.followers, "seed {seed}");
        eprintln!(
            "seed {seed:2}: collisions {:2} in the plane, {:2} at 5 m; faces seen {:?}; rocks seen by the fleet {}",
            collisions(plane),
            collisions(depth),
            seen.faces,
            fleet.len()
        );
    }
}

/// Seed 6 at 5 m, where the depth run without its obstacles showed no
/// avoidance at all (slot error RMS 0.07 m, no face seen) and two collisions
/// of the blind leader: the followers now see the rocks and leave their slots
/// for them, the leader's avoidance turns its rudder, and every collision is
/// one the plane's run has too.
#[test]
fn seed_6_at_depth_avoids_with_what_its_sonars_see() {
    let sets = ["simulation.seed=6", "vehicles.leader.depth.start_m=5"];
    let (depth, seen) = run_seen(&common::preset("obstacle-field", &sets));
    let (plane, _) = run_seen(&common::preset("obstacle-field", &sets[..1]));
    for f in &depth.followers {
        let s = f.sonar.as_ref().unwrap();
        assert!(
            s.obstacle_detections.unwrap_or(0) > 1000,
            "{}: {s:?}",
            f.name
        );
        let a = f.after_convergence.as_ref().expect("converged");
        assert!(a.slot_error_rms_m > 1.0, "{}: {a:?}", f.name);
    }
    let o = depth.obstacles.as_ref().unwrap();
    let leader = &o.vehicles[0];
    assert_eq!(leader.name, "leader");
    assert!(seen.faces[0] > 1000, "{:?}", seen.faces);
    assert!(leader.rudder_rms_deg > 1.0, "{leader:?}");
    for v in &o.vehicles[1..] {
        assert!(v.time_out_of_formation_s.unwrap() > 60.0, "{v:?}");
    }
    assert_eq!(o.collisions, plane.obstacles.unwrap().collisions);
}

/// The fused sensor's sonar sees the seabed: dive-wedge (a sloping bottom,
/// every follower 10 m over it) with fused followers and a modem has bottom
/// echoes in every follower's sonar statistics and in its detections, as
/// many as the plain sonar's within a factor of two, and the trackers never
/// take one for the leader.
#[test]
fn the_fused_sensors_sonar_sees_the_seabed_as_the_plain_one_does() {
    let base = include_str!("../scenarios/dive-wedge.toml");
    let text = format!(
        "{base}\n[modem]\nrate = 1\nslot_s = 3.0\nsound_speed_mps = 1500.0\n\
         message_bytes = 32\ncoast_s = 45.0\n"
    );
    let load = |sets: &[&str]| {
        let overrides: Vec<_> = sets
            .iter()
            .map(|s| shoal::scenario::Override::parse(s).unwrap())
            .collect();
        scenario::load(&text, "dive-wedge-fused.toml", "dive-wedge", &overrides)
            .unwrap()
            .scenario
    };
    let short = "simulation.duration_s=300";
    let fused_sc = load(&[short, "formation.sonar.kind=fused"]);
    assert!(fused_sc.seabed().is_some());
    let (fused, fused_seen) = run_seen(&fused_sc);
    let (fls, fls_seen) = run_seen(&load(&[short]));
    assert_eq!(fused.followers.len(), 4);
    for (f, p) in fused.followers.iter().zip(&fls.followers) {
        assert!(f.modem.is_some(), "{}: a fused follower", f.name);
        assert!(p.modem.is_none(), "{}: an fls follower", p.name);
        let (s, q) = (f.sonar.as_ref().unwrap(), p.sonar.as_ref().unwrap());
        let (b, c) = (
            s.bottom_detections.unwrap_or(0),
            q.bottom_detections.unwrap(),
        );
        assert!(b > 1000, "{}: {b} bottom echoes", f.name);
        assert!(
            b as f64 > 0.5 * c as f64 && (b as f64) < 2.0 * c as f64,
            "{}: fused {b}, fls {c}",
            f.name
        );
        assert_eq!(s.bottom_associations.unwrap_or(0), 0, "{}", f.name);
        let v = fused.vehicles.iter().position(|n| *n == f.name).unwrap();
        assert_eq!(fused_seen.bottom[v], b, "{}", f.name);
        eprintln!(
            "{}: bottom echoes fused {b} ({} detections), fls {c} ({} detections)",
            f.name, s.detections, q.detections
        );
    }
    // The leader carries no sonar: nothing of the bottom.
    assert_eq!(fused_seen.bottom[0], 0);
    assert_eq!(fls_seen.bottom[0], 0);
    // The altitude is kept over the sloping bottom in both.
    for d in fused.depth.as_ref().unwrap() {
        assert!(d.min_altitude_m.unwrap() > 5.0, "{d:?}");
    }
}
