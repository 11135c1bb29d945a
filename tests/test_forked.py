"""Pieces of a run given to forked children (`brim_cli.forked`)."""

from __future__ import annotations

import json

import pytest

from brim_cli import forked
from brim_cli.model_files.build import _prefetch_parameters
from brim_cli.pipeline import build_model, load_model_file



@pytest.fixture(autouse=True)
def _can_fork():
    """Threads left by an earlier test in this worker (dask's) turn forking off, as
    they should (see forked.available): these tests then have nothing to test."""
    if not forked.available():
        pytest.skip("no fork here (one core, no os.fork, or other threads running)")


def test_a_job_returns_what_the_child_computed():
    job = forked.start(lambda: {"made": [i * i for i in range(5)]})
    assert job is not None
    assert job.join() == {"made": [0, 1, 4, 9, 16]}


def test_a_failing_job_raises_its_error_by_name_and_result_gives_none():
    def fail() -> None:
        raise ValueError("no such bicycle")

    with pytest.raises(RuntimeError, match="no such bicycle") as caught:
        forked.start(fail).join()
    assert type(caught.value).__name__ == "ValueError"
    assert forked.result(forked.start(fail)) is None
    assert forked.result(None) is None


def test_brim_fork_0_turns_forking_off(monkeypatch):
    monkeypatch.setenv("BRIM_FORK", "0")
    assert forked.start(lambda: 1) is None


def test_stop_ends_a_child_that_is_still_working():
    import time

    job = forked.start(lambda: time.sleep(30))
    started = time.perf_counter()
    job.stop()
    assert time.perf_counter() - started < 5 and job.pid is None


def test_the_prefetched_bicycle_gives_the_values_of_the_in_order_reading(
        tmp_path, monkeypatch):
    """The child reads the bicycle before the kinematics exist; its stored values
    must be exactly those read after to_system, in order, without a fork."""
    loaded = load_model_file("models/whipple_tutorial.yaml")
    monkeypatch.setenv("BRIM_CACHE_DIR", str(tmp_path / "forked"))
    from brim_cli.model_files import build as build_module

    started = []
    original = build_module._prefetch_parameters

    def recording(*args):
        job = original(*args)
        started.append(job)
        return job

    monkeypatch.setattr(build_module, "_prefetch_parameters", recording)
    with_fork = build_model(loaded)
    assert started and started[0] is not None  # the Browser was loaded by the child
    stored = list((tmp_path / "forked" / "parameters").glob("*.json"))
    assert len(stored) == 1
    monkeypatch.setenv("BRIM_CACHE_DIR", str(tmp_path / "in_order"))
    monkeypatch.setenv("BRIM_FORK", "0")
    in_order = build_model(loaded)
    assert {str(k): v for k, v in with_fork.values.items()} == \
        {str(k): v for k, v in in_order.values.items()}
    again = json.loads((tmp_path / "in_order" / "parameters" / stored[0].name).read_text())
    assert json.loads(stored[0].read_text()) == again
    # with the values stored, nothing is left to prefetch
    monkeypatch.setenv("BRIM_FORK", "1")
    monkeypatch.setenv("BRIM_CACHE_DIR", str(tmp_path / "forked"))
    assert _prefetch_parameters(loaded, with_fork.root) is None
