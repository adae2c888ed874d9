"""The Gymnasium and PettingZoo environments."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode
from pettingzoo.test import parallel_api_test

import shoal
import shoal.envs
from shoal.envs import OBSERVATION, FleetEnv, FollowEnv, FollowVectorEnv


def test_check_env_passes():
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # not even a warning but the advice below
        warnings.filterwarnings("ignore", message=".*symmetric and normalized space.*")
        warnings.filterwarnings("ignore", message=".*alternative render modes.*")
        check_env(FollowEnv())
    check_env(gym.make("shoal/Follow-v0").unwrapped)


def test_the_observation_is_the_followers_own_not_the_truth():
    env = FollowEnv(start_jitter_m=0, start_jitter_deg=0)
    obs, info = env.reset(seed=0)
    assert OBSERVATION[:2] == ("range_m", "bearing_rad")
    assert obs.dtype == np.float32 and obs.shape == (9,)
    # The thesis start: 35.4 m at -45 degrees, seen by the gate sensor.
    assert obs[0] == pytest.approx(np.hypot(25, 25), rel=1e-6)
    assert obs[1] == pytest.approx(-np.pi / 4, rel=1e-6)
    assert obs[4] == 1.0
    # The gate sensor sees the truth; a real sonar's estimate is not it.
    def errors(env):
        env.reset(seed=0)
        out = []
        for _ in range(400):
            obs, r, term, trunc, info = env.step(np.array([1.5, 0.0], np.float32))
            p = env.poses()
            if obs[4] == 1.0:
                out.append(abs(obs[0] - np.hypot(p[0, 0] - p[1, 0], p[0, 1] - p[1, 1])))
        return np.array(out)
    gate = errors(FollowEnv(start_jitter_m=0, start_jitter_deg=0))
    fls = errors(FollowEnv(sensor="fls", start_jitter_m=0, start_jitter_deg=0))
    assert len(gate) == 400 and gate.max() < 1e-4  # float32 of the true range
    assert len(fls) > 100 and 0.01 < fls.mean() < 2.0


def test_reset_is_deterministic_and_seeds_differ():
    env = FollowEnv(sensor="fls")
    a, _ = env.reset(seed=42)
    roll = [env.step(env.action_space.sample())[0] for _ in range(50)]
    b, _ = env.reset(seed=42)
    env.action_space.seed(0)
    assert np.array_equal(a, b)
    c, _ = env.reset(seed=43)
    assert not np.array_equal(a, c)
    # Same seed, same actions: the same episode.
    def episode(seed):
        env.reset(seed=seed)
        acts = np.random.default_rng(1).uniform(env.action_space.low, env.action_space.high, (100, 2))
        return np.array([env.step(x)[0] for x in acts])
    assert np.array_equal(episode(7), episode(7))
    assert roll


def test_episodes_end_on_lost_contact_collision_and_the_missions_end():
    # Turning hard away from the leader loses it: terminated.
    env = FollowEnv(start_jitter_m=0, start_jitter_deg=0, lost_after_s=5)
    env.reset(seed=0)
    for n in range(2000):
        obs, r, term, trunc, info = env.step(np.array([2.0, 0.35], np.float32))
        if term or trunc:
            break
    assert term and not trunc and obs[4] == 0.0 and r < -50
    # Charging at the leader collides.
    sc = shoal.Scenario.preset("thesis").set("vehicles.follower.start", {"x_m": -3.0, "y_m": 100.0, "heading_deg": 0.0})
    env = FollowEnv(sc, start_jitter_m=0, start_jitter_deg=0)
    env.reset(seed=0)
    for n in range(2000):
        obs, r, term, trunc, info = env.step(np.array([2.0, 0.0], np.float32))
        if term or trunc:
            break
    assert term and info["slot_error_m"] > 5 and r < -100
    # Flown by the thesis law, the follower stays to the mission's end: truncated.
    env = FollowEnv(start_jitter_m=0, start_jitter_deg=0, rudder_limit_rad=10.0)
    obs, _ = env.reset(seed=0)
    last, steps = 1.543, 0
    while True:
        rng, b, contact, r_yaw = obs[0], obs[1], obs[4], obs[6]
        # A proportional stand-in for the thesis law (no leader heading here).
        speed = float(np.clip(1.543 + 0.5 * (rng - 10.0), 1.0, 2.0)) if contact else last
        rudder = -5.0 * b + 10.0 * r_yaw
        last = speed
        obs, r, term, trunc, info = env.step(np.array([speed, rudder], np.float32))
        steps += 1
        if term or trunc:
            break
    assert trunc and not term and steps == 8690 and info["t_s"] == 543.125


def test_the_vector_env_steps_many_worlds_with_autoreset():
    env = FollowVectorEnv(num_envs=32, lost_after_s=2)
    assert env.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    obs, info = env.reset(seed=5)
    assert obs.shape == (32, 9) and obs.dtype == np.float32
    assert env.observation_space.contains(obs)
    ended = np.zeros(32, bool)
    hard = np.tile(np.array([2.0, 0.35], np.float32), (32, 1))
    for _ in range(400):
        prev_end = ended.copy()
        obs, rew, term, trunc, info = env.step(hard)
        assert rew.shape == (32,) and term.dtype == bool and trunc.dtype == bool
        # The step after an end is the reset: reward 0, not ended.
        assert np.all(rew[prev_end] == 0.0) and not np.any(term[prev_end])
        ended = term | trunc
        if ended.any() and prev_end.any():
            break
    assert ended.any() or prev_end.any()
    assert env.observation_space.contains(obs)
    made = gym.make_vec("shoal/Follow-v0", num_envs=4, vectorization_mode="vector_entry_point")
    o, _ = made.reset(seed=0)
    assert o.shape == (4, 9)


def test_the_vector_env_matches_single_envs():
    n = 4
    vec = FollowVectorEnv(num_envs=n, sensor="fls")
    singles = [FollowEnv(sensor="fls") for _ in range(n)]
    seeds = [11, 12, 13, 14]
    vo, _ = vec.reset(seed=seeds)
    rng = np.random.default_rng(0)
    acts = rng.uniform(vec.single_action_space.low, vec.single_action_space.high, (60, n, 2))
    # A single env draws its episode's seed from its np_random: seed it the
    # same way through the core to compare.
    for env, s in zip(singles, seeds):
        env.reset(seed=0)
        env._core.reset([s])
    for t in range(60):
        vo, vr, vt, vtr, _ = vec.step(acts[t])
        for i, env in enumerate(singles):
            o, r, te, tr, _ = env.step(acts[t, i])
            assert np.array_equal(o, vo[i]) and r == vr[i]


def test_the_fleet_env_passes_pettingzoo_parallel_api_test():
    env = FleetEnv()
    assert env.possible_agents == ["f1", "f2", "f3", "f4"]
    parallel_api_test(env, num_cycles=1000)
    obs, infos = env.reset(seed=3)
    assert set(obs) == set(env.possible_agents)
    o, r, te, tr, info = env.step({a: env.action_space(a).sample() for a in env.agents})
    assert set(r) == set(env.possible_agents)
    assert all(np.isfinite(list(r.values())))


def test_the_fleet_ends_together_and_keeps_missing_actions():
    env = FleetEnv(lost_after_s=2)
    env.reset(seed=0)
    for _ in range(2000):
        o, r, te, tr, info = env.step({"f1": np.array([2.0, 0.35], np.float32)})
        if not env.agents:
            break
    assert env.agents == [] and all(te.values())
    with pytest.raises(RuntimeError, match="reset"):
        env.step({})


def test_a_scenario_with_a_vertical_plane_is_flown_in_both_planes():
    # The agent flies rudder and speed; the follower's own depth pilot holds
    # its depth, 2 m above its leader.
    env = FollowEnv("thesis-depth", start_jitter_m=0, start_jitter_deg=0)
    obs, _ = env.reset(seed=0)
    for _ in range(200):
        obs, reward, terminated, truncated, _ = env.step(np.array([1.6, 0.0], np.float32))
        assert np.all(np.isfinite(obs)) and np.isfinite(reward)
        if terminated or truncated:
            break
    fleet = FleetEnv("dive-wedge")
    fleet.reset(seed=0)
    for _ in range(50):
        if not fleet.agents:
            break
        fleet.step({a: np.array([1.5, 0.0], np.float32) for a in fleet.agents})


def test_scenario_sensor_and_settings_are_chosen():
    env = FollowEnv("thesis-current", sensor="ideal", speed_min_mps=0.5, rudder_limit_rad=0.2)
    assert env.scenario.get("vehicles.follower.sonar.kind") == "ideal"
    assert env.scenario.get("current.north") == 0.2
    assert list(env.action_space.low) == [0.5, np.float32(-0.2)]
    env = FollowEnv("thesis-sonar", sensor="gate")
    assert env.scenario.get("vehicles.follower.sonar.kind") == "gate"
    env.reset(seed=0)
    with pytest.raises(TypeError, match="unknown setting"):
        FollowEnv(speed=3)
    with pytest.raises(ValueError, match="flies a mission"):
        FollowEnv(follower="leader")
    with pytest.raises(ValueError, match="sensor is"):
        FollowEnv(sensor="lidar")
