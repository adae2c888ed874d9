//! The core of the reinforcement-learning environments (`shoal.envs`): many
//! worlds, each with one or more followers flown by an agent, stepped per
//! call with NumPy arrays in and out and the GIL released.
//!
//! An agent's observation is what its follower's own sensor and estimator
//! give, and its own state: never the truth. Per agent, float32:
//!
//! | index | name | meaning |
//! | --- | --- | --- |
//! | 0 | `range_m` | estimated range to the target, m (0 without contact; at most 1000) |
//! | 1 | `bearing_rad` | estimated bearing, relative to the heading, wrapped to [-pi, pi) (0 without) |
//! | 2 | `range_rate_mps` | change of the estimated range over the last step, m/s (0 unless contact in both; within +-100) |
//! | 3 | `bearing_rate_radps` | change of the estimated bearing, rad/s (likewise, within +-100) |
//! | 4 | `contact` | 1 with an estimate of the target this step, else 0 |
//! | 5 | `time_since_contact_s` | time without one, s (up to `lost_after_s`) |
//! | 6 | `yaw_rate_radps` | the follower's own yaw rate (its gyro; within +-10) |
//! | 7 | `speed_mps` | its speed command now |
//! | 8 | `rudder_rad` | its rudder command now |
//!
//! The reward (per step, per agent) uses the truth, as rewards may:
//! `-(slot_error_m / slot_scale_m) - effort_weight (rudder_rad /
//! rudder_limit_rad)^2`, where the slot error is the distance from the
//! follower to its slot after the step (the library's: `World::slot_error_m`,
//! the slot error of the record and the summary), minus `collision_penalty` on a
//! collision and `lost_penalty` on losing contact for good. An episode
//! terminates on a collision (closer than the scenario's
//! `separation.collision_m` to any vehicle, by `World::nearest_other_m`), on contact lost for longer than
//! `lost_after_s`, or if the simulation diverges; it is truncated at the
//! mission's end, the time limit or `max_episode_steps`.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use shoal::angle::ssa;
use shoal::control::Command;
use shoal::scenario::{self, Scenario};
use shoal::sim::{NoObserver, StopReason, World};
use shoal::spatial::VehicleId;

use crate::errors::guard;
use crate::scenario::PyScenario;

/// Values in an agent's observation.
pub const OBS: usize = 9;
/// The observation's names, in order.
pub const OBS_NAMES: [&str; OBS] = [
    "range_m",
    "bearing_rad",
    "range_rate_mps",
    "bearing_rate_radps",
    "contact",
    "time_since_contact_s",
    "yaw_rate_radps",
    "speed_mps",
    "rudder_rad",
];
/// Worlds stepped on one thread below this many.
const PARALLEL_FROM: usize = 16;

/// The environments' settings (see the module's docs).
#[derive(Debug, Clone, Copy)]
struct Config {
    speed_min_mps: f64,
    speed_max_mps: f64,
    rudder_limit_rad: f64,
    slot_scale_m: f64,
    effort_weight: f64,
    collision_penalty: f64,
    lost_penalty: f64,
    lost_after_s: f64,
    start_jitter_m: f64,
    start_jitter_deg: f64,
    max_episode_steps: Option<u64>,
    /// One agent's end ends the episode for all (a fleet).
    end_together: bool,
    /// Reset an ended world at its next step (gymnasium's next-step autoreset).
    autoreset: bool,
}

/// Largest range observed, m.
const RANGE_MAX_M: f32 = 1000.0;
/// Largest range rate and bearing rate observed (a rate is clipped to it).
const RATE_MAX: f32 = 100.0;
/// Largest yaw rate observed, rad/s.
const YAW_RATE_MAX: f32 = 10.0;

