"""shoal.sweep and Plan: the same table as `shoal sweep`, statistics across
seeds, points run one by one anywhere."""

from __future__ import annotations

import pickle

import pyarrow as pa
import pyarrow.csv as pacsv
import pytest

import shoal
from conftest import cli_error, run_cli

SONAR = ["thesis-sonar", "--set", "simulation.duration_s=60"]


def sonar_scenario() -> shoal.Scenario:
    return shoal.Scenario.preset("thesis-sonar").set("simulation.duration_s", 60)


def same_table(got: pa.Table, csv_path) -> None:
    """The table against a runs.csv, column by column, value by value (floats
    exactly: the CSV prints the shortest form that reads back the same)."""
    want = pacsv.read_csv(csv_path)
    assert got.column_names == want.column_names
    assert got.num_rows == want.num_rows
    for name in got.column_names:
        a, b = got.column(name).to_pylist(), want.column(name).to_pylist()
        if pa.types.is_floating(got.schema.field(name).type):
            b = [None if v is None else float(v) for v in b]
        elif pa.types.is_string(got.schema.field(name).type):
            b = [None if v in (None, "") else str(v) for v in b]
        assert a == b, name


def test_a_sweep_is_the_command_lines_table(cli, tmp_path):
    run_cli(cli, ["sweep", *SONAR, "--out", str(tmp_path / "cli"), "--vary", "current.north=0,0.1",
                  "--seeds", "3", "--jobs", "2", "--no-plots"], tmp_path)
    table = shoal.sweep(sonar_scenario(), vary={"current.north": [0, 0.1]}, seeds=3, jobs=2, progress=False)
    assert len(table) == 6
    same_table(pa.table(table), tmp_path / "cli" / "runs.csv")
    # A spec as --vary writes it gives the same.
    again = shoal.sweep(sonar_scenario(), vary={"current.north": "0,0.1"}, seeds=3, jobs=1, progress=False)
    assert pa.table(again).equals(pa.table(table))


def test_a_grid_with_a_failed_run_is_the_command_lines(cli, tmp_path):
    run_cli(cli, ["sweep", "thesis", "--out", str(tmp_path / "cli"), "--vary",
                  "vehicles.follower.follow.yaw_rate_gain=10.0,-1000.0", "--vary", "current.east=0:0.1:2", "--no-plots"], tmp_path)
    table = shoal.sweep("thesis", vary={"vehicles.follower.follow.yaw_rate_gain": [10.0, -1000.0],
                                        "current.east": "0:0.1:2"}, progress=False)
    same_table(pa.table(table), tmp_path / "cli" / "runs.csv")
    status = table.column("status")
    assert status == ["ok", "ok", "diverged", "diverged"]


def test_seed_stats_give_mean_and_spread_per_point():
    import polars as pl

    table = shoal.sweep(sonar_scenario(), vary={"current.north": [0.0, 0.1]}, seeds=3, progress=False)
    metric = "followers.follower.sonar.range_est_rms_error_m"
    stats = pl.DataFrame(shoal.seed_stats(table, [metric, "steps"]))
    assert stats.columns == ["current.north", "runs", "ok", f"{metric}.mean", f"{metric}.sd", f"{metric}.n",
                             "steps.mean", "steps.sd", "steps.n"]
    assert stats["runs"].to_list() == [3, 3]
    runs = pl.DataFrame(table)
    want = runs.group_by("current.north", maintain_order=True).agg(
        pl.col(metric).mean().alias("mean"), pl.col(metric).std().alias("sd"))
    assert stats[f"{metric}.mean"].to_list() == pytest.approx(want["mean"].to_list(), rel=1e-12)
    assert stats[f"{metric}.sd"].to_list() == pytest.approx(want["sd"].to_list(), rel=1e-12)
    assert stats["steps.sd"].to_list() == [0.0, 0.0]
    # Every numeric metric by default.
    assert len(table.seed_stats().column_names) > 30
    with pytest.raises(KeyError, match="no column 'nosuch'"):
        table.seed_stats(["nosuch"])
    with pytest.raises(TypeError, match="sweep's table"):
        shoal.run("thesis").trace.seed_stats()


