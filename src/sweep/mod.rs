//! Parameter sweeps and Monte Carlo studies: many runs of one scenario, each
//! with some keys set to other values.
//!
//! A run is the base scenario (text plus its overrides) with the point's
//! values and seed written over it ([`point`]). This module is pure: it
//! parses specs ([`spec`]), expands them into runs with stable ids ([`plan`],
//! [`id`]), runs one point into a table row ([`Sweep::run`]) and builds the
//! result table ([`table`]). Files, threads and progress live at the edges
//! (`output::sweep` and the `shoal sweep` command), and so do the
//! command-line flags: the errors here are typed and name keys and values,
//! never flags.
//!
//! ```
//! use shoal::sweep::{Options, Sweep, Vary};
//! let p = shoal::scenario::preset("thesis").unwrap();
//! let vary = vec![Vary::parse("current.north=0,0.1").unwrap()];
//! let sweep = Sweep::new(p.toml, "preset thesis", "thesis", &[], vary, Options::default()).unwrap();
//! assert_eq!(sweep.plan.points.len(), 2);
//! let row = sweep.run(&sweep.plan.points[1]).row;
//! assert_eq!(row.status, shoal::sweep::Status::Ok);
//! ```

pub mod flatten;
pub mod id;
pub mod plan;
pub mod point;
pub mod record;
pub mod spec;
pub mod table;

pub use plan::{MAX_RUNS, Plan, PlanError, Point, SEED_KEY, Shard, ShardError, ShardProblem};
pub use point::{Dropped, PointError, ValueProblem};
pub use record::{Difference, FORMAT, Field, Record};
pub use spec::{Spec, SpecProblem, Vary, VaryError};
pub use table::{Cell, Column, Kind, Row, Status, Table};

use std::collections::HashSet;

use crate::run::{self, RunError, RunOutput, Summary};
use crate::scenario::{self, Override, Scenario, ScenarioError};
use crate::sim::World;
use crate::sonar::SonarKind;

/// What changes each run's world before it runs (flies some of its vehicles
/// with controllers of the caller's); an error says why it could not.
pub type Fly<'a> = dyn Fn(&mut World) -> Result<(), String> + Sync + 'a;
use point::Base;

/// How a sweep repeats and records its points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Options {
    /// Runs per point, with seeds `simulation.seed`, `+ 1`, ...
    pub seeds: usize,
    /// Seed of the random draws (default: the scenario's `simulation.seed`).
    pub draw_seed: Option<u64>,
    /// Keep each run's trace, every this many steps.
    pub traces: Option<u64>,
    /// Most runs the plan may have ([`MAX_RUNS`] by default).
    pub max_runs: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            seeds: 1,
            draw_seed: None,
            traces: None,
            max_runs: MAX_RUNS,
        }
    }
}

/// Why a sweep cannot be made. The library names keys and values; the
/// command line words them with its flags.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// The base scenario does not load.
    #[error(transparent)]
    Base(Box<ScenarioError>),
    /// A key is both varied and overridden in the base.
    #[error("{key}: the key is both varied and overridden")]
    AlsoSet {
        /// The key.
        key: String,
    },
    /// The specs do not make a plan (or too large a one).
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// A varied key's value makes an invalid scenario.
    #[error("{key} (value {value}): {}", problem.shown_for(key))]
    Value {
        /// The varied key.
        key: String,
        /// The value, as TOML.
        value: String,
        /// What the scenario's checks say.
        problem: ValueProblem,
    },
}

/// A sweep ready to run: the base scenario parsed once, and the plan.
#[derive(Debug, Clone)]
pub struct Sweep {
    base: Base,
    /// The runs.
    pub plan: Plan,
    /// Its record.
    pub record: Record,
    /// Tables left out of some runs because a varied value made a follower's
    /// sensor another kind than the one they apply to.
    pub dropped: Vec<Dropped>,
    /// Whether any run draws from its seed: some vehicle has an fls sonar or a
    /// modem (sensor noise, clutter, packet losses; nothing else in a run is random). When none
    /// does, several seeds of a point give identical runs.
    pub draws_from_seed: bool,
}

