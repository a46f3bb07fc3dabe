"""to_pandas() on a run (its trace) and on a campaign result (its runs table); pandas is
imported lazily and its absence is a clear ImportError."""

import sys

import numpy as np
import pytest

import quadctl
from campaign_files import small


@pytest.fixture(scope="module")
def run():
    return quadctl.run(quadctl.Scenario.builtin("circle").with_values({"duration_s": 1.0}))


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    return quadctl.Campaign.load(small(tmp_path_factory.mktemp("pandas"), runs=3)).run(jobs=2)


def test_a_run_as_a_dataframe(run):
    pandas = pytest.importorskip("pandas")
    frame = run.to_pandas()
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns) == quadctl.TRACE_COLUMNS == list(run.trace)
    assert len(frame) == len(run.trace["t_s"]) == 1001
    for name in quadctl.TRACE_COLUMNS:
        np.testing.assert_array_equal(frame[name].to_numpy(), run.trace[name], err_msg=name)
    assert frame.equals(run.trace_frame())


def test_a_campaign_result_as_a_dataframe(result):
    pandas = pytest.importorskip("pandas")
    frame = result.to_pandas()
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns) == result.columns
    assert len(frame) == len(result) == 6
    assert list(frame["controller"][:2]) == ["mpc-hinf", "backstepping"]
    np.testing.assert_array_equal(frame["ise_x"].to_numpy(), result.rows["ise_x"])
    np.testing.assert_array_equal(frame["draw"].to_numpy(), result.rows["draw"])
    assert frame["draw"].dtype == np.int64
    # The same table as runs.csv.
    from io import StringIO

    from_csv = pandas.read_csv(StringIO(result.runs_csv()), keep_default_na=False)
    assert list(from_csv.columns) == list(frame.columns)
    np.testing.assert_array_equal(from_csv["plant.mass_scale"], frame["plant.mass_scale"])


def test_without_pandas_the_import_error_says_how_to_install_it(run, result, monkeypatch):
    # `None` in sys.modules makes `import pandas` raise ImportError, as if it were missing.
    monkeypatch.setitem(sys.modules, "pandas", None)
    for call, what in [
        (run.to_pandas, "Run.to_pandas()"),
        (run.trace_frame, "Run.trace_frame()"),
        (result.to_pandas, "CampaignResult.to_pandas()"),
    ]:
        with pytest.raises(ImportError) as info:
            call()
        assert f"{what} needs pandas, which is not installed: pip install pandas" in str(info.value)


def test_quadctl_does_not_import_pandas():
    import subprocess

    code = "import sys, quadctl; quadctl.run(quadctl.Scenario.builtin('circle').with_values({'duration_s': 0.1})); print('pandas' in sys.modules)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "False"
