"""Ctrl-C stops a long run, a long step and a sweep (the GIL is released
while they run, and they read Python's signal flag as they go)."""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import pytest

PROGRAMS = {
    "run": "shoal.run(shoal.Scenario.preset('fleet-1000').set('simulation.duration_s', 3000), trace=False)",
    "step": "shoal.Sim(shoal.Scenario.preset('fleet-1000').set('simulation.duration_s', 3000)).step(10**9)",
    "small-step": "s = shoal.Sim(shoal.Scenario.preset('thesis').set('simulation.duration_s', 1e6)); "
    "s.set_command('leader', speed_mps=1.0); s.step(10**12)",
    "sweep": "shoal.sweep('thesis', vary={'current.north': '0:0.3:200000'}, allow_large=True, progress=False)",
}


@pytest.mark.parametrize("what", sorted(PROGRAMS))
def test_ctrl_c_stops_it(what):
    code = f"import shoal, sys\nprint('started', flush=True)\n{PROGRAMS[what]}\nprint('finished', flush=True)\n"
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "started"
        time.sleep(1.5)  # well into the work
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=20)
        took = time.monotonic() - sent
    finally:
        p.kill()
    assert "KeyboardInterrupt" in err, err
    assert "finished" not in out
    assert took < 5.0, took