/// Runs that differ only in a seed nothing draws from: a front end warns of
/// them in its own words ([`seed_unused`] says why).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeedsUnused {
    /// Several seeds a point, each point's runs identical.
    Repeated {
        /// Seeds a point.
        seeds: usize,
    },
    /// `simulation.seed` among the varied keys.
    Varied,
}

impl Sweep {
    /// Whether the sweep runs seeds that change nothing.
    pub fn seeds_unused(&self) -> Option<SeedsUnused> {
        if self.draws_from_seed {
            None
        } else if self.record.seeds > 1 {
            Some(SeedsUnused::Repeated {
                seeds: self.record.seeds,
            })
        } else if self.plan.keys.iter().any(|k| k == SEED_KEY) {
            Some(SeedsUnused::Varied)
        } else {
            None
        }
    }
}

/// One finished run: its table row, and with traces the run itself.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The row.
    pub row: Row,
    /// The run and the scenario it ran (with traces, for runs that ran).
    pub trace: Option<Box<Traced>>,
}

/// A run kept whole, to be written as a run directory.
#[derive(Debug, Clone)]
pub struct Traced {
    /// The point's scenario as run (`output.record_every` the trace interval).
    pub scenario: Scenario,
    /// The run.
    pub output: RunOutput,
}

impl Sweep {
    /// Loads the base scenario with `sets`, sizes and expands the plan and
    /// checks every value of every varied key (each with the others at their
    /// first value), so that a typo fails before anything runs.
    pub fn new(
        text: &str,
        source: &str,
        default_name: &str,
        sets: &[Override],
        varies: Vec<Vary>,
        opts: Options,
    ) -> Result<Sweep, SweepError> {
        let loaded = scenario::load(text, source, default_name, sets)
            .map_err(|e| SweepError::Base(Box::new(e)))?;
        if let Some(s) = sets.iter().find(|s| varies.iter().any(|v| v.key == s.key)) {
            return Err(SweepError::AlsoSet { key: s.key.clone() });
        }
        Plan::size_within(&varies, opts.seeds, opts.max_runs)?;
        let base_seed = loaded.scenario.simulation.seed;
        let draw_seed = opts.draw_seed.unwrap_or(base_seed);
        let plan = Plan::expand(&varies, opts.seeds, base_seed, draw_seed)?;
        let name = loaded.scenario.name().to_string();
        // The base twice: before its templates are expanded (for the template's
        // keys), and as loaded.
        let mut raw: toml::Table = toml::from_str(text).expect("the loader parsed it");
        for o in sets {
            o.apply(&mut raw).expect("the loader applied it");
        }
        let resolved = point::as_table(&loaded.scenario);
        let mut sweep = Sweep {
            base: Base::new(raw, resolved, source, &name),
            record: Record {
                format: FORMAT,
                base_toml: loaded.resolved_toml,
                vary: varies
                    .iter()
                    .map(|v| format!("{}={}", v.key, v.text))
                    .collect(),
                seeds: opts.seeds,
                draw_seed,
                runs: plan.points.len(),
                traces: opts.traces,
            },
            plan,
            dropped: Vec::new(),
            draws_from_seed: draws_from_seed(&loaded.scenario),
        };
        sweep.check_values(&varies, draw_seed)?;
        Ok(sweep)
    }

