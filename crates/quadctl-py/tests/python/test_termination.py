"""Run.termination: a typed Termination that still reads as metrics.json's dict."""

import dataclasses
import pickle

import pytest

import quadctl
from quadctl import Termination


@pytest.fixture(scope="module")
def completed():
    return quadctl.run(quadctl.Scenario.builtin("circle").with_values({"duration_s": 0.5}))


@pytest.fixture(scope="module")
def diverged():
    sc = quadctl.Scenario.builtin("circle").with_values({"termination.max_position_error_m": 0.01})
    return quadctl.run(sc)


def test_a_completed_run(completed):
    t = completed.termination
    assert isinstance(t, Termination)
    assert t.kind == "completed" and t.completed
    assert (t.t_s, t.t, t.reason, t.detail) == (None, None, None, None)
    assert t == "completed" and t != "diverged"
    assert str(t) == "completed" and repr(t) == "Termination(kind='completed')"
    assert repr(completed).startswith("Run(completed, ")


def test_a_diverged_run(diverged):
    t = diverged.termination
    assert t.kind == "diverged" and not t.completed and t == "diverged"
    assert t.reason == "position" and t.t_s == 0.0 and t.t == 0.0
    assert "0.01" in t.detail
    assert str(t).startswith("diverged (position) at t = 0.0 s: ")


def test_it_reads_as_the_dict_of_metrics_json(completed, diverged):
    assert completed.termination == {"kind": "completed"} == completed.metrics["termination"]
    assert {"kind": "completed"} == completed.termination
    record = diverged.metrics["termination"]
    assert set(record) == {"kind", "reason", "t_s", "detail"}
    assert diverged.termination == record and record == diverged.termination
    assert diverged.termination.to_dict() == record and dict(diverged.termination) == record
    assert diverged.termination["kind"] == "diverged" and diverged.termination["t_s"] == 0.0
    assert len(diverged.termination) == 4 and "reason" in diverged.termination
    assert diverged.termination != completed.termination
    with pytest.raises(KeyError):
        completed.termination["reason"]
    assert completed.termination.get("reason") is None


def test_a_controller_error_record():
    # The record metrics.json holds for a controller error (a test double of the library makes
    # one; no scenario does).
    record = {"kind": "controller_error", "t_s": 0.1, "detail": "E-SSPC position: not positive definite"}
    t = Termination._from_record(record)
    assert t.kind == "controller_error" and not t.completed and t.reason is None
    assert t.t_s == 0.1 and t == record and t.to_dict() == record
    assert str(t) == "controller_error at t = 0.1 s: E-SSPC position: not positive definite"
    assert set(quadctl._results.KINDS) == {"completed", "diverged", "controller_error"}


def test_it_is_frozen_hashable_and_pickles(diverged):
    t = diverged.termination
    with pytest.raises(dataclasses.FrozenInstanceError):
        t.kind = "completed"
    assert hash(t) == hash(Termination._from_record(diverged.metrics["termination"]))
    assert pickle.loads(pickle.dumps(t)) == t


def test_an_unknown_kind_or_key_is_refused():
    with pytest.raises(ValueError, match="termination kind must be one of"):
        Termination("crashed")
    with pytest.raises(ValueError, match="unknown key"):
        Termination._from_record({"kind": "completed", "when": 1.0})
