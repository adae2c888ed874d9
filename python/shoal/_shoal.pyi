"""Type stubs of shoal's Rust extension module (use it through ``shoal``)."""

from os import PathLike
from pathlib import Path
from typing import Any, Callable, Dict, List, Literal, Mapping, Optional, Protocol, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

StopReason = Literal["mission-complete", "time-limit"]
ScenarioLike = Union["Scenario", str, PathLike[str]]
VehicleRef = Union[str, int]
Progress = Union[None, bool, Callable[[int, int], Any]]

class Scenario:
    """A scenario: where it came from (a preset, a file, text), the overrides
    set on it, and the scenario they make, validated.

    Make one with ``Scenario.preset("thesis")``, ``Scenario.load(path)`` or
    ``Scenario.from_toml(text)``; change any key with ``.set(key, value)``, as
    ``--set KEY=VALUE`` does on the command line. Every change is checked at
    once: a bad key or value raises ``shoal.ScenarioError`` with the command
    line's one-line message, and leaves the scenario as it was.
    """

    @staticmethod
    def preset(name: str) -> "Scenario":
        """The built-in scenario with this name (see ``Scenario.presets()``)."""
    @staticmethod
    def load(path: Union[str, PathLike[str]]) -> "Scenario":
        """The scenario in a TOML file. A file without a ``name`` key is named
        after its file name (its output directory ``out/<name>``). Raises
        ``FileNotFoundError`` for a missing file."""
    @staticmethod
    def from_toml(text: str, name: str = "scenario", source: str = "<string>") -> "Scenario":
        """A scenario from TOML text. ``name`` is its name when the text has
        none; ``source`` names the text in error messages."""
    @staticmethod
    def presets() -> Dict[str, str]:
        """The built-in scenarios: name to a line on what each is."""
    def set(self, key: Union[str, Mapping[str, Any]], value: Any = None) -> "Scenario":
        """Sets a key by its dotted path, as ``--set KEY=VALUE`` does, and
        returns the scenario (changed in place, so that calls chain).

        ``value`` is a bool, int, float, str, list or dict (a str is a string,
        not TOML text). Given one ``"KEY=VALUE"`` text instead, the value is
        read as the command line reads it (TOML, or a bare word as a string).
        Given a mapping of keys to values, sets them all at once, as several
        ``--set`` on one command line do: checked together, so that keys
        which only agree with each other (every vehicle's ``model.kind``)
        change in one call. A bad key or value raises ``shoal.ScenarioError``
        and changes nothing.
        """
    def unset(self, key: str) -> "Scenario":
        """Removes a key or a whole table by its dotted path (from the text
        and from any ``.set()`` of it or inside it), e.g.
        ``unset("vehicles.follower.tracker")``, and returns the scenario.
        Raises ``KeyError`` if there is no such key."""
    def get(self, key: str) -> Any:
        """The value at a dotted key of the scenario as it runs (after the
        overrides, formations expanded), e.g. ``get("current.north")``.
        Raises ``KeyError`` if there is none."""
    def to_toml(self) -> str:
        """The scenario as it runs, as TOML: what a run writes as its
        ``scenario.toml``."""
    def check(self) -> Dict[str, Any]:
        """Builds the scenario without running it (``shoal check``): raises
        ``shoal.ScenarioError`` for a problem only the build finds, else
        returns ``vehicles``, ``dt_s``, ``max_steps``, ``record_every``,
        ``trace_rows``, ``trace_memory_bytes``, ``trace_csv_bytes``."""
    def copy(self) -> "Scenario":
        """A copy, to change without changing this one."""
    @property
    def name(self) -> str:
        """The scenario's name (its output directory ``out/<name>``)."""
    @property
    def source(self) -> str:
        """Where it came from, as error messages name it (``preset thesis``, a path)."""
    @property
    def vehicles(self) -> List[str]:
        """The vehicles' names, in order (formations expanded)."""
    @property
    def followers(self) -> List[str]:
        """The followers' names (vehicles with a target), in order."""
    @property
    def overrides(self) -> List[str]:
        """The overrides set, as ``KEY=VALUE`` texts."""
    def __eq__(self, other: object) -> bool: ...

