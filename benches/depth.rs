//! The vertical plane's cost: the thesis mission's step loop in the
//! horizontal plane (`thesis`) against the same mission in both planes
//! (`thesis-depth`: the vertical model, the depth autopilot, 3D geometry in
//! the sonar), both cut at 500 s so that they step alike (8,000 steps of two
//! vehicles), no observer.
//!
//! Throughput is reported in vehicle-steps per second (criterion's "elements").

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use shoal::scenario::{self, Override};
use shoal::sim::NoObserver;

fn load(name: &str) -> scenario::Scenario {
    let p = scenario::preset(name).unwrap();
    let cut = [Override::parse("simulation.duration_s=500").unwrap()];
    scenario::load(p.toml, name, name, &cut).unwrap().scenario
}

fn depth(c: &mut Criterion) {
    let flat = load("thesis");
    let deep = load("thesis-depth");
    let steps = flat.simulation.max_steps();
    assert_eq!(steps, deep.simulation.max_steps());
    let mut g = c.benchmark_group("depth");
    g.throughput(Throughput::Elements(steps * flat.vehicles.len() as u64));
    g.bench_function("thesis_2d_step_loop", |b| {
        b.iter_batched(
            || scenario::build(&flat).unwrap().world,
            |mut world| world.run(&mut NoObserver).unwrap(),
            criterion::BatchSize::SmallInput,
        )
    });
    g.bench_function("thesis_depth_step_loop", |b| {
        b.iter_batched(
            || scenario::build(&deep).unwrap().world,
            |mut world| world.run(&mut NoObserver).unwrap(),
            criterion::BatchSize::SmallInput,
        )
    });
    g.finish();
}

criterion_group!(benches, depth);
criterion_main!(benches);
