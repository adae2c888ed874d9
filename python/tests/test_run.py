"""shoal.run: the same run as `shoal run`, its data as Arrow tables, its run
directory, its failures as exceptions."""

from __future__ import annotations

import json
import math
import struct

import numpy as np
import pyarrow as pa
import pyarrow.csv as pacsv
import pytest

import shoal
from conftest import cli_error, run_cli


def bits(x: float) -> int:
    return struct.unpack("<q", struct.pack("<d", x))[0]


def columns_equal_bitwise(got: pa.Table, want: pa.Table) -> None:
    """Every column, floats compared bit for bit (nulls in the same places)."""
    assert got.column_names == want.column_names
    assert got.num_rows == want.num_rows
    for name in got.column_names:
        a, b = got.column(name).to_pylist(), want.column(name).to_pylist()
        if pa.types.is_floating(got.schema.field(name).type):
            for x, y in zip(a, b):
                assert (x is None) == (y is None), name
                if x is not None:
                    assert bits(x) == bits(float(y)), (name, x, y)
        else:
            assert [None if v is None else str(v) for v in a] == [
                None if v is None else str(v) for v in b
            ], name


def read_csv(path) -> pa.Table:
    """A trace.csv as the Arrow types of Run.trace (empty cells null)."""
    opts = pacsv.ConvertOptions(
        column_types={"waypoint": pa.int64(), "step": pa.int64(), "vehicle": pa.string(), "contact": pa.string()},
        strings_can_be_null=False,
    )
    return pacsv.read_csv(path, convert_options=opts)


