"""A vehicle model added as one file in `src/model/` and one line in the
`models!` list runs from Python as from the command line (docs/core.md,
"Adding a vehicle model"): the first-order Nomoto model, `kind = "nomoto"`.
The command line's side is `tests/toy_model.rs`."""

from __future__ import annotations

import math

import pyarrow as pa
import pytest

import shoal
from conftest import run_cli
from test_run import columns_equal_bitwise, read_csv

# Both vehicles of the thesis preset of the new kind (a scenario's vehicles
# share one kind, so they change together).
NOMOTO = {"vehicles.leader.model.kind": "nomoto", "vehicles.follower.model.kind": "nomoto"}
SETS = ["--set", "vehicles.leader.model.kind=nomoto", "--set", "vehicles.follower.model.kind=nomoto"]
# The state the model declares: position, heading, yaw rate; no sway.
STATE = ["x_m", "y_m", "psi_rad", "r_radps"]


def nomoto() -> shoal.Scenario:
    return shoal.Scenario.preset("thesis").set(NOMOTO)


def test_the_kind_is_set_on_every_vehicle_at_once():
    with pytest.raises(shoal.ScenarioError) as e:
        shoal.Scenario.preset("thesis").set("vehicles.leader.model.kind", "nomoto")
    assert "same model kind" in str(e.value)
    sc = nomoto()
    assert sc.get("vehicles.follower.model.kind") == "nomoto"
    # The parameters resolved to the kind's defaults (REMUS 100's Nomoto fit).
    assert sc.get("vehicles.leader.model.T_s") == 3.426
    assert sc.get("vehicles.leader.model.K_per_s") == -2.812
    with pytest.raises(shoal.ScenarioError) as e:
        nomoto().set("vehicles.leader.model.T_s", -1.0)
    assert "vehicles.leader.model.T_s" in str(e.value)


def test_shoal_run_gives_the_command_lines_trace(cli, tmp_path):
    run_cli(cli, ["run", "thesis", *SETS, "--out", str(tmp_path / "cli"), "--no-plots"], tmp_path)
    run = shoal.run(nomoto())
    assert run.stop_reason == "mission-complete"
    trace = pa.table(run.trace)
    assert trace.column_names[2:6] == STATE and "v_mps" not in trace.column_names
    want = read_csv(tmp_path / "cli" / "trace.csv")
    assert trace.column_names == want.column_names
    columns_equal_bitwise(trace, want)
    out = run.save(tmp_path / "py", plots=False)
    for name in ["trace.csv", "scenario.toml"]:
        assert (out / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert set(run.summary["final_states"][0]) == {"name", *STATE}


def test_a_stepped_sim_gives_shoal_runs_run():
    want = pa.table(shoal.run(nomoto()).trace)
    sim = shoal.Sim(nomoto())
    assert list(sim.states().dtype.names) == STATE
    while sim.step(1000) is None:
        pass
    assert sim.stop_reason == "mission-complete"
    got = pa.table(sim.finish().trace)
    columns_equal_bitwise(got, want)


def test_a_held_rudder_answers_with_the_gain_and_the_time_constant():
    """From rest under a rudder step delta, T r' + r = K delta gives
    r(t) = K delta (1 - exp(-t/T)), by hand; RK4 follows it closely."""
    T, K, delta = 2.0, -0.5, 0.1
    sc = nomoto().set({
        "vehicles.leader.model.T_s": T,
        "vehicles.leader.model.K_per_s": K,
        "simulation.integrator": "rk4",
    })
    sim = shoal.Sim(sc)
    sim.set_command("leader", speed_mps=1.5, rudder_rad=delta)
    i = sim.vehicles.index("leader")
    r_at_t = None
    for n in range(1, 641):
        assert sim.step() is None
        t = n * sim.dt
        r = float(sim.states()["r_radps"][i])
        assert abs(r - K * delta * (1.0 - math.exp(-t / T))) < 1e-8, (t, r)
        if t == T:
            r_at_t = r
    assert r_at_t is not None and abs(r_at_t / (K * delta) - (1.0 - math.exp(-1.0))) < 1e-8
    # By 20 T, the steady turn K delta, within e^-20 (to port: K < 0, as REMUS).
    assert abs(float(sim.states()["r_radps"][i]) - K * delta) < 1e-8 * abs(K * delta)
