"""Python controllers (docs/extending.md §2): any object with update(t, measurement, reference)."""

import importlib.util
import pathlib

import numpy as np
import pytest

import quadctl

ROOT = pathlib.Path(__file__).resolve().parents[4]


def load_example():
    spec = importlib.util.spec_from_file_location(
        "python_controller", ROOT / "examples" / "python_controller.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def short_circle(seconds=1.0):
    return quadctl.Scenario.load("circle").with_values({"duration_s": seconds})


def test_the_example_flies_the_circle_and_reports_an_exception():
    load_example().main()


class Hover:
    """Constant hover thrust, no torque; records what it was given."""

    def __init__(self):
        self.calls = []
        self.resets = 0

    def reset(self, measurement):
        self.resets += 1
        assert measurement.t == 0.0

    def update(self, t, m, r):
        self.calls.append((t, m.position.copy(), r.position.copy(), r.snap.copy()))
        return {"thrust": 0.74 * 9.81, "torque": (0.0, 0.0, 0.0)}


def test_the_controller_sees_the_measurement_and_the_reference_each_period():
    c = Hover()
    run = quadctl.run(short_circle(0.1), controller=c)
    assert run.metrics["termination"]["kind"] == "completed"
    assert c.resets == 1
    # h_att = 1 ms: one call per plant step, t = 0 … 0.099 s.
    assert len(c.calls) == 100
    assert c.calls[0][0] == 0.0 and c.calls[-1][0] == pytest.approx(0.099)
    # The reference is the paper's circle: (r, 0, z_mean − z_amplitude) at t = 0, its snap
    # r ω⁴ along x.
    t0, p0, r0, s0 = c.calls[0]
    np.testing.assert_allclose(r0, [0.5, 0.0, 1.0], atol=1e-12)
    w = 2 * np.pi / 40.0
    np.testing.assert_allclose(s0, [0.5 * w**4, 0.0, -2.0 * w**4], rtol=1e-12)
    # The trace logs its thrust command.
    np.testing.assert_allclose(run.trace["thrust_cmd_n"], 0.74 * 9.81)
    assert run.metrics["controller"] == "python"


def test_measurement_arrays_are_views_made_fresh_and_read_only_objects():
    seen = {}

    class Peek(Hover):
        def update(self, t, m, r):
            if not seen:
                seen["q"] = m.attitude
                seen["eta"] = m.eta
                with pytest.raises(AttributeError):
                    m.position = np.zeros(3)
            return super().update(t, m, r)

    quadctl.run(short_circle(0.01), controller=Peek())
    # The circle starts yawed by 0.5 rad: q = (cos 0.25, 0, 0, sin 0.25).
    np.testing.assert_allclose(seen["q"], [np.cos(0.25), 0.0, 0.0, np.sin(0.25)], atol=1e-12)
    np.testing.assert_allclose(seen["eta"], [0.0, 0.0, 0.5], atol=1e-12)


def test_an_exception_ends_the_run_controller_error_with_the_message():
    class Raises(Hover):
        def update(self, t, m, r):
            if t >= 0.005:
                raise RuntimeError("boom at five")
            return super().update(t, m, r)

    run = quadctl.run(short_circle(0.1), controller=Raises())
    term = run.metrics["termination"]
    assert term["kind"] == "controller_error"
    assert term["t_s"] == pytest.approx(0.005)
    assert "RuntimeError: boom at five" in term["detail"]


def test_a_bad_return_value_is_a_controller_error_not_a_crash():
    class Bad(Hover):
        def update(self, t, m, r):
            return 3.0

    run = quadctl.run(short_circle(0.1), controller=Bad())
    assert run.metrics["termination"]["kind"] == "controller_error"
    assert "must return a dict" in run.metrics["termination"]["detail"]


def test_a_period_off_the_grid_and_rotor_speeds_on_the_ideal_plant_are_refused():
    class OffGrid(Hover):
        period_s = 0.0015

    with pytest.raises(quadctl.ScenarioError) as info:
        quadctl.run(short_circle(), controller=OffGrid())
    assert info.value.key == "controller.kind"
    assert "timing.plant_step_s" in str(info.value)

    class Mixer(Hover):
        commands = "rotor_speeds"

    with pytest.raises(quadctl.ScenarioError) as info:
        quadctl.run(short_circle(), controller=Mixer())
    assert 'plant.kind = "ideal"' in str(info.value) and "rotor speeds" in str(info.value)


def test_rotor_speeds_fly_the_rotor_plant():
    class Spin(Hover):
        commands = "rotor_speeds"

        def update(self, t, m, r):
            self.calls.append(m.rotor_speeds.copy())
            return {"rotor_speeds": tuple(m.rotor_speeds)}

    c = Spin()
    sc = quadctl.Scenario.load("circle-rotors").with_values({"duration_s": 0.05})
    run = quadctl.run(sc, controller=c)
    assert run.metrics["termination"]["kind"] in ("completed", "diverged")
    assert len(c.calls) == 50 and np.all(c.calls[0] > 0)


def test_a_kind_word_still_selects_a_built_in_controller():
    run = quadctl.run(short_circle(0.1), controller="backstepping")
    assert run.metrics["controller"] == "backstepping"
    with pytest.raises(TypeError):
        quadctl.run(short_circle(0.1), controller=3)
