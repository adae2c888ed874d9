//! Statistics computed from a run as it goes (an [`Observer`]), for the summary.
//!
//! Every step is counted, whatever the trace records.

mod depth;
mod effort;
mod modem;
mod separation;

pub use depth::{DepthStats, DepthSummary};
pub use effort::{
    CommandStats, EffortSpec, EffortStats, EffortSummary, JUMP_MPS, REVERSAL_DEG, StraightLegs,
};
pub use modem::{ModemAcc, ModemSummary};
pub use separation::{Encounter, Separation, SeparationSummary, Thresholds};

use effort::{EffortAcc, Legs};

use rayon::prelude::*;
use serde::Serialize;

use crate::angle::rad_to_deg;
use crate::sim::{MeasurementView, Observer, StepView};

pub mod obstacles;
pub mod sonar;

pub use obstacles::{ObstacleAcc, ObstacleSummary};
pub use sonar::{SonarAcc, SonarSummary, TrackLoss};

/// What the metrics need to know about a follower.
#[derive(Debug, Clone)]
pub struct FollowerSpec {
    /// Arena index of the follower.
    pub vehicle: usize,
    /// Its name.
    pub name: String,
    /// Its target's name.
    pub target: String,
    /// Commanded range, m.
    pub range_cmd_m: f64,
    /// Commanded bearing, rad.
    pub bearing_cmd_rad: f64,
    /// For an FLS follower: its target's arena index, ping rate (Hz) and step (s).
    pub fls: Option<(usize, f64, f64)>,
    /// For a modem follower: its channel.
    pub modem: Option<std::sync::Arc<crate::modem::Channel>>,
}

/// Online statistics of one follower's range and bearing.
#[derive(Debug, Clone)]
struct FollowerAcc {
    spec: FollowerSpec,
    initial_range_m: f64,
    initial_bearing_rad: f64,
    converged_at_s: Option<f64>,
    n: u64,
    sum_range: f64,
    sum_range_err2: f64,
    min_range: f64,
    max_range: f64,
    sum_bearing_err: f64,
    sum_bearing_err2: f64,
    max_abs_bearing_err: f64,
    sum_slot_err2: f64,
    max_slot_err: f64,
    n_straight: u64,
    sum_slot_err2_straight: f64,
    steps: u64,
    steps_in_contact: u64,
    sonar: Option<SonarAcc>,
    modem: Option<ModemAcc>,
}

/// Per-follower summary figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FollowerSummary {
    /// Follower name.
    pub name: String,
    /// Target name.
    pub target: String,
    /// Commanded range, m.
    pub range_cmd_m: f64,
    /// Commanded bearing, degrees.
    pub bearing_cmd_deg: f64,
    /// Range at the first step, m.
    pub initial_range_m: f64,
    /// Bearing at the first step, degrees.
    pub initial_bearing_deg: f64,
    /// Tolerance used for convergence, m.
    pub converge_tol_m: f64,
    /// First time the range was within the tolerance of its command, s.
    pub time_to_converge_s: Option<f64>,
    /// Statistics from convergence to the end (None if it never converged).
    pub after_convergence: Option<RangeBearingStats>,
    /// Share of steps in which the follower had its target: seen by a gate or
    /// ideal sensor, or tracked or coasted on by an FLS tracker, 0..1.
    pub contact_fraction: f64,
    /// Sensor and tracker statistics of an FLS follower.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sonar: Option<SonarSummary>,
    /// Channel statistics of a modem follower.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modem: Option<ModemSummary>,
}

