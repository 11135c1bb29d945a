"""Pieces of a run given to forked children (`brim_cli.forked`).

`forked.available` is false in a process with other threads (rightly: a child could
wait on a lock one of them held), and a test worker may have some left by earlier tests
(dask's). These tests then run their checks in a fresh interpreter, which has none, so
that they never skip where forking works: only without ``os.fork`` or with one core.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import threading
from collections.abc import Callable
from pathlib import Path

import pytest

from brim_cli import forked
from brim_cli.model_files.build import _prefetch_parameters
from brim_cli.pipeline import build_model, load_model_file

ROOT = Path(__file__).resolve().parents[1]


def _in_a_fork_friendly_process(check: Callable[[], None]) -> str:
    """Run ``check`` here when this process may fork, else in a fresh interpreter;
    which of the two it was. Skips only where no process could fork."""
    if not hasattr(os, "fork") or (os.cpu_count() or 1) < 2:
        pytest.skip("no fork here (no os.fork, or one core)")
    if forked.available():
        check()
        return "here"
    environment = {k: v for k, v in os.environ.items() if k != "BRIM_FORK"}
    path = environment.get("PYTHONPATH")
    environment["PYTHONPATH"] = str(ROOT) + (os.pathsep + path if path else "")
    code = (f"import sys; sys.path.insert(0, {str(ROOT / 'tests')!r}); "
            f"import test_forked; test_forked.{check.__name__}()")
    run = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=environment,
                         capture_output=True, text=True, timeout=300, check=False)
    assert run.returncode == 0, run.stdout + run.stderr
    return "fresh interpreter"


def check_a_job_returns_what_the_child_computed() -> None:
    assert forked.available()
    job = forked.start(lambda: {"made": [i * i for i in range(5)]})
    assert job is not None
    assert job.join() == {"made": [0, 1, 4, 9, 16]}


def check_a_failing_job_raises_its_error_by_name_and_result_gives_none() -> None:
    def fail() -> None:
        raise ValueError("no such bicycle")

    assert forked.available()
    with pytest.raises(RuntimeError, match="no such bicycle") as caught:
        forked.start(fail).join()
    assert type(caught.value).__name__ == "ValueError"
    assert forked.result(forked.start(fail)) is None
    assert forked.result(None) is None


def check_brim_fork_0_turns_forking_off() -> None:
    assert forked.start(lambda: 1) is not None
    os.environ["BRIM_FORK"] = "0"
    try:
        assert forked.start(lambda: 1) is None
    finally:
        del os.environ["BRIM_FORK"]


def check_stop_ends_a_child_that_is_still_working() -> None:
    import time

    job = forked.start(lambda: time.sleep(30))
    assert job is not None
    started = time.perf_counter()
    job.stop()
    assert time.perf_counter() - started < 5 and job.pid is None


def check_the_prefetched_bicycle_gives_the_values_of_the_in_order_reading() -> None:
    """The child reads the bicycle before the kinematics exist; its stored values
    must be exactly those read after to_system, in order, without a fork."""
    from brim_cli.model_files import build as build_module

    assert forked.available()
    loaded = load_model_file(str(ROOT / "models" / "whipple_tutorial.yaml"))
    started = []
    original = build_module._prefetch_parameters

    def recording(*args):
        job = original(*args)
        started.append(job)
        return job

    saved = {name: os.environ.get(name) for name in ("BRIM_CACHE_DIR", "BRIM_FORK")}
    with tempfile.TemporaryDirectory() as folder:
        tmp_path = Path(folder)
        try:
            build_module._prefetch_parameters = recording
            os.environ["BRIM_CACHE_DIR"] = str(tmp_path / "forked")
            with_fork = build_model(loaded)
            assert started and started[0] is not None  # the Browser was loaded by the child
            stored = list((tmp_path / "forked" / "parameters").glob("*.json"))
            assert len(stored) == 1
            os.environ["BRIM_CACHE_DIR"] = str(tmp_path / "in_order")
            os.environ["BRIM_FORK"] = "0"
            in_order = build_model(loaded)
            assert {str(k): v for k, v in with_fork.values.items()} == \
                {str(k): v for k, v in in_order.values.items()}
            again = json.loads((tmp_path / "in_order" / "parameters" /
                                stored[0].name).read_text())
            assert json.loads(stored[0].read_text()) == again
            # with the values stored, nothing is left to prefetch
            os.environ["BRIM_FORK"] = "1"
            os.environ["BRIM_CACHE_DIR"] = str(tmp_path / "forked")
            assert _prefetch_parameters(loaded, with_fork.root) is None
        finally:
            build_module._prefetch_parameters = original
            for name, value in saved.items():
                if value is None:
                    os.environ.pop(name, None)
                else:
                    os.environ[name] = value


def check_nothing_forks() -> None:
    """A check that fails in the fresh interpreter (the runner must say so)."""
    assert forked.start(lambda: 1) is None


def test_a_job_returns_what_the_child_computed():
    _in_a_fork_friendly_process(check_a_job_returns_what_the_child_computed)


def test_a_failing_job_raises_its_error_by_name_and_result_gives_none():
    _in_a_fork_friendly_process(
        check_a_failing_job_raises_its_error_by_name_and_result_gives_none)


def test_brim_fork_0_turns_forking_off():
    _in_a_fork_friendly_process(check_brim_fork_0_turns_forking_off)


def test_stop_ends_a_child_that_is_still_working():
    _in_a_fork_friendly_process(check_stop_ends_a_child_that_is_still_working)


def test_the_prefetched_bicycle_gives_the_values_of_the_in_order_reading():
    _in_a_fork_friendly_process(
        check_the_prefetched_bicycle_gives_the_values_of_the_in_order_reading)


def test_a_thread_left_running_moves_the_checks_to_a_fresh_interpreter():
    """What a test worker with dask's threads sees: forking is off here, and the checks
    still run (and can fail) in a fresh interpreter."""
    if not hasattr(os, "fork") or (os.cpu_count() or 1) < 2:
        pytest.skip("no fork here (no os.fork, or one core)")
    release = threading.Event()
    thread = threading.Thread(target=release.wait, daemon=True)
    thread.start()
    try:
        assert not forked.available() and forked.start(lambda: 1) is None
        assert _in_a_fork_friendly_process(check_a_job_returns_what_the_child_computed) == \
            "fresh interpreter"
        with pytest.raises(AssertionError, match="AssertionError"):
            _in_a_fork_friendly_process(check_nothing_forks)
    finally:
        release.set()
        thread.join()
