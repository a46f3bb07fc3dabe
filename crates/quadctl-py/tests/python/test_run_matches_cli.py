"""`quadctl.run` gives the CLI's metrics.json and trace.csv, number for number, and its
timing.json's shape and counts."""

import csv
import json
import math
import subprocess

import numpy as np
import pytest

import quadctl

CASES = [
    ("circle", None, {}),
    ("stretches", None, {}),
    ("circle", "backstepping", {"plant.mass_scale": 1.3}),
]


def cli_command(quadctl_bin, name, controller, values, out):
    cmd = [str(quadctl_bin), "run", name, "--out", str(out)]
    if controller:
        cmd += ["--controller", controller]
    for key, value in values.items():
        cmd += ["--set", f"{key}={value}"]
    return subprocess.run(cmd, capture_output=True, text=True)


def cli_run(quadctl_bin, name, controller, values, out):
    done = cli_command(quadctl_bin, name, controller, values, out)
    assert done.returncode == 0, done.stderr
    with open(out / "metrics.json") as f:
        metrics = json.load(f)
    with open(out / "timing.json") as f:
        timing = json.load(f)
    with open(out / "trace.csv", newline="") as f:
        rows = list(csv.reader(f))
    return metrics, timing, rows[0], rows[1:]


@pytest.mark.parametrize("name,controller,values", CASES)
def test_metrics_and_trace_equal_the_cli(quadctl_bin, tmp_path, name, controller, values):
    cli_metrics, cli_timing, header, rows = cli_run(quadctl_bin, name, controller, values, tmp_path)
    sc = quadctl.Scenario.load(name).with_values(values)
    run = quadctl.run(sc, controller=controller)

    assert run.termination == cli_metrics["termination"] == {"kind": "completed"}
    assert run.metrics["controller"] == (controller or "mpc-hinf")
    assert run.metrics == cli_metrics
    # timing.json: measured wall-clock times differ from run to run; what was timed does not.
    assert run.timing.keys() == cli_timing.keys()
    assert run.timing["timed_updates"] == cli_timing["timed_updates"]
    assert run.timing["control_time_us"].keys() == cli_timing["control_time_us"].keys()
    assert run.timing["control_time_us"]["position"]["median"] > 0

    assert header == quadctl.TRACE_COLUMNS
    assert list(run.trace) == header
    columns = np.array([[float(v) for v in row] for row in rows]).T
    for name_, column in zip(header, columns):
        got = run.trace[name_]
        assert got.dtype == np.float64 and got.shape == column.shape, name_
        # trace.csv holds shortest round-trip numbers: equal bit for bit.
        np.testing.assert_array_equal(got, column, err_msg=name_)


def test_the_trace_follows_log_every():
    run = quadctl.run(quadctl.Scenario.load("circle").with_values({"duration_s": 1.0, "simulation.log_every": 7}))
    t = run.trace["t_s"]
    # 1001 plant rows: every 7th (0, 7, …, 994) and the last (1000).
    assert len(t) == 144
    assert t[-1] == 1.0
    assert math.isclose(t[1], 0.007)


def test_a_diverging_run_returns_its_termination():
    sc = quadctl.Scenario.load("circle").with_values({"termination.max_position_error_m": 0.01})
    run = quadctl.run(sc)
    assert run.termination["kind"] == "diverged"
    assert run.termination["reason"] == "position"
    assert run.termination["t_s"] == 0.0
    assert run.metrics["termination"] == run.termination
    assert len(run.trace["t_s"]) >= 1


def test_a_run_cut_short_has_the_rows_of_the_cli_trace(quadctl_bin, tmp_path):
    # Five times the mass: the vehicle falls and the run stops at t = 4.631 s, between two
    # logged rows (every 7th): the trace ends with the last row, as trace.csv does.
    values = {"plant.mass_scale": 5.0, "simulation.log_every": 7}
    done = cli_command(quadctl_bin, "circle", None, values, tmp_path)
    assert done.returncode != 0 and "diverged" in done.stderr, done.stderr
    with open(tmp_path / "trace.csv", newline="") as f:
        rows = list(csv.reader(f))[1:]
    with open(tmp_path / "metrics.json") as f:
        cli_metrics = json.load(f)
    run = quadctl.run(quadctl.Scenario.load("circle").with_values(values))
    assert run.termination["kind"] == "diverged" and run.termination["t_s"] > 4.0
    assert run.metrics == cli_metrics
    columns = np.array([[float(v) for v in row] for row in rows]).T
    assert len(rows) < 40001 // 7
    for name, column in zip(quadctl.TRACE_COLUMNS, columns):
        got = run.trace[name]
        assert got.flags["C_CONTIGUOUS"], name
        np.testing.assert_array_equal(got, column, err_msg=name)


def test_trace_frame_is_a_dataframe_of_the_trace():
    pandas = pytest.importorskip("pandas")
    run = quadctl.run(quadctl.Scenario.load("circle").with_values({"duration_s": 2.0}))
    frame = run.trace_frame()
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns) == quadctl.TRACE_COLUMNS
    np.testing.assert_array_equal(frame["z_m"].to_numpy(), run.trace["z_m"])


@pytest.mark.parametrize(
    "controller,values",
    [
        ("se3", {}),
        ("se3", {"controller.se3.inner": "indi", "controller.se3.feedforward": "flatness"}),
        ("px4", {}),
        ("px4", {"controller.px4.rate": "indi"}),
    ],
)
def test_the_baselines_run_from_python_as_from_the_cli(quadctl_bin, tmp_path, controller, values):
    # The kind first, so that its own keys can be set (as `--controller` does on the CLI).
    values = {"duration_s": 3.0, "controller.kind": controller, **values}
    cli_metrics, _, header, rows = cli_run(quadctl_bin, "circle-rotors", controller, values, tmp_path)
    sc = quadctl.Scenario.load("circle-rotors").with_values(values)
    run = quadctl.run(sc, controller=controller)
    assert run.termination == {"kind": "completed"}
    assert run.metrics["controller"] == controller
    assert run.metrics == cli_metrics
    # The controller's own columns follow the plant's: flat outputs, wrench (and INDI's ω̇_f).
    assert list(run.trace) == header
    assert header[: len(quadctl.TRACE_COLUMNS)] == quadctl.TRACE_COLUMNS
    assert "az_ref_m_s2" in header and "tau_z_cmd_n_m" in header
    assert ("alpha_f_x_rad_s2" in header) == ("indi" in values.values())
    columns = np.array([[float(v) for v in row] for row in rows]).T
    for name_, column in zip(header, columns):
        np.testing.assert_array_equal(run.trace[name_], column, err_msg=name_)
