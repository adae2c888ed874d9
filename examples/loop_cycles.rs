use shoal::scenario;
use shoal::sim::NoObserver;
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(200);
    let p = scenario::preset("thesis").unwrap();
    let sc = scenario::load(p.toml, "preset thesis", "thesis", &[])
        .unwrap()
        .scenario;
    let mut ts = Vec::new();
    for _ in 0..n {
        let mut w = scenario::build(&sc).unwrap().world;
        let t = std::time::Instant::now();
        w.run(&mut NoObserver).unwrap();
        ts.push(t.elapsed().as_secs_f64() * 1e3);
    }
    ts.sort_by(|a, b| a.partial_cmp(b).unwrap());
    eprintln!(
        "min {:.4} ms  p10 {:.4}  median {:.4}",
        ts[0],
        ts[n / 10],
        ts[n / 2]
    );
}
