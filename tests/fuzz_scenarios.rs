//! Mutated scenarios thrown at the loader: no panic, no abort, no hang, and
//! every rejection one line naming the key.
//!
//! Each case takes a preset's TOML and changes it: numbers scaled to extremes,
//! values replaced by extremes, NaN, infinities, wrong types and other enum
//! words; keys dropped, misspelt, written twice or made up; tables removed;
//! then adds `--set`/`--vary`-style `KEY=VALUE` texts, well formed or not. A
//! case that loads is built and run for at most [`RUN_CAP_S`] simulated
//! seconds and [`RUN_CAP_STEPS`] steps, and only built when that would be more
//! than [`RUN_CAP_VEHICLE_STEPS`] vehicle-steps, so that every case is bounded
//! in time and memory.
//!
//! `cargo test --release --test fuzz_scenarios` runs 10,000 cases (a few
//! seconds); a debug build runs 1,000. The cases come from a fixed seed, so a
//! failure repeats; proptest shrinks it and the panic shows the scenario text
//! and overrides.
//!
//! A nightly soak raises the count and varies the seed:
//!
//! ```sh
//! SHOAL_FUZZ_CASES=1000000 SHOAL_FUZZ_SEED=$(date +%s) \
//!     cargo test --release --locked --test fuzz_scenarios -- --nocapture
//! ```
//!
//! Any panic fails the case.

use std::panic::{self, AssertUnwindSafe};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use shoal::scenario::{self, Override, PRESETS};

/// Simulated time a loaded case runs for, at most, s.
const RUN_CAP_S: f64 = 2.0;
/// Steps a loaded case runs for, at most (a tiny `dt_s` would otherwise give
/// billions of steps in [`RUN_CAP_S`]).
const RUN_CAP_STEPS: f64 = 2_000.0;
/// Vehicles times steps above which a loaded case is only built, not run.
const RUN_CAP_VEHICLE_STEPS: u64 = 40_000;
/// Followers a `fleet-1000` case starts from (a mutation may change it):
/// more than its 37 columns, two rows.
const FLEET_COUNT: i64 = 40;
/// Wall time after which one case counts as a hang.
const HANG_S: u64 = if cfg!(debug_assertions) { 120 } else { 30 };

fn cases() -> u32 {
    std::env::var("SHOAL_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(if cfg!(debug_assertions) {
            1_000
        } else {
            10_000
        })
}

