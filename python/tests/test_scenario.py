"""Scenarios from Python: presets, files, text, overrides; bad input raises
the command line's own message."""

from __future__ import annotations

import pickle

import pytest

import shoal
from conftest import cli_error


def test_presets_are_the_command_lines():
    presets = shoal.presets()
    assert list(presets)[0] == "thesis"
    assert {"thesis", "thesis-sonar", "wedge-5-ideal", "fleet-1000"} <= set(presets)
    assert shoal.Scenario.presets() == presets


def test_a_preset_loads_with_its_vehicles():
    sc = shoal.Scenario.preset("thesis")
    assert sc.name == "thesis"
    assert sc.source == "preset thesis"
    assert sc.vehicles == ["leader", "follower"]
    assert sc.followers == ["follower"]
    assert sc.get("simulation.dt_s") == 0.0625
    assert shoal.Scenario.preset("wedge-5-ideal").followers == ["f1", "f2", "f3", "f4"]


def test_set_changes_a_key_in_place_and_chains():
    sc = shoal.Scenario.preset("thesis")
    same = sc.set("current.north", 0.2).set("current.east", -0.1)
    assert same is sc
    assert sc.get("current.north") == 0.2
    assert sc.get("current") == {"north": 0.2, "east": -0.1}
    assert sc.overrides == ["current.north=0.2", "current.east=-0.1"]
    # KEY=VALUE text, read as the command line reads it.
    sc.set("simulation.integrator=rk4")
    assert sc.get("simulation.integrator") == "rk4"
    sc.set("vehicles.follower.follow.range_m", 15)
    assert sc.get("vehicles.follower.follow.range_m") == 15.0


def test_a_failed_set_changes_nothing():
    sc = shoal.Scenario.preset("thesis").set("current.north", 0.1)
    with pytest.raises(shoal.ScenarioError):
        sc.set("simulation.dt_s", 0)
    assert sc.get("simulation.dt_s") == 0.0625
    assert sc.overrides == ["current.north=0.1"]


def test_to_toml_round_trips(tmp_path):
    sc = shoal.Scenario.preset("wedge-5-ideal").set("current.north", 0.2)
    again = shoal.Scenario.from_toml(sc.to_toml())
    assert again == sc
    path = tmp_path / "mine.toml"
    path.write_text(sc.to_toml())
    loaded = shoal.Scenario.load(path)
    assert loaded == sc
    assert loaded.source == str(path)


def test_a_file_without_a_name_is_named_after_the_file(tmp_path):
    text = shoal.Scenario.preset("thesis").to_toml().replace('name = "thesis"\n', "")
    path = tmp_path / "my run.toml"
    path.write_text(text)
    assert shoal.Scenario.load(path).name == "my_run"
    assert shoal.Scenario.from_toml(text, name="other").name == "other"


def test_check_builds_and_sizes_the_trace():
    info = shoal.Scenario.preset("thesis").check()
    assert info["vehicles"] == 2
    assert info["max_steps"] == 28800
    assert info["trace_rows"] == 2 * 28800


def test_unset_removes_a_table():
    sc = shoal.Scenario.preset("thesis-sonar")
    sc.unset("vehicles.follower.tracker")
    sc.set("vehicles.follower.sonar.kind", "gate")
    assert sc.get("vehicles.follower.sonar.kind") == "gate"
    with pytest.raises(KeyError):
        sc.get("vehicles.follower.tracker")
    assert sc.source == "preset thesis-sonar (edited)"
    with pytest.raises(KeyError):
        sc.unset("vehicles.follower.nosuch")


def test_scenarios_pickle():
    sc = (
        shoal.Scenario.preset("thesis")
        .set("current.north", 0.2)
        .set("vehicles.follower.start", {"x_m": -20.0, "y_m": 120.0})
    )
    back = pickle.loads(pickle.dumps(sc))
    assert back == sc
    assert back.overrides == sc.overrides
    assert back.source == sc.source


def test_values_of_every_type_convert():
    import numpy as np

    sc = shoal.Scenario.preset("thesis")
    sc.set("current.north", np.float64(0.05))
    sc.set("simulation.seed", np.int64(7))
    assert sc.get("simulation.seed") == 7
    # Above TOML's integers: a string, as the command line reads it.
    sc.set("simulation.seed", 18446744073709551615)
    assert sc.get("simulation.seed") == "18446744073709551615"
    with pytest.raises(TypeError):
        sc.set("current.north", object())


# Bad input: the same one-line message as the command line.
CASES = [
    (lambda: shoal.Scenario.preset("thesis").set("simulation.dt_s", 0), ["check", "thesis", "--set", "simulation.dt_s=0"]),
    (lambda: shoal.Scenario.preset("thesis").set("current.nrth", 0.1), ["check", "thesis", "--set", "current.nrth=0.1"]),
    (
        lambda: shoal.Scenario.preset("thesis").set("vehicles.folower.follow.range_m", 3),
        ["check", "thesis", "--set", "vehicles.folower.follow.range_m=3"],
    ),
    (lambda: shoal.Scenario.preset("thesis").set("simulation.integrator", "rk5"), ["check", "thesis", "--set", "simulation.integrator=rk5"]),
    (lambda: shoal.Scenario.preset("thesis").set("a..b", 1), ["check", "thesis", "--set", "a..b=1"]),
    (lambda: shoal.Scenario.preset("thesis").set("x"), ["check", "thesis", "--set", "x"]),
    (lambda: shoal.Scenario.preset("thesis").set("current.north=@@"), ["check", "thesis", "--set", "current.north=@@"]),
    (lambda: shoal.run("nosuch"), ["check", "nosuch"]),
]


@pytest.mark.parametrize("call,args", CASES)
def test_bad_input_raises_the_command_lines_message(call, args, cli, tmp_path):
    with pytest.raises(shoal.ScenarioError) as e:
        call()
    assert str(e.value) == cli_error(cli, args, tmp_path)
    assert isinstance(e.value, ValueError)


def test_a_bad_file_names_its_line_and_key(cli, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('name = "x"\n[simulation]\ndt_s = -1\n')
    with pytest.raises(shoal.ScenarioError) as e:
        shoal.Scenario.load(path)
    assert str(e.value) == cli_error(cli, ["check", str(path)], tmp_path)
    assert (e.value.source, e.value.line, e.value.key) == (str(path), 3, "simulation.dt_s")
    assert e.value.reason == "must be greater than 0, got -1"
    path.write_text('name = "x"\n[simulation]\ndt_s = 0.1\nbogus = 2\n')
    with pytest.raises(shoal.ScenarioError) as e:
        shoal.Scenario.load(path)
    assert str(e.value) == cli_error(cli, ["check", str(path)], tmp_path)
    assert e.value.line == 4


def test_an_override_error_names_the_override(cli, tmp_path):
    with pytest.raises(shoal.ScenarioError) as e:
        shoal.Scenario.preset("thesis").set("simulation.dt_s", 0)
    assert e.value.override_key == "simulation.dt_s"
    assert e.value.key == "simulation.dt_s"
    assert e.value.source == "preset thesis"
    assert e.value.line is None


def test_an_unknown_preset_lists_the_presets():
    with pytest.raises(shoal.ScenarioError, match=r"no preset named 'thesys' \(presets: thesis, "):
        shoal.Scenario.preset("thesys")


def test_a_missing_file_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError, match="cannot read"):
        shoal.Scenario.load(tmp_path / "none.toml")
