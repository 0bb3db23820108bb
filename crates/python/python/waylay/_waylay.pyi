"""Type stubs of waylay's extension module (units: SI, s, m, rad, m/s, rad/s, N m)."""

import os
from typing import Any, Callable, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

class WaylayError(Exception):
    """An error of waylay: the base of the others."""

class ScenarioError(WaylayError):
    """A scenario that is not accepted, with the command line's message."""

    file: str
    line: Optional[int]
    """1-based line of the offending value, None where the text has no place for it."""
    column: Optional[int]
    key: str
    """The key path (``robot.mass``), empty for the file as a whole."""
    message: str

class RunError(WaylayError):
    """A computation that failed: a run that diverged, a tune that tuned nothing."""

Value = Union[bool, int, float, str, Sequence[Any]]

def load(path: Union[str, "os.PathLike[str]"], /) -> Scenario:
    """Reads and validates a scenario file (TOML). FileNotFoundError if there is none,
    ScenarioError if it is not accepted."""

def loads(text: str, /, name: str = "<string>") -> Scenario:
    """Validates scenario text; ``name`` names it in messages."""

def merge(scenario: Scenario, parts: Sequence[str]) -> Campaign:
    """Joins the runs.csv texts of parts 0 to len(parts) - 1 of the scenario's campaign."""

class Scenario:
    """A scenario file, read and validated; immutable, pickles as its text."""

    @property
    def name(self) -> str: ...
    @property
    def file(self) -> str: ...
    @property
    def horizon(self) -> float:
        """The run's length (s)."""
    @property
    def parameters(self) -> list[tuple[str, float, float]]:
        """``[tune] params``: (name, min, max), in the order of a candidate's coordinates."""
    @property
    def cases(self) -> int:
        """The number of cases of the ``[sweep]`` campaign."""
    def to_toml(self) -> str: ...
    def with_values(self, values: Mapping[str, Value]) -> Scenario:
        """A new scenario with ``values`` set (keys as in the file, ``"controller.g1"``)."""
    def simulate(self) -> Run:
        """One run: the trace as numpy arrays and the summary of ``waylay simulate --json``."""
    def cost(
        self, x: npt.ArrayLike, below: Union[None, float, Sequence[Optional[float]]] = None
    ) -> Union[Optional[float], list[Optional[float]]]:
        """The tuning cost of a candidate (d,), or of each row of an (n, d) array; with
        ``below`` (one bound or one per row, as ``Optimizer.bounds()``), None where the cost is
        proven at least its bound. A call of at most a million integration steps runs on the
        calling thread (Ctrl-C is seen when it returns); a bigger one stops within a fraction of
        a second of Ctrl-C."""
    def tune(
        self,
        seed: Optional[int] = None,
        threads: Optional[int] = None,
        progress: Optional[Callable[[dict[str, Any]], None]] = None,
        executor: Any = None,
    ) -> TuneResult:
        """``waylay tune``, bit for bit with the same seed (default ``tune.seed``); with
        ``executor`` each generation is evaluated there."""
    def optimizer(self, seed: Optional[int] = None) -> Optimizer:
        """The tune's swarm as ask/tell."""
    def sweep(self, executor: Any = None, parts: Optional[int] = None) -> Campaign:
        """The ``[sweep]`` campaign (``waylay sweep``), here or in parts on ``executor``."""
    def sweep_part(self, index: int, count: int) -> str:
        """Part ``index`` of ``count`` of the campaign, as runs.csv text."""

class Run:
    """One run: ``run["x"]`` is a trace column (numpy float64), ``run.summary`` a dict."""

    @property
    def trace(self) -> dict[str, npt.NDArray[np.float64]]: ...
    @property
    def summary(self) -> dict[str, Any]: ...
    @property
    def columns(self) -> list[str]: ...
    def __getitem__(self, name: str) -> npt.NDArray[np.float64]: ...
    def __len__(self) -> int: ...

class TuneResult:
    """A tune's outcome."""

    @property
    def best_cost(self) -> float: ...
    @property
    def gains(self) -> dict[str, float]: ...
    @property
    def history(self) -> npt.NDArray[np.float64]:
        """The best cost after each iteration, the initial swarm first."""
    @property
    def mean_history(self) -> npt.NDArray[np.float64]: ...
    @property
    def report(self) -> dict[str, Any]:
        """``waylay tune``'s result.json."""
    @property
    def scenario(self) -> Scenario:
        """The tuned scenario (tuned.toml)."""

class Optimizer:
    """The tune's swarm driven by ask/tell."""

    def ask(self) -> npt.NDArray[np.float64]:
        """The (n, d) positions to evaluate; (0, d) once done."""
    def bounds(self) -> npt.NDArray[np.float64]:
        """Each asked position's member's best cost (inf for the initial swarm)."""
    def tell(self, costs: Sequence[Optional[float]]) -> bool:
        """Their costs (inf for a failure, None for one proven at least its bound); whether done."""
    @property
    def done(self) -> bool: ...
    @property
    def iteration(self) -> int: ...
    @property
    def best_cost(self) -> float: ...
    @property
    def parameters(self) -> list[str]: ...
    def result(self) -> TuneResult:
        """Once done: the polish and the result, ``tune``'s."""

class Campaign:
    """A campaign's runs and summary."""

    @property
    def rows(self) -> dict[str, Any]:
        """runs.csv's columns: numpy arrays of numbers (NaN where absent), lists of str."""
    @property
    def summary(self) -> dict[str, Any]: ...
    @property
    def groups(self) -> list[dict[str, Any]]: ...
    @property
    def cases(self) -> int: ...
    def to_csv(self) -> str:
        """runs.csv's text, as ``waylay sweep --out`` writes it."""
    def __len__(self) -> int: ...