class Table:
    """A table in Arrow memory: a run's trace or detections, a sweep's runs,
    or their statistics across seeds.

    Read it with any Arrow library, without a copy: ``pyarrow.table(t)``,
    ``polars.DataFrame(t)`` (``polars.from_arrow(t)`` gives a struct Series),
    ``pandas.DataFrame.from_arrow(t)``, or ``t.to_pyarrow()``,
    ``t.to_polars()``, ``t.to_pandas()``; ``t.column(name)`` gives one column
    as a NumPy array.
    """

    def __arrow_c_stream__(self, requested_schema: Optional[object] = None) -> object:
        """The Arrow PyCapsule stream of the table (its buffers, not a copy)."""
    def __arrow_c_schema__(self) -> object:
        """The Arrow PyCapsule schema of the table."""
    @property
    def column_names(self) -> List[str]:
        """The column names, in order."""
    @property
    def num_rows(self) -> int:
        """The number of rows."""
    def __len__(self) -> int: ...
    def column(self, name: str) -> Union[npt.NDArray[Any], List[Optional[str]]]:
        """One column as a NumPy array (a copy): numbers as ``float64`` with
        nulls as NaN (whole numbers as ``int64`` when none is null), bools as
        ``bool``, text as a list of ``str`` (None for nulls)."""
    def to_pyarrow(self) -> Any:
        """The table as a ``pyarrow.Table`` (no copy)."""
    def to_polars(self) -> Any:
        """The table as a ``polars.DataFrame``."""
    def to_pandas(self) -> Any:
        """The table as a ``pandas.DataFrame``."""
    def seed_stats(self, metrics: Optional[Sequence[str]] = None) -> "Table":
        """For a sweep's table: the mean and spread across seeds at each point
        of the grid: the varied keys (the seed left out), ``runs``, ``ok``
        (runs that ran to their end), and per metric ``<metric>.mean``,
        ``<metric>.sd`` (sample standard deviation; null below two values)
        and ``<metric>.n``. ``metrics`` names the columns (default: every
        numeric metric)."""

class Run:
    """A finished run: its summary, its trace and detections as Arrow
    tables, and ``save(dir)`` to write the run directory ``shoal run``
    writes."""

    @property
    def summary(self) -> Dict[str, Any]:
        """The summary, as ``summary.json`` holds it (a new dict each time)."""
    @property
    def trace(self) -> Table:
        """The trace: one row per vehicle per recorded step, the columns of
        ``trace.csv`` (empty cells as nulls)."""
    @property
    def detections(self) -> Table:
        """Every detection of every recorded ping, the columns of
        ``detections.csv`` (no rows without an fls sonar)."""
    @property
    def scenario(self) -> Scenario:
        """The scenario as run (``output.record_every`` the trace's interval)."""
    @property
    def stop_reason(self) -> StopReason:
        """Why it stopped."""
    @property
    def steps(self) -> int:
        """Steps taken."""
    @property
    def end_time_s(self) -> float:
        """Simulated time at the end, s."""
    @property
    def vehicles(self) -> List[str]:
        """Vehicle names, in arena order."""
    def save(
        self, dir: Union[str, PathLike[str]], plots: bool = True, html: bool = False, mcap: bool = False
    ) -> Path:
        """Writes the run directory ``shoal run`` writes (``trace.csv``,
        ``detections.csv``, ``summary.json``, ``scenario.toml``, the plots,
        ``report.html`` with ``html=True``, ``run.mcap`` with ``mcap=True``),
        staged then moved into place; ``dir`` is replaced only if empty,
        absent or a run directory shoal wrote (else ``shoal.OutputError``).
        Returns the directory (a ``pathlib.Path``)."""

class Pose:
    """A vehicle's pose: position, heading with its cosine and sine as the
    core computes them, yaw rate, pitch."""

    @property
    def x_m(self) -> float:
        """North, m."""
    @property
    def y_m(self) -> float:
        """East, m."""
    @property
    def z_m(self) -> float:
        """Depth, m, positive down (0 without a vertical plane)."""
    @property
    def psi_rad(self) -> float:
        """Heading, rad, clockwise from north (not wrapped)."""
    @property
    def cos_psi(self) -> float:
        """cos(psi), as the core computes it."""
    @property
    def sin_psi(self) -> float:
        """sin(psi), as the core computes it."""
    @property
    def r_radps(self) -> float:
        """Yaw rate, rad/s."""
    @property
    def theta_rad(self) -> float:
        """Pitch, rad, positive nose up."""

class Situation:
    """What a vehicle knows when its controller decides a step's command."""

    @property
    def t_s(self) -> float:
        """The time at the step's start, s."""
    @property
    def dt_s(self) -> float:
        """The step, s."""
    @property
    def own(self) -> Pose:
        """Where the vehicle believes it is."""
    @property
    def estimate(self) -> Estimate:
        """Its estimator's estimate of its target."""
    @property
    def target(self) -> Optional[Pose]:
        """Its target's true pose (what the appendix's speed law reads; None
        without a target)."""

class Controller(Protocol):
    """A controller written in Python: ``command(situation)`` returns
    ``(speed_mps, rudder_rad)`` or ``(speed_mps, rudder_rad, stern_rad)``."""

    def command(self, situation: Situation) -> Tuple[float, ...]: ...

ControllerLike = Union[Controller, Callable[[], Controller]]

