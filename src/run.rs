//! Running a scenario: build the world, step it to the end with a trace recorder
//! and the metrics, and gather the summary. No IO, no clock.

use serde::Serialize;

use crate::metrics::{
    DepthStats, EffortSummary, FleetSample, FollowerSummary, Metrics, ObstacleSummary,
    SeparationSummary, WaypointLog,
};
use crate::model::{DepthState, Dynamics, VehicleState};
use crate::scenario::{self, Invalid, Scenario};
use crate::sensor::Detection;
use crate::sim::{
    MeasurementView, Observer, Sensors, SimError, StepView, StopReason, Telemetry, World,
};

/// One recorded row: a vehicle's state at the start of a step and what it computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceRow<S = VehicleState> {
    /// Step number, 0-based.
    pub step: u64,
    /// Time at the start of the step, s.
    pub t_s: f64,
    /// Arena index of the vehicle.
    pub vehicle: u32,
    /// State at the start of the step.
    pub state: S,
    /// What the vehicle computed in the step.
    pub telemetry: Telemetry,
}

/// One detection of one ping (a row of `detections.csv`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectionRow {
    /// Time of the ping, s.
    pub t_s: f64,
    /// Arena index of the observer.
    pub vehicle: u32,
    /// The detection.
    pub detection: Detection,
    /// Whether the tracker used it for its target.
    pub associated: bool,
}

/// Records every Nth step, and every sonar detection, as the run goes.
///
/// Its memory grows with the steps actually recorded (from room for the first
/// [`TraceRecorder::FIRST_ROWS`] rows), not with the time limit.
#[derive(Debug, Clone)]
pub struct TraceRecorder<S = VehicleState> {
    every: u64,
    /// The rows, step-major, arena order within a step.
    pub rows: Vec<TraceRow<S>>,
    /// Every detection of every recorded ping, in time order.
    pub detections: Vec<DetectionRow>,
}

impl<S> TraceRecorder<S> {
    /// Rows allocated at the start, at most.
    pub const FIRST_ROWS: u64 = 1 << 20;

    /// A recorder keeping every `every`-th step (1 = all), with room for
    /// `max_steps` steps of `n_vehicles` vehicles (at most
    /// [`FIRST_ROWS`](Self::FIRST_ROWS) rows) before it grows.
    pub fn new(every: u64, max_steps: u64, n_vehicles: usize) -> Self {
        let every = every.max(1);
        let rows = (max_steps / every + 1).saturating_mul(n_vehicles as u64);
        TraceRecorder {
            every,
            rows: Vec::with_capacity(rows.min(Self::FIRST_ROWS) as usize),
            detections: Vec::new(),
        }
    }

    /// Reserves room for the detections of the world's sonars over the run:
    /// pings times (mean clutter + the other vehicles + 4) each (at most
    /// [`FIRST_ROWS`](Self::FIRST_ROWS) rows before it grows).
    pub fn reserve_detections<D: Dynamics>(&mut self, world: &World<D>) {
        let n = world.vehicles().len();
        let t = world.max_steps() as f64 * world.dt_s();
        let cap: f64 = world
            .vehicles()
            .iter()
            .filter_map(|v| match &v.sensor {
                Some(Sensors::Fls(f)) => {
                    Some((t * f.rate_hz() + 1.0) * (f.clutter_per_ping() + n.min(16) as f64 + 4.0))
                }
                Some(Sensors::Fused(f)) => Some(
                    (t * f.fls.rate_hz() + 1.0)
                        * (f.fls.clutter_per_ping() + n.min(16) as f64 + 4.0),
                ),
                _ => None,
            })
            .sum();
        let cap = (cap / self.every as f64).min(Self::FIRST_ROWS as f64);
        self.detections.reserve(cap as usize);
    }
}