/// Range and bearing statistics over a stretch of the run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RangeBearingStats {
    /// Steps counted.
    pub steps: u64,
    /// Mean range, m.
    pub range_mean_m: f64,
    /// RMS of range minus commanded range, m.
    pub range_rms_error_m: f64,
    /// Minimum range, m.
    pub range_min_m: f64,
    /// Maximum range, m.
    pub range_max_m: f64,
    /// Mean bearing error (wrapped), degrees.
    pub bearing_mean_error_deg: f64,
    /// RMS bearing error, degrees.
    pub bearing_rms_error_deg: f64,
    /// Largest absolute bearing error, degrees.
    pub bearing_max_abs_error_deg: f64,
    /// RMS distance from the slot, m.
    pub slot_error_rms_m: f64,
    /// Largest distance from the slot, m.
    pub slot_error_max_m: f64,
    /// RMS distance from the slot on the straight legs (as the effort
    /// statistics tell them), m; absent when none were counted.
    pub slot_error_rms_straight_m: Option<f64>,
}

/// The fleet's formation error and separation at one recorded step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FleetSample {
    /// Time, s.
    pub t_s: f64,
    /// Mean distance of the followers from their slots, m.
    pub slot_error_mean_m: f64,
    /// Largest distance of a follower from its slot, m.
    pub slot_error_max_m: f64,
    /// Smallest distance between two vehicles (within the search radius, else
    /// infinite), m.
    pub min_separation_m: f64,
}

/// Waypoint arrivals of one mission vehicle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WaypointLog {
    /// Vehicle name.
    pub vehicle: String,
    /// Time of the step in which each waypoint was reached (start of that step), s.
    pub reached_s: Vec<f64>,
}

/// The run's statistics, fed by the loop.
#[derive(Debug, Clone)]
pub struct Metrics {
    tol_m: f64,
    followers: Vec<FollowerAcc>,
    /// Each follower's distance from its slot this step.
    slot_err: Vec<f64>,
    /// Arena index -> the follower's accumulator (for its pings).
    follower_slot: Vec<Option<u32>>,
    /// Arena index -> waypoint log slot.
    waypoint_slot: Vec<Option<usize>>,
    waypoints: Vec<WaypointLog>,
    separation: Option<Separation>,
    every: u64,
    fleet_series: bool,
    samples: Vec<FleetSample>,
    /// Each vehicle's control effort (empty unless asked for).
    effort: Vec<EffortAcc>,
    /// The straight legs, for the effort.
    legs: Legs,
    /// The step, s.
    dt_s: f64,
    /// Obstacle statistics (absent with no obstacles).
    obstacles: Option<ObstacleAcc>,
    /// Depth keeping (absent without a vertical plane).
    depth: Option<DepthStats>,
}

/// Fleet samples allocated at the start (more are added as the run goes).
const FIRST_SAMPLES: u64 = 1 << 16;