    /// Checks each value of each key against the base, the others at their
    /// first values: quickly from the parsed table, and through the full
    /// loader only for a failure, for its message.
    fn check_values(&mut self, varies: &[Vary], draw_seed: u64) -> Result<(), SweepError> {
        let first = self
            .plan
            .points
            .first()
            .expect("a plan has at least one point")
            .values
            .clone();
        // With keys varied, the checked scenarios are the runs' (the base is
        // not one of them).
        if !varies.is_empty() {
            self.draws_from_seed = false;
        }
        for (i, v) in varies.iter().enumerate() {
            let mut seen = HashSet::new();
            for value in v.values(draw_seed) {
                if !seen.insert(value.to_string()) {
                    continue;
                }
                let mut values = first.clone();
                values[i].1 = value.clone();
                let fail = |problem: ValueProblem| SweepError::Value {
                    key: v.key.clone(),
                    value: value.to_string(),
                    problem,
                };
                let sc = self
                    .base
                    .scenario(&values, &mut self.dropped)
                    .map_err(|e| fail(self.base.explain(&values, &e)))?;
                scenario::build(&sc).map_err(|inv| {
                    fail(ValueProblem {
                        source: self.base.source().to_string(),
                        key: Some(inv.key),
                        message: inv.kind.to_string(),
                    })
                })?;
                self.draws_from_seed |= draws_from_seed(&sc);
            }
        }
        Ok(())
    }

    /// The scenario of one point.
    pub fn scenario(&self, p: &Point) -> Result<Scenario, PointError> {
        let mut values = p.values.clone();
        // TOML integers stop at i64::MAX; a larger seed is written as its
        // decimal string, which the scenario's seed also reads.
        let seed = i64::try_from(p.seed).map_or_else(
            |_| toml::Value::String(p.seed.to_string()),
            toml::Value::Integer,
        );
        values.push((SEED_KEY.to_string(), seed));
        self.base.scenario(&values, &mut Vec::new())
    }

    /// Runs one point (single-threaded, deterministic), keeping the whole run
    /// when the sweep keeps traces. A failed run is a row with a status.
    pub fn run(&self, p: &Point) -> Outcome {
        self.run_with(p, None)
    }

    /// [`Sweep::run`] with `fly` changing each point's world before it runs
    /// (flying some vehicles with the caller's controllers); its error makes
    /// the row invalid.
    pub fn run_with(&self, p: &Point, fly: Option<&Fly<'_>>) -> Outcome {
        let mut row = Row {
            run: p.index,
            id: p.id.clone(),
            values: p
                .values
                .iter()
                .map(|(k, v)| (k.clone(), Cell::from_toml(v)))
                .collect(),
            seed: p.seed,
            status: Status::Ok,
            error: None,
            metrics: Vec::new(),
        };
        let mut sc = match self.scenario(p) {
            Ok(sc) => sc,
            Err(e) => {
                row.status = Status::Invalid;
                row.error = Some(e.to_string());
                return Outcome { row, trace: None };
            }
        };
        let built = scenario::build(&sc)
            .map_err(RunError::Build)
            .and_then(|mut b| match fly {
                Some(fly) => fly(&mut b.world)
                    .map(|()| b)
                    .map_err(|e| RunError::Build(crate::scenario::Invalid::new("vehicles", e))),
                None => Ok(b),
            });
        let result = match (built, self.record.traces) {
            (Err(e), _) => Err(e),
            (Ok(b), None) => run::execute(&sc, b, None, None).map(|d| (d.summary, None)),
            (Ok(b), Some(every)) => {
                sc.output.record_every = every;
                run::run_built(&sc, b, Some(every)).map(|r| {
                    let summary = r.summary.clone();
                    let traced = Traced {
                        scenario: sc,
                        output: r,
                    };
                    (summary, Some(Box::new(traced)))
                })
            }
        };
        match result {
            Ok((summary, trace)) => {
                if summary
                    .followers
                    .iter()
                    .any(|f| f.time_to_converge_s.is_none())
                {
                    row.status = Status::NotConverged;
                }
                row.metrics = summary_columns(&summary);
                Outcome { row, trace }
            }
            Err(e) => {
                row.status = match e {
                    RunError::Build(_) => Status::Invalid,
                    RunError::Sim(crate::sim::SimError::Controller { .. }) => Status::Failed,
                    RunError::Sim(_) => Status::Diverged,
                    RunError::Record(_) | RunError::Interrupted => {
                        unreachable!("a sweep's run records into memory and is never stopped")
                    }
                };
                row.error = Some(e.to_string());
                Outcome { row, trace: None }
            }
        }
    }

