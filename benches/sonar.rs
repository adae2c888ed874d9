//! Benchmarks of the forward-looking sonar and the tracker.
//!
//! - `sonar_ping`: one ping over a leader 10 m ahead with the default clutter,
//!   and the tracker's association and update (elements = pings);
//! - `obstacle_ping`: one ping over the same leader with no obstacles and
//!   among 200 rocks (a seeded field of 1 to 4 m rocks over 400 m x 400 m
//!   round the sonar, about a dozen in its fan) and among 2000 (the same
//!   density over ten times the area: as many in the fan), elements = pings;
//!   and the face geometry alone (`faces_of_200_rocks`). A ping's cost follows
//!   the echoes it returns (the rocks in its fan), not the rocks in the world;
//!   docs/obstacles.md gives the figures;
//! - `thesis_sensor`: the thesis mission with the gate sensor (`thesis`) and with
//!   the FLS and tracker (`thesis-sonar`), in vehicle-steps per second; the issue
//!   asks for the second within a factor of two of the first.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use shoal::model::Pose;
use shoal::obstacle::echo::{self, BeamHits};
use shoal::obstacle::{FieldParams, Obstacles};
use shoal::scenario;
use shoal::sensor::Measurements;
use shoal::sim::NoObserver;
use shoal::sonar::{Fls, SonarKind, SonarParams};
use shoal::tracking::{Tracker, TrackerParams};

fn ping(c: &mut Criterion) {
    let p = SonarParams {
        kind: SonarKind::Fls,
        min_range_m: 1.0,
        ..SonarParams::default()
    };
    let mut fls = Fls::new(&p, 0.0625, 1, 0);
    let mut tracker = Tracker::new(&TrackerParams::default());
    let own = Pose::default();
    let mut m = Measurements::default();
    let (sr, sb) = fls.measurement_sigmas();
    let period = 1.0 / fls.rate_hz();
    let mut t = 0.0;
    let mut g = c.benchmark_group("sonar_ping");
    g.throughput(Throughput::Elements(1));
    g.bench_function("fls_ping_and_track", |b| {
        b.iter(|| {
            t += period;
            // The leader 10 m ahead, moving north at 1.5 m/s with the follower.
            tracker.predict(t);
            fls.ping_offsets(&[(1, 10.0, 0.0)], (1.0, 0.0), &mut m);
            tracker.on_ping(t, &own, &m.detections, sr, sb)
        })
    });
    g.finish();
}

fn obstacle_ping(c: &mut Criterion) {
    let p = SonarParams {
        kind: SonarKind::Fls,
        min_range_m: 1.0,
        ..SonarParams::default()
    };
    // A seeded field of 1,250 rocks a square kilometre over a square of half
    // side `half_m` about the sonar, none within 15 m of it or its target.
    let field = |half_m: f64| {
        let f: FieldParams = toml::from_str(&format!(
            "density_per_km2 = 1250.0\nkeep_out_m = 15.0\n\
             area = {{ x_min_m = -{half_m}, x_max_m = {half_m}, y_min_m = -{half_m}, y_max_m = {half_m} }}"
        ))
        .unwrap();
        Obstacles::new(f.generate(1, &[(0.0, 0.0), (10.0, 0.0)]))
    };
    let rocks = field(200.0);
    assert_eq!(rocks.len(), 200);
    // The same density over ten times the area: as many rocks in the fan,
    // ten times as many outside it (what the spatial index must not pay for).
    let many = field(632.5);
    assert_eq!(many.len(), 2000);
    let mut g = c.benchmark_group("obstacle_ping");
    g.throughput(Throughput::Elements(1));
    for (name, world) in [
        ("open_water", None),
        ("among_200_rocks", Some(&rocks)),
        ("among_2000_rocks", Some(&many)),
    ] {
        let mut fls = Fls::new(&p, 0.0625, 1, 0);
        let mut m = Measurements::default();
        let trig = (1.0, 0.0);
        g.bench_function(name, |b| {
            b.iter(|| {
                m.clear();
                fls.ping_among(
                    |o| o.offer(1, 10.0, 0.0, trig),
                    world.map(|w| (w, (0.0, 0.0), trig)),
                    &mut m,
                );
                m.detections.len()
            })
        });
    }
    // The face geometry alone (the spatial index's query and each face's
    // echo per beam), without the detections it makes.
    let fls = Fls::new(&p, 0.0625, 1, 0);
    let beams = fls.beams();
    let area = ((-110.0, -110.0), (110.0, 110.0));
    let mut hits = BeamHits::new();
    g.bench_function("faces_of_200_rocks", |b| {
        b.iter(|| {
            echo::faces(&rocks, (0.0, 0.0), (1.0, 0.0), &beams, area, &mut hits);
            hits.echoes().map(|e| e.ts_db).sum::<f64>()
        })
    });
    g.finish();
}

fn thesis_sensor(c: &mut Criterion) {
    let mut g = c.benchmark_group("thesis_sensor");
    for name in ["thesis", "thesis-sonar"] {
        let p = scenario::preset(name).unwrap();
        let sc = scenario::load(p.toml, name, name, &[]).unwrap().scenario;
        let steps = shoal::run::run_metrics_only(&sc).unwrap().steps;
        g.throughput(Throughput::Elements(steps * sc.vehicles.len() as u64));
        g.bench_function(name, |b| {
            b.iter_batched(
                || scenario::build(&sc).unwrap().world,
                |mut world| world.run(&mut NoObserver).unwrap(),
                criterion::BatchSize::SmallInput,
            )
        });
    }
    g.finish();
}

criterion_group!(benches, ping, obstacle_ping, thesis_sensor);
criterion_main!(benches);