impl Config {
    /// The bounds of an observation (a value beyond is clipped to them).
    fn bounds(&self) -> ([f32; OBS], [f32; OBS]) {
        let pi = std::f64::consts::PI as f32;
        (
            [
                0.0,
                -pi,
                -RATE_MAX,
                -RATE_MAX,
                0.0,
                0.0,
                -YAW_RATE_MAX,
                self.speed_min_mps as f32,
                -self.rudder_limit_rad as f32,
            ],
            [
                RANGE_MAX_M,
                pi,
                RATE_MAX,
                RATE_MAX,
                1.0,
                self.lost_after_s as f32,
                YAW_RATE_MAX,
                self.speed_max_mps as f32,
                self.rudder_limit_rad as f32,
            ],
        )
    }
}

/// One agent's follower in one world.
#[derive(Debug, Clone, Copy)]
struct Agent {
    id: VehicleId,
    command: Command,
    since_contact_s: f64,
    last: Option<(f64, f64)>,
}

/// One world and its episode.
struct Episode {
    world: World,
    agents: Vec<Agent>,
    rng: ChaCha8Rng,
    steps: u64,
    ended: bool,
}

/// The core of the environments: `worlds` copies of a scenario, each with
/// the same followers flown by agents.
#[pyclass(name = "EnvCore", module = "shoal._shoal")]
pub struct PyEnvCore {
    base: Scenario,
    source: PyScenario,
    agent_names: Vec<String>,
    config: Config,
    collision_m: f64,
    episodes: Vec<Episode>,
}

fn get(config: Option<&Bound<'_, PyDict>>, key: &str, default: f64) -> PyResult<f64> {
    match config.map(|c| c.get_item(key)).transpose()?.flatten() {
        Some(v) if !v.is_none() => {
            let x: f64 = v.extract()?;
            if x.is_nan() {
                return Err(PyValueError::new_err(format!(
                    "{key} must be a number, got nan"
                )));
            }
            Ok(x)
        }
        _ => Ok(default),
    }
}

/// The outcome of one world's step, for its agents.
struct Out<'a> {
    obs: &'a mut [f32],
    reward: &'a mut [f64],
    terminated: &'a mut [bool],
    truncated: &'a mut [bool],
    slot_error: &'a mut [f64],
    t_s: &'a mut f64,
}

