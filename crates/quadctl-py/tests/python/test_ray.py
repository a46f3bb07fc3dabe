"""Ray: a local 2-CPU cluster starts, and scenarios shipped to Ray tasks (pickled) run there
exactly as they run here. (Campaign.run_ray and its tests come with the campaign API.)"""

import sys

import pytest

import quadctl

ray = pytest.importorskip("ray", reason="ray is not installed (scripts/test installs it)")


@pytest.fixture(scope="module")
def local_ray():
    # The tasks below are defined in this test module, which Ray's workers cannot import:
    # ship them by value.
    ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        yield
    finally:
        ray.shutdown()


def test_runs_in_ray_tasks_equal_local_runs(local_ray):
    @ray.remote(max_retries=2)
    def fly(scenario):
        return quadctl.run(scenario).metrics

    scenarios = [
        quadctl.Scenario.load("circle").with_values({"duration_s": 2.0, "plant.mass_scale": m})
        for m in (0.8, 1.0, 1.3)
    ]
    remote = ray.get([fly.remote(s) for s in scenarios])
    local = [quadctl.run(s).metrics for s in scenarios]
    assert remote == local
    assert len({r["ise"]["z"] for r in remote}) == 3
