"""quadctl: integral predictive / nonlinear H-infinity control of a quadrotor, from Python.

The same scenarios, keys, errors and results as the ``quadctl`` command::

    import quadctl
    sc = quadctl.Scenario.load("circle")              # built-in name or path to a TOML file
    sc = sc.with_values({"plant.mass_scale": 1.3})    # same keys and errors as --set
    run = quadctl.run(sc, controller="mpc-hinf")      # releases the GIL while it runs
    run.termination                                   # {"kind": "completed"} or with reason, t_s
    run.metrics["ise"]["x"]                           # metrics.json as a dict
    run.trace["x_m"]                                  # numpy arrays by trace.csv column
    run.trace_frame()                                 # a pandas DataFrame (needs pandas)

A bad key or value raises :class:`ScenarioError` (a ``ValueError``) with ``key`` and ``rule``;
a Rust panic (a bug) comes back as ``RuntimeError``.
"""

from ._quadctl import (
    BUILTIN_SCENARIOS,
    TRACE_COLUMNS,
    Run,
    Scenario,
    ScenarioError,
    __version__,
    run,
)

__all__ = [
    "BUILTIN_SCENARIOS",
    "TRACE_COLUMNS",
    "Run",
    "Scenario",
    "ScenarioError",
    "__version__",
    "run",
]
