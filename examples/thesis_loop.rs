//! One thesis mission's step loop, built and run once, for instruction
//! counts under callgrind (`bench/callgrind.sh`): `bare` steps the world with
//! no observer, `metrics` with the statistics a sweep keeps.

use shoal::scenario;
use shoal::sim::NoObserver;

fn main() {
    let what = std::env::args().nth(1).unwrap_or_else(|| "bare".into());
    let p = scenario::preset("thesis").expect("the thesis preset");
    let sc = scenario::load(p.toml, "preset thesis", "thesis", &[])
        .expect("the thesis preset loads")
        .scenario;
    let mut built = scenario::build(&sc).expect("the thesis preset builds");
    let stop = match what.as_str() {
        "bare" => built.world.run(&mut NoObserver),
        "metrics" => built.world.run(&mut built.metrics),
        other => panic!("unknown loop {other:?}: bare or metrics"),
    }
    .expect("the thesis mission runs");
    println!("{what}: {} steps, {stop:?}", built.world.steps());
}
