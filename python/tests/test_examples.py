"""Every example in examples/python runs, and shows what it says."""

from __future__ import annotations

import subprocess
import sys

import pyarrow as pa
import pyarrow.csv as pacsv
import pytest

from conftest import ROOT, run_cli

EXAMPLES = ROOT / "examples" / "python"


def example(name, *args, cwd):
    p = subprocess.run([sys.executable, str(EXAMPLES / name), *args], cwd=cwd,
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_every_example_is_tested():
    tested = {"thesis_polars.py", "own_follow_law.py", "seeded_sweep.py", "random_episode.py", "cluster_sweep.py"}
    assert {p.name for p in EXAMPLES.glob("*.py")} == tested


def test_thesis_into_polars_and_a_figure(tmp_path):
    out = example("thesis_polars.py", "--out", str(tmp_path), cwd=tmp_path)
    assert "converged at t = 46.0 s" in out
    assert "0.067347" in out  # the range RMS error after convergence, as summary.json
    assert (tmp_path / "thesis.png").stat().st_size > 10_000


def test_a_users_law_against_the_thesis_law(tmp_path):
    out = example("own_follow_law.py", cwd=tmp_path)
    lines = {l[:26].strip(): l[26:].split() for l in out.splitlines()[1:]}
    assert lines["built-in thesis follower"] == lines["thesis law in Python"]
    smooth = [float(x) for x in lines["smooth law in Python"]]
    thesis = [float(x) for x in lines["thesis law in Python"]]
    assert smooth[3] < thesis[3] / 100  # far less speed switching


def test_a_seeded_sweep_with_its_mean_and_sd_table(tmp_path):
    out = example("seeded_sweep.py", "--seeds", "3", "--duration", "200", cwd=tmp_path)
    assert out.count("±") >= 9
    assert "current north (m/s)" in out


def test_a_random_episode(tmp_path):
    out = example("random_episode.py", "--seed", "3", cwd=tmp_path)
    assert "steps" in out and ("terminated" in out or "truncated" in out)
    assert out == example("random_episode.py", "--seed", "3", cwd=tmp_path)  # seeded


def test_the_cluster_sweep_gives_shoal_sweeps_table(cli, tmp_path):
    pytest.importorskip("dask.distributed")
    example("cluster_sweep.py", "--out", str(tmp_path / "cluster.csv"), cwd=tmp_path)
    run_cli(cli, ["sweep", "thesis-sonar", "--set", "simulation.duration_s=120", "--out", str(tmp_path / "cli"),
                  "--vary", "current.north=0:0.2:3", "--vary", "current.east=-0.1,0.1", "--seeds", "2", "--no-plots"],
            tmp_path)
    got = pacsv.read_csv(tmp_path / "cluster.csv")
    want = pacsv.read_csv(tmp_path / "cli" / "runs.csv")
    assert got.column_names == want.column_names and got.num_rows == want.num_rows == 12
    for name in want.column_names:
        a, b = got.column(name).to_pylist(), want.column(name).to_pylist()
        norm = lambda v: None if v in (None, "") else v
        assert [norm(x) for x in a] == [norm(y) for y in b], name


def test_the_benchmark_runs(tmp_path):
    import json

    p = subprocess.run([sys.executable, str(ROOT / "python" / "bench" / "bench.py"), "--smoke", "--json",
                        str(tmp_path / "b.json")], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    figures = json.loads((tmp_path / "b.json").read_text())
    assert figures["step"]["calls"] == 2000 and len(figures["vector"]) == 3
    assert "env-steps/s" in p.stdout
