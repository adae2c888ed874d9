//! Running a scenario: build the world, step it to the end with its
//! statistics and, when asked, its record ([`Recorder`] into a [`Sink`]), and
//! gather the summary. One path for every model. No IO, no clock.

use indexmap::IndexMap;
use serde::Serialize;

use crate::metrics::{
    EffortSummary, FleetSample, FollowerSummary, Metrics, ObstacleSummary, SeparationSummary,
    WaypointLog,
};
use crate::record::{Recorder, Schema, Sink, SinkError, Table};
use crate::scenario::{self, Built, Invalid, Scenario};
use crate::sim::{SimError, StopReason, World};

/// A vehicle's final state, for the summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FinalState {
    /// Vehicle name.
    pub name: String,
    /// State after the last step: its model's recorded components.
    #[serde(flatten)]
    pub state: IndexMap<&'static str, f64>,
    /// Forward speed through the water after the last step, for a vehicle
    /// with propulsion (its speed is a state), m/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub u_mps: Option<f64>,
}

/// Wall-clock figures, filled in by the caller that owns a clock.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Timing {
    /// Wall time of the simulation loop, s.
    pub wall_time_s: f64,
    /// Simulated time over wall time.
    pub real_time_factor: f64,
    /// Vehicle-steps per wall second.
    pub vehicle_steps_per_s: f64,
}

/// What `summary.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Steps taken.
    pub steps: u64,
    /// Step, s.
    pub dt_s: f64,
    /// Start time of the last step, s.
    pub last_step_start_s: f64,
    /// Simulated time at the end (after the last step), s.
    pub end_time_s: f64,
    /// Why the run stopped.
    pub stop_reason: StopReason,
    /// Vehicle names, in arena order.
    pub vehicles: Vec<String>,
    /// Waypoint arrivals per mission vehicle.
    pub waypoints: Vec<WaypointLog>,
    /// Follower statistics.
    pub followers: Vec<FollowerSummary>,
    /// Every vehicle's control effort, in arena order.
    pub effort: Vec<EffortSummary>,
    /// Separation safety over the whole fleet (absent with one vehicle).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub separation: Option<SeparationSummary>,
    /// Obstacle clearances, collisions and steering effort (absent with no
    /// obstacles).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub obstacles: Option<ObstacleSummary>,
    /// The modem channel: its use and each broadcaster's traffic (absent
    /// without a `[modem]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modem: Option<ChannelSummary>,
    /// Final states.
    pub final_states: Vec<FinalState>,
    /// Depth keeping per vehicle (absent without a vertical plane).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub depth: Option<Vec<crate::metrics::DepthSummary>>,
    /// Wall-clock figures (absent when the caller had no clock).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub timing: Option<Timing>,
}

/// The modem channel over a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChannelSummary {
    /// Slot length, s.
    pub slot_s: f64,
    /// Time between one broadcaster's slots, s.
    pub cycle_s: f64,
    /// A report's time on the air, s.
    pub airtime_s: f64,
    /// Share of the time the channel carries a packet.
    pub utilisation: f64,
    /// Bytes of one report.
    pub message_bytes: u32,
    /// What each broadcaster sent, in slot order.
    pub broadcasters: Vec<Broadcast>,
}

/// One broadcaster's traffic.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Broadcast {
    /// The vehicle.
    pub name: String,
    /// Packets sent.
    pub packets_sent: u64,
    /// Bytes sent.
    pub bytes_sent: u64,
}

/// The channel's figures over `steps` steps of `dt_s`.
fn channel_summary(
    sc: &Scenario,
    names: &[String],
    steps: u64,
    dt_s: f64,
) -> Option<ChannelSummary> {
    let c = scenario::modem_channel(sc)?;
    Some(ChannelSummary {
        slot_s: c.slot_s,
        cycle_s: c.slot_s * c.broadcasters.len() as f64,
        airtime_s: c.airtime_s,
        utilisation: c.utilisation(),
        message_bytes: c.message_bytes,
        broadcasters: c
            .broadcasters
            .iter()
            .enumerate()
            .map(|(i, &v)| {
                let packets = c.packets_sent(i, steps, dt_s);
                Broadcast {
                    name: names[v].clone(),
                    packets_sent: packets,
                    bytes_sent: packets * u64::from(c.message_bytes),
                }
            })
            .collect(),
    })
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The recorded trace (empty when none was recorded).
    pub trace: Table,
    /// Formation error and minimum separation at each recorded step.
    pub fleet: Vec<FleetSample>,
    /// Summary figures.
    pub summary: Summary,
}

/// Why a run failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    /// The scenario could not be built.
    #[error("{0}")]
    Build(Invalid),
    /// The simulation diverged.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The record could not be written.
    #[error("the trace could not be written: {0}")]
    Record(SinkError),
    /// The caller asked the run to stop.
    #[error("interrupted")]
    Interrupted,
}

/// How a run records its trace: every `every`-th step into `sink`.
pub struct Recording<'a> {
    /// Every how many steps.
    pub every: u64,
    /// Where the rows go.
    pub sink: &'a mut dyn Sink,
}

/// Steps at which a run asks whether to stop ([`execute`]).
pub const POLL_STEPS: u64 = 64;

/// What a run did: why it stopped, its statistics and its world at the end.
#[derive(Debug)]
pub struct Finished {
    /// Why it stopped.
    pub stop: StopReason,
    /// Its summary.
    pub summary: Summary,
    /// Formation error and minimum separation at each recorded step.
    pub fleet: Vec<FleetSample>,
}

