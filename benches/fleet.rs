//! Fleet scaling: vehicle-steps per second for 10 to 10,000 vehicles in the
//! `fleet-1000` grid formation (sonar gate, slot law, separation statistics),
//! no IO. Near-linear growth shows as a flat vehicle-steps/s across sizes.

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use shoal::scenario::{self, Override};

const STEPS: u64 = 160;

fn fleet(c: &mut Criterion) {
    let p = scenario::preset("fleet-1000").unwrap();
    let mut g = c.benchmark_group("fleet");
    g.sample_size(10);
    for (n, columns) in [(10usize, 3usize), (100, 11), (1000, 37), (10_000, 101)] {
        let sets = [
            format!("formation.count={}", n - 1),
            format!("formation.columns={columns}"),
            format!("simulation.duration_s={}", STEPS as f64 * 0.0625),
        ];
        let overrides: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
        let sc = scenario::load(p.toml, "preset fleet-1000", "fleet", &overrides)
            .unwrap()
            .scenario;
        g.throughput(Throughput::Elements(STEPS * n as u64));
        g.bench_with_input(
            BenchmarkId::new("grid_steps_with_metrics", n),
            &sc,
            |b, sc| {
                b.iter_batched(
                    || scenario::build(sc).unwrap(),
                    |mut built| built.world.run(&mut built.metrics).unwrap(),
                    BatchSize::LargeInput,
                )
            },
        );
    }
    g.finish();
}

criterion_group!(benches, fleet);
criterion_main!(benches);
