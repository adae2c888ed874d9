"""A seeded sweep into a DataFrame, with its mean ± sd table.

    python examples/python/seeded_sweep.py [--seeds N] [--duration S]

The realistic sonar (`thesis-sonar`: noise, clutter, a Kalman tracker) under
three northward currents, each with several seeds of the sonar's noise, run
in Rust threads as `shoal sweep` runs them. The runs table goes into polars;
`shoal.seed_stats` gives the mean and spread across seeds at each current.
"""

from __future__ import annotations

import argparse

import polars as pl

import shoal

METRICS = {
    "followers.follower.after_convergence.range_rms_error_m": "range RMS error (m)",
    "followers.follower.sonar.range_est_rms_error_m": "estimate RMS error (m)",
    "followers.follower.after_convergence.slot_error_rms_m": "slot RMS error (m)",
}


def main(argv=None) -> pl.DataFrame:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--duration", type=float, default=543.125, help="simulated seconds per run")
    a = ap.parse_args(argv)

    sc = shoal.Scenario.preset("thesis-sonar").set("simulation.duration_s", a.duration)
    table = shoal.sweep(sc, vary={"current.north": [0.0, 0.1, 0.2]}, seeds=a.seeds)
    runs = pl.DataFrame(table)
    print(runs.select("run", "current.north", "seed", "status", *METRICS).head(6))

    stats = pl.DataFrame(shoal.seed_stats(table, list(METRICS)))
    shown = stats.select(
        pl.col("current.north").alias("current north (m/s)"),
        pl.col("runs"),
        *[
            pl.format("{} ± {}", pl.col(f"{m}.mean").round(3), pl.col(f"{m}.sd").round(3)).alias(label)
            for m, label in METRICS.items()
        ],
    )
    with pl.Config(tbl_cols=-1, tbl_width_chars=200, fmt_str_lengths=40):
        print(shown)
    return stats


if __name__ == "__main__":
    main()