def run(
    scenario: ScenarioLike,
    every: Optional[int] = None,
    trace: bool = True,
    controllers: Optional[Mapping[str, ControllerLike]] = None,
) -> Run:
    """Runs a scenario to its end, as ``shoal run`` does, and returns the
    ``Run``. ``scenario`` is a ``Scenario``, a preset name or a scenario file.
    ``every`` records every Nth step in the trace (the scenario's
    ``output.record_every`` unless given); ``trace=False`` keeps only the
    summary. ``controllers`` flies vehicles (by name) with controllers
    written in Python instead of their own pilots. The GIL is released while
    it runs; Ctrl-C stops it. Raises ``shoal.ScenarioError`` for a scenario
    that does not build, ``shoal.Diverged`` for a simulation that blows up,
    and what a controller raised."""

class Fix:
    """An exact relative fix of a vehicle (the gate and ideal sensors)."""

    @property
    def target(self) -> str:
        """The vehicle seen."""
    @property
    def range_m(self) -> float:
        """Range, m."""
    @property
    def bearing_rad(self) -> float:
        """Bearing off the observer's heading, rad, clockwise, not wrapped."""
    @property
    def dx_m(self) -> float:
        """Target minus observer, north, m."""
    @property
    def dy_m(self) -> float:
        """Target minus observer, east, m."""

class Measurements:
    """A step's measurements of one vehicle's sensor."""

    @property
    def delivered(self) -> bool:
        """Whether the sensor delivered in this step."""
    @property
    def t_s(self) -> float:
        """When they were taken, s."""
    @property
    def fixes(self) -> List[Fix]:
        """Exact fixes of named vehicles (the gate and ideal sensors)."""
    @property
    def detections(self) -> npt.NDArray[np.void]:
        """An fls sonar's detections: a structured array with fields
        ``range_m``, ``bearing_rad``, ``intensity_db``."""

class Estimate:
    """A follower's estimate of its target, from its own sensor and estimator."""

    @property
    def contact(self) -> str:
        """``none``, ``direct``, ``unseen``, ``tentative``, ``tracking``, ``coasting``, ``no-track``."""
    @property
    def range_m(self) -> Optional[float]:
        """The range the follower steers by, m (None without a contact)."""
    @property
    def bearing_rad(self) -> Optional[float]:
        """The bearing it steers by, rad, off its heading (None without)."""
    @property
    def dx_m(self) -> Optional[float]:
        """Target minus follower, north, m."""
    @property
    def dy_m(self) -> Optional[float]:
        """Target minus follower, east, m."""
    @property
    def state(self) -> Optional[Tuple[float, float, float, float]]:
        """A tracker's world estimate: ``(x_m, y_m, vx_mps, vy_mps)``."""
    @property
    def lost(self) -> bool:
        """Not measured for longer than the estimator coasts."""

class Sim:
    """A run stepped from Python.

    ``measurements(name)`` and ``estimate(name)`` run the current step's
    sense and estimate stages and give what the vehicle's own sensor and
    estimator make of the scene; ``set_command(name, ...)`` flies the
    vehicle from then on with the caller's command; ``step()`` runs the rest
    of the step. Every step is recorded as ``shoal.run`` records it, so
    ``finish()`` gives the same trace and summary.
    """

    def __init__(self, scenario: ScenarioLike, every: Optional[int] = None) -> None: ...
    def step(self, n: int = 1) -> Optional[StopReason]:
        """Takes ``n`` steps; returns None while the run goes on, else why it
        stopped (and takes no step once it has). Raises ``shoal.Diverged`` if
        a state blows up. A long ``step(n)`` releases the GIL and stops at
        Ctrl-C."""
    @property
    def t(self) -> float:
        """Simulated time now, s (the start of the next step)."""
    @property
    def steps(self) -> int:
        """Steps taken."""
    @property
    def dt(self) -> float:
        """The step, s."""
    @property
    def max_steps(self) -> int:
        """The step limit."""
    @property
    def done(self) -> bool:
        """Whether the run has stopped."""
    @property
    def stop_reason(self) -> Optional[StopReason]:
        """Why the run stopped (None while it goes on)."""
    @property
    def vehicles(self) -> List[str]:
        """The vehicles' names, in arena order (index = row of ``states()``)."""
    @property
    def scenario(self) -> Scenario:
        """The scenario being run."""
    def states(self) -> npt.NDArray[np.void]:
        """Every vehicle's state now: a structured array, one record per
        vehicle, fields ``x_m``, ``y_m``, ``psi_rad``, ``v_mps``, ``r_radps``."""
    def telemetry(self) -> npt.NDArray[np.void]:
        """What each vehicle computed in the last step: fields ``rudder_rad``,
        ``speed_mps``, ``range_m``, ``bearing_rad``, ``range_meas_m``,
        ``bearing_meas_rad``, ``range_est_m``, ``bearing_est_rad``,
        ``slot_x_m``, ``slot_y_m`` (NaN where none)."""
    def measurements(self, vehicle: VehicleRef) -> Measurements:
        """What ``vehicle``'s sensor delivers in the current step."""
    def estimate(self, vehicle: VehicleRef) -> Estimate:
        """``vehicle``'s estimate of its target in the current step."""
    def set_command(
        self, vehicle: VehicleRef, speed_mps: Optional[float] = None, rudder_rad: Optional[float] = None
    ) -> None:
        """Flies ``vehicle`` from now on with this command (positive rudder
        turns to port); either left out keeps its last value."""
    def set_controller(self, vehicle: VehicleRef, controller: Controller) -> None:
        """Flies ``vehicle`` from now on with ``controller``, called once a
        step with its ``Situation``."""
    def finish(self, early: bool = False) -> Run:
        """The run as ``shoal.run`` gives it. Before the run has stopped,
        raises unless ``early=True``."""

