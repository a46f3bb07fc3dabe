"""Scenario: loading, overrides, TOML text, pickling."""

import pickle

import quadctl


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
