"""Reinforcement-learning environments on shoal's worlds.

- ``FollowEnv`` (Gymnasium, registered as ``shoal/Follow-v0``): the agent
  flies one follower behind the thesis leader.
- ``FollowVectorEnv`` (Gymnasium's vector API, ``gymnasium.make_vec(
  "shoal/Follow-v0", num_envs=N, vectorization_mode="vector_entry_point")``):
  N worlds stepped inside Rust per call, NumPy arrays in and out.
- ``FleetEnv`` (PettingZoo ``ParallelEnv``): every follower of a fleet an
  agent (``wedge-5-ideal`` by default).

Importing this module registers the Gymnasium ids; ``gymnasium.make(
"shoal.envs:shoal/Follow-v0")`` imports it first.

**Observation** (float32, per agent): what the follower's own sensor and
estimator give, and its own state; never the truth:

0. ``range_m``: estimated range to the target, m (0 without contact; <= 1000)
1. ``bearing_rad``: estimated bearing off the heading, in [-pi, pi) (0 without)
2. ``range_rate_mps``: its change over the last step, m/s (0 unless contact
   in both steps; within +-100)
3. ``bearing_rate_radps``: likewise for the bearing, rad/s (within +-100)
4. ``contact``: 1 with an estimate of the target this step, else 0
5. ``time_since_contact_s``: time without one, s (up to ``lost_after_s``)
6. ``yaw_rate_radps``: the follower's own yaw rate (its gyro; within +-10)
7. ``speed_mps``: its speed command now
8. ``rudder_rad``: its rudder command now

**Action** (float32, per agent): ``[speed_mps, rudder_rad]``, bounded by
``speed_min_mps``/``speed_max_mps`` (default: the follower's ``follow``
table, 1 to 2 m/s for the thesis) and ``+-rudder_limit_rad`` (default: its
``follow.rudder_limit_deg``, else 20 degrees); positive rudder turns to port.

**Reward** (per step, per agent): ``-(slot_error_m / slot_scale_m) -
effort_weight * (rudder_rad / rudder_limit_rad)**2``, the slot error being
the true distance from the follower to its slot after the step
(``slot_scale_m`` default: the commanded range, 10 m; ``effort_weight``
0.05); minus ``collision_penalty`` (100) on a collision and
``lost_penalty`` (100) on contact lost for good.

**Episode end**: terminated on a collision (closer than the scenario's
``separation.collision_m``, 1 m, to any vehicle), on no contact for longer
than ``lost_after_s`` (20 s), or if the simulation diverges; truncated at the
end of the leader's mission (all waypoints reached), at the scenario's time
limit, or after ``max_episode_steps``.

**Reset**: ``reset(seed=s)`` is deterministic: the seed draws the sensor's
seed and a jitter of each agent's start, uniform within ``start_jitter_m``
(5 m) north and east and ``start_jitter_deg`` (10 degrees) of heading (0
for the scenario's own start).

Any setting above is a keyword argument of the environments.
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from .._shoal import EnvCore, Scenario

__all__ = [
    "FollowEnv",
    "FollowVectorEnv",
    "FleetEnv",
    "OBSERVATION",
    "register_envs",
]

#: The names of an observation's values, in order.
OBSERVATION: Tuple[str, ...] = tuple(EnvCore.observation_names())

_SETTINGS = (
    "speed_min_mps",
    "speed_max_mps",
    "rudder_limit_rad",
    "slot_scale_m",
    "effort_weight",
    "collision_penalty",
    "lost_penalty",
    "lost_after_s",
    "start_jitter_m",
    "start_jitter_deg",
    "max_episode_steps",
)

ScenarioLike = Union[Scenario, str]


def _scenario(scenario: ScenarioLike, agents: Sequence[str], sensor: Optional[str]) -> Scenario:
    """The scenario with the agents' sensor set to ``sensor`` (``gate``,
    ``ideal`` or ``fls``), when given."""
    if isinstance(scenario, Scenario):
        sc = scenario.copy()
    elif scenario in Scenario.presets():
        sc = Scenario.preset(scenario)
    else:
        sc = Scenario.load(scenario)
    if sensor is None:
        return sc
    if sensor not in ("gate", "ideal", "fls"):
        raise ValueError(f"sensor is 'gate', 'ideal' or 'fls', got {sensor!r}")
    for a in agents:
        if a not in sc.vehicles:
            break  # the core names the agent that is not there
        if sensor != "fls":
            for table in ("tracker", "search"):
                try:
                    sc.unset(f"vehicles.{a}.{table}")
                except KeyError:
                    pass
        elif sc.get(f"vehicles.{a}.follow.speed_heading") == "target":
            # An fls cannot measure the leader's true heading.
            sc.set(f"vehicles.{a}.follow.speed_heading", "own")
        sc.set(f"vehicles.{a}.sonar.kind", sensor)
    return sc


def _config(settings: Dict[str, Any], **flags: bool) -> Dict[str, Any]:
    unknown = set(settings) - set(_SETTINGS)
    if unknown:
        raise TypeError(
            f"unknown setting(s) {sorted(unknown)}; the settings are {list(_SETTINGS)}"
        )
    return dict(settings, **flags)


def _first_follower(sc: Scenario) -> str:
    followers = sc.followers
    if not followers:
        raise ValueError(f"{sc.source} has no follower for an agent to fly")
    return followers[0]


def _seed(rng: np.random.Generator) -> int:
    return int(rng.integers(0, 2**63 - 1))


try:
    import gymnasium as gym
    from gymnasium import spaces
    from gymnasium.vector import AutoresetMode, VectorEnv
    from gymnasium.vector.utils import batch_space
except ImportError:  # pragma: no cover - gymnasium is optional
    gym = None  # type: ignore[assignment]


if gym is not None:

    class FollowEnv(gym.Env):
        """One follower flown by the agent behind the scenario's leader (the
        thesis by default), seen through its own sensor and estimator.

        ``scenario``: a ``Scenario``, preset name or file; ``follower``: the
        vehicle flown (default: the first follower); ``sensor``: ``"gate"``
        (the thesis's), ``"ideal"`` or ``"fls"`` (a real sonar and tracker),
        default the scenario's. Settings (see ``shoal.envs``) as keywords.
        """

        metadata = {"render_modes": [], "render_fps": 16}

        def __init__(
            self,
            scenario: ScenarioLike = "thesis",
            follower: Optional[str] = None,
            sensor: Optional[str] = None,
            render_mode: Optional[str] = None,
            **settings: Any,
        ) -> None:
            if render_mode is not None:
                raise ValueError("FollowEnv draws nothing: render_mode must be None")
            base = _scenario(scenario, [], None)
            follower = follower or _first_follower(base)
            self.scenario = _scenario(base, [follower], sensor)
            self.follower = follower
            self._core = EnvCore(self.scenario, [follower], 1, _config(settings))
            low, high = self._core.observation_bounds()
            self.observation_space = spaces.Box(low, high, dtype=np.float32)
            alow, ahigh = self._core.action_bounds()
            self.action_space = spaces.Box(alow, ahigh, dtype=np.float32)
            self.render_mode = None
            self._t = 0.0

        @property
        def settings(self) -> Dict[str, Any]:
            """The settings in force."""
            return self._core.config

        def reset(
            self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
        ) -> Tuple[np.ndarray, Dict[str, Any]]:
            super().reset(seed=seed)
            obs = self._core.reset([_seed(self.np_random)])
            self._t = 0.0
            return obs[0], {"t_s": 0.0}

        def step(
            self, action: Any
        ) -> Tuple[np.ndarray, float, bool, bool, Dict[str, Any]]:
            a = np.asarray(action, dtype=np.float64).reshape(1, 2)
            obs, reward, terminated, truncated, slot, t = self._core.step(a)
            self._t = float(t[0])
            info = {"t_s": self._t, "slot_error_m": float(slot[0])}
            return obs[0], float(reward[0]), bool(terminated[0]), bool(truncated[0]), info

        def poses(self) -> np.ndarray:
            """Every vehicle's (north, east, heading) now, for drawing."""
            return self._core.poses(0)

    class FollowVectorEnv(VectorEnv):
        """``num_envs`` worlds of ``FollowEnv``, stepped inside Rust per call
        (on all cores, the GIL released), with Gymnasium's next-step
        autoreset: the step after one that ended resets that world (its
        action ignored, reward 0). Observations (num_envs, 9) float32,
        actions (num_envs, 2)."""

        metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

        def __init__(
            self,
            num_envs: int = 1,
            scenario: ScenarioLike = "thesis",
            follower: Optional[str] = None,
            sensor: Optional[str] = None,
            render_mode: Optional[str] = None,
            **settings: Any,
        ) -> None:
            if render_mode is not None:
                raise ValueError("FollowVectorEnv draws nothing: render_mode must be None")
            base = _scenario(scenario, [], None)
            follower = follower or _first_follower(base)
            self.scenario = _scenario(base, [follower], sensor)
            self.follower = follower
            self.num_envs = num_envs
            self._core = EnvCore(
                self.scenario, [follower], num_envs, _config(settings, autoreset=True)
            )
            low, high = self._core.observation_bounds()
            self.single_observation_space = spaces.Box(low, high, dtype=np.float32)
            alow, ahigh = self._core.action_bounds()
            self.single_action_space = spaces.Box(alow, ahigh, dtype=np.float32)
            self.observation_space = batch_space(self.single_observation_space, num_envs)
            self.action_space = batch_space(self.single_action_space, num_envs)
            self.render_mode = None

        def reset(
            self,
            *,
            seed: Union[int, Sequence[int], None] = None,
            options: Optional[Dict[str, Any]] = None,
        ) -> Tuple[np.ndarray, Dict[str, Any]]:
            if seed is None or isinstance(seed, (int, np.integer)):
                super().reset(seed=None if seed is None else int(seed))
                if seed is None:
                    seeds = [_seed(self.np_random) for _ in range(self.num_envs)]
                else:
                    seeds = [int(seed) + i for i in range(self.num_envs)]
            else:
                seeds = [int(s) for s in seed]
                super().reset(seed=seeds[0] if seeds else None)
            obs = self._core.reset(seeds)
            return obs, {}

        def step(
            self, actions: Any
        ) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Dict[str, Any]]:
            a = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, 2)
            obs, reward, terminated, truncated, _slot, _t = self._core.step(a)
            return obs, reward, terminated, truncated, {}

        def step_info(
            self, actions: Any
        ) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Dict[str, Any]]:
            """``step`` with ``info`` holding ``slot_error_m`` and ``t_s`` per world."""
            a = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, 2)
            obs, reward, terminated, truncated, slot, t = self._core.step(a)
            return obs, reward, terminated, truncated, {"slot_error_m": slot, "t_s": t}