class Point:
    """One run of a ``Plan``: its index, id, values and seed, and its scenario."""

    @property
    def index(self) -> int: ...
    @property
    def id(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def values(self) -> Dict[str, Any]: ...
    @property
    def scenario(self) -> Scenario:
        """The run's scenario: the base with this point's values and seed."""
    def row(self, result: Union[Run, BaseException]) -> "Row":
        """This run's row of the table from its result: the ``Run`` of
        ``shoal.run(point.scenario, ...)``, or the ``shoal.Diverged`` or
        ``shoal.ScenarioError`` it raised."""

class Row:
    """One row of a sweep's table."""

    @property
    def run(self) -> int: ...
    @property
    def id(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def status(self) -> Literal["ok", "not-converged", "diverged", "invalid", "failed"]: ...
    @property
    def error(self) -> Optional[str]: ...
    @property
    def values(self) -> Dict[str, Any]: ...
    @property
    def metrics(self) -> Dict[str, Any]: ...

class Plan:
    """The plan of a sweep: every run of a scenario with some keys varied and
    several seeds, as ``shoal sweep`` makes it (the same runs, ids, table).

    ``vary`` maps a key to a list of values or a spec as ``--vary`` writes
    it (``"a,b,c"``, ``"start:stop:count"``, ``"uniform(low,high)*N"``,
    ``"normal(mean,std_dev)*N"``). ``plan.run()`` runs it in Rust threads;
    ``plan.points`` run anywhere, put back with ``plan.table(rows)``.
    """

    def __init__(
        self,
        scenario: ScenarioLike,
        vary: Optional[Mapping[str, Any]] = None,
        seeds: int = 1,
        draw_seed: Optional[int] = None,
        allow_large: bool = False,
    ) -> None: ...
    @property
    def keys(self) -> List[str]: ...
    @property
    def draws_from_seed(self) -> bool: ...
    @property
    def points(self) -> List[Point]: ...
    @property
    def scenario(self) -> Scenario: ...
    def __len__(self) -> int: ...
    def __getitem__(self, i: int) -> Point: ...
    def table(self, rows: Sequence[Row]) -> Table:
        """The table of finished runs (any order, each run once)."""
    def run(
        self,
        jobs: Optional[int] = None,
        progress: Progress = None,
        controllers: Optional[Mapping[str, ControllerLike]] = None,
    ) -> Table:
        """Runs every point on ``jobs`` Rust threads (default: all cores), the
        GIL released, and returns the table. ``controllers`` as ``run``'s, one
        of each per run (a factory called, an object deep-copied). Ctrl-C
        stops it."""

class EnvCore:
    """The core of ``shoal.envs``: worlds whose followers ``agents`` are flown
    by agents, stepped per call (see ``shoal.envs`` for the observation,
    reward and settings)."""

    def __init__(
        self, scenario: ScenarioLike, agents: Sequence[str], worlds: int = 1, config: Optional[Dict[str, Any]] = None
    ) -> None: ...
    def reset(self, seeds: Sequence[int]) -> npt.NDArray[np.float32]: ...
    def step(
        self, actions: npt.NDArray[np.float64]
    ) -> Tuple[
        npt.NDArray[np.float32],
        npt.NDArray[np.float64],
        npt.NDArray[np.bool_],
        npt.NDArray[np.bool_],
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
    ]: ...
    def observation_bounds(self) -> Tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]: ...
    def action_bounds(self) -> Tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]: ...
    @staticmethod
    def observation_names() -> List[str]: ...
    def poses(self, i: int) -> npt.NDArray[np.float64]: ...
    @property
    def agents(self) -> List[str]: ...
    @property
    def worlds(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def config(self) -> Dict[str, Any]: ...
    @property
    def vehicles(self) -> List[str]: ...

def _panic_for_test(message: str) -> None: ...