impl<S: Copy> Observer<S> for TraceRecorder<S> {
    fn on_step(&mut self, view: &StepView<'_, S>) {
        if !view.step.is_multiple_of(self.every) {
            return;
        }
        for (i, (s, t)) in view.states.iter().zip(view.telemetry).enumerate() {
            self.rows.push(TraceRow {
                step: view.step,
                t_s: view.t_s,
                vehicle: i as u32,
                state: *s,
                telemetry: *t,
            });
        }
    }

    fn on_measurement(&mut self, m: &MeasurementView<'_>) {
        // Detections are kept at the trace's own sampling: those of recorded steps.
        if !m.step.is_multiple_of(self.every) {
            return;
        }
        for (k, d) in m.measurements.detections.iter().enumerate() {
            self.detections.push(DetectionRow {
                t_s: m.t_s,
                vehicle: m.vehicle as u32,
                detection: *d,
                associated: m.used == Some(k),
            });
        }
    }
}

/// A vehicle's final state, for the summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FinalState {
    /// Vehicle name.
    pub name: String,
    /// State after the last step.
    #[serde(flatten)]
    pub state: VehicleState,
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
    /// The recorded trace.
    pub trace: TraceRecorder,
    /// Formation error and minimum separation at each recorded step.
    pub fleet: Vec<FleetSample>,
    /// Summary figures.
    pub summary: Summary,
    /// The vertical plane of each trace row, aligned with `trace.rows`
    /// (empty without a vertical plane).
    pub vertical: Vec<VerticalRow>,
}

/// A trace row's vertical plane: what a [`DepthState`] has beyond the
/// horizontal [`VehicleState`] (the stern planes and the commanded depth are
/// in the row's telemetry).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct VerticalRow {
    /// Depth, m, positive down.
    pub z_m: f64,
    /// Pitch, rad, positive nose up.
    pub theta_rad: f64,
    /// Heave, m/s.
    pub w_mps: f64,
    /// Pitch rate, rad/s.
    pub q_radps: f64,
    /// Altitude over the seabed, m (NaN without a seabed).
    pub altitude_m: f64,
}

/// The horizontal part of a state in both planes.
fn flat(s: &DepthState) -> VehicleState {
    VehicleState {
        x_m: s.x_m,
        y_m: s.y_m,
        psi_rad: s.psi_rad,
        v_mps: s.v_mps,
        r_radps: s.r_radps,
    }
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
}

/// Builds and runs a validated scenario, recording every `record_every`-th step
/// (the scenario's `output.record_every` unless given).
pub fn run(sc: &Scenario, record_every: Option<u64>) -> Result<RunOutput, RunError> {
    if sc.has_depth() {
        return run_depth(sc, record_every);
    }
    let built = scenario::build(sc).map_err(RunError::Build)?;
    let (mut world, metrics) = (built.world, built.metrics);
    let every = record_every.unwrap_or(sc.output.record_every);
    let mut trace = TraceRecorder::new(every, world.max_steps(), world.vehicles().len());
    trace.reserve_detections(&world);
    let mut obs = (trace, metrics);
    let stop = on_pool(|| world.run(&mut obs))?;
    let (trace, metrics) = obs;
    Ok(RunOutput {
        summary: summarize(sc, &world, stop, &metrics),
        fleet: metrics.samples().to_vec(),
        trace,
        vertical: Vec::new(),
    })
}