    /// The metric columns a run of this sweep can have, from a few steps of
    /// its first point (with every follower taken as converged, so that the
    /// statistics after convergence are there): to check names of columns
    /// before running. None when that point does not run.
    pub fn columns(&self) -> Option<flatten::Columns> {
        let mut sc = self.scenario(self.plan.points.first()?).ok()?;
        let steps = sc.simulation.max_steps().min(16);
        sc.simulation.duration_s = steps as f64 * sc.simulation.dt_s;
        sc.metrics.converge_tol_m = 1e12;
        let summary = run::run_metrics_only(&sc).ok()?;
        Some(flatten::Columns::of(&summary_json(&summary)))
    }
}

/// The parts of a run that draw from `simulation.seed`, as the front ends'
/// warnings name them: what [`Sweep::draws_from_seed`] looks for (an fls
/// sonar's noise and clutter, a modem's packet losses, a vehicle's drawn
/// navigation errors).
pub const RANDOM_PARTS: [&str; 3] = ["an fls sonar", "a modem", "navigation errors"];

/// Why seeds change nothing in scenario `name` (no vehicle has any of the
/// [`RANDOM_PARTS`]), for the front ends' seed warnings.
pub fn seed_unused(name: &str) -> String {
    let [a, b, c] = RANDOM_PARTS;
    format!(
        "nothing in {name} draws from simulation.seed (no vehicle has {a}, {b} or {c}, the only random parts of a run)"
    )
}

/// True when the scenario draws from its seed: some vehicle has an fls sonar
/// or a modem (its packet losses), or navigates with errors.
fn draws_from_seed(sc: &Scenario) -> bool {
    sc.vehicles.values().any(|v| {
        v.sonar
            .is_some_and(|s| matches!(s.kind, SonarKind::Fls | SonarKind::Modem | SonarKind::Fused))
            || sc.navigation_of(v).is_some_and(|n| !n.is_exact())
    })
}

/// A run's summary as the table's columns: every field flattened, and per
/// follower `converged` (true once it came within the tolerance) and, for an
/// fls follower, `sonar.track_loss_count`.
pub fn summary_columns(summary: &Summary) -> Vec<(String, Cell)> {
    flatten::flatten(&summary_json(summary))
}

/// The summary as JSON with the derived fields of [`summary_columns`].
fn summary_json(summary: &Summary) -> serde_json::Value {
    use serde_json::Value as J;
    let mut json = serde_json::to_value(summary).expect("a summary serialises");
    let followers = json.get_mut("followers").and_then(J::as_array_mut);
    for f in followers.into_iter().flatten() {
        let Some(map) = f.as_object_mut() else {
            continue;
        };
        let converged = map.get("time_to_converge_s").is_some_and(|t| !t.is_null());
        insert_beside(
            map,
            "time_to_converge_s",
            1,
            "converged",
            J::Bool(converged),
        );
        if let Some(so) = map.get_mut("sonar").and_then(J::as_object_mut) {
            let losses = so
                .get("track_losses")
                .and_then(J::as_array)
                .map_or(0, Vec::len);
            insert_beside(so, "track_losses", 0, "track_loss_count", J::from(losses));
        }
    }
    json
}

