"""Speed of the Python binding against its targets.

    python python/bench/bench.py [--quick] [--json FILE]

1. ``shoal.run`` of the thesis against the command line's simulation time
   (the ``wall_time_s`` that ``shoal run thesis`` writes into its
   ``summary.json``: build, run and summary, the same span): target within 10 %.
2. ``Sim.step()``: the time of one call from Python over 100,000 calls, and
   its overhead over the same steps taken inside Rust (``Sim.step(n)``):
   target under 2 microseconds a call.
3. The vectorised environment (``FollowVectorEnv``, the thesis follower,
   random actions): env-steps per second on all cores: target 1 million.

Each figure is the best of several repeats (a machine with other work on it
swings in speed from minute to minute), with the median beside it.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import shoal
from shoal.envs import FollowVectorEnv

ROOT = Path(__file__).resolve().parents[2]


def cli_path() -> Path:
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    exe = target / "release" / "shoal"
    if shutil.which("cargo"):  # brought up to date with the checkout
        subprocess.run(["cargo", "build", "--release", "--locked", "--bin", "shoal"], cwd=ROOT, check=True,
                       capture_output=True)
    if not exe.exists():
        sys.exit(f"the command line is not built ({exe}) and cargo is not there to build it")
    return exe


def bench_run(repeats: int) -> dict:
    exe = cli_path()
    cli = []
    with tempfile.TemporaryDirectory() as d:
        for i in range(repeats):
            out = Path(d) / "thesis"
            subprocess.run([str(exe), "run", "thesis", "--out", str(out), "--no-plots"], check=True,
                           capture_output=True)
            cli.append(json.loads((out / "summary.json").read_text())["timing"]["wall_time_s"])
    # Cold against cold: the first shoal.run in a fresh Python process.
    first = []
    code = (
        "import time, shoal\n"
        "sc = shoal.Scenario.preset('thesis')\n"
        "t = time.perf_counter(); shoal.run(sc); print(time.perf_counter() - t)\n"
    )
    for _ in range(repeats):
        out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
        first.append(float(out.stdout))
    sc = shoal.Scenario.preset("thesis")
    shoal.run(sc)  # warm
    py_call, py_inside = [], []
    for _ in range(repeats * 5):
        t = time.perf_counter()
        r = shoal.run(sc)
        py_call.append(time.perf_counter() - t)
        py_inside.append(r.summary["timing"]["wall_time_s"])
    return {
        "cli_simulated_s": {"best": min(cli), "median": statistics.median(cli)},
        "py_first_call_s": {"best": min(first), "median": statistics.median(first)},
        "py_run_call_s": {"best": min(py_call), "median": statistics.median(py_call)},
        "py_run_inside_s": {"best": min(py_inside), "median": statistics.median(py_inside)},
        "ratio_best": min(py_call) / min(cli),
        "ratio_median": statistics.median(py_call) / statistics.median(cli),
        "ratio_first_best": min(first) / min(cli),
        "ratio_first_median": statistics.median(first) / statistics.median(cli),
    }


def endless_sim() -> shoal.Sim:
    """The thesis pair with the leader flown straight from outside: no
    mission ends the run, so it steps to its time limit (7,000 s, 112,000
    steps)."""
    sc = shoal.Scenario.preset("thesis").set("simulation.duration_s", 7000)
    sim = shoal.Sim(sc)
    sim.set_command("leader", speed_mps=1.543, rudder_rad=0.0)
    return sim


def bench_step(calls: int, repeats: int) -> dict:
    per_call, inside, flown = [], [], []
    for _ in range(repeats):
        sim = endless_sim()
        step = sim.step
        t = time.perf_counter()
        for _ in range(calls):
            step()
        per_call.append((time.perf_counter() - t) / calls)
        sim = endless_sim()
        t = time.perf_counter()
        sim.step(calls)
        inside.append((time.perf_counter() - t) / calls)
        # A whole loop of flying from Python: read, decide, command, step.
        sim = endless_sim()
        n = calls // 10
        t = time.perf_counter()
        for _ in range(n):
            m = sim.measurements("follower")
            s = sim.states()
            sim.set_command("follower", speed_mps=1.5, rudder_rad=0.0 if not m.fixes else -0.1 * m.fixes[0].bearing_rad + s["r_radps"][1])
            sim.step()
        flown.append((time.perf_counter() - t) / n)
    return {
        "calls": calls,
        "step_call_s": {"best": min(per_call), "median": statistics.median(per_call)},
        "step_in_rust_s": {"best": min(inside), "median": statistics.median(inside)},
        # The cost of calling from Python: a call's time less the same step's
        # inside one Rust loop (best against best, median against median).
        "overhead_s": {
            "best": min(per_call) - min(inside),
            "median": statistics.median(per_call) - statistics.median(inside),
        },
        "fly_loop_s": {"best": min(flown), "median": statistics.median(flown)},
    }


def bench_vector(num_envs: int, calls: int, repeats: int) -> dict:
    env = FollowVectorEnv(num_envs=num_envs)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    low, high = env.single_action_space.low, env.single_action_space.high
    pool = rng.uniform(low, high, (16, num_envs, 2)).astype(np.float32)
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        for i in range(calls):
            env.step(pool[i % 16])
        rates.append(num_envs * calls / (time.perf_counter() - t))
    return {
        "num_envs": num_envs,
        "calls": calls,
        "threads": os.cpu_count(),
        "env_steps_per_s": {"best": max(rates), "median": statistics.median(rates)},
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats")
    ap.add_argument("--smoke", action="store_true", help="a few calls of each, to check that it runs (figures meaningless)")
    ap.add_argument("--json", type=Path, help="also write the figures here")
    a = ap.parse_args()
    repeats = 1 if a.smoke else 2 if a.quick else 7
    calls = 2_000 if a.smoke else 20_000 if a.quick else 100_000
    vector_calls = 3 if a.smoke else 50 if a.quick else 400
    res = {
        "machine": {"cpus": os.cpu_count(), "python": sys.version.split()[0], "load_average": os.getloadavg()},
        "run": bench_run(repeats),
        "step": bench_step(calls, repeats),
        "vector": [bench_vector(n, vector_calls, repeats) for n in (256, 1024, 4096)],
    }
    res["machine"]["load_average_end"] = os.getloadavg()
    r, s = res["run"], res["step"]
    print(f"shoal.run(thesis): {r['py_run_call_s']['best'] * 1e3:.2f} ms best, {r['py_run_call_s']['median'] * 1e3:.2f} ms median;"
          f" command line {r['cli_simulated_s']['best'] * 1e3:.2f} ms best, {r['cli_simulated_s']['median'] * 1e3:.2f} ms median;"
          f" ratio {r['ratio_best']:.3f} (best), {r['ratio_median']:.3f} (median);"
          f" first call in a fresh process {r['py_first_call_s']['best'] * 1e3:.2f} ms best,"
          f" {r['py_first_call_s']['median'] * 1e3:.2f} ms median (ratio {r['ratio_first_best']:.3f},"
          f" {r['ratio_first_median']:.3f})")
    print(f"Sim.step(): {s['step_call_s']['best'] * 1e6:.3f} us a call best ({s['step_call_s']['median'] * 1e6:.3f} median) over"
          f" {s['calls']} calls; the same steps in Rust {s['step_in_rust_s']['best'] * 1e6:.3f} us; overhead"
          f" {s['overhead_s']['best'] * 1e6:.3f} us best, {s['overhead_s']['median'] * 1e6:.3f} us median;"
          f" read-decide-command-step loop {s['fly_loop_s']['best'] * 1e6:.2f} us")
    for v in res["vector"]:
        print(f"FollowVectorEnv({v['num_envs']}): {v['env_steps_per_s']['best'] / 1e6:.2f} M env-steps/s best,"
              f" {v['env_steps_per_s']['median'] / 1e6:.2f} M median ({v['threads']} cores)")
    print(f"load average: {res['machine']['load_average'][0]:.2f} at the start, "
          f"{res['machine']['load_average_end'][0]:.2f} at the end, on {os.cpu_count()} cores")
    if a.json:
        a.json.write_text(json.dumps(res, indent=2))


if __name__ == "__main__":
    main()