impl Metrics {
    /// Metrics for these followers and mission vehicles (arena index, name,
    /// waypoint count) of a world of `n_vehicles`; `converge_tol_m` defines
    /// convergence; with `separation` thresholds, separation statistics; with
    /// more than two vehicles, a fleet time series sampled every `sampling.0`
    /// steps (`sampling.1`, the step limit, sizes its first allocation).
    pub fn new(
        n_vehicles: usize,
        followers: Vec<FollowerSpec>,
        missions: Vec<(usize, String, usize)>,
        converge_tol_m: f64,
        separation: Option<Thresholds>,
        sampling: (u64, u64),
    ) -> Metrics {
        let every = sampling.0.max(1);
        let mut waypoint_slot = vec![None; n_vehicles];
        let waypoints = missions
            .into_iter()
            .enumerate()
            .map(|(slot, (i, name, n_wp))| {
                waypoint_slot[i] = Some(slot);
                WaypointLog {
                    vehicle: name,
                    reached_s: Vec::with_capacity(n_wp),
                }
            })
            .collect();
        let mut follower_slot = vec![None; n_vehicles];
        for (k, f) in followers.iter().enumerate() {
            if let Some(slot) = follower_slot.get_mut(f.vehicle) {
                // The first follower spec of a vehicle takes its pings.
                slot.get_or_insert(k as u32);
            }
        }
        Metrics {
            tol_m: converge_tol_m,
            follower_slot,
            slot_err: Vec::with_capacity(followers.len()),
            followers: followers
                .into_iter()
                .map(|spec| FollowerAcc {
                    sonar: spec
                        .fls
                        .map(|(target, rate, dt)| SonarAcc::new(target, rate, dt)),
                    modem: spec.modem.clone().map(ModemAcc::new),
                    spec,
                    initial_range_m: f64::NAN,
                    initial_bearing_rad: f64::NAN,
                    converged_at_s: None,
                    n: 0,
                    sum_range: 0.0,
                    sum_range_err2: 0.0,
                    min_range: f64::INFINITY,
                    max_range: f64::NEG_INFINITY,
                    sum_bearing_err: 0.0,
                    sum_bearing_err2: 0.0,
                    max_abs_bearing_err: 0.0,
                    sum_slot_err2: 0.0,
                    max_slot_err: 0.0,
                    n_straight: 0,
                    sum_slot_err2_straight: 0.0,
                    steps: 0,
                    steps_in_contact: 0,
                })
                .collect(),
            waypoint_slot,
            waypoints,
            separation: separation
                .filter(|_| n_vehicles > 1)
                .map(|th| Separation::new(n_vehicles, th)),
            every,
            // The fleet series is for fleets (it feeds the formation plot); it
            // grows as the run goes, from room for the first hour's samples.
            fleet_series: n_vehicles > 2,
            samples: Vec::with_capacity(if n_vehicles > 2 {
                (sampling.1 / every + 1).min(FIRST_SAMPLES) as usize
            } else {
                0
            }),
            effort: Vec::new(),
            legs: Legs::new(
                StraightLegs {
                    yaw_rate_radps: 0.0,
                    settle_s: 0.0,
                },
                Vec::new(),
            ),
            dt_s: 0.0,
            obstacles: None,
            depth: None,
        }
    }

    /// With control-effort statistics for every vehicle (`vehicles`, in arena
    /// order), stepped every `dt_s`, the straight legs told by `legs` from the
    /// mission vehicles' yaw rates.
    pub fn with_effort(mut self, vehicles: Vec<EffortSpec>, dt_s: f64, legs: StraightLegs) -> Self {
        let missions = self
            .waypoint_slot
            .iter()
            .enumerate()
            .filter_map(|(i, w)| w.map(|_| i))
            .collect();
        self.effort = vehicles.into_iter().map(EffortAcc::new).collect();
        self.legs = Legs::new(legs, missions);
        self.dt_s = dt_s;
        self
    }

    /// Each vehicle's control effort, in arena order (empty unless asked for
    /// with [`Metrics::with_effort`]).
    pub fn effort(&self) -> Vec<EffortSummary> {
        self.effort.iter().map(|e| e.summary(self.dt_s)).collect()
    }

    /// With obstacle statistics.
    pub fn with_obstacles(mut self, acc: ObstacleAcc) -> Metrics {
        self.obstacles = Some(acc);
        self
    }

    /// With depth keeping statistics of every vehicle.
    pub fn with_depth(mut self, stats: DepthStats) -> Metrics {
        self.depth = Some(stats);
        self
    }

    /// The depth keeping of each vehicle (names in arena order), when kept.
    pub fn depth(&self, names: &[String]) -> Option<Vec<DepthSummary>> {
        self.depth.as_ref().map(|d| d.summary(names))
    }

    /// The obstacle statistics, when kept.
    pub fn obstacles(&self) -> Option<ObstacleSummary> {
        self.obstacles.as_ref().map(ObstacleAcc::summary)
    }

    /// Separation statistics, when kept.
    pub fn separation(&self) -> Option<&Separation> {
        self.separation.as_ref()
    }

    /// The fleet time series.
    pub fn samples(&self) -> &[FleetSample] {
        &self.samples
    }

    /// Waypoint logs, one per mission vehicle.
    pub fn waypoints(&self) -> &[WaypointLog] {
        &self.waypoints
    }