impl Episode {
    /// A new episode of `base` seeded by `seed`: its start jittered, its
    /// sensor seeded, its agents' pilots taken over.
    fn start(
        base: &Scenario,
        names: &[String],
        config: &Config,
        seed: u64,
    ) -> Result<Episode, scenario::Invalid> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut sc = base.clone();
        sc.simulation.seed = rng.next_u64();
        for name in names {
            let v = sc.vehicles.get_mut(name).expect("checked agents");
            let mut jitter = |half: f64| {
                if half > 0.0 {
                    rng.random_range(-half..half)
                } else {
                    0.0
                }
            };
            v.start.x_m += jitter(config.start_jitter_m);
            v.start.y_m += jitter(config.start_jitter_m);
            v.start.heading_deg += jitter(config.start_jitter_deg);
        }
        let mut world = scenario::build(&sc)?.world;
        let agents = names
            .iter()
            .map(|n| {
                let id = world.id(n).expect("checked agents");
                // The agent starts at its follow law's nominal speed, as the law does.
                let speed = base.vehicles[n]
                    .follow
                    .as_ref()
                    .map_or(1.5, |f| f.nominal_speed_mps)
                    .clamp(config.speed_min_mps, config.speed_max_mps);
                Agent {
                    id,
                    command: Command {
                        rudder_rad: 0.0,
                        speed_mps: speed,
                        stern_rad: 0.0,
                    },
                    since_contact_s: 0.0,
                    last: None,
                }
            })
            .collect::<Vec<_>>();
        for a in &agents {
            world.set_command(a.id, a.command);
        }
        world.sense();
        let mut e = Episode {
            world,
            agents,
            rng,
            steps: 0,
            ended: false,
        };
        e.observe_contacts(0.0);
        Ok(e)
    }

    /// Updates each agent's contact bookkeeping from its estimate, `dt_s`
    /// after the last.
    fn observe_contacts(&mut self, dt_s: f64) {
        for a in &mut self.agents {
            let est = self.world.vehicles()[a.id].estimate();
            match est.relative {
                Some(_) => a.since_contact_s = 0.0,
                None => a.since_contact_s += dt_s,
            }
        }
    }

    /// Writes each agent's observation (`last` updated).
    fn write_obs(&mut self, config: &Config, obs: &mut [f32]) {
        let dt = self.world.dt_s();
        for (a, o) in self.agents.iter_mut().zip(obs.chunks_mut(OBS)) {
            let v = &self.world.vehicles()[a.id];
            let now = v
                .estimate()
                .relative
                .map(|c| (c.range_m, ssa(c.bearing_rad)));
            let (range, bearing, rr, br) = match (now, a.last) {
                (Some((r, b)), Some((r0, b0))) => (r, b, (r - r0) / dt, ssa(b - b0) / dt),
                (Some((r, b)), None) => (r, b, 0.0, 0.0),
                (None, _) => (0.0, 0.0, 0.0, 0.0),
            };
            a.last = now;
            let r_radps = self.world.poses()[a.id].r_radps;
            let values = [
                range,
                bearing,
                rr,
                br,
                if now.is_some() { 1.0 } else { 0.0 },
                a.since_contact_s.min(config.lost_after_s),
                r_radps,
                a.command.speed_mps,
                a.command.rudder_rad,
            ];
            let (low, high) = config.bounds();
            for (((o, v), lo), hi) in o.iter_mut().zip(values).zip(low).zip(high) {
                *o = (v as f32).clamp(lo, hi);
            }
        }
    }

    /// One step of the episode with these actions (speed, rudder per agent).
    fn step(&mut self, config: &Config, collision_m: f64, actions: &[f64], out: Out<'_>) {
        let n = self.agents.len();
        for (a, act) in self.agents.iter_mut().zip(actions.chunks(2)) {
            // A missing (non-finite) part keeps the last command.
            let speed = if act[0].is_finite() {
                act[0]
            } else {
                a.command.speed_mps
            };
            let rudder = if act[1].is_finite() {
                act[1]
            } else {
                a.command.rudder_rad
            };
            a.command = Command {
                speed_mps: speed.clamp(config.speed_min_mps, config.speed_max_mps),
                rudder_rad: rudder.clamp(-config.rudder_limit_rad, config.rudder_limit_rad),
                stern_rad: 0.0,
            };
            self.world.set_command(a.id, a.command);
        }
        let dt = self.world.dt_s();
        let result = self.world.step(&mut NoObserver);
        self.steps += 1;
        let stopped = match result {
            Ok(r) => r,
            Err(_) => {
                // A blown-up state: the episode ends, penalised as a collision.
                out.obs.fill(0.0);
                out.reward.fill(-config.collision_penalty);
                out.slot_error.fill(f64::NAN);
                out.terminated.fill(true);
                out.truncated.fill(false);
                *out.t_s = self.world.time_s();
                self.ended = true;
                return;
            }
        };
        self.world.sense();
        self.observe_contacts(dt);
        self.write_obs(config, out.obs);
        let mut any_end = false;
        for (k, a) in self.agents.iter().enumerate() {
            let slot_error = self.world.slot_error_m(a.id);
            let closest = self.world.nearest_other_m(a.id);
            let collided = closest < collision_m;
            let lost = a.since_contact_s > config.lost_after_s;
            let effort = a.command.rudder_rad / config.rudder_limit_rad;
            let mut reward =
                -slot_error / config.slot_scale_m - config.effort_weight * effort * effort;
            if collided {
                reward -= config.collision_penalty;
            }
            if lost {
                reward -= config.lost_penalty;
            }
            out.reward[k] = reward;
            out.slot_error[k] = slot_error;
            out.terminated[k] = collided || lost;
            any_end |= collided || lost;
        }
        if config.end_together && any_end {
            out.terminated.fill(true);
        }
        let truncated = matches!(
            stopped,
            Some(StopReason::MissionComplete | StopReason::TimeLimit)
        ) || config.max_episode_steps.is_some_and(|m| self.steps >= m);
        for k in 0..n {
            out.truncated[k] = truncated && !out.terminated[k];
        }
        self.ended = truncated || out.terminated.iter().any(|&t| t);
        *out.t_s = self.world.time_s();
    }
}

