//! Benchmarks of the viewer writers on the thesis run at full rate
//! (8690 frames x 2 vehicles): loading the run directory, rendering
//! `report.html`, rendering `run.mcap`. Files are read from a temporary
//! directory written once; the writers themselves do no IO.
//!
//! Throughput is reported in vehicle-frames per second (criterion's "elements").

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use shoal::output::run_dir::RunDir;
use shoal::output::{html, mcap, trace_csv};
use shoal::scenario;

fn viewers(c: &mut Criterion) {
    let p = scenario::preset("thesis").unwrap();
    let loaded = scenario::load(p.toml, "preset thesis", "thesis", &[]).unwrap();
    let out = shoal::run::run(&loaded.scenario, Some(1)).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("trace.csv"), trace_csv(&out.trace)).unwrap();
    std::fs::write(
        d.join("summary.json"),
        serde_json::to_string(&out.summary).unwrap(),
    )
    .unwrap();
    std::fs::write(d.join("scenario.toml"), &loaded.resolved_toml).unwrap();
    let run = RunDir::load(d).unwrap();
    let mut g = c.benchmark_group("thesis_viewers");
    g.sample_size(20);
    g.throughput(Throughput::Elements(
        (run.frames() * run.vehicles.len()) as u64,
    ));
    g.bench_function("load_run_dir", |b| b.iter(|| RunDir::load(d).unwrap()));
    g.bench_function("report_html", |b| {
        b.iter(|| html::report_html(&run, html::Budgets::default()))
    });
    g.bench_function("write_mcap", |b| {
        b.iter(|| mcap::write_mcap(&run, mcap::DEFAULT_SAMPLE_BUDGET).unwrap())
    });
    g.finish();
}

criterion_group!(benches, viewers);
criterion_main!(benches);
