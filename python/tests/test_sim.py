"""shoal.Sim: a run stepped from Python, a vehicle flown by a Python law."""

from __future__ import annotations

import math

import numpy as np
import pyarrow as pa
import pytest

import shoal


class ThesisLaw:
    """The thesis's follower law as Appendix A codes it, written from the
    documentation of `formation::RangeBearingFollower`: speed from range
    (Eq. 45, projected on the leader's true heading), rudder from bearing
    (Eq. 49, the bearing error wrapped once, no saturation)."""

    def __init__(self, range_m=10.0, bearing_rad=0.0, nominal_mps=1.543,
                 min_mps=1.0, max_mps=2.0, bearing_gain=5.0, yaw_rate_gain=10.0):
        self.range_m, self.bearing_rad = range_m, bearing_rad
        self.nominal, self.min, self.max = nominal_mps, min_mps, max_mps
        self.kb, self.kr = bearing_gain, yaw_rate_gain
        self.last_speed = min(max(nominal_mps, min_mps), max_mps)

    @staticmethod
    def wrap_once(a):
        return a - 2.0 * math.pi * math.copysign(1.0, a) if abs(a) > math.pi else a

    def command(self, fix, r_radps, leader_psi_rad):
        if fix is None:  # no contact: hold the speed, damp the turn
            return self.last_speed, self.kr * r_radps
        c, s = math.cos(leader_psi_rad), math.sin(leader_psi_rad)
        fx, fy = -fix.dx_m, -fix.dy_m  # follower minus leader
        r = fix.range_m
        sign = (r > self.range_m) - (r < self.range_m)
        num = -sign * r + self.nominal * c * fx + self.nominal * s * fy
        den = c * fx + s * fy
        if den != 0.0:
            u = num / den
        else:
            u = math.nan if num == 0.0 else math.copysign(math.inf, num)
        if math.isnan(u):
            u = self.min
        u = min(max(u, self.min), self.max)
        self.last_speed = u
        rudder = -self.kb * self.wrap_once(fix.bearing_rad - self.bearing_rad) + self.kr * r_radps
        return u, rudder


def fly(sim, law, follower="follower", leader="leader"):
    names = sim.vehicles
    f, l = names.index(follower), names.index(leader)
    while True:
        m = sim.measurements(follower)
        fix = m.fixes[0] if m.fixes else None
        s = sim.states()
        speed, rudder = law.command(fix, s["r_radps"][f], s["psi_rad"][l])
        sim.set_command(follower, speed_mps=speed, rudder_rad=rudder)
        if sim.step() is not None:
            return sim.finish()


def test_the_thesis_law_in_python_flies_the_thesis_trace():
    want = pa.table(shoal.run("thesis").trace)
    got = pa.table(fly(shoal.Sim("thesis"), ThesisLaw()).trace)
    assert got.num_rows == want.num_rows == 2 * 8690
    worst = 0.0
    for col in ["x_m", "y_m"]:
        d = np.abs(got.column(col).to_numpy() - want.column(col).to_numpy())
        worst = max(worst, float(d.max()))
    assert worst <= 1e-9, worst
    for col in ["psi_rad", "speed_mps", "rudder_rad", "range_m"]:
        a = got.column(col).to_numpy(zero_copy_only=False)
        b = want.column(col).to_numpy(zero_copy_only=False)
        assert np.allclose(a, b, rtol=0, atol=1e-9, equal_nan=True), col


def test_a_stepped_sim_gives_shoal_runs_run():
    sim = shoal.Sim(shoal.Scenario.preset("thesis-sonar").set("simulation.duration_s", 60))
    assert sim.t == 0.0 and sim.steps == 0 and not sim.done
    assert sim.step() is None
    assert sim.steps == 1 and sim.t == 0.0625
    assert sim.step(100) is None
    assert sim.steps == 101
    reason = sim.step(10**9)
    assert reason == "time-limit" and sim.done and sim.stop_reason == "time-limit"
    assert sim.step() == "time-limit" and sim.steps == 960  # no step once stopped
    run = sim.finish()
    want = shoal.run(shoal.Scenario.preset("thesis-sonar").set("simulation.duration_s", 60))
    assert pa.table(run.trace).equals(pa.table(want.trace))
    assert pa.table(run.detections).equals(pa.table(want.detections))
    got_s, want_s = run.summary, want.summary
    assert "timing" not in got_s
    del want_s["timing"]
    assert got_s == want_s
    with pytest.raises(RuntimeError, match="finished"):
        sim.step()