    /// The per-follower summaries.
    pub fn followers(&self) -> Vec<FollowerSummary> {
        self.followers
            .iter()
            .map(|f| {
                let after = (f.n > 0).then(|| {
                    let n = f.n as f64;
                    RangeBearingStats {
                        steps: f.n,
                        range_mean_m: f.sum_range / n,
                        range_rms_error_m: (f.sum_range_err2 / n).sqrt(),
                        range_min_m: f.min_range,
                        range_max_m: f.max_range,
                        bearing_mean_error_deg: rad_to_deg(f.sum_bearing_err / n),
                        bearing_rms_error_deg: rad_to_deg((f.sum_bearing_err2 / n).sqrt()),
                        bearing_max_abs_error_deg: rad_to_deg(f.max_abs_bearing_err),
                        slot_error_rms_m: (f.sum_slot_err2 / n).sqrt(),
                        slot_error_max_m: f.max_slot_err,
                        slot_error_rms_straight_m: (f.n_straight > 0)
                            .then(|| (f.sum_slot_err2_straight / f.n_straight as f64).sqrt()),
                    }
                });
                FollowerSummary {
                    name: f.spec.name.clone(),
                    target: f.spec.target.clone(),
                    range_cmd_m: f.spec.range_cmd_m,
                    bearing_cmd_deg: rad_to_deg(f.spec.bearing_cmd_rad),
                    initial_range_m: f.initial_range_m,
                    initial_bearing_deg: rad_to_deg(f.initial_bearing_rad),
                    converge_tol_m: self.tol_m,
                    time_to_converge_s: f.converged_at_s,
                    after_convergence: after,
                    contact_fraction: if f.steps > 0 {
                        f.steps_in_contact as f64 / f.steps as f64
                    } else {
                        0.0
                    },
                    sonar: f.sonar.as_ref().map(SonarAcc::summary),
                    modem: f.modem.as_ref().map(ModemAcc::summary),
                }
            })
            .collect()
    }
}

impl FollowerAcc {
    /// One step of this follower; returns its distance from its slot (NaN for none).
    #[inline(always)]
    fn on_step(&mut self, view: &StepView<'_>, tol_m: f64, straight: bool) -> f64 {
        let f = self;
        let own = &view.poses[f.spec.vehicle];
        let slot_err = view.telemetry[f.spec.vehicle].slot_error_m(own.x_m, own.y_m);
        let tel = &view.telemetry[f.spec.vehicle];
        let range = tel.range_m;
        let b_err = crate::angle::ssa(tel.bearing_rad - f.spec.bearing_cmd_rad);
        if f.steps == 0 {
            f.initial_range_m = range;
            f.initial_bearing_rad = crate::angle::ssa(tel.bearing_rad);
        }
        f.steps += 1;
        f.steps_in_contact += tel.contact.has_target() as u64;
        if let Some(a) = &mut f.sonar {
            a.on_step(view.t_s, tel);
        }
        let err = range - f.spec.range_cmd_m;
        if f.converged_at_s.is_none() && err.abs() <= tol_m {
            f.converged_at_s = Some(view.t_s);
        }
        if f.converged_at_s.is_some() {
            f.n += 1;
            f.sum_range += range;
            f.sum_range_err2 += err * err;
            f.min_range = f.min_range.min(range);
            f.max_range = f.max_range.max(range);
            f.sum_bearing_err += b_err;
            f.sum_bearing_err2 += b_err * b_err;
            f.max_abs_bearing_err = f.max_abs_bearing_err.max(b_err.abs());
            if slot_err.is_finite() {
                f.sum_slot_err2 += slot_err * slot_err;
                f.max_slot_err = f.max_slot_err.max(slot_err);
                if straight {
                    f.n_straight += 1;
                    f.sum_slot_err2_straight += slot_err * slot_err;
                }
            }
        }
        slot_err
    }
}

