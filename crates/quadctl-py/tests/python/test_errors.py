"""Bad input is a ScenarioError (a ValueError) or a TypeError naming the key, never a crash."""

import math

import numpy as np
import pytest

import quadctl
from quadctl import ScenarioError


@pytest.fixture(scope="module")
def circle():
    return quadctl.Scenario.load("circle")


def test_scenario_error_is_a_value_error():
    assert issubclass(ScenarioError, ValueError)


@pytest.mark.parametrize(
    "values,key,rule",
    [
        ({"plant.mas_scale": 1.3}, "plant.mas_scale", "unknown field `mas_scale`"),
        ({"plant.mass_scale": -1.0}, "plant.mass_scale", "must be > 0"),
        ({"plant.mass_scale": "1.3"}, "plant.mass_scale", 'invalid type: string "1.3"'),
        ({"plant.mass_scale": math.nan}, "plant.mass_scale", "must be a finite number, got NaN"),
        ({"plant.mass_scale": math.inf}, "plant.mass_scale", "must be a finite number"),
        ({"initial.position_m": [0.0, 0.0]}, "initial.position_m", "invalid length 2"),
        ({"initial.position_m": [0.0, 0.0, "x"]}, "initial.position_m[2]", "invalid type: string"),
        ({"disturbance[9].value": 1.0}, "disturbance[9].value", "index 9 is out of range"),
        ({"plant": 3}, "plant", "must be a table, got integer"),
        ({"controller.kind": "foo"}, "controller.kind", "unknown variant `foo`"),
        ({"controller.hinf.w1": -2.0}, "controller.hinf.w1", "must be > 0, got -2"),
        ({"a=b": 1}, "a=b", "is not a dotted key path"),
        ({"plant..mass_scale": 1.0}, "plant..mass_scale", "is not a dotted key path"),
    ],
)
def test_bad_values_name_the_key(circle, values, key, rule):
    with pytest.raises(ScenarioError) as info:
        circle.with_values(values)
    err = info.value
    if key is not None:
        assert err.key == key
        assert key in str(err)
    assert rule in err.rule
    assert rule in str(err)


@pytest.mark.parametrize(
    "value,what",
    [(None, "None"), (object(), "object"), ({1: 2}, "keys must be strings"), (2**70, "64 bits")],
)
def test_values_without_a_toml_form_are_type_errors_naming_the_key(circle, value, what):
    with pytest.raises(TypeError, match=r"^plant\.mass_scale") as info:
        circle.with_values({"plant.mass_scale": value})
    assert what in str(info.value)


def test_a_key_that_is_not_a_string_is_a_type_error(circle):
    with pytest.raises(TypeError, match="key must be a str"):
        circle.with_values({1: 2.0})


def test_numpy_values_are_taken_as_their_python_values(circle):
    sc = circle.with_values({"plant.mass_scale": np.float32(1.25), "initial.position_m": np.zeros(3)})
    assert 'mass_scale = 1.25' in sc.to_toml()
    assert 'position_m = [0.0, 0.0, 0.0]' in sc.to_toml()


def test_unknown_controller_is_a_scenario_error(circle):
    with pytest.raises(ScenarioError) as info:
        quadctl.run(circle, controller="pid")
    assert info.value.key == "controller.kind"


def test_unknown_name_and_bad_files(tmp_path):
    with pytest.raises(ScenarioError, match="no built-in scenario") as info:
        quadctl.Scenario.load("no-such-scenario")
    assert info.value.key is None
    bad = tmp_path / "bad.toml"
    bad.write_text("name = \n")
    with pytest.raises(ScenarioError, match="TOML parse error") as info:
        quadctl.Scenario.load(bad)
    assert info.value.key is None
    missing = tmp_path / "m.toml"
    missing.write_text('name = "m"\nduration_s = 1.0\n')
    with pytest.raises(ScenarioError) as info:
        quadctl.Scenario.load(missing)
    # A required key missing at the top: no key to name, the rule names it (as the CLI says).
    assert info.value.key is None and info.value.rule == "missing field `path`"
    inner = tmp_path / "p.toml"
    inner.write_text('name = "p"\nduration_s = 1.0\n[path]\nkind = "pieces"\n')
    with pytest.raises(ScenarioError) as info:
        quadctl.Scenario.load(inner)
    # Inside a table the key is the table's.
    assert info.value.key == "path" and "`start_m` is required" in info.value.rule


def test_wrong_argument_types_are_type_errors(circle):
    with pytest.raises(TypeError):
        quadctl.Scenario.load(None)
    with pytest.raises(TypeError):
        circle.with_values([("plant.mass_scale", 1.0)])
    with pytest.raises(TypeError):
        quadctl.run("circle")


def test_a_rust_panic_is_a_runtime_error_and_the_interpreter_lives_on(circle):
    with pytest.raises(RuntimeError, match="internal error"):
        quadctl._quadctl._test_panic()
    assert quadctl.run(circle.with_values({"duration_s": 0.5})).termination == {"kind": "completed"}