fn seed() -> u64 {
    std::env::var("SHOAL_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2005)
}

/// One change to a scenario.
#[derive(Debug, Clone)]
enum Mutation {
    /// A number multiplied by one of [`SCALES`].
    Scale(Index, Index),
    /// A value replaced by one of [`replacements`].
    Replace(Index, Index),
    /// A key removed.
    Drop(Index),
    /// A key renamed by a typo.
    Misspell(Index, Index),
    /// A table removed.
    RemoveTable(Index),
    /// A key the scenario does not know added to a table.
    AddUnknown(Index),
    /// A line `key = value` written twice (after the text is written out).
    Duplicate(Index),
}

/// One `KEY=VALUE` text.
#[derive(Debug, Clone)]
enum SetArg {
    /// A key of the scenario (maybe misspelt) and one of [`SET_VALUES`].
    Known(Index, Index, bool),
    /// One of [`RAW_SETS`].
    Raw(Index),
}

#[derive(Debug, Clone)]
struct Case {
    preset: Index,
    mutations: Vec<Mutation>,
    sets: Vec<SetArg>,
}

/// Factors for numbers: mild ones that mostly stay valid and reach the core,
/// and extremes.
const SCALES: &[f64] = &[
    0.9, 1.1, 0.5, 2.0, 10.0, -1.0, 0.0, 1e-9, 1e-3, 1e3, 1e6, 1e12, 1e300, -1e300,
];

const SET_VALUES: &[&str] = &[
    "0",
    "-1",
    "0.5",
    "1e308",
    "-1e308",
    "1e-300",
    "nan",
    "inf",
    "-inf",
    "4096",
    "100001",
    "9223372036854775807",
    "18446744073709551615",
    "18446744073709551616",
    "-9223372036854775809",
    "true",
    "rk4",
    "rk5",
    "fls",
    "ideal",
    "target",
    "own",
    "track",
    "leader",
    "follower",
    "f1",
    "\"\"",
    "../../x",
    "[1, 2, 3]",
    "[[1.0, 2.0, 3.0]]",
    "[[1.0, 2.0], [1.0, 2.0]]",
    "{ a = 1 }",
    "@@",
    "0.1,0.2",
    "0:1:3",
    "uniform(0,1)*3",
];

const RAW_SETS: &[&str] = &[
    "current",
    "=1",
    "a..b=1",
    ".a=1",
    "a.=1",
    "current.north=",
    "current.north.x=1",
    "vehicles=3",
    "vehicles.ghost.follow.range_m=3",
    "vehicles.ghost.start.x_m=1",
    "vehicles.leader.follow.target=follower",
    "vehicles.follower.follow.target=follower",
    "vehicles.follower.follow.target=ghost",
    "name=../../victim",
    "name=/tmp/x",
    "name=",
    "simulation.seed=18446744073709551615",
    "simulation.seed=-1",
    "formation.count=10000000",
    "formation.leader=nobody",
    "formation.name_prefix=a/",
    "vehicles.leader.mission.waypoints=[]",
    "vehicles.leader.mission.waypoints=[[0.0, 100.0]]",
];

fn replacements() -> Vec<toml::Value> {
    use toml::Value::*;
    let mut v = vec![
        Float(0.0),
        Float(-0.0),
        Float(-1.0),
        Float(1e-300),
        Float(5e-324),
        Float(1e308),
        Float(-1e308),
        Float(f64::NAN),
        Float(f64::INFINITY),
        Float(f64::NEG_INFINITY),
        Integer(0),
        Integer(-1),
        Integer(1),
        Integer(4097),
        Integer(100_001),
        Integer(i64::MAX),
        Integer(i64::MIN),
        Boolean(true),
        Array(vec![]),
        Array(vec![Integer(1), Integer(2), Integer(3)]),
        Array(vec![Array(vec![Float(1.0), Float(2.0), Float(3.0)])]),
        Table(toml::Table::new()),
    ];
    for s in [
        "",
        "x",
        "../../x",
        "fls",
        "gate",
        "ideal",
        "rk4",
        "euler",
        "ssa",
        "target",
        "own",
        "track",
        "follower",
        "leader",
        "f1",
        "diagonal",
        "scaled",
        "perpendicular",
        "grid",
        "chain",
    ] {
        v.push(String(s.into()));
    }
    v
}

fn case() -> impl Strategy<Value = Case> {
    let index = any::<Index>;
    let mutation = prop_oneof![
        8 => (index(), index()).prop_map(|(a, b)| Mutation::Scale(a, b)),
        5 => (index(), index()).prop_map(|(a, b)| Mutation::Replace(a, b)),
        2 => index().prop_map(Mutation::Drop),
        2 => (index(), index()).prop_map(|(a, b)| Mutation::Misspell(a, b)),
        1 => index().prop_map(Mutation::RemoveTable),
        1 => index().prop_map(Mutation::AddUnknown),
        1 => index().prop_map(Mutation::Duplicate),
    ];
    let set = prop_oneof![
        4 => (index(), index(), prop::bool::weighted(0.1))
            .prop_map(|(a, b, m)| SetArg::Known(a, b, m)),
        1 => index().prop_map(SetArg::Raw),
    ];
    (
        index(),
        prop::collection::vec(mutation, 1..4),
        prop::collection::vec(set, 0..3),
    )
        .prop_map(|(preset, mutations, sets)| Case {
            preset,
            mutations,
            sets,
        })
}

/// A step of a path into a TOML document.
#[derive(Debug, Clone, PartialEq)]
enum Seg {
    Key(String),
    Idx(usize),
}

/// Every value's path (tables excluded), and every table's.
fn paths(t: &toml::Table) -> (Vec<Vec<Seg>>, Vec<Vec<Seg>>) {
    fn walk(
        v: &toml::Value,
        at: &mut Vec<Seg>,
        leaves: &mut Vec<Vec<Seg>>,
        tables: &mut Vec<Vec<Seg>>,
    ) {
        match v {
            toml::Value::Table(t) => {
                tables.push(at.clone());
                for (k, v) in t {
                    at.push(Seg::Key(k.clone()));
                    walk(v, at, leaves, tables);
                    at.pop();
                }
            }
            toml::Value::Array(a) => {
                leaves.push(at.clone());
                for (i, v) in a.iter().enumerate() {
                    at.push(Seg::Idx(i));
                    walk(v, at, leaves, tables);
                    at.pop();
                }
            }
            _ => leaves.push(at.clone()),
        }
    }
    let (mut leaves, mut tables) = (Vec::new(), Vec::new());
    walk(
        &toml::Value::Table(t.clone()),
        &mut Vec::new(),
        &mut leaves,
        &mut tables,
    );
    tables.retain(|p| !p.is_empty());
    (leaves, tables)
}

fn get_mut<'a>(v: &'a mut toml::Value, path: &[Seg]) -> Option<&'a mut toml::Value> {
    path.iter().try_fold(v, |v, s| match (v, s) {
        (toml::Value::Table(t), Seg::Key(k)) => t.get_mut(k),
        (toml::Value::Array(a), Seg::Idx(i)) => a.get_mut(*i),
        _ => None,
    })
}

