"""quadsmc from Python: scenarios, flights, step-by-step loops, Python controllers, sweeps.

The C++ library does the work (the extension ``_quadsmc``); this package gives it Python shapes:
results with NumPy columns, ``to_pandas()``, a temporary folder for sweeps. docs/python.md has the
guide; every function returns what the CLI writes for the same scenario.

    import quadsmc
    paper = quadsmc.Scenario.load("scenarios/paper.toml")
    for r in quadsmc.run(paper):
        print(r.name, r.status, r.metrics["windows"][0]["axes"]["x"]["rmse"])
"""

from __future__ import annotations

import os
import tempfile
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Union

import numpy as np

from ._quadsmc import Measurement, Reference, Scenario, ScenarioError
from . import _quadsmc

__all__ = [
    "ClosedLoop",
    "Measurement",
    "PythonController",
    "Reference",
    "Result",
    "Scenario",
    "ScenarioError",
    "run",
    "stability",
    "sweep",
    "tune",
]


class Result:
    """One finished flight: what ``quadsmc run`` writes for one controller.

    Attributes:
        name: the controller's name.
        law: the ``law`` column of metrics.csv ("asosmc", "pid", "python", ...).
        status: "completed" or "diverged".
        end_time: the last time flown [s] (the divergence time for a diverged run).
        divergence_reason: None, or "position_limit", "attitude_limit", "non_finite_state".
        message: "completed" or the CLI's "diverged at t = ... s: ..." line.
        metrics: this run's entry of metrics.json (windows, z_step, ...), as a dict.
        columns: the log's column names, those of the CLI's CSV, in its order.
        log: column name -> 1-D float64 array (views of one block; no per-row objects).
        wall_time_s: the flight's wall-clock time [s].
    """

    __slots__ = ("name", "law", "status", "end_time", "divergence_reason", "message", "metrics",
                 "columns", "log", "wall_time_s")

    def __init__(self, raw: Dict[str, Any]) -> None:
        metrics = raw["metrics"]
        self.metrics: Dict[str, Any] = metrics
        self.name: str = metrics["controller"]
        self.law: str = metrics["law"]
        self.status: str = metrics["status"]
        self.end_time: float = metrics["end_time"]
        divergence = metrics["divergence"]
        self.divergence_reason: Optional[str] = None if divergence is None else divergence["reason"]
        self.message: str = "completed" if divergence is None else divergence["message"]
        self.columns: List[str] = list(raw["columns"])
        self.log: Dict[str, np.ndarray] = raw["log"]
        for column in self.log.values():
            column.flags.writeable = False
        self.wall_time_s: float = raw["wall_time_s"]

    @property
    def completed(self) -> bool:
        """True when the flight reached its end."""
        return self.status == "completed"

    @property
    def divergence_time(self) -> Optional[float]:
        """The time of the divergence [s], None for a completed flight."""
        return None if self.completed else self.end_time

    @property
    def data(self) -> np.ndarray:
        """The log as one (columns, rows) array, row i the column ``columns[i]`` (a copy)."""
        return np.stack([self.log[c] for c in self.columns]) if self.columns else np.empty((0, 0))

    @property
    def rows(self) -> int:
        """The number of logged instants."""
        return len(self.log["t"]) if "t" in self.log else 0

    def __getitem__(self, column: str) -> np.ndarray:
        return self.log[column]

    def to_pandas(self) -> Any:
        """The log as a pandas DataFrame (one column per CSV column). Needs pandas."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the machine
            raise ImportError("Result.to_pandas() needs pandas (apt-get install python3-pandas)") \
                from e
        return pd.DataFrame({c: self.log[c] for c in self.columns})

    def __repr__(self) -> str:
        return (f"<quadsmc.Result {self.name}: {self.message}, {self.rows} rows x "
                f"{len(self.columns)} columns>")


class PythonController:
    """A Python controller with a name and an output kind (a bare callable works too).

    ``fn(measurement, reference)`` returns four numbers: with ``output="inputs"`` the thrust u1
    [N] and the torques u2, u3, u4 [N m]; with ``output="rotor_speeds"`` the rotor speeds w1..w4
    [rad/s], mapped through the vehicle's mixer. ``reset`` (optional) is called at every reset of
    the loop, for a controller with memory.
    """

    def __init__(self, fn: Callable[[Measurement, Reference], Sequence[float]],
                 name: str = "python", output: str = "inputs",
                 reset: Optional[Callable[[], None]] = None) -> None:
        if not callable(fn):
            raise TypeError(f"PythonController: fn must be callable, got {fn!r}")
        if output not in ("inputs", "rotor_speeds"):
            raise ValueError(f"PythonController: output = {output!r}, must be one of: "
                             "'inputs', 'rotor_speeds'")
        self.fn = fn
        self.name = name
        self.output = output
        self._reset = reset

    def __call__(self, measurement: Measurement, reference: Reference) -> Sequence[float]:
        return self.fn(measurement, reference)

    def reset(self) -> None:
        if self._reset is not None:
            self._reset()


ControllerLike = Union[str, Callable[[Measurement, Reference], Sequence[float]]]


def _scenario(scenario: Union[Scenario, str, "os.PathLike[str]"]) -> Scenario:
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, (str, os.PathLike)):
        return Scenario.load(scenario)
    raise TypeError("expected a quadsmc.Scenario or a scenario file path, got "
                    f"{type(scenario).__name__}")


def run(scenario: Union[Scenario, str],
        controllers: Optional[Iterable[ControllerLike]] = None) -> List[Result]:
    """Flies the scenario's controllers (or those named, or Python controllers), as ``quadsmc run``.

    ``controllers``: None for all the scenario's controllers, in file order; else a list whose
    items are controller names of the scenario or Python controllers (callables). Returns one
    Result per controller. The C++ flights run without the GIL (other Python threads go on).
    A diverged flight is a result (status "diverged"), not an exception.
    """
    return [Result(r) for r in _quadsmc._run(_scenario(scenario), controllers)]


class ClosedLoop:
    """One controller flying the scenario's plant, step by step (the C++ ClosedLoop's step API).

    ``controller``: a controller name of the scenario, or a Python controller (callable). The
    loop starts reset at the scenario's initial condition, t = 0 recorded.
    """

    def __init__(self, scenario: Union[Scenario, str], controller: ControllerLike) -> None:
        self._loop = _quadsmc._ClosedLoop(_scenario(scenario), controller)

    def step(self) -> bool:
        """Advances one control period; False once the flight has ended (completed or diverged)."""
        return self._loop.step()

    def run_until(self, t: float) -> bool:
        """Steps to the first control sample at or after ``t`` [s]; False once the flight has
        ended."""
        return self._loop.run_until(t)

    def reset(self, initial_state: Optional[Dict[str, Sequence[float]]] = None) -> None:
        """Back to t = 0: the scenario's initial condition, or ``initial_state`` (keys position,
        velocity, euler, euler_rates, body_rates, rotor_speeds; missing keys keep the scenario's
        values). The flight that follows is bit for bit a fresh loop's."""
        self._loop.reset(initial_state)

    def finish(self) -> Result:
        """Flies to the end (if not there yet) and returns the Result; the next step() starts a
        new flight from the scenario's initial condition."""
        return Result(self._loop.finish())

    @property
    def time(self) -> float:
        """The time of the last recorded instant [s]."""
        return self._loop.time

    @property
    def state(self) -> np.ndarray:
        """The plant's state at ``time`` (the plant's own layout, a copy)."""
        return self._loop.state

    @property
    def measurement(self) -> Measurement:
        """The true measurement of the state at ``time``."""
        return self._loop.measurement

    @property
    def finished(self) -> bool:
        return self._loop.finished

    @property
    def last_row(self) -> Dict[str, float]:
        """The last recorded log row, column name -> value (the CSV's columns)."""
        return self._loop.last_row


