"""Type stubs of the native module ``quadctl._quadctl`` (re-exported by ``quadctl``)."""

import os
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
#: The columns of ``trace.csv`` (and the keys of ``Run.trace``), in order.
TRACE_COLUMNS: List[str]
#: The names ``Scenario.load`` accepts besides paths.
BUILTIN_SCENARIOS: List[str]

class ScenarioError(ValueError):
    """A bad scenario key or value: the CLI's key and rule."""

    #: The dotted key path (``plant.mass_scale``, ``disturbance[2].value``), or None when the
    #: problem is with the file as a whole (unreadable, not TOML, unknown built-in name).
    key: Optional[str]
    #: What is wrong, with the offending value.
    rule: str

class Scenario:
    """A validated scenario. Immutable: ``with_values`` returns a new one. Picklable."""

    @staticmethod
    def load(name_or_path: Union[str, "os.PathLike[str]"]) -> "Scenario":
        """A built-in scenario by name (``"circle"``, ``"stretches"``) or a TOML file by path.

        Raises ScenarioError for an unknown name, an unreadable file or a bad key or value.
        """
    def with_values(self, values: Mapping[str, Any]) -> "Scenario":
        """A new scenario with ``{dotted key: value}`` set as ``--set KEY=VALUE`` would.

        Values are bool, int, float, str, list, tuple, dict (or numpy scalars and arrays);
        they are not converted (``"1.3"`` is a string). Raises ScenarioError for an unknown key
        or a value that breaks a rule, TypeError naming the key for None or a value with no
        TOML form.
        """
    def to_toml(self) -> str:
        """The scenario as TOML, every default written out (the CLI's ``scenario.toml``)."""
    @property
    def name(self) -> str: ...
    @property
    def controller(self) -> str:
        """``controller.kind``: ``"mpc-hinf"`` or ``"backstepping"``."""
    @property
    def overrides(self) -> List[Tuple[str, str]]:
        """The values set so far: (key, value as TOML text), in order."""

class Run:
    """The result of :func:`run`."""

    #: ``{"kind": "completed"}``, or ``{"kind": "diverged", "reason": "tilt" | "position" |
    #: "non_finite", "t_s": float, "detail": str}``.
    termination: Dict[str, Any]
    #: The contents of ``metrics.json`` (``metrics["ise"]["x"]``; termination included).
    metrics: Dict[str, Any]
    #: Column name (``TRACE_COLUMNS``) -> float64 array: the rows ``trace.csv`` holds. The
    #: arrays are views of one (rows, columns) array, strided by a row (use
    #: ``numpy.ascontiguousarray`` where contiguous memory is needed).
    trace: Dict[str, npt.NDArray[np.float64]]
    #: The scenario as run (with the ``controller`` given to ``run``).
    scenario: Scenario
    def trace_frame(self) -> Any:
        """The trace as a ``pandas.DataFrame``; ImportError if pandas is not installed."""

def run(scenario: Scenario, controller: Optional[str] = None) -> Run:
    """Runs ``scenario`` (with ``controller.kind = controller`` if given), GIL released.

    A run that diverges is returned (see ``Run.termination``), not raised. Raises
    ScenarioError for an unknown controller, RuntimeError if Rust panicked (a bug).
    """