def test_points_run_anywhere_give_the_same_table():
    plan = shoal.Plan(sonar_scenario(), {"current.north": [0, 0.1]}, seeds=2)
    assert len(plan) == 4 and plan.keys == ["current.north"]
    rows = []
    for point in reversed(plan.points):
        point = pickle.loads(pickle.dumps(point))  # as a cluster sends it
        assert point.scenario.get("current.north") == point.values["current.north"]
        assert point.scenario.get("simulation.seed") == point.seed
        row = point.row(shoal.run(point.scenario, trace=False))
        rows.append(pickle.loads(pickle.dumps(row)))
    assert pa.table(plan.table(rows)).equals(pa.table(plan.run(progress=False)))


def test_a_failed_point_is_a_row_with_its_status():
    plan = shoal.Plan("thesis", {"vehicles.follower.follow.yaw_rate_gain": [-1000.0]})
    (point,) = plan.points
    with pytest.raises(shoal.Diverged) as e:
        shoal.run(point.scenario, trace=False)
    row = point.row(e.value)
    assert row.status == "diverged" and row.error.startswith("simulation diverged at t =")
    assert pa.table(plan.table([row])).equals(pa.table(plan.run(progress=False)))
    with pytest.raises(TypeError):
        point.row(42)


def test_progress_is_reported_to_a_callable():
    seen = []
    shoal.sweep("thesis", vary={"current.north": "0:0.2:9"}, progress=lambda done, total: seen.append((done, total)))
    assert seen[-1] == (9, 9)


def test_bad_specs_raise_the_command_lines_message(cli, tmp_path):
    cases = [
        ({"current.nrth": [0, 1]}, ["--vary", "current.nrth=0,1"]),
        ({"current.north": "uniform(0,1)"}, ["--vary", "current.north=uniform(0,1)"]),
        ({"simulation.dt_s": [0.1, -1]}, ["--vary", "simulation.dt_s=0.1,-1"]),
        ({"a": "1", "b": "uniform(0,1)*3", "c": "normal(0,1)*4"}, ["--vary", "a=1", "--vary", "b=uniform(0,1)*3", "--vary", "c=normal(0,1)*4"]),
    ]
    for vary, args in cases:
        with pytest.raises(shoal.SweepError) as e:
            shoal.Plan("thesis", vary)
        assert str(e.value) == cli_error(cli, ["sweep", "thesis", "--out", str(tmp_path / "x"), *args], tmp_path)
        assert isinstance(e.value, ValueError)
    with pytest.raises(shoal.SweepError, match="--allow-large"):
        shoal.Plan("thesis", {"current.north": "0:1:1000000"})


def test_seeds_that_change_nothing_are_warned_about():
    # In this function's parameters, not the command line's flags.
    with pytest.warns(UserWarning, match=r"^seeds=2: nothing in thesis draws .* identical runs \(seeds=1 gives the same results\)$"):
        shoal.Plan("thesis", {}, seeds=2)
    with pytest.warns(UserWarning, match=r"^vary=\{'simulation.seed': \.\.\.\}: "):
        shoal.Plan("thesis", {"simulation.seed": [1, 2]})


def test_the_progress_bar_draws_without_tqdm(capsys, monkeypatch):
    import builtins

    from shoal import _progress

    real = builtins.__import__

    def no_tqdm(name, *a, **k):
        if name.startswith("tqdm"):
            raise ImportError(name)
        return real(name, *a, **k)

    monkeypatch.setattr(builtins, "__import__", no_tqdm)
    bar = _progress.Bar(10)
    bar(4, 10)
    bar(10, 10)
    bar.close()
    err = capsys.readouterr().err
    assert "\rsweep [" in err and "10/10 runs" in err and err.endswith("\n")
    shoal.sweep("thesis", vary={"current.north": [0, 0.1]}, progress=True)
    assert "2/2 runs" in capsys.readouterr().err
