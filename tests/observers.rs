//! An observer that does not read the telemetry (`Observer::wants_telemetry`)
//! lets the world skip computing it; the vehicles must move exactly as they do
//! for one that reads it. Each case runs a preset twice, once per kind of
//! observer, and compares every step's states bit for bit. The small worlds
//! step on one core with one loop per integration scheme, so each scheme is run.

mod common;

use shoal::model::VehicleState;
use shoal::sim::{NoObserver, Observer, StepView};

/// Records every step's states, and how much telemetry it was shown.
struct States {
    wants: bool,
    states: Vec<VehicleState>,
    telemetry_rows: Vec<usize>,
}

impl States {
    fn new(wants: bool) -> States {
        States {
            wants,
            states: Vec::new(),
            telemetry_rows: Vec::new(),
        }
    }
}

impl Observer for States {
    fn wants_telemetry(&self) -> bool {
        self.wants
    }
    fn on_step(&mut self, view: &StepView<'_>) {
        self.states.extend_from_slice(view.states);
        self.telemetry_rows.push(view.telemetry.len());
    }
}

fn run(preset: &str, sets: &[&str], wants: bool) -> (States, Vec<VehicleState>, u64) {
    let sc = common::preset(preset, sets);
    let mut world = shoal::scenario::build(&sc).unwrap().world;
    let mut obs = States::new(wants);
    world.run(&mut obs).unwrap();
    (obs, world.states().to_vec(), world.steps())
}

fn bits(states: &[VehicleState]) -> Vec<[u64; 5]> {
    states
        .iter()
        .map(|s| [s.x_m, s.y_m, s.psi_rad, s.v_mps, s.r_radps].map(f64::to_bits))
        .collect()
}

fn same_motion(preset: &str, sets: &[&str]) {
    let (with, end_with, steps_with) = run(preset, sets, true);
    let (without, end_without, steps_without) = run(preset, sets, false);
    assert_eq!(steps_with, steps_without, "{preset} {sets:?}: steps");
    assert!(
        steps_with > 100,
        "{preset} {sets:?}: ran {steps_with} steps"
    );
    assert_eq!(
        bits(&with.states),
        bits(&without.states),
        "{preset} {sets:?}: the states of some step differ"
    );
    assert_eq!(
        bits(&end_with),
        bits(&end_without),
        "{preset} {sets:?}: end states"
    );
    let n = end_with.len();
    assert!(with.telemetry_rows.iter().all(|&r| r == n));
    assert!(without.telemetry_rows.iter().all(|&r| r == 0));
}

#[test]
fn the_thesis_moves_the_same_without_telemetry_in_every_scheme() {
    same_motion("thesis", &[]);
    same_motion("thesis-current", &[]);
    same_motion("thesis", &["simulation.integrator=euler"]);
    same_motion("thesis-corrected", &["simulation.integrator=rk4"]);
}

#[test]
fn fleets_and_sonar_followers_move_the_same_without_telemetry() {
    // wedge-5 on its FLS; chain-10's followers on the geometric gate with the
    // target-frame slot law and its avoidance term; thesis-sonar on its FLS
    // with the thesis's law.
    same_motion("wedge-5", &["simulation.duration_s=60"]);
    same_motion("chain-10", &["simulation.duration_s=60"]);
    same_motion("thesis-sonar", &["simulation.duration_s=200"]);
}

#[test]
fn combined_observers_want_telemetry_if_either_does() {
    assert!(!NoObserver.wants_telemetry());
    assert!(!(NoObserver, NoObserver).wants_telemetry());
    assert!((NoObserver, States::new(true)).wants_telemetry());
    assert!((States::new(true), NoObserver).wants_telemetry());
    // Through the impl for `&mut T`, as `World::run(&mut obs)` sees them.
    fn by_ref<O: Observer>(o: O) -> bool {
        o.wants_telemetry()
    }
    assert!(!by_ref(&mut NoObserver));
    assert!(by_ref(&mut States::new(true)));
}
