"""Sensing from Python (docs/sensing.md): the seed, noise and latencies set like any key, the
controller's view and the IMU in the trace, the estimation error in the metrics."""

import numpy as np
import pytest

import quadctl
from quadctl import ScenarioError


def sensed(**values):
    base = {"duration_s": 2.0}
    base.update(values)
    return quadctl.Scenario.load("circle-rotors-sensed").with_values(base)


def test_the_seed_repeats_a_run_and_another_seed_changes_it():
    a = quadctl.run(sensed(**{"sensors.seed": 3}))
    b = quadctl.run(sensed(**{"sensors.seed": 3}))
    c = quadctl.run(sensed(**{"sensors.seed": 4}))
    assert a.termination == {"kind": "completed"}
    for name in ("x_est_m", "vz_est_m_s", "psi_est_rad", "r_est_rad_s", "gyro_x_rad_s", "acc_z_m_s2"):
        assert name in a.trace
        np.testing.assert_array_equal(a.trace[name], b.trace[name])
    assert not np.array_equal(a.trace["gyro_x_rad_s"], c.trace["gyro_x_rad_s"])
    # The sensing columns come after every other column; hovering, the accelerometer reads ≈ +g.
    assert list(a.trace)[-18] == "x_est_m"
    assert abs(np.median(a.trace["acc_z_m_s2"]) - 9.81) < 0.5
    e = a.metrics["estimation_error_rms"]
    assert 0 < e["position_m"] < 0.01 and 0 < e["attitude_rad"] < 0.01


def test_an_unsensed_run_has_neither_the_columns_nor_the_metric():
    run = quadctl.run(quadctl.Scenario.load("circle-rotors").with_values({"duration_s": 1.0}))
    assert "x_est_m" not in run.trace and "estimation_error_rms" not in run.metrics


def test_an_estimation_latency_delays_the_view_by_its_steps():
    run = quadctl.run(
        quadctl.Scenario.load("circle").with_values({"duration_s": 1.0, "latency.estimate_s": 0.005})
    )
    np.testing.assert_array_equal(run.trace["x_est_m"][5:], run.trace["x_m"][:-5])


@pytest.mark.parametrize(
    "values,key",
    [
        ({"sensors.imu.gyro_noise_density": -1.0}, "sensors.imu.gyro_noise_density"),
        ({"sensors.mocap.rate_hz": 300.0}, "sensors.mocap.rate_hz"),
        ({"latency.actuation_s": 0.0005}, "latency.actuation_s"),
        ({"sensors.mocap.dropout_prob": 1.0}, "sensors.mocap.dropout_prob"),
        ({"estimator.k_i": -1.0}, "estimator.k_i"),
    ],
)
def test_bad_sensing_values_name_the_key(values, key):
    with pytest.raises(ScenarioError) as info:
        sensed(**values)
    assert key in str(info.value)