else:  # pragma: no cover

    class FollowEnv:  # type: ignore[no-redef]
        def __init__(self, *args: Any, **kwargs: Any) -> None:
            raise ImportError("FollowEnv needs gymnasium: pip install gymnasium")

    class FollowVectorEnv(FollowEnv):  # type: ignore[no-redef]
        pass


try:
    from pettingzoo import ParallelEnv
except ImportError:  # pragma: no cover - pettingzoo is optional
    ParallelEnv = None  # type: ignore[assignment,misc]


if ParallelEnv is not None and gym is not None:

    class FleetEnv(ParallelEnv):
        """A fleet in which every follower is an agent (``wedge-5-ideal`` by
        default: a leader and four followers in a wedge, each holding a
        slot), flown in parallel. Each agent observes and acts as in
        ``FollowEnv``, and is rewarded for its own slot; a collision or a
        lost contact of any agent ends the episode for all (the formation is
        broken), and all are truncated together at the mission's end."""

        metadata = {"name": "shoal_fleet_v0", "render_modes": []}

        def __init__(
            self,
            scenario: ScenarioLike = "wedge-5-ideal",
            agents: Optional[Sequence[str]] = None,
            sensor: Optional[str] = None,
            render_mode: Optional[str] = None,
            **settings: Any,
        ) -> None:
            if render_mode is not None:
                raise ValueError("FleetEnv draws nothing: render_mode must be None")
            base = _scenario(scenario, [], None)
            names = list(agents) if agents is not None else base.followers
            self.scenario = _scenario(base, names, sensor)
            self.possible_agents: List[str] = names
            self.agents: List[str] = []
            self._core = EnvCore(self.scenario, names, 1, _config(settings, end_together=True))
            low, high = self._core.observation_bounds()
            alow, ahigh = self._core.action_bounds()
            self._obs_spaces = {
                a: spaces.Box(low, high, dtype=np.float32) for a in names
            }
            self._act_spaces = {
                a: spaces.Box(alow, ahigh, dtype=np.float32) for a in names
            }
            self._rng = np.random.default_rng()
            self.render_mode = None
            self._nan = np.full(2, np.nan)

        def observation_space(self, agent: str) -> "spaces.Box":
            return self._obs_spaces[agent]

        def action_space(self, agent: str) -> "spaces.Box":
            return self._act_spaces[agent]

        def reset(
            self, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
        ) -> Tuple[Dict[str, np.ndarray], Dict[str, Dict[str, Any]]]:
            if seed is not None:
                self._rng = np.random.default_rng(seed)
            obs = self._core.reset([_seed(self._rng)])
            self.agents = list(self.possible_agents)
            return (
                {a: obs[i] for i, a in enumerate(self.possible_agents)},
                {a: {} for a in self.possible_agents},
            )

        def step(self, actions: Dict[str, Any]) -> Tuple[
            Dict[str, np.ndarray],
            Dict[str, float],
            Dict[str, bool],
            Dict[str, bool],
            Dict[str, Dict[str, Any]],
        ]:
            if not self.agents:
                raise RuntimeError("the episode has ended: reset() first")
            # An agent that gives no action keeps its last command.
            a = np.stack(
                [
                    np.asarray(actions.get(n, self._nan), dtype=np.float64).reshape(2)
                    for n in self.possible_agents
                ]
            )
            obs, reward, terminated, truncated, slot, t = self._core.step(a)
            live = self.agents
            out = (
                {n: obs[i] for i, n in enumerate(self.possible_agents) if n in live},
                {n: float(reward[i]) for i, n in enumerate(self.possible_agents) if n in live},
                {n: bool(terminated[i]) for i, n in enumerate(self.possible_agents) if n in live},
                {n: bool(truncated[i]) for i, n in enumerate(self.possible_agents) if n in live},
                {
                    n: {"t_s": float(t[0]), "slot_error_m": float(slot[i])}
                    for i, n in enumerate(self.possible_agents)
                    if n in live
                },
            )
            self.agents = [n for n in live if not (out[2][n] or out[3][n])]
            return out

        def poses(self) -> np.ndarray:
            """Every vehicle's (north, east, heading) now, for drawing."""
            return self._core.poses(0)

else:  # pragma: no cover

    class FleetEnv:  # type: ignore[no-redef]
        def __init__(self, *args: Any, **kwargs: Any) -> None:
            raise ImportError("FleetEnv needs pettingzoo and gymnasium: pip install pettingzoo")


def register_envs() -> None:
    """Registers ``shoal/Follow-v0`` with Gymnasium (done on import)."""
    if gym is None:
        return
    if "shoal/Follow-v0" not in gym.registry:
        gym.register(
            id="shoal/Follow-v0",
            entry_point="shoal.envs:FollowEnv",
            vector_entry_point="shoal.envs:FollowVectorEnv",
        )


register_envs()
