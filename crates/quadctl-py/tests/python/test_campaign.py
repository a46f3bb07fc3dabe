"""Campaign.load / run: the CLI's runs.csv and summary.json, progress, the GIL released."""

import json
import subprocess
import threading
import time

import numpy as np
import pytest

import quadctl
from campaign_files import small


@pytest.fixture(scope="module")
def small_file(tmp_path_factory):
    return small(tmp_path_factory.mktemp("campaign"))


@pytest.fixture(scope="module")
def small_result(small_file):
    return quadctl.Campaign.load(small_file).run(jobs=2)


def test_rows_and_summary_equal_the_cli(quadctl_bin, small_file, small_result, tmp_path):
    out = tmp_path / "out"
    done = subprocess.run(
        [str(quadctl_bin), "campaign", str(small_file), "--out", str(out), "--jobs", "2"],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    assert small_result.runs_csv() == (out / "runs.csv").read_text()
    assert small_result.summary == json.loads((out / "summary.json").read_text())


def test_rows_are_the_runs_csv_columns(small_file, small_result):
    camp = quadctl.Campaign.load(small_file)
    rows = small_result.rows
    assert list(rows) == camp.columns == small_result.columns
    assert len(small_result) == camp.draws * camp.runs_per_draw == 12
    assert rows["draw"].dtype == np.int64 and list(rows["draw"][:4]) == [0, 0, 1, 1]
    assert list(rows["controller"][:2]) == ["mpc-hinf", "backstepping"]
    assert rows["plant.mass_scale"].dtype == np.float64
    assert ((0.7 <= rows["plant.mass_scale"]) & (rows["plant.mass_scale"] <= 1.3)).all()
    # Both controllers fly the same draw.
    assert rows["plant.mass_scale"][0] == rows["plant.mass_scale"][1]
    assert rows["ise_x"].dtype == np.float64 and (rows["ise_x"] > 0).all()
    assert set(rows["termination"]) == {"completed"}


def test_the_result_does_not_depend_on_jobs(small_file, small_result):
    again = quadctl.Campaign.load(small_file).run(jobs=1)
    assert again.runs_csv() == small_result.runs_csv()


def test_a_range_of_draws(small_file, small_result):
    part = quadctl.Campaign.load(small_file).run(jobs=2, start=2, stop=4)
    assert list(part.rows["draw"]) == [2, 2, 3, 3]
    np.testing.assert_array_equal(part.rows["ise_z"], small_result.rows["ise_z"][4:8])


def test_progress_is_reported_up_to_the_total(small_file):
    calls = []
    quadctl.Campaign.load(small_file).run(jobs=2, progress=lambda d, t: calls.append((d, t)))
    assert calls[-1] == (12, 12)
    assert all(t == 12 for _, t in calls)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)


def test_an_exception_in_progress_is_raised(small_file):
    def fail(done, total):
        raise KeyError("from progress")

    with pytest.raises(KeyError, match="from progress"):
        quadctl.Campaign.load(small_file).run(jobs=2, progress=fail)


def test_a_python_thread_keeps_counting_while_a_campaign_runs(tmp_path):
    camp = quadctl.Campaign.load(small(tmp_path, runs=20, duration=40.0))
    count = 0
    stop = threading.Event()

    def counter():
        nonlocal count
        while not stop.is_set():
            count += 1
            time.sleep(0.001)

    thread = threading.Thread(target=counter)
    thread.start()
    try:
        time.sleep(0.05)
        before = count
        t0 = time.perf_counter()
        camp.run(jobs=2)
        elapsed = time.perf_counter() - t0
        during = count - before
    finally:
        stop.set()
        thread.join()
    assert elapsed > 0.1, f"the campaign took {elapsed:.3f} s: too short to tell"
    # With the GIL held the counter would stand still for the whole campaign.
    assert during >= 10, f"the counter moved {during} times in {elapsed:.2f} s"


def test_a_bad_campaign_file_names_the_key(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(small(tmp_path).read_text().replace("high = 1.3", "high = 1.3\nhihg = 2"))
    with pytest.raises(quadctl.CampaignFileError, match="hihg") as info:
        quadctl.Campaign.load(path)
    assert isinstance(info.value, ValueError)
    path.write_text(small(tmp_path).read_text().replace("low = 0.7", "low = -1.0"))
    with pytest.raises(quadctl.CampaignFileError, match="plant.mass_scale"):
        quadctl.Campaign.load(path)
    with pytest.raises(quadctl.CampaignFileError, match="no built-in campaign"):
        quadctl.Campaign.load("no-such-campaign")


def test_a_campaign_pickles(small_file, small_result):
    import pickle

    back = pickle.loads(pickle.dumps(quadctl.Campaign.load(small_file)))
    assert back.run(jobs=2, stop=1).runs_csv() == quadctl.Campaign.load(small_file).run(
        jobs=2, stop=1
    ).runs_csv()


def test_jobs_none_is_every_core_and_the_default(small_file, small_result):
    camp = quadctl.Campaign.load(small_file)
    assert camp.run().runs_csv() == small_result.runs_csv()
    assert camp.run(jobs=None, stop=2).runs_csv() == camp.run(jobs=1, stop=2).runs_csv()
    assert camp._run_chunk(0, 2, jobs=None) == camp._run_chunk(0, 2)
    import inspect

    assert inspect.signature(camp.run).parameters["jobs"].default is None


@pytest.mark.parametrize(
    "old,new,key",
    [
        ("runs = 6", "runs = 0", "campaign.runs"),
        ('name = "small"', 'name = ""', "campaign.name"),
        ('"backstepping"]', '"backsteping"]', "campaign.controllers[1]"),
        ('dist = "uniform"', 'dist = "beta"', "plant.mass_scale"),
        ("high = 1.3", "high = 1.3\nhihg = 2", "vary[0].hihg"),
        ("low = 0.7", "low = -1.0", "plant.mass_scale"),
        ('key = "disturbance[0].value"', 'key = "disturbance[7].value"', "disturbance[7].value"),
        ("seed = 7", 'seed = "seven"', "campaign.seed"),
    ],
)
def test_campaign_file_error_key_is_the_key_it_names(tmp_path, old, new, key):
    text = small(tmp_path).read_text()
    assert old in text
    with pytest.raises(quadctl.CampaignFileError) as info:
        quadctl.Campaign.from_text("bad.toml", text.replace(old, new, 1))
    assert info.value.key == key
    assert key.split(".")[-1].split("[")[0] in str(info.value)


def test_campaign_file_error_key_is_none_for_the_file_as_a_whole(tmp_path):
    for load in [
        lambda: quadctl.Campaign.load("no-such-campaign"),
        lambda: quadctl.Campaign.load(tmp_path / "missing.toml"),
        lambda: quadctl.Campaign.from_text("bad.toml", "[campaign\n"),
    ]:
        with pytest.raises(quadctl.CampaignFileError) as info:
            load()
        assert info.value.key is None
