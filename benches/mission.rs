//! Benchmarks of whole missions, no IO: the bare step loop (no observer), with
//! the statistics (what a sweep runs), with the trace recorder and the
//! statistics (what `shoal run` runs), and a whole `run_metrics_only`.
//!
//! Throughput is reported in vehicle-steps per second (criterion's "elements").

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use shoal::output::CsvSink;
use shoal::output::run_writer::PLOT_ROWS;
use shoal::record::{Schema, Table, Tee};
use shoal::run::Recording;
use shoal::scenario;
use shoal::sim::NoObserver;

fn thesis(c: &mut Criterion) {
    let p = scenario::preset("thesis").unwrap();
    let loaded = scenario::load(p.toml, "preset thesis", "thesis", &[]).unwrap();
    let sc = loaded.scenario;
    // One run to learn the mission's size.
    let steps = shoal::run::run_metrics_only(&sc).unwrap().steps;
    let mut g = c.benchmark_group("thesis_mission");
    g.throughput(Throughput::Elements(steps * sc.vehicles.len() as u64));
    g.bench_function("step_loop", |b| {
        b.iter_batched(
            || scenario::build(&sc).unwrap().world,
            |mut world| world.run(&mut NoObserver).unwrap(),
            criterion::BatchSize::SmallInput,
        )
    });
    g.bench_function("step_loop_with_metrics", |b| {
        b.iter_batched(
            || scenario::build(&sc).unwrap(),
            |mut built| built.world.run(&mut built.metrics).unwrap(),
            criterion::BatchSize::SmallInput,
        )
    });
    g.bench_function("step_loop_with_recorder", |b| {
        // What `shoal run` steps: the statistics, and the recorder (every
        // step) into trace.csv (formatted, written nowhere) and the table the
        // plots are drawn from.
        b.iter_batched(
            || scenario::build(&sc).unwrap(),
            |built| {
                let schema = Schema::of(&built.world);
                let names = shoal::run::names(&built.world);
                let mut csv =
                    CsvSink::new(schema.clone(), names.clone(), std::io::sink(), None).unwrap();
                let mut table = Table::new(schema, names, 1, PLOT_ROWS);
                let mut files = Tee(&mut csv, &mut table);
                let recording = Recording {
                    every: 1,
                    sink: &mut files,
                };
                shoal::run::execute(&sc, built, Some(recording), None).unwrap()
            },
            criterion::BatchSize::SmallInput,
        )
    });
    g.bench_function("build_and_run_metrics_only", |b| {
        b.iter(|| shoal::run::run_metrics_only(&sc).unwrap())
    });
    g.finish();
}

criterion_group!(benches, thesis);
criterion_main!(benches);
