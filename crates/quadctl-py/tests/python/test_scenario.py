"""Scenario: loading (built-in names, files), overrides, read access, TOML text, pickling."""

import pathlib
import pickle

import pytest

import quadctl

try:
    from tomllib import loads as tomllib_loads  # Python >= 3.11
except ImportError:  # pragma: no cover
    tomllib_loads = None


def test_builtin_names_and_paths_load_the_same(tmp_path):
    by_name = quadctl.Scenario.load("circle")
    assert by_name.name == "circle" and by_name.controller == "mpc-hinf"
    assert set(quadctl.BUILTIN_SCENARIOS) >= {"circle", "stretches"}
    path = tmp_path / "c.toml"
    path.write_text(by_name.to_toml())
    for spec in (path, str(path)):
        assert quadctl.Scenario.load(spec).to_toml() == by_name.to_toml()


def test_with_values_sets_values_and_leaves_the_original_alone():
    base = quadctl.Scenario.load("circle")
    sc = base.with_values({"plant.mass_scale": 1.3, "controller.kind": "backstepping"})
    assert sc.controller == "backstepping" and base.controller == "mpc-hinf"
    assert "mass_scale = 1.3" in sc.to_toml() and "mass_scale = 1.3" not in base.to_toml()
    assert sc.overrides == [("plant.mass_scale", "1.3"), ("controller.kind", '"backstepping"')]
    # Later values win, as with repeated --set.
    again = sc.with_values({"plant.mass_scale": 0.7})
    assert "mass_scale = 0.7" in again.to_toml()


def test_to_toml_round_trips(tmp_path):
    sc = quadctl.Scenario.load("stretches").with_values({"disturbance[0].value": 0.5})
    path = tmp_path / "s.toml"
    path.write_text(sc.to_toml())
    assert quadctl.Scenario.load(path).to_toml() == sc.to_toml()


def test_a_scenario_pickles_with_its_overrides():
    sc = quadctl.Scenario.load("circle").with_values({"duration_s": 1.0})
    back = pickle.loads(pickle.dumps(sc))
    assert back.to_toml() == sc.to_toml() and back.overrides == sc.overrides
    assert quadctl.run(back).metrics == quadctl.run(sc).metrics


def test_builtin_and_from_file_never_mix_names_and_paths(tmp_path, monkeypatch):
    circle = quadctl.Scenario.builtin("circle")
    assert circle.to_toml() == quadctl.Scenario.load("circle").to_toml()
    stretches = quadctl.Scenario.builtin("stretches")
    # A file named like a built-in, in the working directory, holding another scenario.
    monkeypatch.chdir(tmp_path)
    pathlib.Path("circle").write_text(stretches.to_toml())
    assert quadctl.Scenario.from_file("circle").name == "stretches"
    assert quadctl.Scenario.from_file(pathlib.Path("circle")).name == "stretches"
    # A pathlib.Path given to load is a file too; a str stays a built-in name, as the CLI.
    assert quadctl.Scenario.load(pathlib.Path("circle")).name == "stretches"
    assert quadctl.Scenario.load("circle").name == "circle"
    assert quadctl.Scenario.builtin("circle").name == "circle"


def test_builtin_refuses_a_path_and_from_file_a_missing_file(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text(quadctl.Scenario.builtin("circle").to_toml())
    with pytest.raises(quadctl.ScenarioError, match="no built-in scenario") as info:
        quadctl.Scenario.builtin(str(path))
    assert info.value.key is None and "circle" in str(info.value)
    with pytest.raises(quadctl.ScenarioError, match="cannot read the file") as info:
        quadctl.Scenario.from_file(tmp_path / "stretches")
    assert info.value.key is None
    with pytest.raises(TypeError):
        quadctl.Scenario.from_file(3)


def test_read_access_by_dotted_key():
    sc = quadctl.Scenario.builtin("stretches").with_values(
        {"plant.mass_scale": 1.3, "disturbance[1].value": 0.25}
    )
    assert sc["plant.mass_scale"] == 1.3
    assert sc["disturbance[1].value"] == 0.25 and sc["disturbance.1.value"] == 0.25
    assert sc["controller.kind"] == "mpc-hinf"
    assert sc["simulation.log_every"] == 1 and type(sc["simulation.log_every"]) is int
    assert sc["initial.position_m"] == [0.0, 0.5, 0.5]  # as stretches.toml sets it
    assert isinstance(sc["plant"], dict) and sc["plant"]["mass_scale"] == 1.3
    # Every default is there, not only what the file sets.
    assert sc["duration_s"] == sc.to_dict()["duration_s"]
    assert "plant.mass_scale" in sc and "plant.mass_scael" not in sc


@pytest.mark.parametrize(
    "key", ["plant.mass_scael", "disturbance[99].value", "plant..mass_scale", "", "a=b"]
)
def test_reading_a_key_that_is_not_there_is_a_key_error_naming_it(key):
    sc = quadctl.Scenario.builtin("circle")
    with pytest.raises(KeyError) as info:
        sc[key]
    assert f"{key}: not a key of this scenario" in str(info.value)


def test_to_dict_is_the_scenario_as_toml_writes_it():
    sc = quadctl.Scenario.builtin("circle").with_values({"plant.mass_scale": 0.7})
    d = sc.to_dict()
    if tomllib_loads is not None:  # Python >= 3.11
        assert d == tomllib_loads(sc.to_toml())
    assert d["plant"]["mass_scale"] == 0.7 and d["name"] == "circle"
    # A fresh dict each time: editing it leaves the scenario alone.
    d["plant"]["mass_scale"] = 5.0
    assert sc["plant.mass_scale"] == 0.7
    # Every top-level key reads the same through [].
    assert all(sc[k] == v for k, v in sc.to_dict().items())
