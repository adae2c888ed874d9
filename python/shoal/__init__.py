"""shoal: formations of AUVs that keep station on each other with
forward-looking sonar, simulated in Rust and driven from Python.

    >>> import shoal
    >>> sc = shoal.Scenario.preset("thesis").set("current.north", 0.2)
    >>> run = shoal.run(sc)                      # as `shoal run thesis --set current.north=0.2`
    >>> run.summary["stop_reason"]
    'mission-complete'
    >>> trace = run.trace.to_polars()            # Arrow memory, no copy

- ``Scenario``: presets, files, TOML text; ``.set(key, value)`` as ``--set``.
- ``run(scenario)`` -> ``Run``: ``.summary``, ``.trace``, ``.detections``
  (``Table``: Arrow PyCapsule, read by pyarrow, polars, pandas), ``.save(dir)``.
- ``sweep(scenario, vary={...}, seeds=...)`` -> the runs table (``runs.csv``'s
  columns), run in Rust threads; ``seed_stats(table)`` the mean and spread
  across seeds; ``Plan`` and ``Point`` to spread a sweep over a cluster.
- ``Sim(scenario)``: step a run, read each vehicle's own measurements and
  estimate, fly any vehicle with ``set_command``; ``finish()`` -> ``Run``.
- ``run(scenario, controllers={"follower": MyLaw()})``, ``sweep(...,
  controllers=...)``, ``Sim.set_controller``: fly a vehicle with a controller
  written in Python (a ``command(situation)`` method, called each step).
- ``shoal.envs``: Gymnasium (``shoal/Follow-v0``, vectorised) and PettingZoo
  environments.
"""

from __future__ import annotations

from typing import Any, Callable, Dict, Iterable, Mapping, Optional, Sequence, Union

from . import errors
from ._shoal import (
    Estimate,
    Fix,
    Measurements,
    Plan,
    Point,
    Pose,
    Row,
    Run,
    Scenario,
    Sim,
    Situation,
    Table,
    __version__,
    run,
)
from .errors import (
    Diverged,
    InternalError,
    OutputError,
    ScenarioError,
    ShoalError,
    SweepError,
    TooLarge,
)

__all__ = [
    "Diverged",
    "Estimate",
    "Fix",
    "InternalError",
    "Measurements",
    "OutputError",
    "Plan",
    "Point",
    "Pose",
    "Row",
    "Run",
    "Scenario",
    "ScenarioError",
    "ShoalError",
    "Sim",
    "Situation",
    "SweepError",
    "Table",
    "TooLarge",
    "__version__",
    "errors",
    "presets",
    "run",
    "seed_stats",
    "sweep",
]

Progress = Union[None, bool, Callable[[int, int], Any]]
VarySpec = Union[str, int, float, bool, Sequence[Any]]


def presets() -> Dict[str, str]:
    """The built-in scenarios: name to a line on what each is (``shoal presets``)."""
    return Scenario.presets()


def sweep(
    scenario: Union[Scenario, str],
    vary: Optional[Mapping[str, VarySpec]] = None,
    *,
    seeds: int = 1,
    jobs: Optional[int] = None,
    draw_seed: Optional[int] = None,
    allow_large: bool = False,
    progress: Progress = None,
    controllers: Optional[Mapping[str, Any]] = None,
) -> Table:
    """Runs a scenario many times, as ``shoal sweep`` does, and returns the
    runs table: one row per run, the columns of ``runs.csv`` (``run``,
    ``run_id``, the varied keys, ``seed``, ``status``, ``error``, then every
    summary figure flattened, units in the names).

    ``vary`` maps a scenario key to its values: a list (``[0.0, 0.1]``) or a
    spec as ``--vary`` writes it (``"0:0.3:7"`` for 7 values from 0 to 0.3,
    ``"uniform(0,0.3)*100"``, ``"normal(10,2)*100"``). ``seeds`` repeats each
    point with seeds ``simulation.seed``, ``+ 1``, ...; ``jobs`` is the number
    of Rust threads (default: all cores), which run with the GIL released.
    ``progress``: None shows a bar on a terminal or in a notebook (tqdm's if
    installed), False none, or a callable ``progress(done, total)``. Ctrl-C
    stops the sweep. ``seed_stats(table)`` gives the mean and spread across
    seeds per point. ``controllers`` flies vehicles with controllers written in
    Python, as ``run`` takes them, one of each per run: a factory (a class) is
    called for each run, an object is deep-copied; a run whose controller
    raised has the status ``failed`` and the exception in ``error``.
    """
    plan = Plan(scenario, dict(vary or {}), seeds, draw_seed, allow_large)
    return plan.run(jobs=jobs, progress=progress, controllers=dict(controllers) if controllers else None)


def seed_stats(table: Table, metrics: Optional[Iterable[str]] = None) -> Table:
    """The mean and spread across seeds at each point of a sweep's grid: one
    row per point (the varied keys, the seed left out), ``runs``, ``ok`` (runs
    that ran to their end), and per metric ``<metric>.mean``, ``<metric>.sd``
    (the sample standard deviation; null below two runs) and ``<metric>.n``.
    ``metrics`` names the columns (default: every numeric metric)."""
    return table.seed_stats(list(metrics) if metrics is not None else None)