def _lanes(function: str, lanes: Union[int, str]) -> int:
    """The lane count of ``lanes=``: "auto" (0) or 1, 2, 4, 8, as the CLI's ``--lanes``."""
    if lanes == "auto":
        return 0
    if isinstance(lanes, int) and not isinstance(lanes, bool) and lanes in (1, 2, 4, 8):
        return lanes
    raise ValueError(f"{function}(lanes={lanes!r}): \"auto\", 1, 2, 4 or 8")


def sweep(scenario: Union[Scenario, str], out: Optional[str] = None, threads: int = 0,
          shard: Optional[str] = None,
          progress: Optional[Callable[[int, int], None]] = None,
          lanes: Union[int, str] = "auto") -> Dict[str, Any]:
    """Runs the scenario's Monte Carlo sweep ([sweep] table) as ``quadsmc sweep`` does.

    Returns summary.json as a dict. ``out``: the output folder (journal, samples.csv,
    summary.json, sweep.json; a rerun resumes it); None flies in a temporary folder, removed
    after. ``threads``: 0 for every core. ``progress(done, total)`` is called about twice a
    second. Ctrl-C (KeyboardInterrupt) stops it within a sample's time; with ``out`` the journal
    keeps what was finished and the next call resumes. ``lanes``: the flights a batch of SIMD
    lanes holds, "auto" (the widest this CPU runs), 1, 2, 4 or 8; never changes a result.
    """
    s = _scenario(scenario)
    if not isinstance(threads, int) or isinstance(threads, bool) or threads < 0:
        raise ValueError(f"sweep(threads={threads!r}): an integer >= 0 (0: every core)")
    n = _lanes("sweep", lanes)
    if out is None:
        with tempfile.TemporaryDirectory(prefix="quadsmc-sweep-") as tmp:
            return _quadsmc._sweep(s, tmp, threads, shard, progress, n)["summary"]
    return _quadsmc._sweep(s, str(out), threads, shard, progress, n)["summary"]


