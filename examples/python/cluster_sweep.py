"""A sweep spread over a Dask cluster, one `shoal.run` per task, giving the
table `shoal sweep` gives.

    python examples/python/cluster_sweep.py [--scheduler ADDRESS] [--out FILE]

Without `--scheduler` it starts a local cluster of two worker processes.
`shoal.Plan` makes the sweep's runs (the same ids, values and seeds as
`shoal sweep`); each task runs one point's scenario on a worker and returns
its row; `plan.table(rows)` puts them back in order as `runs.csv`'s table.
On one machine `shoal.sweep` (or `shoal sweep`) is simpler and as fast; a
cluster helps when one machine's cores are not enough.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import shoal


def run_point(point: shoal.Point) -> shoal.Row:
    """One run of the sweep, on a worker: its row of the table."""
    try:
        return point.row(shoal.run(point.scenario, trace=False))
    except (shoal.Diverged, shoal.ScenarioError) as e:
        return point.row(e)  # a failed run is a row with its status


def main(argv=None) -> shoal.Table:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scheduler", help="a running Dask scheduler's address (default: a local cluster)")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--out", type=Path, help="write the table here as CSV")
    a = ap.parse_args(argv)

    from dask.distributed import Client, LocalCluster

    sc = shoal.Scenario.preset("thesis-sonar").set("simulation.duration_s", 120)
    plan = shoal.Plan(sc, {"current.north": "0:0.2:3", "current.east": [-0.1, 0.1]}, seeds=a.seeds)
    if a.scheduler:
        client, cluster = Client(a.scheduler), None
    else:
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    try:
        futures = client.map(run_point, plan.points, pure=False)
        rows = client.gather(futures)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    table = plan.table(rows)
    print(f"{len(rows)} runs on the cluster: {table}")
    if a.out:
        import pyarrow.csv

        pyarrow.csv.write_csv(table.to_pyarrow(), a.out)
        print(f"wrote {a.out}")
    return table


if __name__ == "__main__":
    main()
