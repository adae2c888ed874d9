//! Fleet scaling: vehicle-steps per second for 10, 100, 1,000 and 10,000
//! vehicles in the `fleet-1000` grid formation, everything included (each
//! follower pinging its own FLS every step, its tracker, the slot law with
//! collision avoidance, and the statistics with separation), no IO.
//!
//! Each sample builds the fleet and runs it 5 s (80 steps, untimed: the grid
//! starts exactly on its slots, where many bearings sit on beam edges), then
//! times the next 10 s (160 steps). Near-linear growth shows as a flat
//! vehicle-steps/s across sizes; compare each size with the 10-vehicle figure
//! of the same run.

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use shoal::scenario::{self, Override};
use shoal::sim::StopReason;

const WARM_STEPS: u64 = 80;
const STEPS: u64 = 160;

fn fleet(c: &mut Criterion) {
    let p = scenario::preset("fleet-1000").unwrap();
    let mut g = c.benchmark_group("fleet");
    g.sample_size(10);
    for (n, columns) in [(10usize, 3usize), (100, 11), (1000, 37), (10_000, 101)] {
        let sets = [
            format!("formation.count={}", n - 1),
            format!("formation.columns={columns}"),
            format!(
                "simulation.duration_s={}",
                (WARM_STEPS + STEPS) as f64 * 0.0625
            ),
        ];
        let overrides: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
        let sc = scenario::load(p.toml, "preset fleet-1000", "fleet", &overrides)
            .unwrap()
            .scenario;
        g.throughput(Throughput::Elements(STEPS * n as u64));
        g.bench_with_input(BenchmarkId::new("fls_grid_steps", n), &sc, |b, sc| {
            b.iter_batched(
                || {
                    let mut built = scenario::build(sc).unwrap();
                    for _ in 0..WARM_STEPS {
                        built.world.step(&mut built.metrics).unwrap();
                    }
                    built
                },
                |mut built| {
                    // On a pool thread, as `shoal run` does (run::run).
                    let stop = rayon::scope(|_| built.world.run(&mut built.metrics)).unwrap();
                    assert_eq!(stop, StopReason::TimeLimit);
                    assert_eq!(built.world.steps(), WARM_STEPS + STEPS);
                    built
                },
                BatchSize::LargeInput,
            )
        });
    }
    g.finish();
}

criterion_group!(benches, fleet);
criterion_main!(benches);