def stability(scenario: Union[Scenario, str], closed_loop: bool = True,
              reaching_tolerance: Optional[float] = None, delta1: Optional[float] = None,
              reduced_form: Optional[str] = None, integrator: Optional[str] = None,
              horizon: Optional[float] = None) -> Dict[str, Any]:
    """The stability analysis of the scenario's controllers: ``quadsmc stability --json`` as a
    dict (docs/stability.md). None keeps the CLI's default of each setting."""
    return _quadsmc._stability(_scenario(scenario), closed_loop, reaching_tolerance, delta1,
                               reduced_form, integrator, horizon)


def tune(scenario: Union[Scenario, str], out: Optional[str] = None,
         threads: Optional[int] = None, lanes: Union[int, str] = "auto") -> Dict[str, Any]:
    """Tunes the gains the scenario's [tune] table frees, as ``quadsmc tune`` does
    (docs/tuning.md), and returns tune.json as a dict.

    ``out``: the output folder (tune-setup.json, tuned.toml, tune.json, <controller>/history.csv;
    a rerun resumes it); None tunes in a temporary folder, removed after. ``threads``: None for
    tune.threads, 0 for every core; never changes a result. The C++ runs without the GIL; unlike
    a sweep, a tuning is not interrupted by Ctrl-C before it ends (kill it and rerun with the
    same ``out`` to resume). ``lanes``: a candidate's Monte Carlo samples per batch of SIMD
    lanes, as for ``sweep``; never changes a result.
    """
    s = _scenario(scenario)
    if threads is not None and (not isinstance(threads, int) or isinstance(threads, bool) or
                                threads < 0):
        raise ValueError(f"tune(threads={threads!r}): None or an integer >= 0 (0: every core)")
    n = _lanes("tune", lanes)
    if out is None:
        with tempfile.TemporaryDirectory(prefix="quadsmc-tune-") as tmp:
            return _quadsmc._tune(s, os.path.join(tmp, "tune"), threads, n)
    return _quadsmc._tune(s, str(out), threads, n)