/// [`run`] for a scenario with a vertical plane: the world in both planes,
/// its trace split into the horizontal rows and their vertical parts.
fn run_depth(sc: &Scenario, record_every: Option<u64>) -> Result<RunOutput, RunError> {
    let built = scenario::build_depth(sc).map_err(RunError::Build)?;
    let (mut world, metrics) = (built.world, built.metrics);
    let n = world.vehicles().len();
    let every = record_every.unwrap_or(sc.output.record_every);
    let mut trace = TraceRecorder::<DepthState>::new(every, world.max_steps(), n);
    trace.reserve_detections(&world);
    let seabed = sc.seabed();
    let mut obs = (trace, (metrics, DepthStats::new(n, seabed.clone())));
    let stop = on_pool(|| world.run(&mut obs))?;
    let (deep, (metrics, stats)) = obs;
    let mut summary = summarize_any(sc, &world, stop, &metrics, flat);
    summary.depth = Some(stats.summary(&summary.vehicles));
    let vertical = deep
        .rows
        .iter()
        .map(|r| VerticalRow {
            z_m: r.state.z_m,
            theta_rad: r.state.theta_rad,
            w_mps: r.state.w_mps,
            q_radps: r.state.q_radps,
            altitude_m: seabed.as_ref().map_or(f64::NAN, |b| {
                b.altitude_m(r.state.x_m, r.state.y_m, r.state.z_m)
            }),
        })
        .collect();
    let trace = TraceRecorder {
        every: deep.every,
        rows: deep
            .rows
            .iter()
            .map(|r| TraceRow {
                step: r.step,
                t_s: r.t_s,
                vehicle: r.vehicle,
                state: flat(&r.state),
                telemetry: r.telemetry,
            })
            .collect(),
        detections: deep.detections,
    };
    Ok(RunOutput {
        summary,
        fleet: metrics.samples().to_vec(),
        trace,
        vertical,
    })
}

/// Builds and runs a scenario keeping only the statistics (for sweeps and benches).
pub fn run_metrics_only(sc: &Scenario) -> Result<Summary, RunError> {
    if sc.has_depth() {
        return run_depth(sc, Some(u64::MAX)).map(|r| r.summary);
    }
    let built = scenario::build(sc).map_err(RunError::Build)?;
    let (mut world, mut metrics) = (built.world, built.metrics);
    let stop = on_pool(|| world.run(&mut metrics))?;
    Ok(summarize(sc, &world, stop, &metrics))
}

/// Runs `f` on a thread of rayon's pool (inline when already on one), so that
/// a large fleet's parallel loops start from a pool thread: every step's loops
/// then hand work to the other threads without waking the caller's thread in
/// between.
fn on_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    rayon::scope(|_| f())
}

/// The summary of a run of `sc` that `world` has stepped to `stop` with
/// `metrics` watching every step (timing left empty): what [`run`] returns,
/// for a caller that steps the world itself (flying a vehicle from outside,
/// stopping between steps).
pub fn summarize(sc: &Scenario, world: &World, stop: StopReason, metrics: &Metrics) -> Summary {
    summarize_any(sc, world, stop, metrics, |s| *s)
}

/// [`summarize`] for a world of any dynamics, `flat` taking a state to its
/// horizontal part.
fn summarize_any<D: Dynamics>(
    sc: &Scenario,
    world: &World<D>,
    stop: StopReason,
    metrics: &Metrics,
    flat: impl Fn(&D::State) -> VehicleState,
) -> Summary {
    let steps = world.steps();
    let names: Vec<String> = world.vehicles().iter().map(|v| v.name.clone()).collect();
    Summary {
        scenario: sc.name().to_string(),
        steps,
        dt_s: world.dt_s(),
        last_step_start_s: steps.saturating_sub(1) as f64 * world.dt_s(),
        end_time_s: world.time_s(),
        stop_reason: stop,
        vehicles: world.vehicles().iter().map(|v| v.name.clone()).collect(),
        waypoints: metrics.waypoints().to_vec(),
        followers: metrics.followers(),
        effort: metrics.effort(),
        separation: metrics.separation().map(|s| s.summary(&names)),
        obstacles: metrics.obstacles(),
        modem: channel_summary(sc, &names, steps, world.dt_s()),
        final_states: world
            .vehicles()
            .iter()
            .zip(world.states())
            .map(|(v, s)| FinalState {
                name: v.name.clone(),
                state: flat(s),
                u_mps: v.speed_mps(),
            })
            .collect(),
        depth: None,
        timing: None,
    }
}
