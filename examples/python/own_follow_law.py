"""A follow law of your own, flown through `Sim.set_command`, against the
thesis's.

    python examples/python/own_follow_law.py

The thesis follower's speed law (Eq. 45) is bang-bang in practice: it
switches between 1 and 2 m/s as the range crosses 10 m. Here a smoother law,
written in Python, flies the same follower through the same sonar: speed
proportional to the range error (plus the leader's nominal speed), the
thesis's rudder law from bearing. Each law sees only what the follower's
own sensor delivers (`sim.measurements`); the thesis's reads the leader's
true heading as the appendix does. The table compares both with the
built-in thesis follower.
"""

from __future__ import annotations

import math

import shoal


class ThesisLaw:
    """Eqs. 45 and 49 as Appendix A codes them (see `formation::range_bearing`)."""

    def __init__(self) -> None:
        self.last_speed = 1.543

    def command(self, fix, r_radps: float, leader_psi_rad: float):
        if fix is None:  # no contact: hold the speed, damp the turn
            return self.last_speed, 10.0 * r_radps
        c, s = math.cos(leader_psi_rad), math.sin(leader_psi_rad)
        fx, fy = -fix.dx_m, -fix.dy_m
        sign = (fix.range_m > 10.0) - (fix.range_m < 10.0)
        den = c * fx + s * fy
        u = (-sign * fix.range_m + 1.543 * (c * fx + s * fy)) / den if den else math.nan
        u = 1.0 if math.isnan(u) else min(max(u, 1.0), 2.0)
        self.last_speed = u
        b = fix.bearing_rad
        b = b - 2 * math.pi * math.copysign(1.0, b) if abs(b) > math.pi else b
        return u, -5.0 * b + 10.0 * r_radps


class SmoothLaw:
    """Speed proportional to the range error, the thesis's rudder law."""

    def __init__(self, gain_per_s: float = 0.4) -> None:
        self.gain = gain_per_s
        self.last_speed = 1.543

    def command(self, fix, r_radps: float, leader_psi_rad: float):
        if fix is None:
            return self.last_speed, 10.0 * r_radps
        u = min(max(1.543 + self.gain * (fix.range_m - 10.0), 1.0), 2.0)
        self.last_speed = u
        b = math.remainder(fix.bearing_rad, 2 * math.pi)
        return u, -5.0 * b + 10.0 * r_radps


def fly(law) -> shoal.Run:
    sim = shoal.Sim(shoal.Scenario.preset("thesis"))
    leader, follower = sim.vehicles.index("leader"), sim.vehicles.index("follower")
    while True:
        m = sim.measurements("follower")  # this step's fix, if the leader is in the fan
        fix = m.fixes[0] if m.fixes else None
        s = sim.states()
        speed, rudder = law.command(fix, s["r_radps"][follower], s["psi_rad"][leader])
        sim.set_command("follower", speed_mps=speed, rudder_rad=rudder)
        if sim.step() is not None:
            return sim.finish()


def row(name: str, run: shoal.Run) -> dict:
    f = run.summary["followers"][0]
    a = f["after_convergence"] or {}
    speed = run.trace.column("speed_mps")[1::2]
    changes = sum(abs(x - y) for x, y in zip(speed[1:], speed[:-1]))
    return {
        "law": name,
        "converged_s": f["time_to_converge_s"],
        "range_rms_error_m": a.get("range_rms_error_m"),
        "slot_error_rms_m": a.get("slot_error_rms_m"),
        "speed_travel_m_s": changes,
    }


def main(argv=None) -> list:
    rows = [
        row("built-in thesis follower", shoal.run("thesis")),
        row("thesis law in Python", fly(ThesisLaw())),
        row("smooth law in Python", fly(SmoothLaw())),
    ]
    print(f"{'law':26} {'converged s':>11} {'range RMS m':>11} {'slot RMS m':>10} {'speed travel m/s':>16}")
    for r in rows:
        print(f"{r['law']:26} {r['converged_s']:11.2f} {r['range_rms_error_m']:11.4f} "
              f"{r['slot_error_rms_m']:10.4f} {r['speed_travel_m_s']:16.1f}")
    return rows


if __name__ == "__main__":
    main()
