"""The thesis run into polars and a matplotlib figure.

    python examples/python/thesis_polars.py [--out DIR]

Runs the thesis preset (as `shoal run thesis`), reads its trace as a polars
DataFrame straight from Arrow memory, prints the follower's range statistics
after convergence, and draws the tracks and the range (the thesis's
Figures 7 and 9) into DIR/thesis.png.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import polars as pl

import shoal


def main(argv=None) -> pl.DataFrame:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out/python-examples"))
    a = ap.parse_args(argv)

    run = shoal.run(shoal.Scenario.preset("thesis"))
    trace = pl.DataFrame(run.trace)  # no copy: Arrow memory handed over
    follower = trace.filter(pl.col("vehicle") == "follower")
    converged_at = run.summary["followers"][0]["time_to_converge_s"]
    after = follower.filter(pl.col("t_s") >= converged_at)
    stats = after.select(
        pl.col("range_m").mean().alias("range_mean_m"),
        ((pl.col("range_m") - 10.0) ** 2).mean().sqrt().alias("range_rms_error_m"),
        pl.col("range_m").min().alias("range_min_m"),
        pl.col("range_m").max().alias("range_max_m"),
    )
    print(f"{run}: converged at t = {converged_at} s")
    print(stats)

    fig, (tracks, rng) = plt.subplots(1, 2, figsize=(11, 4.5))
    for name, style in [("leader", "-"), ("follower", "--")]:
        v = trace.filter(pl.col("vehicle") == name)
        tracks.plot(v["y_m"], v["x_m"], style, label=name)
    tracks.set(xlabel="east (m)", ylabel="north (m)", title="tracks", aspect="equal")
    tracks.legend()
    rng.plot(follower["t_s"], follower["range_m"], label="range")
    rng.axhline(10.0, color="k", lw=0.8, ls=":", label="commanded")
    rng.set(xlabel="time (s)", ylabel="range (m)", title="follower to leader", ylim=(0, 40))
    rng.legend()
    a.out.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(a.out / "thesis.png", dpi=90)
    print(f"wrote {a.out / 'thesis.png'}")
    return stats


if __name__ == "__main__":
    main()