/// Fleets with at least this many followers update their statistics on all cores.
const PARALLEL_FROM: usize = 256;

impl Metrics {
    /// The effort statistics' step, on a straight leg or not: on all cores
    /// for large fleets.
    fn effort_step(&mut self, view: &StepView<'_>, straight: bool) {
        if self.effort.is_empty() {
            return;
        }
        let dt = self.dt_s;
        let tel = view.telemetry;
        if self.effort.len() >= PARALLEL_FROM {
            let min = (self.effort.len() / (2 * rayon::current_num_threads())).max(64);
            self.effort
                .par_iter_mut()
                .zip(tel.par_iter())
                .with_min_len(min)
                .for_each(|(e, t)| e.on_step(t, straight, dt));
        } else {
            for (e, t) in self.effort.iter_mut().zip(tel) {
                e.on_step(t, straight, dt);
            }
        }
    }
}

impl Observer for Metrics {
    fn on_step(&mut self, view: &StepView<'_>) {
        let straight = self.legs.straight(view.t_s, |i| view.poses[i].r_radps);
        self.effort_step(view, straight);
        // Each follower's accumulator on its own (on all cores for large fleets),
        // then the fleet's sum in follower order, so the bits do not depend on
        // the thread count.
        let tol = self.tol_m;
        let (mut slot_sum, mut slot_max) = (0.0, 0.0f64);
        let mut add = |slot_err: f64| {
            if slot_err.is_finite() {
                slot_sum += slot_err;
                slot_max = slot_max.max(slot_err);
            }
        };
        if self.followers.len() >= PARALLEL_FROM {
            self.slot_err.resize(self.followers.len(), f64::NAN);
            let min = (self.followers.len() / (2 * rayon::current_num_threads())).max(64);
            let (followers, slot_err) = (&mut self.followers, &mut self.slot_err);
            // The separation grid is binned beside the followers' statistics.
            rayon::join(
                || {
                    followers
                        .par_iter_mut()
                        .zip(slot_err.par_iter_mut())
                        .with_min_len(min)
                        .for_each(|(f, e)| *e = f.on_step(view, tol, straight))
                },
                || {
                    if let Some(sep) = &mut self.separation {
                        sep.index(view);
                    }
                },
            );
            self.slot_err.iter().for_each(|&e| add(e));
            if let Some(sep) = &mut self.separation {
                sep.scan(view);
            }
        } else {
            for f in &mut self.followers {
                add(f.on_step(view, tol, straight));
            }
            if let Some(sep) = &mut self.separation {
                sep.on_step(view);
            }
        }
        if let Some(o) = &mut self.obstacles {
            o.on_step(view);
        }
        if let Some(d) = &mut self.depth {
            d.on_step(view);
        }
        if self.fleet_series && view.step.is_multiple_of(self.every) {
            let n = self.followers.len().max(1) as f64;
            self.samples.push(FleetSample {
                t_s: view.t_s,
                slot_error_mean_m: slot_sum / n,
                slot_error_max_m: slot_max,
                min_separation_m: self
                    .separation
                    .as_ref()
                    .map_or(f64::INFINITY, |s| s.step_min_m),
            });
        }
    }

    fn on_measurement(&mut self, m: &MeasurementView<'_>) {
        if let Some(k) = self.follower_slot.get(m.vehicle).copied().flatten() {
            let f = &mut self.followers[k as usize];
            if let Some(a) = &mut f.sonar
                && m.measurements.pinged
            {
                a.on_ping(m);
            }
            if let Some(a) = &mut f.modem {
                a.on_listen(m);
            }
        }
    }

    fn on_waypoint(&mut self, vehicle: usize, _waypoint: usize, t_s: f64) {
        if let Some(slot) = self.waypoint_slot.get(vehicle).copied().flatten() {
            self.waypoints[slot].reached_s.push(t_s);
        }
    }
}