/// Inserts `key` just before (`after` 0) or after (1) the field `beside`, or
/// at the end when there is none.
fn insert_beside(
    map: &mut serde_json::Map<String, serde_json::Value>,
    beside: &str,
    after: usize,
    key: &str,
    value: serde_json::Value,
) {
    let old = std::mem::take(map);
    let mut value = Some(value);
    for (k, v) in old {
        let here = k == beside;
        if here && after == 0 {
            map.insert(key.to_string(), value.take().expect("inserted once"));
        }
        map.insert(k, v);
        if here && after == 1 {
            map.insert(key.to_string(), value.take().expect("inserted once"));
        }
    }
    if let Some(v) = value {
        map.insert(key.to_string(), v);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep_of(preset: &str, vary: &[&str], seeds: usize) -> Result<Sweep, SweepError> {
        let p = scenario::preset(preset).unwrap();
        let v = vary.iter().map(|s| Vary::parse(s).unwrap()).collect();
        let opts = Options {
            seeds,
            ..Options::default()
        };
        Sweep::new(p.toml, &format!("preset {preset}"), preset, &[], v, opts)
    }

    fn thesis(vary: &[&str], seeds: usize) -> Result<Sweep, SweepError> {
        sweep_of("thesis", vary, seeds)
    }

    fn metric(row: &Row, k: &str) -> Cell {
        row.metrics
            .iter()
            .find(|(c, _)| c == k)
            .unwrap_or_else(|| panic!("no column {k}"))
            .1
            .clone()
    }

    #[test]
    fn a_point_runs_as_the_scenario_with_its_values_set() {
        let sw = thesis(&["current.north=0.0,0.2"], 1).unwrap();
        let p = &sw.plan.points[1];
        let sc = sw.scenario(p).unwrap();
        assert_eq!(sc.current.north, 0.2);
        // Against the same run done the ordinary way, through `load` with --set.
        let text = scenario::preset("thesis").unwrap().toml;
        let o = [Override::parse("current.north=0.2").unwrap()];
        let direct = scenario::load(text, "x", "thesis", &o).unwrap().scenario;
        let want = run::run_metrics_only(&direct).unwrap();
        let row = sw.run(p).row;
        assert_eq!(row.metrics, summary_columns(&want));
        assert_eq!(row.values, vec![("current.north".into(), Cell::Float(0.2))]);
    }

    #[test]
    fn the_unvaried_point_is_the_thesis_run_bit_for_bit() {
        let sw = thesis(&["current.north=0.0"], 1).unwrap();
        let row = sw.run(&sw.plan.points[0]).row;
        let text = scenario::preset("thesis").unwrap().toml;
        let sc = scenario::load(text, "x", "thesis", &[]).unwrap().scenario;
        let s = run::run_metrics_only(&sc).unwrap();
        assert_eq!(
            metric(&row, "final_states.follower.x_m"),
            Cell::Float(s.final_states[1].state["x_m"])
        );
        assert_eq!(metric(&row, "steps"), Cell::Int(8690));
        assert_eq!(
            metric(&row, "followers.follower.converged"),
            Cell::Bool(true)
        );
    }

    #[test]
    fn bad_values_fail_before_running_naming_the_key() {
        let e = thesis(&["current.nrth=0,1"], 1).unwrap_err();
        assert!(
            matches!(&e, SweepError::Value { key, .. } if key == "current.nrth"),
            "{e:?}"
        );
        let e = thesis(&["simulation.dt_s=0.1,-1"], 1).unwrap_err();
        assert!(
            e.to_string().starts_with("simulation.dt_s (value -1"),
            "{e}"
        );
        let e = thesis(&["simulation.integrator=rk4,rk5"], 1).unwrap_err();
        assert!(e.to_string().contains("rk5"), "{e}");
    }

    /// The library's errors carry the key, the value and the numbers, and
    /// name no command-line flag; the command line words them.
    #[test]
    fn sweep_errors_are_typed_and_name_no_flags() {
        let e = thesis(&["simulation.dt_s=0.1,-0.1"], 1).unwrap_err();
        let SweepError::Value {
            key,
            value,
            problem,
        } = &e
        else {
            panic!("{e:?}")
        };
        assert_eq!((key.as_str(), value.as_str()), ("simulation.dt_s", "-0.1"));
        assert_eq!(problem.source, "preset thesis");
        assert_eq!(problem.key.as_deref(), Some("simulation.dt_s"));
        assert_eq!(problem.message, "must be greater than 0, got -0.1");
        assert_eq!(
            e.to_string(),
            "simulation.dt_s (value -0.1): preset thesis: must be greater than 0, got -0.1"
        );
        let e = thesis(&["a=1", "a=2"], 1).unwrap_err();
        assert_eq!(e, SweepError::Plan(PlanError::Duplicate("a".into())));
        let e = thesis(&["current.north=0:1:1000000"], 1).unwrap_err();
        assert_eq!(
            e,
            SweepError::Plan(PlanError::TooLarge {
                runs: Some(1_000_000),
                limit: MAX_RUNS
            })
        );
        let p = scenario::preset("thesis").unwrap();
        let sets = [Override::parse("current.north=1").unwrap()];
        let v = vec![Vary::parse("current.north=0,1").unwrap()];
        let e = Sweep::new(
            p.toml,
            "preset thesis",
            "thesis",
            &sets,
            v,
            Options::default(),
        )
        .unwrap_err();
        assert_eq!(
            e,
            SweepError::AlsoSet {
                key: "current.north".into()
            }
        );
        for e in [
            thesis(&["current.nrth=0,1"], 1).unwrap_err(),
            thesis(&["simulation.seed=1,2"], 2).unwrap_err(),
            thesis(
                &["current.north=uniform(0,1)*3", "current.east=normal(0,1)*4"],
                1,
            )
            .unwrap_err(),
        ] {
            assert!(!e.to_string().contains("--"), "{e}");
        }
    }

    #[test]
    fn a_diverging_run_is_a_row_with_a_status_not_a_crash() {
        // A positive-feedback yaw-rate gain makes the follower spin up without bound.
        let sw = thesis(&["vehicles.follower.follow.yaw_rate_gain=10.0,-1000.0"], 1).unwrap();
        let rows: Vec<Row> = sw.plan.points.iter().map(|p| sw.run(p).row).collect();
        assert_eq!(rows[0].status, Status::Ok);
        assert_eq!(rows[1].status, Status::Diverged);
        assert!(rows[1].metrics.is_empty());
        assert!(rows[1].error.as_ref().unwrap().contains("diverged"));
        let t = Table::new(&sw.plan.keys, rows);
        assert_eq!(t.len(), 2);
        let steps = t.column("steps").unwrap();
        assert_eq!(steps.cells[1], Cell::Empty, "same schema, empty metrics");
    }

    /// A follower that never converges makes a `not-converged` run, with
    /// `converged` false, instead of an `ok` row whose empty metrics an
    /// average silently drops.
    #[test]
    fn a_follower_that_never_converges_is_marked_not_converged() {
        let sw = thesis(&["metrics.converge_tol_m=0.1,0.0"], 1).unwrap();
        let rows: Vec<Row> = sw.plan.points.iter().map(|p| sw.run(p).row).collect();
        assert_eq!(rows[0].status, Status::Ok);
        assert_eq!(rows[1].status, Status::NotConverged);
        assert_eq!(rows[1].status.as_str(), "not-converged");
        assert_eq!(
            metric(&rows[1], "followers.follower.converged"),
            Cell::Bool(false)
        );
        assert_eq!(metric(&rows[1], "steps"), Cell::Int(8690), "the run ran");
    }

    /// An fls follower's track losses are a count column.
    #[test]
    fn track_losses_are_a_count_in_the_table() {
        let sw = sweep_of(
            "thesis-sonar",
            &[
                "vehicles.follower.sonar.fov_deg=30",
                "simulation.duration_s=200",
            ],
            1,
        )
        .unwrap();
        let row = sw.run(&sw.plan.points[0]).row;
        let count = match metric(&row, "followers.follower.sonar.track_loss_count") {
            Cell::Int(n) => n,
            c => panic!("{c:?}"),
        };
        assert!(count > 0, "a narrow fan loses the leader in the turns");
        let listed = row
            .metrics
            .iter()
            .filter(|(k, _)| {
                k.starts_with("followers.follower.sonar.track_losses.") && k.ends_with(".lost_at_s")
            })
            .count();
        assert_eq!(count as usize, listed);
    }

    /// `formation.*` keys are written into the template before it is
    /// expanded: the followers move with the spacing.
    #[test]
    fn a_formation_key_is_varied_before_the_template_is_expanded() {
        let sw = sweep_of("wedge-5-ideal", &["formation.spacing_m=8,12"], 1).unwrap();
        let start = |i: usize| {
            let sc = sw.scenario(&sw.plan.points[i]).unwrap();
            let v = &sc.vehicles;
            let (a, b) = (&v["leader"].start, &v["f1"].start);
            (a.x_m - b.x_m).hypot(a.y_m - b.y_m)
        };
        assert!((start(0) - 8.0).abs() < 1e-9, "{}", start(0));
        assert!((start(1) - 12.0).abs() < 1e-9, "{}", start(1));
        // The template's own followers can be varied after expansion too.
        let sw = sweep_of("wedge-5-ideal", &["vehicles.f2.follow.range_m=15,20"], 1).unwrap();
        let sc = sw.scenario(&sw.plan.points[1]).unwrap();
        assert_eq!(sc.vehicles["f2"].follow.as_ref().unwrap().range_m, 20.0);
    }

    /// A gate run of a scenario written for the fls leaves out the tables only
    /// an fls uses, and says so.
    #[test]
    fn a_sensor_kind_is_varied_leaving_out_the_tables_of_the_other_kind() {
        let sw = sweep_of(
            "thesis-sonar",
            &["vehicles.follower.sonar.kind=gate,fls"],
            1,
        )
        .unwrap();
        assert_eq!(
            sw.dropped,
            vec![Dropped {
                owner: "vehicles.follower".into(),
                tables: vec!["tracker".into()],
                kind: "gate".into()
            }]
        );
        let gate = sw.scenario(&sw.plan.points[0]).unwrap();
        let fls = sw.scenario(&sw.plan.points[1]).unwrap();
        assert!(gate.vehicles["follower"].tracker.is_none());
        assert!(fls.vehicles["follower"].tracker.is_some());
        // The fls run is the preset's own run.
        let p = scenario::preset("thesis-sonar").unwrap();
        let direct = scenario::load(p.toml, "x", "thesis-sonar", &[])
            .unwrap()
            .scenario;
        assert_eq!(fls, direct);
        // The template's sensor likewise.
        let sw = sweep_of("wedge-5-ideal", &["formation.sonar.kind=fls,gate"], 1).unwrap();
        let gate = sw.scenario(&sw.plan.points[1]).unwrap();
        assert_eq!(gate.vehicles["f1"].sonar.unwrap().kind, SonarKind::Gate);
    }

    /// Seeds change nothing where nothing draws from them.
    #[test]
    fn a_sweep_knows_whether_its_runs_draw_from_the_seed() {
        assert!(!thesis(&[], 3).unwrap().draws_from_seed);
        assert!(sweep_of("thesis-sonar", &[], 3).unwrap().draws_from_seed);
        let kind = |k: &str| {
            let v = format!("vehicles.follower.sonar.kind={k}");
            sweep_of("thesis-sonar", &[v.as_str()], 2).unwrap()
        };
        assert!(kind("gate,fls").draws_from_seed, "some runs have an fls");
        assert!(!kind("gate").draws_from_seed, "every run has the gate");
        let modem = sweep_of("thesis-modem", &[], 2).unwrap();
        assert!(modem.draws_from_seed, "a modem loses packets at random");
        let drift = sweep_of("thesis", &["navigation.speed_scale_sd=0.01"], 2).unwrap();
        assert!(drift.draws_from_seed, "navigation errors are drawn");
        assert_eq!(
            seed_unused("thesis"),
            "nothing in thesis draws from simulation.seed (no vehicle has an fls sonar, a modem or navigation errors, the only random parts of a run)"
        );
    }

    /// The columns a run can have are known before running, for checking
    /// names of columns: those after convergence included.
    #[test]
    fn the_columns_are_known_before_running() {
        let sw = thesis(&["current.north=0,0.1"], 1).unwrap();
        let cols = sw.columns().unwrap();
        assert!(cols.admits("followers.follower.after_convergence.range_rms_error_m"));
        assert!(cols.admits("steps"));
        assert!(!cols.admits("nosuchcolumn"));
        let sw = sweep_of("thesis-sonar", &["current.north=0"], 1).unwrap();
        let cols = sw.columns().unwrap();
        assert!(cols.admits("followers.follower.sonar.track_losses.0.lost_at_s"));
        assert!(cols.admits("followers.follower.sonar.track_loss_count"));
    }
}