/// Removes the value at `path`, returning it with its last key.
fn take(root: &mut toml::Value, path: &[Seg]) -> Option<(String, toml::Value)> {
    let (last, parent) = path.split_last()?;
    match (get_mut(root, parent)?, last) {
        (toml::Value::Table(t), Seg::Key(k)) => t.remove(k).map(|v| (k.clone(), v)),
        (toml::Value::Array(a), Seg::Idx(i)) if *i < a.len() => Some((String::new(), a.remove(*i))),
        _ => None,
    }
}

fn misspell(key: &str, how: usize) -> String {
    let mut k: Vec<char> = key.chars().collect();
    match how % 4 {
        0 if k.len() > 1 => {
            k.remove(k.len() / 2);
        }
        1 => k.push('x'),
        2 if k.len() > 1 => k.swap(0, 1),
        _ => k.insert(0, '_'),
    }
    k.into_iter().collect()
}

fn dotted(path: &[Seg]) -> String {
    path.iter()
        .take_while(|s| matches!(s, Seg::Key(_)))
        .map(|s| match s {
            Seg::Key(k) => k.as_str(),
            Seg::Idx(_) => "",
        })
        .collect::<Vec<_>>()
        .join(".")
}

/// A case made concrete: the text and the override texts.
#[derive(Debug)]
struct Input {
    #[allow(dead_code, reason = "shown in a failure's report")]
    preset: &'static str,
    text: String,
    sets: Vec<String>,
}

