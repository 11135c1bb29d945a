"""Hostile and confused command lines: the documented exit code, a message that names
what is wrong, no traceback, and nothing written or overwritten.

Each case runs against an output folder of earlier results where it could write one,
and compares that folder's files (bytes and modification times) before and after.
Cases that could hang run in a subprocess with a timeout.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from brim_cli.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"
DISC = MODELS / "rolling_disc.yaml"
WHIPPLE = MODELS / "benchmark_whipple.yaml"


def run(*args: str, timeout: float = 60, **kwargs) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "brim_cli", *args], capture_output=True,
                          text=True, timeout=timeout, cwd=ROOT, **kwargs)


def snapshot(folder: Path) -> dict[str, tuple[bytes, int]]:
    """Every file under ``folder`` (hidden ones too) with its bytes and mtime."""
    if not folder.exists():
        return {}
    return {str(p.relative_to(folder)): (
        p.read_bytes() if p.is_file() and not p.is_fifo() else
        (b"<dir>" if p.is_dir() else b"<other>"), p.lstat().st_mtime_ns)
            for p in sorted(folder.rglob("*"))}


@pytest.fixture
def earlier(tmp_path):
    """An output folder holding earlier results."""
    folder = tmp_path / "results"
    folder.mkdir()
    (folder / "trajectory.csv").write_text("t,x\n0.0,1.0\n")
    (folder / "metadata.json").write_text('{"status": "complete"}\n')
    (folder / "coordinates.png").write_bytes(b"\x89PNG earlier")
    return folder


def refused(capsys, argv: list[str], code: int, *words: str) -> str:
    """Run ``argv`` in this process; check the exit code, the words, no traceback."""
    assert main(argv) == code
    captured = capsys.readouterr()
    err = captured.err
    for word in words:  # diagnostics of a file go to stdout, errors to stderr
        assert word in err + captured.out, err + captured.out
    assert "Traceback" not in err + captured.out
    assert "internal error" not in err
    return err


def _model(tmp_path: Path, source: Path, edit) -> Path:
    path = tmp_path / source.name
    path.write_text(edit(source.read_text()))
    return path


# 1. Numbers of the command line ----------------------------------------------------------
@pytest.mark.parametrize(("speeds", "words"), [
    ("1,,2", ["'1,,2'", "speed 2 is empty"]),
    ("1,nan", ["speed 2", "not finite"]),
    ("inf", ["not finite"]),
    ("0:inf:1", ["finite"]),
    ("nan:1:0.1", ["finite"]),
    ("5:1:1", ["reversed"]),
    ("0:1:0", ["step > 0"]),
    ("0:1:-1", ["step > 0"]),
    ("0:1e9:1", ["1e+09 speeds", "at most 100000"]),
    ("1:2", ["start:stop:step"]),
    ("", ["no speeds"]),
    ("fast", ["'fast'", "not a number"]),
])
def test_bad_speeds_are_refused_before_any_work(capsys, speeds, words):
    err = refused(capsys, ["eig", str(DISC), "--speeds", speeds], 2, "--speeds", *words)
    assert "building" not in err and "derive" not in err


def test_the_speed_cap_can_be_raised(capsys):
    refused(capsys, ["eig", str(DISC), "--speeds", "0:3:1", "--max-speeds", "3"], 2,
            "at most 3")
    assert main(["eig", str(DISC), "--speeds", "1:2:1", "--max-speeds", "2", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["speeds"] == [1.0, 2.0]


@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "1e999"])
def test_non_finite_inputs_and_speeds(capsys, value):
    refused(capsys, ["linearize", str(WHIPPLE), "--speed", "5", "--input",
                     f"steer_T={value}"], 2, "--input", "steer_T", "finite")
    refused(capsys, ["eig", str(WHIPPLE), "--speeds", "5", "--input", f"steer_T={value}"],
            2, "--input", "finite")
    refused(capsys, ["linearize", str(WHIPPLE), "--speed", value], 2, "--speed", "finite")


def test_an_input_given_twice(capsys):
    refused(capsys, ["linearize", str(WHIPPLE), "--speed", "5", "--input", "steer_T=1",
                     "--input", "steer_T=2"], 2, "given twice")


@pytest.mark.parametrize(("duration", "words"), [
    ("inf", ["finite"]), ("nan", ["finite"]), ("-1", ["positive"]), ("0", ["positive"])])
def test_bad_durations_write_nothing(capsys, earlier, duration, words):
    before = snapshot(earlier)
    err = refused(capsys, ["simulate", str(DISC), "-o", str(earlier), "--duration",
                           duration], 2, "--duration", *words)
    assert "building" not in err
    assert snapshot(earlier) == before


def test_too_many_output_rows_is_refused_before_simulating(capsys, earlier):
    before = snapshot(earlier)
    refused(capsys, ["simulate", str(DISC), "-o", str(earlier), "--duration", "1e6"], 2,
            "output rows", "--max-rows")
    refused(capsys, ["simulate", str(DISC), "-o", str(earlier), "--max-rows", "0"], 2,
            "--max-rows")
    assert snapshot(earlier) == before


@pytest.mark.parametrize(("options", "words"), [
    (["--workers", "-1"], ["--workers", "0 or more"]),
    (["--workers", "100000"], ["--workers", "per CPU"]),
    (["--max-points", "0"], ["--max-points"]),
    (["--scheduler", "bogus"], ["--scheduler", "not an address"]),
    (["--scheduler", "tcp://127.0.0.1:notaport"], ["--scheduler"]),
    (["--scheduler", "tcp://127.0.0.1:9", "--scheduler-timeout", "nan"],
     ["--scheduler-timeout"]),
    (["--scheduler", "tcp://127.0.0.1:9", "--workers", "2"], ["not both"]),
])
def test_bad_sweep_options(capsys, tmp_path, options, words):
    out = tmp_path / "sweep"
    refused(capsys, ["sweep", str(MODELS / "benchmark_trail_sweep.yaml"), "-o", str(out),
                     *options], 2, *words)
    assert not out.exists()


# 2. Non-finite values at run time -------------------------------------------------------
def test_a_nan_sample_in_a_time_series_is_located(capsys, tmp_path, earlier):
    (tmp_path / "steer.csv").write_text("t,torque\n0.0,0.0\n0.5,nan\n1.0,0.0\n")
    path = _model(tmp_path, WHIPPLE, lambda s: s.replace(
        "steer_T: {type: constant, value: 0}",
        "steer_T: {type: time_series, file: steer.csv, column: torque}"))
    before = snapshot(earlier)
    refused(capsys, ["simulate", str(path), "-o", str(earlier)], 1,
            "steer.csv:3:2", "'torque'", "not a finite number")
    assert snapshot(earlier) == before


def test_a_time_series_that_is_a_folder(capsys, tmp_path):
    (tmp_path / "steer.csv").mkdir()
    path = _model(tmp_path, WHIPPLE, lambda s: s.replace(
        "steer_T: {type: constant, value: 0}",
        "steer_T: {type: time_series, file: steer.csv, column: torque}"))
    refused(capsys, ["simulate", str(path), "-o", str(tmp_path / "out")], 1,
            "steer.csv", "not a regular file")
    assert not (tmp_path / "out").exists()


def test_a_controller_reading_its_own_input(capsys, tmp_path, earlier):
    path = _model(tmp_path, WHIPPLE, lambda s: s.replace(
        "steer_T: {type: constant, value: 0}",
        "steer_T: {type: expression, expression: 'steer_T + 1'}"))
    before = snapshot(earlier)
    refused(capsys, ["simulate", str(path), "-o", str(earlier)], 1,
            "simulation.inputs.steer_T", "reads 'steer_T' itself")
    assert snapshot(earlier) == before


def test_a_state_that_becomes_nan_keeps_the_trajectory_it_reached(capsys, tmp_path, earlier):
    # issue 12: a solver failure keeps the partial trajectory, marked, with exit code 2
    path = _model(tmp_path, WHIPPLE, lambda s: s.replace(
        "steer_T: {type: constant, value: 0}",
        "steer_T: {type: expression, expression: 'log(1 - t)'}"))
    refused(capsys, ["simulate", str(path), "-o", str(earlier), "--no-animation"], 2,
            "the solver failed", "marked failed in metadata.json")
    metadata = json.loads((earlier / "metadata.json").read_text())
    assert metadata["status"] == "failed" and metadata["t_end"] < 1.0 + 1e-9
    assert [p.name for p in earlier.parent.iterdir() if p.name.startswith(".")] == []


def test_a_non_finite_initial_speed_writes_nothing(capsys, tmp_path, earlier):
    path = _model(tmp_path, DISC, lambda s: s.replace("forward_speed: 2.0",
                                                      "forward_speed: 1e400"))
    before = snapshot(earlier)
    assert main(["simulate", str(path), "-o", str(earlier)]) in (1, 2)  # 1: the file check
    err = capsys.readouterr().err
    assert "Traceback" not in err and "internal error" not in err
    assert snapshot(earlier) == before


def test_a_nan_constant_input_from_python_fails_cleanly(benchmark_numeric):
    import numpy as np

    from brim_cli.simulation import Simulator

    numeric, values, guess = benchmark_numeric
    simulator = Simulator(numeric)
    simulator.constants = values
    simulator.inputs = {r: (lambda t, x: float("nan")) for r in numeric.inputs}
    simulator.initial_conditions = guess
    simulator.initialize()
    result = simulator.solve(np.linspace(0, 0.1, 3))
    assert result.status == "failed"
    assert "is nan at t = 0" in result.message
    simulator.initial_conditions = {**guess, next(iter(guess)): float("nan")}
    from brim_cli.simulation import InitializationError

    with pytest.raises(InitializationError, match="finite"):
        simulator.initialize()


@pytest.fixture(scope="module")
def benchmark_numeric():
    from brim_cli.dynamics.stability import UprightMotion
    from brim_cli.model_files.derive import derive
    from brim_cli.pipeline import build_model, load_model_file

    derived = derive(build_model(load_model_file(WHIPPLE)))
    motion = UprightMotion.of(derived.built.root, derived.numeric)
    values = derived.built.values
    return derived.numeric, values, motion.guess(derived.numeric, 5.0, values)


# 3. Outputs: never an earlier result replaced by a failed run ------------------------------
def test_a_run_that_cannot_start_leaves_earlier_results(capsys, tmp_path, earlier):
    path = _model(tmp_path, WHIPPLE, lambda s: s.replace(
        "  - bicycle: Benchmark", "  - bicycle: Benchmark\n  - values: {rear_frame_d1: 0, "
        "front_frame_d2: 0, front_frame_d3: 0}"))
    before = snapshot(earlier)
    refused(capsys, ["simulate", str(path), "-o", str(earlier)], 2,
            "cannot satisfy the constraints")
    assert snapshot(earlier) == before


def test_a_fallen_bicycle_is_a_result_and_replaces_the_files(capsys, tmp_path, earlier):
    path = _model(tmp_path, WHIPPLE, lambda s: s.replace("forward_speed: 5.0",
                                                         "forward_speed: 1.0"))
    assert main(["simulate", str(path), "-o", str(earlier), "--no-animation",
                 "--no-plots"]) == 1
    assert "the bicycle fell" in capsys.readouterr().err
    assert json.loads((earlier / "metadata.json").read_text())["status"] == "fell"
    # The plot of the earlier run stays; metadata.json lists this run's files.
    assert (earlier / "coordinates.png").read_bytes() == b"\x89PNG earlier"


@pytest.mark.parametrize("extra", [["--no-animation"], ["--duration", "0.2"]],
                         ids=["plots alone", "plots beside the animation"])
def test_an_interrupted_simulation_writes_nothing(capsys, earlier, monkeypatch, extra):
    import brim_cli.simulation.run as run_module

    def interrupt(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(run_module, "_plots", interrupt)
    before = snapshot(earlier)
    refused(capsys, ["simulate", str(DISC), "-o", str(earlier), *extra], 130,
            "interrupted", "no output of this run was written")
    assert snapshot(earlier) == before
    assert [p.name for p in earlier.parent.iterdir() if p.name.startswith(".")] == []


@pytest.mark.parametrize("where", ["file", "fifo", "under_file", "model", "read_only",
                                   "broken_link"])
def test_output_paths_that_cannot_hold_results(capsys, tmp_path, where):
    model = tmp_path / "disc.yaml"
    model.write_text(DISC.read_text())
    taken = tmp_path / "taken"
    taken.write_text("mine")
    locked = tmp_path / "locked"
    locked.mkdir()
    if where == "read_only":
        if os.geteuid() == 0:
            pytest.skip("root writes into read-only folders")
        locked.chmod(0o500)
    link = tmp_path / "link"
    link.symlink_to(tmp_path / "nowhere" / "deeper")
    fifo = tmp_path / "fifo"  # stands for /dev/null: a test must never risk the real one
    os.mkfifo(fifo)
    target = {"file": taken, "fifo": fifo, "under_file": taken / "sub",
              "model": model, "read_only": locked / "out", "broken_link": link}[where]
    words = {"file": "is a file", "fifo": "not a folder", "under_file": "which is a file",
             "model": "is the input file", "read_only": "cannot write",
             "broken_link": "not a folder"}[where]
    before = snapshot(tmp_path)
    for command in (["simulate", str(model), "-o", str(target)],
                    ["derive", str(model), "-o", str(target)],
                    ["eig", str(model), "--speeds", "1", "-o", str(target)]):
        err = refused(capsys, command, 2, words)
        assert "building" not in err
    assert snapshot(tmp_path) == before
    locked.chmod(0o700)


def test_derive_into_earlier_results_replaces_only_its_files(capsys, earlier):
    assert main(["derive", str(DISC), "-o", str(earlier)]) == 0
    capsys.readouterr()
    assert (earlier / "rolling_disc_eoms.py").is_file()
    assert (earlier / "trajectory.csv").read_text() == "t,x\n0.0,1.0\n"


def test_derive_that_fails_to_write_changes_nothing(capsys, earlier, monkeypatch):
    import brim_cli.model_files.export as export

    assert main(["derive", str(DISC), "-o", str(earlier)]) == 0
    capsys.readouterr()
    before = snapshot(earlier)

    def broken(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(export, "python_module", broken)
    assert main(["derive", str(DISC), "-o", str(earlier)]) != 0
    assert "Traceback" not in capsys.readouterr().err
    assert snapshot(earlier) == before


def test_an_output_name_taken_by_a_folder(capsys, tmp_path):
    out = tmp_path / "out"
    (out / "trajectory.csv").mkdir(parents=True)
    (out / "trajectory.csv" / "keep").write_text("mine")
    before = snapshot(out)
    refused(capsys, ["simulate", str(DISC), "-o", str(out), "--no-animation", "--no-plots"],
            2, "trajectory.csv", "a folder of that name")
    assert snapshot(out) == before


# Sweeps ---------------------------------------------------------------------------------
def _sweep_file(tmp_path: Path, grid: str) -> Path:
    return _model(tmp_path, MODELS / "benchmark_trail_sweep.yaml", lambda s: s.replace(
        "    trail: {start: 0.0, stop: 0.16, count: 9}", grid))


def test_a_huge_grid_is_refused_before_anything_is_made(capsys, tmp_path):
    path = _sweep_file(tmp_path, "    trail: {start: 0.0, stop: 0.16, count: 100000}\n"
                                 "    rear_wheel_r: {start: 0.3, stop: 0.4, count: 100000}")
    out = tmp_path / "out"
    start = time.perf_counter()
    refused(capsys, ["sweep", str(path), "-o", str(out)], 1, "points, more than the limit of 100000",
            "--max-points")
    assert time.perf_counter() - start < 30 and not out.exists()


def test_a_nan_grid_value_is_refused_before_anything_is_written(capsys, tmp_path):
    path = _sweep_file(tmp_path, "    trail: [0.0, .nan, 0.1]")
    out = tmp_path / "out"
    assert main(["sweep", str(path), "-o", str(out), "--workers", "0"]) == 1
    err = capsys.readouterr().err + capsys.readouterr().out
    assert "Traceback" not in err
    assert not out.exists()


def test_a_set_expression_that_is_not_finite(capsys, tmp_path):
    path = _model(tmp_path, MODELS / "benchmark_trail_sweep.yaml", lambda s: s.replace(
        "rear_frame_d1: cos(pi/10) * (1.02 + trail - 0.3 * tan(pi/10))",
        "rear_frame_d1: 1 / trail"))
    out = tmp_path / "out"
    assert main(["sweep", str(path), "-o", str(out), "--workers", "0"]) == 1
    captured = capsys.readouterr()
    assert "sweep.set.rear_frame_d1" in captured.out + captured.err
    assert not out.exists()


def test_a_sweep_that_cannot_start_leaves_the_folder(capsys, tmp_path):
    pytest.importorskip("distributed")
    path = _sweep_file(tmp_path, "    trail: {start: 0.0, stop: 0.16, count: 3}")
    out = tmp_path / "out"
    assert main(["sweep", str(path), "-o", str(out), "--workers", "0", "--no-plots"]) == 0
    capsys.readouterr()
    next((out / "points").iterdir()).unlink()  # one point left to do
    before = snapshot(out)
    refused(capsys, ["sweep", str(path), "-o", str(out), "--scheduler", "tcp://127.0.0.1:9",
                     "--scheduler-timeout", "2"], 2, "cannot reach the Dask scheduler")
    assert snapshot(out) == before
    new = tmp_path / "new"
    refused(capsys, ["sweep", str(path), "-o", str(new), "--scheduler", "tcp://127.0.0.1:9",
                     "--scheduler-timeout", "2"], 2, "tcp://127.0.0.1:9")
    assert not new.exists()


def test_a_sweep_refuses_a_folder_of_other_results(capsys, tmp_path, earlier):
    path = _sweep_file(tmp_path, "    trail: {start: 0.0, stop: 0.16, count: 3}")
    before = snapshot(earlier)
    refused(capsys, ["sweep", str(path), "-o", str(earlier), "--workers", "0"], 2,
            "holds no sweep")
    assert snapshot(earlier) == before


@pytest.mark.parametrize("content", ["not json", "[1, 2]", '{"variables": 3}'])
def test_plot_sweep_of_a_broken_folder(capsys, tmp_path, content):
    (tmp_path / "sweep.json").write_text(content)
    (tmp_path / "points").mkdir()
    (tmp_path / "points" / "a.json").write_text('{"id": "a", "status": "done"}')
    refused(capsys, ["plot-sweep", str(tmp_path)], 2, "cannot draw", "sweep.json")


# 4. Golden files of brim check ------------------------------------------------------------
@pytest.mark.parametrize(("content", "words"), [
    ("[1, 2, 3]", ["holds a list"]),
    ('{"format": 1}', ["no 'structure'"]),
    ('{"format": 1, "structure": {}, "parameter_values": {"a": "x"}, "samples": []}',
     ["parameter_values.a is not a finite number"]),
    ('{"format": 1, "structure": {}, "parameter_values": {"a": NaN}, "samples": []}',
     ["not valid JSON", "NaN"]),
    ('{"format": 1, "structure": {}, "parameter_values": {}, "samples": [3]}',
     ["samples[0] is not a mapping"]),
    ("{not json", ["not valid JSON"]),
    ("", ["not valid JSON"]),
    ("\udcff", ["UTF-8"]),
])
def test_a_broken_golden_file(capsys, tmp_path, content, words):
    model = tmp_path / "disc.yaml"
    model.write_text(DISC.read_text())
    golden = tmp_path / "disc.yaml.check.json"
    golden.write_bytes(content.encode("utf-8", "surrogateescape"))
    assert main(["check", str(model)]) == 1
    captured = capsys.readouterr()
    text = captured.out + captured.err
    for word in [str(golden), "brim check --update", *words]:
        assert word in text, text
    assert "Traceback" not in text and "internal error" not in text
    assert golden.read_bytes() == content.encode("utf-8", "surrogateescape")


def test_a_golden_file_that_is_a_folder(capsys, tmp_path):
    model = tmp_path / "disc.yaml"
    model.write_text(DISC.read_text())
    (tmp_path / "disc.yaml.check.json").mkdir()
    assert main(["check", str(model)]) == 1
    assert "is a folder" in capsys.readouterr().out
    refused(capsys, ["check", "--update", str(model)], 2, "a folder of that name")


def test_a_golden_file_that_is_a_fifo_does_not_block(tmp_path):
    model = tmp_path / "disc.yaml"
    model.write_text(DISC.read_text())
    os.mkfifo(tmp_path / "disc.yaml.check.json")
    result = run("check", str(model))
    assert result.returncode == 1
    assert "not a regular file" in result.stdout and "brim check --update" in result.stdout
    assert "Traceback" not in result.stderr


# 5. And more --------------------------------------------------------------------------------
def test_a_model_file_that_is_a_fifo_or_a_folder(tmp_path):
    fifo = tmp_path / "model.yaml"
    os.mkfifo(fifo)
    for command in (["validate", str(fifo)], ["derive", str(fifo)],
                    ["simulate", str(fifo), "-o", str(tmp_path / "out")],
                    ["eig", str(fifo)], ["linearize", str(fifo), "--speed", "1"],
                    ["describe-symbols", str(fifo)], ["check", str(fifo)],
                    ["sweep", str(fifo), "-o", str(tmp_path / "out")],
                    ["simulate", str(tmp_path), "-o", str(tmp_path / "out")]):
        result = run(*command)
        assert result.returncode == 2, (command, result.stderr)
        assert "not a regular file" in result.stderr or "is a folder" in result.stderr
        assert "Traceback" not in result.stderr
    assert not (tmp_path / "out").exists()


def test_an_unanswering_scheduler_times_out(tmp_path):
    pytest.importorskip("distributed")
    import socket

    # A listening socket that never answers: the connection must give up on its own.
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(1)
    port = server.getsockname()[1]
    try:
        start = time.perf_counter()
        result = run("sweep", str(MODELS / "benchmark_trail_sweep.yaml"), "-o",
                     str(tmp_path / "out"), "--scheduler", f"tcp://127.0.0.1:{port}",
                     "--scheduler-timeout", "3")
    finally:
        server.close()
    assert result.returncode == 2
    assert f"127.0.0.1:{port}" in result.stderr and "Traceback" not in result.stderr
    assert time.perf_counter() - start < 60
    assert not (tmp_path / "out").exists()


def test_a_closed_pipe_ends_quietly():
    process = subprocess.Popen([sys.executable, "-m", "brim_cli", "list-components"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT)
    process.stdout.read(10)
    process.stdout.close()
    _, err = process.communicate(timeout=60)
    assert process.returncode in (0, 141, -signal.SIGPIPE)
    assert b"Traceback" not in err


def _long_simulation(path: Path, earlier: Path) -> subprocess.Popen:
    """``brim simulate`` of a long run, with Ctrl-C and SIGTERM at their defaults in the
    child (a test run started in the background inherits an ignored SIGINT)."""
    def defaults() -> None:
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)

    return subprocess.Popen([sys.executable, "-m", "brim_cli", "simulate", str(path), "-o",
                             str(earlier), "--max-rows", "10000000"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=ROOT, preexec_fn=defaults)


def test_ctrl_c_during_a_simulation_writes_nothing(tmp_path, earlier):
    path = _model(tmp_path, DISC, lambda s: s.replace("duration: 3.0", "duration: 3000.0"))
    before = snapshot(earlier)
    process = _long_simulation(path, earlier)
    try:
        deadline = time.time() + 50
        while time.time() < deadline:  # wait until it simulates
            time.sleep(0.5)
            if process.poll() is not None:
                break
            if any(p.name.startswith(".") for p in earlier.parent.iterdir()) or \
                    time.time() > deadline - 40:
                break
        process.send_signal(signal.SIGINT)
        _, err = process.communicate(timeout=60)
    finally:
        process.kill()
    assert process.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err
    assert snapshot(earlier) == before
    assert [p.name for p in earlier.parent.iterdir() if p.name.startswith(".")] == []


def test_schema_output_that_is_a_folder_or_a_device(capsys, tmp_path):
    refused(capsys, ["schema", "--output", str(tmp_path)], 2, "is a folder")
    refused(capsys, ["schema", "--check", str(tmp_path)], 2, "is a folder")
    fifo = tmp_path / "null"  # as /dev/null: a device or a pipe is never replaced by a file
    os.mkfifo(fifo)
    refused(capsys, ["schema", "--output", str(fifo)], 2, "not a regular file")
    assert fifo.is_fifo()
    refused(capsys, ["schema", "--check", "/dev/zero"], 2, "not a regular file")


# Units on the axes ------------------------------------------------------------------------
def test_units_come_from_what_each_signal_does(benchmark_numeric):
    from brim_cli.dynamics import parameter_vector
    from brim_cli.simulation.units import signal_units

    numeric, values, _ = benchmark_numeric
    units = signal_units(numeric, parameter_vector(numeric, values))
    assert units["bicycle_q1"] == "m" and units["bicycle_u1"] == "m/s"  # contact point
    assert units["bicycle_q4"] == "rad" and units["bicycle_u4"] == "rad/s"  # roll
    assert units["bicycle_q6"] == "rad" and units["bicycle_u6"] == "rad/s"  # rear wheel
    assert units["steer_T"] == "N m"
    assert units["kinetic_energy"] == "J" and units["t"] == "s"


def test_simulation_plots_label_units(tmp_path, ylabels):
    labels = ylabels
    assert main(["simulate", str(DISC), "-o", str(tmp_path / "out"), "--no-animation",
                 "--duration", "0.1"]) == 0
    assert "[rad]" in labels and "[m]" in labels and "[rad/s]" in labels
    assert "[m/s]" in labels


# LaTeX as the field writes it ---------------------------------------------------------------
def test_latex_export_reads_like_the_field():
    import sympy as sm

    from brim_cli.dynamics import form_eoms
    from brim_cli.model_files.export import latex_names, symbolic_exports
    from brim_cli.pipeline import build_model, load_model_file

    built = build_model(load_model_file(WHIPPLE))
    eoms = form_eoms(built.system)
    tex = symbolic_exports(eoms)["equations.tex"]
    body = tex.split(r"\section*{Kinematics}", 1)[1]
    assert r"\[ \dot{q}_{4} = u_{4} \]" in body
    assert "bicycle" not in body and "(t)" not in body and r"\left(t \right)" not in body
    assert "d_{1}" in body and "r^{\\text{rear wheel}}" in body  # two wheels: two r
    assert r"\verb|bicycle_q4|" in tex  # the legend names the file's symbols
    names = latex_names([sm.Symbol("bicycle_q1"), sm.Symbol("disc_q1"), sm.Symbol("tire_Fz"),
                         sm.Symbol("left_shoulder_q_flexion"), sm.Symbol("steer_T")],
                        ["bicycle", "disc", "tire", "left_shoulder"])
    assert names["bicycle_q1"] == r"q_{1}^{\text{bicycle}}"
    assert names["disc_q1"] == r"q_{1}^{\text{disc}}"
    assert names["tire_Fz"] == "F_{z}" and names["steer_T"] == "T"
    assert names["left_shoulder_q_flexion"] == r"q_{\text{flexion}}"
    assert len(set(names.values())) == len(names)


def test_extreme_but_finite_numbers(capsys, tmp_path):
    refused(capsys, ["linearize", str(WHIPPLE), "--speed", "1e300"], 2, "cannot linearize",
            "not finite")
    refused(capsys, ["eig", str(WHIPPLE), "--speeds", "1e300"], 2, "cannot linearize")
    out = tmp_path / "tiny"
    assert main(["simulate", str(DISC), "-o", str(out), "--duration", "1e-300",
                 "--no-animation", "--no-plots"]) == 0
    assert (out / "trajectory.csv").is_file()


def test_names_with_a_nul_byte(capsys):
    refused(capsys, ["derive", "model\0.yaml"], 2, "NUL")
    refused(capsys, ["simulate", str(DISC), "-o", "out\0put"], 2, "--output")


def test_sigterm_cleans_up_like_ctrl_c(tmp_path, earlier):
    path = _model(tmp_path, DISC, lambda s: s.replace("duration: 3.0", "duration: 3000.0"))
    before = snapshot(earlier)
    process = _long_simulation(path, earlier)
    try:
        time.sleep(8)
        process.terminate()
        _, err = process.communicate(timeout=60)
    finally:
        process.kill()
    assert process.returncode == 130, err
    assert "Traceback" not in err
    assert snapshot(earlier) == before
    assert [p.name for p in earlier.parent.iterdir() if p.name.startswith(".")] == []


def test_a_simulation_sweep_with_a_broken_controller_writes_nothing(capsys, tmp_path):
    path = _model(tmp_path, MODELS / "benchmark_speed_sweep.yaml", lambda s: s.replace(
        "steer_T: {type: constant, value: 0}",
        "steer_T: {type: expression, expression: 'steer_T * 2'}"))
    out = tmp_path / "out"
    refused(capsys, ["sweep", str(path), "-o", str(out), "--workers", "0"], 1,
            "simulation.inputs.steer_T", "itself")
    assert not out.exists()


@pytest.mark.parametrize(("edit", "codes"), [
    (("steer_T: {type: constant, value: 0}", "steer_T: {type: constant, value: .nan}"), (1, 2)),
    (("bicycle_u4: 0.5", "bicycle_u4: .nan"), (1, 2)),
    (("forward_speed: 5.0", "forward_speed: .inf"), (1, 2)),
])
def test_non_finite_values_in_the_simulation_section_write_nothing(capsys, tmp_path, earlier,
                                                                   edit, codes):
    # 1 when the file check refuses the number, 2 when it reaches the simulator.
    path = _model(tmp_path, WHIPPLE, lambda s: s.replace(*edit))
    before = snapshot(earlier)
    assert main(["simulate", str(path), "-o", str(earlier), "--no-animation"]) in codes
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err and "internal error" not in captured.err
    assert "nan" in (captured.err + captured.out).lower() or \
        "inf" in (captured.err + captured.out).lower() or "finite" in captured.err
    assert snapshot(earlier) == before


# 9. Optimization sections ----------------------------------------------------------------
# Problem 1 of the SymBRiM paper on 60 nodes. Every case is refused before IPOPT runs: the
# documented exit code (docs/optimal_control.md: 1 an invalid file, 2 a problem that cannot
# start), the key of the section it is about, no traceback and an earlier output folder
# left exactly as it was.
LANE_CHANGE = MODELS / "paper_lane_change_1.yaml"
BICYCLES = ROOT / "brim_cli" / "parameters" / "data" / "bicycleparameters"
END = "values: {bicycle_q1: 18, bicycle_q2: 1, bicycle_q3: 0, bicycle_q4: 0, bicycle_q7: 0}"
FIXED_DRIVE = ("  inputs: [drive_torque, steer_torque]\n",
               ("  inputs: [steer_torque]\n  fixed_inputs: {drive_torque: {type: constant, "
                "value: 0}}\n"))


def _lane_change(tmp_path: Path, *edits: tuple[str, str]) -> Path:
    text = LANE_CHANGE.read_text().replace("bicycle: Browser",
                                           f"bicycle: Browser\n    data: {BICYCLES}")
    for old, new in (("nodes: 180", "nodes: 60"), *edits):
        assert old in text, old
        text = text.replace(old, new, 1)
    path = tmp_path / "lane_change.yaml"
    path.write_text(text)
    return path


def _guess(entry: str) -> tuple[str, str]:
    return ("  constraints:\n", f"  initial_guess: {entry}\n  constraints:\n")


def _solver(entry: str) -> tuple[str, str]:
    return ("  constraints:\n", f"  solver: {entry}\n  constraints:\n")


def _before_end(entry: str) -> tuple[str, str]:
    """A constraint entry before the one at the end (which becomes constraints[2])."""
    return ("- at: end\n", f"- {entry}\n    - at: end\n")


@pytest.fixture
def earlier_solution(tmp_path):
    """An output folder holding an earlier solution."""
    folder = tmp_path / "results"
    folder.mkdir()
    (folder / "solution.csv").write_text("t,bicycle_q1\n0.0,0.0\n")
    (folder / "metadata.json").write_text('{"status": "solved"}\n')
    return folder


OPTIMIZATION_CASES = {
    # nodes
    "nodes one": (("nodes: 60", "nodes: 1"), 1, "optimization.nodes", "2"),
    "nodes negative": (("nodes: 60", "nodes: -5"), 1, "optimization.nodes", "2"),
    "nodes fraction": (("nodes: 60", "nodes: 2.5"), 1, "optimization.nodes", "integer"),
    "nodes text": (("nodes: 60", "nodes: many"), 1, "optimization.nodes", "number"),
    "nodes too many": (("nodes: 60", "nodes: 1000000000"), 1, "optimization.nodes",
                       "100000"),
    # durations
    "duration zero": (("  duration: 3.6\n  nodes", "  duration: 0\n  nodes"), 1,
                      "optimization.duration", "greater than 0"),
    "duration nan": (("  duration: 3.6\n  nodes", "  duration: .nan\n  nodes"), 1,
                     "optimization.duration", "finite"),
    "duration infinite": (("  duration: 3.6\n  nodes", "  duration: .inf\n  nodes"), 1,
                          "optimization.duration", "finite"),
    "duration with a unit": (("  duration: 3.6\n  nodes", "  duration: 3.6 s\n  nodes"), 1,
                             "optimization.duration", "number"),
    "free duration reversed": (("  duration: 3.6\n  nodes",
                                "  duration: {min: 3.7, max: 3.5}\n  nodes"), 1,
                               "optimization.duration", "above max"),
    "free duration without max": (("  duration: 3.6\n  nodes",
                                   "  duration: {min: 3.5}\n  nodes"), 1,
                                  "optimization.duration", "max"),
    "free duration negative guess": (("  duration: 3.6\n  nodes",
                                      "  duration: {min: 3.5, max: 3.7, guess: -1}\n  nodes"),
                                     1, "optimization.duration", "greater than 0"),
    # bounds
    "bounds reversed": (("bicycle_q1: [-0.1, 18.1]", "bicycle_q1: [18.1, -0.1]"), 1,
                        "optimization.bounds.bicycle_q1", "above the upper bound"),
    "bounds one number": (("bicycle_q1: [-0.1, 18.1]", "bicycle_q1: [-0.1]"), 1,
                          "optimization.bounds.bicycle_q1[1]", "missing"),
    "bounds nan": (("bicycle_q1: [-0.1, 18.1]", "bicycle_q1: [.nan, 18.1]"), 1,
                   "optimization.bounds.bicycle_q1[0]", "finite"),
    "bounds unknown name": (("bicycle_q1: [-0.1, 18.1]", "bicycle_qq1: [-0.1, 18.1]"), 1,
                            "optimization.bounds.bicycle_qq1", "did you mean 'bicycle_q1'"),
    "bounds of a fixed input": (FIXED_DRIVE, 1, "optimization.bounds.drive_torque",
                                "fixed input"),
    # targets and objective terms
    "target unknown name": (('target: "lane_change(bicycle_q1, 7, 11, 1)"',
                             'target: "lane_change(bicycle_qq1, 7, 11, 1)"'), 1,
                            "optimization.objective[0].target", "bicycle_qq1"),
    "target code": (('target: "lane_change(bicycle_q1, 7, 11, 1)"',
                     'target: "__import__(1)"'), 1, "optimization.objective[0].target",
                    "not allowed"),
    "target empty": (('target: "lane_change(bicycle_q1, 7, 11, 1)"', 'target: ""'), 1,
                     "optimization.objective[0].target", ""),
    "tracking an unknown signal": (("signal: bicycle_q2", "signal: bicycle_qq2"), 1,
                                   "optimization.objective[0].signal",
                                   "did you mean 'bicycle_q2'"),
    "objective without terms": ((("  objective:\n    - {type: tracking, name: path, signal: "
                                  "bicycle_q2,\n       target: \"lane_change(bicycle_q1, 7, "
                                  "11, 1)\", weight: 0.9975}\n    - {type: effort, name: "
                                  "inputs, weight: 0.0025}\n"), "  objective: []\n"), 1,
                                "optimization.objective", "1"),
    "two terms of one name": (("name: inputs, weight", "name: path, weight"), 1,
                              "optimization.objective[1].name", "two objective terms"),
    # weights
    "weight negative": (("weight: 0.0025", "weight: -0.0025"), 1,
                        "optimization.objective[1].weight", "greater than or equal to 0"),
    "weight nan": (("weight: 0.0025", "weight: .nan"), 1, "optimization.objective[1].weight",
                   "finite"),
    "weight text": (("weight: 0.0025", "weight: heavy"), 1,
                    "optimization.objective[1].weight", "number"),
    # constraints
    "constraint outside its bounds": ((END, END.replace("q1: 18,", "q1: 18.5,")), 1,
                                      "optimization.constraints[1].values.bicycle_q1",
                                      "outside its bounds [-0.1, 18.1]"),
    "constraint twice at a node": (_before_end("{node: -1, values: {bicycle_q1: 17}}"), 1,
                                   "optimization.constraints[2].values.bicycle_q1",
                                   "fixed to 17 at node 59 by constraints[1] already"),
    "constraint node outside": (("- node: 1", "- node: 60"), 1,
                                "optimization.constraints[0].node", "outside the 60"),
    "constraint at nowhere": (("- at: end", "- at: middle"), 1,
                              "optimization.constraints[1].at", "start"),
    "constraint node and at": (("- at: end\n", "- at: end\n      node: 3\n"), 1,
                               "optimization.constraints[1]", "give one of node, at and time"),
    "constraint after the end": (("- at: end", "- time: 4"), 1,
                                 "optimization.constraints[1].time", "after the end"),
    "constraint at a time of a free duration": (
        ("  duration: 3.6\n  nodes", "  duration: {min: 3.5, max: 3.7}\n  nodes"),
        ("- at: end", "- time: 3.5"), 1, "optimization.constraints[1].time",
        "fixed duration"),
    "constraint of an unknown name": ((END, END.replace("bicycle_q7: 0", "bicycle_q77: 0")),
                                      1, "optimization.constraints[1].values.bicycle_q77",
                                      "did you mean"),
    "constraint value nan": ((END, END.replace("q2: 1,", "q2: .nan,")), 1,
                             "optimization.constraints[1].values.bicycle_q2", "finite"),
    "periodic unknown name": (_before_end("periodic: [bicycle_q99]"),
                              1, "optimization.constraints[1].periodic[0]", "bicycle_q99"),
    "constraint of a fixed input": (FIXED_DRIVE, (END, END[:-1] + ", drive_torque: 0}"), 1,
                                    "optimization.constraints[1].values.drive_torque",
                                    "fixed input"),
    "periodic fixed input": (FIXED_DRIVE, _before_end("periodic: [drive_torque]"), 1,
                             "optimization.constraints[1].periodic[0]", "fixed input"),
    "dependent coordinate against the constraints": (
        ("bicycle_q7: 0, bicycle_q8: 0}", "bicycle_q7: 0, bicycle_q8: 0, bicycle_q5: 1.2}"),
        2, "optimization.constraints[0].values", "holonomic"),
    # initial guesses
    "guess of an unknown type": (_guess("{type: magic}"), 1,
                                 "optimization.initial_guess.type", "magic"),
    "guess csv missing": (_guess("{type: csv, file: nowhere.csv}"), 1,
                          "optimization.initial_guess.file", "nowhere.csv"),
    "guess csv without states": (_guess("{type: csv, file: few.csv}"), 1,
                                 "optimization.initial_guess.file", "no column(s)"),
    "guess csv not numbers": (_guess("{type: csv, file: words.csv}"), 1,
                              "optimization.initial_guess.file", "not a number"),
    "guess csv backwards": (_guess("{type: csv, file: backwards.csv}"), 1,
                            "optimization.initial_guess.file", "increase"),
    "guess solution folder missing": (_guess("{type: solution, folder: nothing_here}"), 1,
                                      "optimization.initial_guess.folder", "nothing_here"),
    "guess constant of an unknown name": (_guess("{type: constant, values: {bicycle_q0: 1}}"),
                                          1, "optimization.initial_guess.values.bicycle_q0",
                                          "bicycle_q0"),
    "guess initial condition unknown": (
        _guess("{type: simulation, initial_conditions: {bicycle_u0: 1}}"), 1,
        "optimization.initial_guess.initial_conditions.bicycle_u0", "bicycle_u0"),
    # collocations
    "collocation unknown": (("collocation: backward_euler", "collocation: euler"), 1,
                            "optimization.collocation", "trapezoidal"),
    "collocation a number": (("collocation: backward_euler", "collocation: 3"), 1,
                             "optimization.collocation", "backward_euler"),
    "free first node of a trapezoid": (("collocation: backward_euler",
                                        "collocation: trapezoidal"), 1,
                                       "optimization.consistent_start", "backward_euler option"),
    # tolerances and the solver
    "tolerance zero": (_solver("{tolerance: 0}"), 1,
                       "optimization.solver.tolerance", "greater than 0"),
    "tolerance negative": (_solver("{tolerance: -1e-8}"), 1,
                           "optimization.solver.tolerance", "greater than 0"),
    "tolerance nan": (_solver("{tolerance: .nan}"), 1,
                      "optimization.solver.tolerance", "finite"),
    "no iterations": (_solver("{max_iterations: 0}"),
                      1, "optimization.solver.max_iterations", "greater than or equal to 1"),
    "hessian unknown": (_solver("{hessian: approximate}"), 1,
                        "optimization.solver.hessian", "limited-memory"),
    "solver setting unknown": (_solver("{linear_solver: ma57}"), 1,
                               "optimization.solver.linear_solver", "linear_solver"),
}


@pytest.mark.parametrize("case", list(OPTIMIZATION_CASES))
def test_bad_optimization_sections_write_nothing(case, capsys, tmp_path, earlier_solution):
    *edits, code, key, words = OPTIMIZATION_CASES[case]
    path = _lane_change(tmp_path, *edits)
    (tmp_path / "few.csv").write_text("t,bicycle_q1\n0,0\n3.6,18\n")
    states = ",".join(f"bicycle_q{i}" for i in range(1, 9)) + "," + \
        ",".join(f"bicycle_u{i}" for i in range(1, 9))
    (tmp_path / "words.csv").write_text(f"t,{states}\n0{',0' * 16}\n3.6{',zero' * 16}\n")
    (tmp_path / "backwards.csv").write_text(f"t,{states}\n3.6{',0' * 16}\n0{',0' * 16}\n")
    before = snapshot(earlier_solution)
    out = refused(capsys, ["optimize", str(path), "-o", str(earlier_solution), "--no-plots",
                           "--no-animation"], code, key, words)
    assert "nothing was written" in out or code == 1 and "problem(s)" in out
    assert snapshot(earlier_solution) == before
    # a file problem is one for brim validate too, located at the same key (the guess's
    # files and two constraints of one node are found when the problem is made)
    if code == 1 and not any(word in case for word in ("csv", "folder", "twice")):
        refused(capsys, ["validate", str(path)], 1, f"error: {key}: ")


def test_a_periodic_constraint_needs_no_node(tmp_path):
    """``{periodic: [names]}`` ties the first and last node: no node, at or time."""
    from brim_cli.optimal_control.model_file import problem_from_file
    from brim_cli.pipeline import open_model

    path = _lane_change(tmp_path, _before_end("periodic: [bicycle_q4, steer_torque]"))
    assert main(["validate", str(path)]) == 0
    problem = problem_from_file(open_model(path)).problem
    assert problem.constraints[1].periodic == ["bicycle_q4", "steer_torque"]


def test_optimize_and_sweep_refuse_files_and_folders_as_documented(capsys, tmp_path,
                                                                   earlier_solution):
    """Usage (2): no such file, an output that is a file or the input; an invalid file
    (1): no optimization section, an optimization file with no sweep section."""
    path = _lane_change(tmp_path)
    plain = tmp_path / "plain.txt"
    plain.write_text("not a folder\n")
    before = snapshot(earlier_solution)
    for argv, code, words in (
            (["optimize", str(tmp_path / "none.yaml"), "-o", str(earlier_solution)], 2,
             ("none.yaml",)),
            (["optimize", str(path), "-o", str(plain)], 2, ("is a file",)),
            (["optimize", str(path), "-o", str(path)], 2, ("is the input file",)),
            (["optimize", str(WHIPPLE), "-o", str(earlier_solution)], 1,
             ("no 'optimization' section", "nothing was written")),
            (["sweep", str(path), "-o", str(earlier_solution), "--workers", "0"], 1,
             ("no 'sweep' section",))):
        refused(capsys, argv, code, *words)
    assert snapshot(earlier_solution) == before
    assert plain.read_text() == "not a folder\n"
