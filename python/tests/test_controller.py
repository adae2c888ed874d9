"""Controllers written in Python: a vehicle flown by a Python object's
``command(situation)`` inside ``shoal.run``, a sweep and a ``Sim``."""

from __future__ import annotations

import math
import struct

import pyarrow as pa
import pytest

import shoal


def bits(x: float) -> int:
    return struct.unpack("<q", struct.pack("<d", x))[0]


class ThesisFollower:
    """The thesis's follower (Eqs. 45 and 49 as Appendix A codes them) in
    plain Python arithmetic: the speed from the range projected on the
    leader's heading, bang-bang between the limits; the rudder from the
    bearing error, wrapped once, and the yaw rate. With no fix it holds its
    speed and damps its turn."""

    def __init__(self, range_m=10.0, bearing_rad=0.0, nominal_mps=1.543, speeds=(1.0, 2.0), kb=5.0, kr=10.0):
        self.range_m, self.bearing_rad, self.uo = range_m, bearing_rad, nominal_mps
        self.min_mps, self.max_mps = speeds
        self.kb, self.kr = kb, kr
        self.last_mps = min(max(nominal_mps, self.min_mps), self.max_mps)

    def command(self, s):
        e = s.estimate
        if e.range_m is None:
            return (self.last_mps, self.kr * s.own.r_radps)
        # The appendix projects on the leader's true heading.
        cos, sin = s.target.cos_psi, s.target.sin_psi
        fx, fy = -e.dx_m, -e.dy_m
        err = e.range_m - self.range_m
        switch = 1.0 if err > 0 else -1.0 if err < 0 else 0.0
        num = -switch * e.range_m + self.uo * cos * fx + self.uo * sin * fy
        den = cos * fx + sin * fy
        u = num / den if den != 0 else math.nan
        if math.isnan(u) or u < self.min_mps:
            u = self.min_mps
        if u > self.max_mps:
            u = self.max_mps
        self.last_mps = u
        b = e.bearing_rad - self.bearing_rad
        if abs(b) > math.pi:
            b = b - 2.0 * math.pi * math.copysign(1.0, b)
        return (u, -self.kb * b + self.kr * s.own.r_radps)


def tables_equal_bitwise(a: pa.Table, b: pa.Table) -> None:
    assert a.column_names == b.column_names
    assert a.num_rows == b.num_rows
    for name in a.column_names:
        x, y = a.column(name).to_pylist(), b.column(name).to_pylist()
        if pa.types.is_floating(a.schema.field(name).type):
            nan = lambda v: math.nan if v is None else v
            assert [bits(nan(v)) for v in x] == [bits(nan(v)) for v in y], name
        else:
            assert x == y, name


def test_a_python_controller_flies_the_thesis_follower_bit_for_bit_in_a_run():
    want = shoal.run("thesis")
    got = shoal.run("thesis", controllers={"follower": ThesisFollower()})
    tables_equal_bitwise(pa.table(got.trace), pa.table(want.trace))
    assert got.steps == want.steps == 8690
    # With a current, a case the law was not tuned on, too.
    sc = shoal.Scenario.preset("thesis").set("current.north", 0.2).set("current.east", -0.1)
    tables_equal_bitwise(
        pa.table(shoal.run(sc, controllers={"follower": ThesisFollower}).trace),
        pa.table(shoal.run(sc).trace),
    )


def test_a_python_controller_flies_the_thesis_follower_bit_for_bit_in_a_sweep():
    vary = {"current.north": [0.0, 0.1, 0.2]}
    want = pa.table(shoal.sweep("thesis", vary, progress=False))
    for controller in [ThesisFollower, ThesisFollower()]:
        got = pa.table(shoal.sweep("thesis", vary, progress=False, controllers={"follower": controller}))
        assert got.column("status").to_pylist() == ["ok"] * 3
        tables_equal_bitwise(got, want)


def test_a_python_controller_flies_a_sim_and_its_exception_is_raised():
    sim = shoal.Sim("thesis")
    sim.set_controller("follower", ThesisFollower())
    sim.step(10**9)
    tables_equal_bitwise(pa.table(sim.finish().trace), pa.table(shoal.run("thesis").trace))

    class Breaks:
        def command(self, s):
            if s.t_s >= 10.0:
                raise ZeroDivisionError("the law divided by zero")
            return (1.5, 0.0)

    with pytest.raises(ZeroDivisionError, match="divided by zero"):
        shoal.run("thesis", controllers={"follower": Breaks()})
    sim = shoal.Sim("thesis")
    sim.set_controller("follower", Breaks())
    with pytest.raises(ZeroDivisionError):
        sim.step(10**9)
    assert sim.t == pytest.approx(10.0)
    table = pa.table(shoal.sweep("thesis", {"current.north": [0.0]}, progress=False, controllers={"follower": Breaks}))
    assert table.column("status").to_pylist() == ["failed"]
    assert "ZeroDivisionError" in table.column("error").to_pylist()[0]


def test_a_bad_controller_is_refused_by_name():
    with pytest.raises(ValueError, match="no vehicle named 'folower'"):
        shoal.run("thesis", controllers={"folower": ThesisFollower()})
    with pytest.raises(ValueError, match="command"):
        shoal.run("thesis", controllers={"follower": object()})

    class Wrong:
        def command(self, s):
            return "fast"

    with pytest.raises(TypeError, match="speed_mps, rudder_rad"):
        shoal.run("thesis", controllers={"follower": Wrong()})