def test_states_are_named_columns_one_row_per_vehicle():
    sim = shoal.Sim("wedge-5-ideal")
    s = sim.states()
    assert s.dtype.names == ("x_m", "y_m", "psi_rad", "v_mps", "r_radps")
    assert s.shape == (5,)
    assert sim.vehicles == ["leader", "f1", "f2", "f3", "f4"]
    assert (s["x_m"][0], s["y_m"][0]) == (0.0, 100.0)
    from numpy.lib import recfunctions

    matrix = recfunctions.structured_to_unstructured(s)
    assert matrix.shape == (5, 5)
    sim.step()
    t = sim.telemetry()
    assert t.shape == (5,) and math.isnan(t["range_m"][0]) and t["range_m"][1] > 0
    assert "slot_x_m" in t.dtype.names


def test_measurements_and_estimate_are_the_vehicles_own():
    sim = shoal.Sim("thesis")
    m = sim.measurements("follower")
    assert m.delivered and m.t_s == 0.0
    (fix,) = m.fixes
    assert fix.target == "leader"
    assert fix.range_m == pytest.approx(math.hypot(25, 25))
    assert fix.bearing_rad == pytest.approx(-math.pi / 4)
    assert m.detections.shape == (0,)
    e = sim.estimate("follower")
    assert e.contact == "direct" and e.range_m == fix.range_m
    assert sim.estimate("leader").contact == "none"
    # A real sonar: detections, a tracker.
    sim = shoal.Sim("thesis-sonar")
    for _ in range(200):
        sim.step()
    m = sim.measurements(1)
    assert m.detections.dtype.names == ("range_m", "bearing_rad", "intensity_db")
    assert len(m.detections) >= 1 and m.fixes == []
    e = sim.estimate(1)
    assert e.contact in ("tracking", "coasting", "tentative")
    assert e.state is not None and len(e.state) == 4


def test_set_command_flies_any_vehicle():
    sim = shoal.Sim("thesis")
    sim.set_command("leader", speed_mps=1.0, rudder_rad=0.0)
    sim.step(160)  # 10 s straight ahead at 1 m/s from (0, 100), heading north
    s = sim.states()
    assert s["x_m"][0] == pytest.approx(10.0, abs=1e-9)
    assert s["y_m"][0] == pytest.approx(100.0, abs=1e-12)
    sim.set_command("leader", rudder_rad=0.1)  # speed kept
    sim.step(16)
    assert sim.telemetry()["speed_mps"][0] == 1.0
    assert sim.telemetry()["rudder_rad"][0] == 0.1
    assert sim.states()["psi_rad"][0] < 0  # positive rudder turns to port


def test_finish_before_the_end_needs_early():
    sim = shoal.Sim("thesis")
    sim.step(100)
    with pytest.raises(RuntimeError, match="has not stopped"):
        sim.finish()
    run = sim.finish(early=True)
    assert run.steps == 100 and run.stop_reason == "time-limit"
    assert len(run.trace) == 200


def test_a_diverging_sim_raises_and_stays_failed():
    sc = shoal.Scenario.preset("thesis").set("vehicles.follower.follow.yaw_rate_gain", -1000.0)
    with pytest.raises(shoal.Diverged) as run_e:
        shoal.run(sc)
    sim = shoal.Sim(sc)
    with pytest.raises(shoal.Diverged) as e:
        sim.step(10**6)
    assert str(e.value) == str(run_e.value)
    assert e.value.t_s == run_e.value.t_s and e.value.vehicle == "follower"
    with pytest.raises(shoal.Diverged):
        sim.step()