def test_the_thesis_run_is_the_command_lines_bit_for_bit(cli, tmp_path):
    run_cli(cli, ["run", "thesis", "--out", str(tmp_path / "cli"), "--no-plots"], tmp_path)
    run = shoal.run(shoal.Scenario.preset("thesis"))
    assert run.steps == 8690 and run.stop_reason == "mission-complete"
    # The run directory, written by the same writer: the same bytes.
    out = run.save(tmp_path / "py", plots=False)
    for name in ["trace.csv", "scenario.toml", ".shoal-run"]:
        assert (out / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    # The Arrow trace: the same bits as the CSV's numbers.
    want = read_csv(tmp_path / "cli" / "trace.csv")
    columns_equal_bitwise(pa.table(run.trace), want)
    # The summary, but for the wall-clock figures.
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    mine = run.summary
    assert set(mine["timing"]) == set(cli_summary["timing"])
    del mine["timing"], cli_summary["timing"]
    assert mine == cli_summary


def test_detections_are_the_command_lines(cli, tmp_path):
    sc = shoal.Scenario.preset("thesis-sonar").set("simulation.duration_s", 120)
    run_cli(cli, ["run", "thesis-sonar", "--set", "simulation.duration_s=120", "--out", str(tmp_path / "cli"), "--no-plots"], tmp_path)
    run = shoal.run(sc)
    out = run.save(tmp_path / "py", plots=False)
    for name in ["trace.csv", "detections.csv"]:
        assert (out / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    det = pa.table(run.detections)
    assert det.column_names == ["t_s", "vehicle", "range_m", "bearing_rad", "intensity_db", "associated"]
    want = pacsv.read_csv(tmp_path / "cli" / "detections.csv")
    assert det.num_rows == want.num_rows > 100
    assert det.column("associated").to_pylist() == [bool(v) for v in want.column("associated").to_pylist()]
    for name in ["t_s", "range_m", "bearing_rad", "intensity_db"]:
        assert [bits(v) for v in det.column(name).to_pylist()] == [bits(v) for v in want.column(name).to_pylist()]


def test_a_depth_run_is_the_command_lines_in_both_planes(cli, tmp_path):
    """A scenario with a vertical plane runs in both planes, as `shoal run`
    runs it: the same trace bytes, the vertical columns in the Arrow trace,
    the depth in the summary; the stepping API steps it too."""
    run_cli(cli, ["run", "dive-wedge", "--out", str(tmp_path / "cli"), "--no-plots"], tmp_path)
    run = shoal.run(shoal.Scenario.preset("dive-wedge"))
    out = run.save(tmp_path / "py", plots=False)
    for name in ["trace.csv", "detections.csv", "scenario.toml"]:
        assert (out / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    trace = pa.table(run.trace)
    for col in ["z_m", "theta_rad", "w_mps", "q_radps", "stern_rad", "depth_cmd_m", "altitude_m"]:
        assert col in trace.column_names, col
    want = read_csv(tmp_path / "cli" / "trace.csv")
    assert [bits(v) for v in trace.column("z_m").to_pylist()] == [bits(v) for v in want.column("z_m").to_pylist()]
    depth = {d["name"]: d for d in run.summary["depth"]}
    assert depth["leader"]["depth_range_m"][1] > 45.0
    sim = shoal.Sim(shoal.Scenario.preset("thesis-depth"))
    sim.step(100)
    states = sim.states()
    assert states.dtype.names[:5] == ("x_m", "y_m", "z_m", "psi_rad", "theta_rad")
    assert states["z_m"][0] == pytest.approx(5.0, abs=0.5)  # the leader on its first leg's depth
    assert shoal.Scenario.preset("thesis-depth").check()["vehicles"] == 2


def test_polars_pyarrow_and_pandas_read_the_trace():
    import pandas as pd
    import polars as pl

    trace = shoal.run("thesis", every=10).trace
    assert len(trace) == 2 * 869  # steps 0, 10, ..., 8680
    via_pa = pa.table(trace)
    via_pl = pl.DataFrame(trace)
    assert via_pl.shape == (1738, 20)
    assert pl.from_arrow(trace).struct.unnest().equals(via_pl)
    assert trace.to_polars().equals(via_pl)
    via_pd = trace.to_pandas()
    assert isinstance(via_pd, pd.DataFrame) and via_pd.shape == (1738, 20)
    x = trace.column("x_m")
    assert isinstance(x, np.ndarray) and x.dtype == np.float64
    assert np.array_equal(x, via_pa.column("x_m").to_numpy())
    assert trace.column("vehicle")[:2] == ["leader", "follower"]
    assert math.isnan(trace.column("range_m")[0]) and trace.column("range_m")[1] > 35
    assert trace.column_names[:3] == ["t_s", "vehicle", "x_m"]


def test_the_arrow_buffers_are_shared_not_copied():
    trace = shoal.run("thesis").trace
    a, b = pa.table(trace), pa.table(trace)
    # Two imports of the same table see the same memory.
    assert a.column("x_m").chunk(0).buffers()[1].address == b.column("x_m").chunk(0).buffers()[1].address


def test_every_and_trace_false():
    run = shoal.run("thesis", every=100)
    assert run.scenario.get("output.record_every") == 100
    assert len(run.trace) == 2 * 87
    quiet = shoal.run("thesis", trace=False)
    assert quiet.summary["steps"] == 8690
    with pytest.raises(ValueError, match="kept no trace"):
        quiet.trace
    with pytest.raises(shoal.ScenarioError, match="every must be at least 1"):
        shoal.run("thesis", every=0)


def test_save_writes_plots_and_the_report_on_request(tmp_path):
    run = shoal.run("thesis", every=20)
    out = run.save(tmp_path / "run", plots=True, html=True)
    assert (out / "tracks.png").stat().st_size > 1000
    assert (out / "report.html").stat().st_size > 1000
    # A run directory shoal wrote is replaced; anything else is refused.
    run.save(tmp_path / "run", plots=False)
    assert not (out / "tracks.png").exists()
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    with pytest.raises(shoal.OutputError, match="did not write") as e:
        run.save(mine)
    assert isinstance(e.value, OSError)
    assert e.value.path == str(mine)
    assert (mine / "notes.txt").read_text() == "keep"


def test_a_diverging_run_raises_diverged_with_the_command_lines_message(cli, tmp_path):
    sc = shoal.Scenario.preset("thesis").set("vehicles.follower.follow.yaw_rate_gain", -1000.0)
    with pytest.raises(shoal.Diverged) as e:
        shoal.run(sc)
    want = cli_error(cli, ["run", "thesis", "--set", "vehicles.follower.follow.yaw_rate_gain=-1000.0", "--out", str(tmp_path / "x"), "--no-plots"], tmp_path)
    assert str(e.value) == want
    assert e.value.vehicle == "follower"
    assert 0 < e.value.t_s < 30
    assert e.value.breach  # what is wrong with the state
    assert set(e.value.state) == {"x_m", "y_m", "psi_rad", "v_mps", "r_radps"}
    assert e.value.detail.startswith("simulation diverged at t = ")
    assert str(e.value) == f"preset thesis: {e.value.detail}"
    assert isinstance(e.value, shoal.ShoalError)


def test_a_panic_in_rust_is_an_exception_not_a_crash():
    # No input of shoal's panics on purpose: the guard is shown with one made to.
    with pytest.raises(shoal.InternalError, match="internal error in shoal: boom") as e:
        shoal._shoal._panic_for_test("boom")
    assert isinstance(e.value, RuntimeError) and isinstance(e.value, Exception)


def test_panic_prone_inputs_raise_exceptions():
    # Inputs that would index out of range, overflow or divide by zero in
    # the core are refused at the edge with an exception.
    sim = shoal.Sim("thesis")
    with pytest.raises(IndexError):
        sim.measurements(7)
    with pytest.raises(ValueError, match="no vehicle named"):
        sim.set_command("nobody", speed_mps=1.0)
    with pytest.raises(ValueError, match="finite"):
        sim.set_command("follower", speed_mps=float("nan"))
    with pytest.raises(OverflowError):
        sim.step(-1)
    # A time limit of 1e300 s (its step count saturates) runs to the
    # mission's end as on the command line.
    huge = shoal.Scenario.preset("thesis").set("simulation.duration_s", 1e300)
    assert shoal.run(huge, trace=False).stop_reason == "mission-complete"
    with pytest.raises(shoal.ScenarioError):
        shoal.Scenario.preset("fleet-1000").set("formation.count", 10**9)
    with pytest.raises(ValueError, match="one seed per world"):
        shoal._shoal.EnvCore(shoal.Scenario.preset("thesis"), ["follower"], 2).reset([1])


def test_run_takes_a_preset_name_or_a_path(tmp_path):
    path = tmp_path / "t.toml"
    path.write_text(shoal.Scenario.preset("thesis").set("simulation.duration_s", 30).to_toml())
    assert shoal.run(str(path), trace=False).summary["steps"] == 480
    assert shoal.run(path, trace=False).summary["steps"] == 480
    assert shoal.run("thesis", trace=False).summary["steps"] == 8690


# Presets run shortened here (their full runs take too long for a test):
# the overrides tests/preset_values.rs runs them with.
SHORTENED = {"fleet-1000": {"simulation.duration_s": 10, "output.record_every": 8}}


def numbers_equal_bitwise(got: pa.Table, want: pa.Table) -> None:
    """Every column equal: reals by their bits (a null is NaN, as an empty
    CSV cell is), the rest as text."""
    assert got.column_names == want.column_names
    assert got.num_rows == want.num_rows
    for name in got.column_names:
        a, b = got.column(name).to_pylist(), want.column(name).to_pylist()
        if pa.types.is_floating(got.schema.field(name).type) or pa.types.is_floating(want.schema.field(name).type):
            nan = lambda v: math.nan if v is None else float(v)
            assert [bits(nan(x)) for x in a] == [bits(nan(y)) for y in b], name
        else:
            assert [None if v is None else str(v) for v in a] == [None if v is None else str(v) for v in b], name


@pytest.mark.parametrize("preset", sorted(shoal.presets()))
def test_every_preset_trace_is_the_command_lines_column_for_column(preset, cli, tmp_path):
    """For every preset (the list, so a new one is covered without editing
    this): `shoal.run`'s trace has the columns of the command line's
    trace.csv, every number with the same bits; its detections too; and a
    `Sim` stepped to the end gives the same trace."""
    sets = SHORTENED.get(preset, {})
    args = ["run", preset, "--out", str(tmp_path / "cli"), "--no-plots"]
    for k, v in sets.items():
        args += ["--set", f"{k}={v}"]
    run_cli(cli, args, tmp_path)
    sc = shoal.Scenario.preset(preset)
    for k, v in sets.items():
        sc.set(k, v)
    run = shoal.run(sc)
    want = read_csv(tmp_path / "cli" / "trace.csv")
    numbers_equal_bitwise(pa.table(run.trace), want)
    if (tmp_path / "cli" / "detections.csv").exists():
        numbers_equal_bitwise(pa.table(run.detections), pacsv.read_csv(tmp_path / "cli" / "detections.csv",
                              convert_options=pacsv.ConvertOptions(column_types={"associated": pa.bool_()})))
    if preset in SHORTENED or len(run.vehicles) > 20:
        return
    sim = shoal.Sim(sc)
    sim.step(10**9)
    numbers_equal_bitwise(pa.table(sim.finish().trace), want)


def test_a_run_whose_trace_cannot_fit_in_memory_is_refused_up_front():
    # 1.6e10 steps to a waypoint 1e9 m away: tens of terabytes of trace.
    sc = (
        shoal.Scenario.preset("thesis")
        .set("simulation.duration_s", 1e9)
        .set("vehicles.leader.mission.waypoints", [[1e9, 100.0]])
    )
    with pytest.raises(shoal.TooLarge) as e:
        shoal.run(sc)
    assert isinstance(e.value, MemoryError)
    assert e.value.need_bytes > e.value.room_bytes > 0
    assert e.value.limit
    msg = str(e.value)
    assert msg.startswith("preset thesis: the run would keep up to ")
    assert " TB in memory (32000000000 trace rows" in msg
    assert "trace=False" in msg
    # Without a trace nothing is kept, so nothing is refused: the summary
    # alone, of a short run of the same scenario.
    short = sc.set("simulation.duration_s", 10.0)
    assert shoal.run(short, trace=False).steps == 160