/// Steps a built scenario to its end: its statistics every step and, with
/// `recording`, its record; `stop`, when given, is asked every
/// [`POLL_STEPS`] steps whether to stop. The one run path: `shoal run`,
/// sweeps and the Python binding run through it. Without `stop`, a large
/// fleet's run starts on rayon's pool (with one, the caller chooses the
/// thread).
pub fn execute(
    sc: &Scenario,
    built: Built,
    recording: Option<Recording<'_>>,
    stop: Option<&dyn Fn() -> bool>,
) -> Result<Finished, RunError> {
    let Built {
        mut world,
        mut metrics,
    } = built;
    let n = world.vehicles().len();
    let dim = world.states().recorded();
    let mut recorder = recording.map(|r| Recorder::new(r.every, dim, r.sink));
    let stopped = match stop {
        None => on_pool(n, || {
            steps(&mut world, &mut metrics, recorder.as_mut(), None)
        }),
        Some(stop) => steps(&mut world, &mut metrics, recorder.as_mut(), Some(stop)),
    }?;
    if let Some(r) = recorder {
        r.finish().map_err(RunError::Record)?;
    }
    Ok(Finished {
        stop: stopped,
        summary: summarize(sc, &world, stopped, &metrics),
        fleet: metrics.samples().to_vec(),
    })
}

/// Steps `world` to its end with `metrics` and `recorder` watching.
fn steps(
    world: &mut World,
    metrics: &mut Metrics,
    recorder: Option<&mut Recorder<&mut dyn Sink>>,
    stop: Option<&dyn Fn() -> bool>,
) -> Result<StopReason, RunError> {
    match (recorder, stop) {
        // The plain loop: statistics only, nothing checked between steps.
        (None, None) => Ok(world.run(metrics)?),
        (mut rec, stop) => loop {
            let step = match &mut rec {
                Some(r) => world.step(&mut (&mut *metrics, &mut **r))?,
                None => world.step(metrics)?,
            };
            if let Some(reason) = step {
                return Ok(reason);
            }
            if rec.as_ref().is_some_and(|r| r.failed()) {
                // The recorder holds the error; its finish reports it.
                return Ok(StopReason::TimeLimit);
            }
            if let Some(stop) = stop
                && world.steps().is_multiple_of(POLL_STEPS)
                && stop()
            {
                return Err(RunError::Interrupted);
            }
        },
    }
}

/// Builds and runs a validated scenario, recording every `record_every`-th step
/// (the scenario's `output.record_every` unless given) into a table in memory.
pub fn run(sc: &Scenario, record_every: Option<u64>) -> Result<RunOutput, RunError> {
    let built = scenario::build(sc).map_err(RunError::Build)?;
    run_built(
        sc,
        built,
        Some(record_every.unwrap_or(sc.output.record_every)),
    )
}

/// Runs a built scenario (whose world a caller may have changed: some of
/// its vehicles flown by controllers of its own), recording every
/// `record_every`-th step into a table in memory (None: no trace, the table
/// empty).
pub fn run_built(
    sc: &Scenario,
    built: Built,
    record_every: Option<u64>,
) -> Result<RunOutput, RunError> {
    let every = record_every.unwrap_or(1);
    let mut table = Table::new(
        Schema::of(&built.world),
        names(&built.world),
        every,
        usize::MAX,
    );
    let recording = record_every.map(|every| Recording {
        every,
        sink: &mut table,
    });
    let done = execute(sc, built, recording, None)?;
    Ok(RunOutput {
        trace: table,
        fleet: done.fleet,
        summary: done.summary,
    })
}

/// Builds and runs a scenario keeping only the statistics (for sweeps and benches).
pub fn run_metrics_only(sc: &Scenario) -> Result<Summary, RunError> {
    let built = scenario::build(sc).map_err(RunError::Build)?;
    Ok(execute(sc, built, None, None)?.summary)
}

/// The vehicles' names, in arena order.
pub fn names(world: &World) -> Vec<String> {
    world.vehicles().iter().map(|v| v.name.clone()).collect()
}

/// Runs `f` on a thread of rayon's pool for a fleet large enough to step
/// on all cores (inline when already on one), so that every step's loops
/// then hand work to the other threads without waking the caller's thread in
/// between.
fn on_pool<R: Send>(n: usize, f: impl FnOnce() -> R + Send) -> R {
    if n >= 128 { rayon::scope(|_| f()) } else { f() }
}

/// The summary of a run of `sc` that `world` has stepped to `stop` with
/// `metrics` watching every step (timing left empty): what [`run`] returns,
/// for a caller that steps the world itself (flying a vehicle from outside,
/// stopping between steps).
pub fn summarize(sc: &Scenario, world: &World, stop: StopReason, metrics: &Metrics) -> Summary {
    let steps = world.steps();
    let names = names(world);
    let states = world.states();
    let components = states.components();
    let recorded = states.recorded();
    let mut values = vec![0.0; recorded];
    Summary {
        scenario: sc.name().to_string(),
        steps,
        dt_s: world.dt_s(),
        last_step_start_s: steps.saturating_sub(1) as f64 * world.dt_s(),
        end_time_s: world.time_s(),
        stop_reason: stop,
        vehicles: names.clone(),
        waypoints: metrics.waypoints().to_vec(),
        followers: metrics.followers(),
        effort: metrics.effort(),
        separation: metrics.separation().map(|s| s.summary(&names)),
        obstacles: metrics.obstacles(),
        modem: channel_summary(sc, &names, steps, world.dt_s()),
        final_states: names
            .iter()
            .enumerate()
            .map(|(i, name)| {
                states.write(i, &mut values);
                FinalState {
                    name: name.clone(),
                    state: components
                        .iter()
                        .map(|c| c.name)
                        .zip(values.iter().copied())
                        .collect(),
                    u_mps: world.speed_state_mps(i),
                }
            })
            .collect(),
        depth: metrics.depth(&names),
        timing: None,
    }
}
