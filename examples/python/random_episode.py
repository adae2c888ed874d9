"""A random-policy episode of the Gymnasium environment.

    python examples/python/random_episode.py [--seed S]

The agent flies the thesis follower with random speed and rudder commands,
seeing only what its own sonar and estimator give; the episode ends when it
loses the leader for too long, collides, or the leader's mission ends.
"""

from __future__ import annotations

import argparse

import gymnasium as gym

import shoal.envs  # registers shoal/Follow-v0


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args(argv)

    env = gym.make("shoal/Follow-v0")
    obs, info = env.reset(seed=a.seed)
    env.action_space.seed(a.seed)
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        total += float(reward)
        steps += 1
        if terminated or truncated:
            break
    why = "terminated" if terminated else "truncated"
    print(f"{steps} steps ({info['t_s']:.1f} s), return {total:.1f}, {why}; "
          f"last observation: range {obs[0]:.1f} m, contact {obs[4]:.0f}, "
          f"{obs[5]:.1f} s without contact")
    env.close()
    return {"steps": steps, "return": total, "terminated": terminated, "truncated": truncated}


if __name__ == "__main__":
    main()