fn realize(c: &Case) -> Option<Input> {
    let p = &PRESETS[c.preset.index(PRESETS.len())];
    let mut table: toml::Table = toml::from_str(p.toml).expect("presets parse");
    if let Some(toml::Value::Table(f)) = table.get_mut("formation") {
        f.insert(
            "count".into(),
            toml::Value::Integer(FLEET_COUNT.min(f["count"].as_integer()?)),
        );
    }
    let mut root = toml::Value::Table(table);
    let repl = replacements();
    let mut duplicate = None;
    for m in &c.mutations {
        let toml::Value::Table(t) = &root else {
            unreachable!()
        };
        let (leaves, tables) = paths(t);
        if leaves.is_empty() {
            break;
        }
        match m {
            Mutation::Scale(l, f) => {
                let f = SCALES[f.index(SCALES.len())];
                match get_mut(&mut root, &leaves[l.index(leaves.len())]) {
                    Some(toml::Value::Float(x)) => *x *= f,
                    Some(toml::Value::Integer(i)) => {
                        *i = ((*i as f64) * f).clamp(i64::MIN as f64, i64::MAX as f64) as i64
                    }
                    _ => {}
                }
            }
            Mutation::Replace(l, r) => {
                if let Some(v) = get_mut(&mut root, &leaves[l.index(leaves.len())]) {
                    *v = repl[r.index(repl.len())].clone();
                }
            }
            Mutation::Drop(l) => {
                take(&mut root, &leaves[l.index(leaves.len())]);
            }
            Mutation::Misspell(l, how) => {
                let path = &leaves[l.index(leaves.len())];
                if let Some(Seg::Key(_)) = path.last()
                    && let Some((k, v)) = take(&mut root, path)
                    && let Some(toml::Value::Table(t)) = get_mut(&mut root, &path[..path.len() - 1])
                {
                    t.insert(misspell(&k, how.index(4)), v);
                }
            }
            Mutation::RemoveTable(i) => {
                if !tables.is_empty() {
                    take(&mut root, &tables[i.index(tables.len())]);
                }
            }
            Mutation::AddUnknown(i) => {
                let at = if tables.is_empty() {
                    Vec::new()
                } else {
                    tables[i.index(tables.len())].clone()
                };
                if let Some(toml::Value::Table(t)) = get_mut(&mut root, &at) {
                    t.insert("surplus_key".into(), toml::Value::Float(1.0));
                }
            }
            Mutation::Duplicate(i) => duplicate = Some(*i),
        }
    }
    let toml::Value::Table(table) = root else {
        unreachable!()
    };
    let mut text = toml::to_string(&table).ok()?;
    if let Some(i) = duplicate {
        let lines: Vec<&str> = text.lines().collect();
        let keyed: Vec<usize> = (0..lines.len())
            .filter(|&n| lines[n].contains(" = ") && !lines[n].starts_with('['))
            .collect();
        if !keyed.is_empty() {
            let n = keyed[i.index(keyed.len())];
            let mut out: Vec<&str> = lines[..=n].to_vec();
            out.push(lines[n]);
            out.extend(&lines[n + 1..]);
            text = out.join("\n") + "\n";
        }
    }
    let (leaves, _) = paths(&table);
    let sets = c
        .sets
        .iter()
        .map(|s| match s {
            SetArg::Known(l, v, miss) => {
                let mut key = if leaves.is_empty() {
                    "current.north".to_string()
                } else {
                    dotted(&leaves[l.index(leaves.len())])
                };
                if *miss {
                    key = misspell(&key, key.len());
                }
                format!("{key}={}", SET_VALUES[v.index(SET_VALUES.len())])
            }
            SetArg::Raw(r) => RAW_SETS[r.index(RAW_SETS.len())].to_string(),
        })
        .collect();
    Some(Input {
        preset: p.name,
        text,
        sets,
    })
}

/// What became of the cases.
#[derive(Debug, Default)]
struct Tally {
    bad_overrides: u64,
    refused: u64,
    build_refused: u64,
    ran: u64,
    diverged: u64,
    too_costly: u64,
}

/// A rejection must be one line that names a key.
fn one_line_with_key(
    what: &str,
    text: &str,
    key: Option<&str>,
    input: &Input,
) -> Result<(), TestCaseError> {
    if text.contains('\n') || text.is_empty() {
        return Err(TestCaseError::fail(format!(
            "{what} is not one line: {text:?}\n{input:#?}"
        )));
    }
    if key.is_none_or(str::is_empty) {
        return Err(TestCaseError::fail(format!(
            "{what} names no key: {text}\n{input:#?}"
        )));
    }
    Ok(())
}

