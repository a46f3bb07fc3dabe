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
    camp = quadctl.Campaign.load("paper-mc")          # built-in name or campaign file path
    res = camp.run(jobs=2)                            # rayon inside, GIL released
    res.rows["ise_x"], res.summary                    # runs.csv columns, summary.json
    res = camp.run_ray(address=None, chunk=250)       # the same on Ray (pip install quadctl[ray])

A bad key or value raises :class:`ScenarioError` (a ``ValueError``) with ``key`` and ``rule``;
a bad campaign file :class:`CampaignFileError` (a ``ValueError``); a Rust panic (a bug) comes
back as ``RuntimeError``.
"""

from ._quadctl import (
    BUILTIN_SCENARIOS,
    TRACE_COLUMNS,
    Campaign,
    CampaignFileError,
    CampaignResult,
    Run,
    Scenario,
    ScenarioError,
    __version__,
    run,
)

__all__ = [
    "BUILTIN_SCENARIOS",
    "TRACE_COLUMNS",
    "Campaign",
    "CampaignFileError",
    "CampaignResult",
    "Run",
    "Scenario",
    "ScenarioError",
    "__version__",
    "run",
]