impl PyEnvCore {
    fn reset_world(&mut self, i: usize, seed: u64) -> PyResult<()> {
        let e = Episode::start(&self.base, &self.agent_names, &self.config, seed)
            .map_err(|inv| self.source.build_error(inv))?;
        self.episodes[i] = e;
        Ok(())
    }
}

#[pymethods]
impl PyEnvCore {
    /// `worlds` copies of `scenario`, each with the followers `agents` flown
    /// by agents; `config` overrides the settings (see `shoal.envs`).
    #[new]
    #[pyo3(signature = (scenario, agents, worlds = 1, config = None))]
    fn new(
        scenario: &Bound<'_, PyAny>,
        agents: Vec<String>,
        worlds: usize,
        config: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyEnvCore> {
        guard(|| {
            let source = PyScenario::resolve(scenario)?;
            let base = source.scenario.clone();
            if agents.is_empty() {
                return Err(PyValueError::new_err(
                    "an environment needs at least one agent",
                ));
            }
            if worlds == 0 {
                return Err(PyValueError::new_err(
                    "an environment needs at least one world",
                ));
            }
            let followers: Vec<&String> = base
                .vehicles
                .iter()
                .filter(|(_, v)| v.follow.is_some())
                .map(|(k, _)| k)
                .collect();
            for a in &agents {
                let Some(v) = base.vehicles.get(a) else {
                    return Err(PyKeyError::new_err(format!(
                        "no vehicle named '{a}' in {} (followers: {})",
                        source.source,
                        followers
                            .iter()
                            .map(|s| s.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )));
                };
                if v.follow.is_none() {
                    return Err(PyValueError::new_err(format!(
                        "'{a}' flies a mission, it does not follow: an agent flies a follower ({})",
                        followers
                            .iter()
                            .map(|s| s.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )));
                }
            }
            let follow = base.vehicles[&agents[0]]
                .follow
                .clone()
                .expect("a follower");
            let c = |k: &str, d: f64| get(config, k, d);
            let steps = match config
                .map(|c| c.get_item("max_episode_steps"))
                .transpose()?
                .flatten()
            {
                Some(v) if !v.is_none() => Some(v.extract::<u64>()?),
                _ => None,
            };
            let flag = |k: &str| -> PyResult<bool> {
                Ok(match config.map(|c| c.get_item(k)).transpose()?.flatten() {
                    Some(v) => v.is_truthy()?,
                    None => false,
                })
            };
            let rudder_default = follow.rudder_limit_deg.map_or(20.0, f64::abs).to_radians();
            let config = Config {
                speed_min_mps: c("speed_min_mps", follow.min_speed_mps)?,
                speed_max_mps: c("speed_max_mps", follow.max_speed_mps)?,
                rudder_limit_rad: c("rudder_limit_rad", rudder_default)?,
                slot_scale_m: c("slot_scale_m", follow.range_m.max(1.0))?,
                effort_weight: c("effort_weight", 0.05)?,
                collision_penalty: c("collision_penalty", 100.0)?,
                lost_penalty: c("lost_penalty", 100.0)?,
                lost_after_s: c("lost_after_s", 20.0)?,
                start_jitter_m: c("start_jitter_m", 5.0)?,
                start_jitter_deg: c("start_jitter_deg", 10.0)?,
                max_episode_steps: steps,
                end_together: flag("end_together")?,
                autoreset: flag("autoreset")?,
            };
            if !(config.speed_min_mps >= 0.0 && config.speed_min_mps < config.speed_max_mps) {
                return Err(PyValueError::new_err(format!(
                    "speed_min_mps must be at least 0 and below speed_max_mps, got {} and {}",
                    config.speed_min_mps, config.speed_max_mps
                )));
            }
            for (k, v) in [
                ("rudder_limit_rad", config.rudder_limit_rad),
                ("slot_scale_m", config.slot_scale_m),
                ("lost_after_s", config.lost_after_s),
            ] {
                if !(v > 0.0 && v.is_finite()) {
                    return Err(PyValueError::new_err(format!(
                        "{k} must be a finite number greater than 0, got {v}"
                    )));
                }
            }
            let collision_m = base.separation.collision_m;
            let mut seeds = ChaCha8Rng::seed_from_u64(base.simulation.seed);
            let episodes = (0..worlds)
                .map(|_| Episode::start(&base, &agents, &config, seeds.next_u64()))
                .collect::<Result<Vec<_>, _>>()
                .map_err(|inv| source.build_error(inv))?;
            Ok(PyEnvCore {
                base,
                source,
                agent_names: agents,
                config,
                collision_m,
                episodes,
            })
        })
    }

    /// Starts a new episode in every world, world `i` seeded by `seeds[i]`;
    /// returns the observations, shape (worlds * agents, 9), float32.
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seeds: Vec<u64>,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        guard(|| {
            if seeds.len() != self.episodes.len() {
                return Err(PyValueError::new_err(format!(
                    "reset takes one seed per world: {} worlds, {} seeds",
                    self.episodes.len(),
                    seeds.len()
                )));
            }
            for (i, s) in seeds.into_iter().enumerate() {
                self.reset_world(i, s)?;
            }
            let k = self.agent_names.len();
            let mut obs = vec![0.0f32; self.episodes.len() * k * OBS];
            let config = self.config;
            for (e, o) in self.episodes.iter_mut().zip(obs.chunks_mut(k * OBS)) {
                e.agents.iter_mut().for_each(|a| a.last = None);
                e.write_obs(&config, o);
            }
            PyArray1::from_vec(py, obs).reshape([self.episodes.len() * k, OBS])
        })
    }

    /// One step of every world. `actions`: (worlds * agents, 2), speed
    /// (m/s) and rudder (rad), clipped to the bounds (a NaN keeps the last
    /// command). Returns `(obs, reward, terminated, truncated, slot_error_m,
    /// t_s)`; with autoreset a world that ended is reset at its next step
    /// (its action ignored, reward 0).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        guard(|| {
            let k = self.agent_names.len();
            let w = self.episodes.len();
            if actions.shape() != [w * k, 2] {
                return Err(PyValueError::new_err(format!(
                    "actions must have shape ({}, 2), got {:?}",
                    w * k,
                    actions.shape()
                )));
            }
            let acts: Vec<f64> = actions.as_array().iter().copied().collect();
            let mut obs = vec![0.0f32; w * k * OBS];
            let mut reward = vec![0.0f64; w * k];
            let mut terminated = vec![false; w * k];
            let mut truncated = vec![false; w * k];
            let mut slot_error = vec![f64::NAN; w * k];
            let mut t_s = vec![0.0f64; w];
            let (config, collision_m) = (self.config, self.collision_m);
            let (base, names) = (&self.base, &self.agent_names);
            let episodes = &mut self.episodes;
            let outs: Vec<Out<'_>> = obs
                .chunks_mut(k * OBS)
                .zip(reward.chunks_mut(k))
                .zip(terminated.chunks_mut(k))
                .zip(truncated.chunks_mut(k))
                .zip(slot_error.chunks_mut(k))
                .zip(t_s.iter_mut())
                .map(
                    |(((((obs, reward), terminated), truncated), slot_error), t_s)| Out {
                        obs,
                        reward,
                        terminated,
                        truncated,
                        slot_error,
                        t_s,
                    },
                )
                .collect();
            let failed: Option<scenario::Invalid> = py.detach(|| {
                let one = |((e, a), out): ((&mut Episode, &[f64]), Out<'_>)| {
                    if e.ended && config.autoreset {
                        let seed = e.rng.next_u64();
                        match Episode::start(base, names, &config, seed) {
                            Ok(new) => *e = new,
                            Err(inv) => return Some(inv),
                        }
                        e.write_obs(&config, out.obs);
                        *out.t_s = e.world.time_s();
                        return None;
                    }
                    e.step(&config, collision_m, a, out);
                    None
                };
                if w >= PARALLEL_FROM {
                    episodes
                        .par_iter_mut()
                        .zip(acts.par_chunks(2 * k))
                        .zip(outs)
                        .with_min_len((w / (4 * rayon::current_num_threads())).max(4))
                        .map(one)
                        .find_any(Option::is_some)
                        .flatten()
                } else {
                    episodes
                        .iter_mut()
                        .zip(acts.chunks(2 * k))
                        .zip(outs)
                        .map(one)
                        .find(Option::is_some)
                        .flatten()
                }
            });
            if let Some(inv) = failed {
                return Err(self.source.build_error(inv));
            }
            let obs = PyArray1::from_vec(py, obs).reshape([w * k, OBS])?;
            (
                obs,
                PyArray1::from_vec(py, reward),
                PyArray1::from_vec(py, terminated),
                PyArray1::from_vec(py, truncated),
                PyArray1::from_vec(py, slot_error),
                PyArray1::from_vec(py, t_s),
            )
                .into_pyobject(py)
        })
    }

    /// The bounds of one agent's observation: `(low, high)`, float32.
    fn observation_bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f32>>, Bound<'py, PyArray1<f32>>) {
        let (low, high) = self.config.bounds();
        (
            PyArray1::from_slice(py, &low),
            PyArray1::from_slice(py, &high),
        )
    }

    /// The bounds of one agent's action: `(low, high)` of (speed_mps,
    /// rudder_rad), float32.
    fn action_bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f32>>, Bound<'py, PyArray1<f32>>) {
        let c = &self.config;
        (
            PyArray1::from_vec(py, vec![c.speed_min_mps as f32, -c.rudder_limit_rad as f32]),
            PyArray1::from_vec(py, vec![c.speed_max_mps as f32, c.rudder_limit_rad as f32]),
        )
    }

    /// The names of an observation's values, in order.
    #[staticmethod]
    fn observation_names() -> Vec<&'static str> {
        OBS_NAMES.to_vec()
    }

    /// The agents' followers, in order.
    #[getter]
    fn agents(&self) -> Vec<String> {
        self.agent_names.clone()
    }

    /// The number of worlds.
    #[getter]
    fn worlds(&self) -> usize {
        self.episodes.len()
    }

    /// The step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.base.simulation.dt_s
    }

    /// The settings in force.
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = &self.config;
        let d = PyDict::new(py);
        d.set_item("speed_min_mps", c.speed_min_mps)?;
        d.set_item("speed_max_mps", c.speed_max_mps)?;
        d.set_item("rudder_limit_rad", c.rudder_limit_rad)?;
        d.set_item("slot_scale_m", c.slot_scale_m)?;
        d.set_item("effort_weight", c.effort_weight)?;
        d.set_item("collision_penalty", c.collision_penalty)?;
        d.set_item("lost_penalty", c.lost_penalty)?;
        d.set_item("lost_after_s", c.lost_after_s)?;
        d.set_item("start_jitter_m", c.start_jitter_m)?;
        d.set_item("start_jitter_deg", c.start_jitter_deg)?;
        d.set_item("max_episode_steps", c.max_episode_steps)?;
        d.set_item("end_together", c.end_together)?;
        d.set_item("autoreset", c.autoreset)?;
        d.set_item("collision_m", self.collision_m)?;
        Ok(d)
    }

    /// The poses of world `i`'s vehicles (north, east, heading) for drawing.
    fn poses<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let e = self
            .episodes
            .get(i)
            .ok_or_else(|| pyo3::exceptions::PyIndexError::new_err(format!("no world {i}")))?;
        let v: Vec<f64> = e
            .world
            .poses()
            .iter()
            .flat_map(|p| [p.x_m, p.y_m, p.psi_rad])
            .collect();
        PyArray1::from_vec(py, v).reshape([e.world.poses().len(), 3])
    }

    /// The vehicles' names in world order.
    #[getter]
    fn vehicles(&self) -> Vec<String> {
        self.base.vehicles.keys().cloned().collect()
    }
}