fn check(input: &Input, tally: &Mutex<Tally>) -> Result<(), TestCaseError> {
    let mut overrides = Vec::new();
    for s in &input.sets {
        match Override::parse(s) {
            Ok(o) => overrides.push(o),
            Err(e) => {
                let text = e.to_string();
                if text.contains('\n') {
                    return Err(TestCaseError::fail(format!(
                        "override error on two lines: {text:?}"
                    )));
                }
                tally.lock().unwrap().bad_overrides += 1;
            }
        }
    }
    let loaded = match scenario::load(&input.text, "fuzz.toml", "fuzz", &overrides) {
        Ok(l) => l,
        Err(e) => {
            tally.lock().unwrap().refused += 1;
            return one_line_with_key("a load error", &e.to_string(), e.key(), input);
        }
    };
    let mut sc = loaded.scenario;
    let s = &mut sc.simulation;
    s.duration_s = s
        .duration_s
        .min(RUN_CAP_S.max(s.dt_s))
        .min(s.dt_s * RUN_CAP_STEPS);
    let cost = s.max_steps().saturating_mul(sc.vehicles.len() as u64);
    if cost > RUN_CAP_VEHICLE_STEPS {
        tally.lock().unwrap().too_costly += 1;
        if let Err(e) = scenario::build(&sc) {
            tally.lock().unwrap().build_refused += 1;
            return one_line_with_key("a build error", &e.to_string(), Some(&e.key), input);
        }
        return Ok(());
    }
    match shoal::run::run(&sc, None) {
        Ok(_) => tally.lock().unwrap().ran += 1,
        Err(shoal::run::RunError::Build(e)) => {
            tally.lock().unwrap().build_refused += 1;
            return one_line_with_key("a build error", &e.to_string(), Some(&e.key), input);
        }
        Err(e) => {
            tally.lock().unwrap().diverged += 1;
            let text = e.to_string();
            if text.contains('\n') {
                return Err(TestCaseError::fail(format!(
                    "run error on two lines: {text:?}"
                )));
            }
        }
    }
    Ok(())
}

thread_local! {
    /// Where the last panic on this thread happened, set by the harness's hook.
    static PANICKED_AT: std::cell::RefCell<String> = const { std::cell::RefCell::new(String::new()) };
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    let msg = p
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into());
    let at = PANICKED_AT.with(|a| a.borrow().clone());
    format!("{msg} (at {at})")
}

#[test]
fn mutated_scenarios_are_refused_on_one_line_or_run() {
    let cases = cases();
    let seed = seed();
    let tally = Arc::new(Mutex::new(Tally::default()));
    // A case that takes too long is a hang: say which and stop.
    let started = Arc::new(AtomicU64::new(0));
    let current = Arc::new(Mutex::new(String::new()));
    let t0 = Instant::now();
    {
        let (started, current) = (started.clone(), current.clone());
        std::thread::spawn(move || {
            loop {
                std::thread::sleep(Duration::from_secs(1));
                let s = started.load(Ordering::Relaxed);
                if s != 0 && t0.elapsed().as_secs().saturating_sub(s) > HANG_S {
                    eprintln!(
                        "a case ran for more than {HANG_S} s (seed {seed}):\n{}",
                        current.lock().unwrap()
                    );
                    std::process::exit(3);
                }
            }
        });
    }
    // Caught panics are reported by the harness, not the default hook.
    let hook = panic::take_hook();
    panic::set_hook(Box::new(|info| {
        let at = info
            .location()
            .map(|l| format!("{}:{}", l.file(), l.line()))
            .unwrap_or_default();
        PANICKED_AT.with(|a| *a.borrow_mut() = at);
    }));
    let mut bytes = [0u8; 32];
    bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            max_shrink_iters: 2_000,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &bytes),
    );
    let result = runner.run(&case(), |c| {
        let Some(input) = realize(&c) else {
            return Ok(());
        };
        *current.lock().unwrap() = format!("{input:#?}");
        started.store(t0.elapsed().as_secs().max(1), Ordering::Relaxed);
        let outcome = panic::catch_unwind(AssertUnwindSafe(|| check(&input, &tally)));
        started.store(0, Ordering::Relaxed);
        match outcome {
            Ok(r) => r,
            Err(p) => {
                let msg = panic_message(p.as_ref());
                Err(TestCaseError::fail(format!("panicked: {msg}\n{input:#?}")))
            }
        }
    });
    panic::set_hook(hook);
    let t = tally.lock().unwrap();
    eprintln!(
        "{cases} cases (seed {seed}) in {:.1} s: {t:?}",
        t0.elapsed().as_secs_f64()
    );
    if let Err(e) = result {
        panic!("seed {seed}: {e}");
    }
    // The harness reaches the core, not only the loader's refusals.
    assert!(t.ran > u64::from(cases) / 20, "{t:?}");
    assert!(t.refused > u64::from(cases) / 10, "{t:?}");
}
