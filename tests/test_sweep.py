"""brim sweep: the benchmark's critical speeds over trail, Dask, resuming, failures."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from brim_cli.cli.main import main

from oracles import CAPSIZE_SPEED, WEAVE_SPEED

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"


def _rows(folder: Path) -> list[dict[str, str]]:
    with open(folder / "summary.csv", newline="") as stream:
        return list(csv.DictReader(stream))


def _trail_sweep(tmp_path: Path, trails: str = "[0.06, 0.08, 0.1]",
                 speeds: str = "0:10:0.5") -> Path:
    text = (MODELS / "benchmark_trail_sweep.yaml").read_text()
    text = text.replace("trail: {start: 0.0, stop: 0.16, count: 9}", f"trail: {trails}")
    text = text.replace("speeds: 0:10:0.25", f"speeds: {speeds}")
    path = tmp_path / "trail.yaml"
    path.write_text(text)
    return path


def _speed_sweep(tmp_path: Path, speeds: str, duration: float = 2.0,
                 extra: str = "") -> Path:
    text = (MODELS / "benchmark_speed_sweep.yaml").read_text()
    text = text.replace("duration: 8.0", f"duration: {duration}")
    text = text.replace("initial_conditions.forward_speed: {start: 1.0, stop: 8.0, count: 15}",
                        f"initial_conditions.forward_speed: {speeds}{extra}")
    path = tmp_path / "speeds.yaml"
    path.write_text(text)
    return path


def test_trail_sweep_finds_the_benchmark_critical_speeds(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["sweep", str(_trail_sweep(tmp_path)), "-o", str(out), "--workers", "2"]) == 0
    assert "3 point(s): 0 done before, 3 computed now (0 failed)" in capsys.readouterr().out
    rows = {round(float(r["trail"]), 6): r for r in _rows(out)}
    benchmark = rows[0.08]  # the benchmark's own trail (oracles §1)
    assert float(benchmark["weave_speed"]) == pytest.approx(WEAVE_SPEED, abs=1e-8)
    assert float(benchmark["capsize_speed"]) == pytest.approx(CAPSIZE_SPEED, abs=1e-8)
    assert float(benchmark["stable_from"]) == pytest.approx(WEAVE_SPEED, abs=1e-8)
    # More trail, more self-stability: both critical speeds rise with the trail.
    weave = [float(rows[c]["weave_speed"]) for c in (0.06, 0.08, 0.1)]
    capsize = [float(rows[c]["capsize_speed"]) for c in (0.06, 0.08, 0.1)]
    assert weave == sorted(weave) and capsize == sorted(capsize)
    assert (out / "stability_map.png").read_bytes()[:4] == b"\x89PNG"
    umask = os.umask(0)
    os.umask(umask)
    for written in (out / "summary.csv", out / "sweep.json", *(out / "points").iterdir()):
        assert written.stat().st_mode & 0o777 == 0o666 & ~umask, written  # as open() makes
    # Rerunning does nothing new.
    assert main(["sweep", str(_trail_sweep(tmp_path)), "-o", str(out)]) == 0
    assert "3 done before, 0 computed now" in capsys.readouterr().out


@pytest.mark.slow
def test_the_same_sweep_on_a_local_dask_cluster_gives_identical_results(tmp_path, capsys):
    distributed = pytest.importorskip("distributed")
    path = _trail_sweep(tmp_path)
    local, remote = tmp_path / "local", tmp_path / "dask"
    assert main(["sweep", str(path), "-o", str(local), "--workers", "0"]) == 0
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        assert main(["sweep", str(path), "-o", str(remote), "--scheduler",
                     cluster.scheduler_address]) == 0
        with distributed.Client(cluster) as client:
            compiled = client.run(lambda: __import__(
                "brim_cli.sweeps.work", fromlist=["COMPILATIONS"]).COMPILATIONS)
    # The model went to each worker once: at most one compilation per worker.
    assert len(compiled) == 2 and all(count <= 1 for count in compiled.values())
    assert sum(compiled.values()) >= 1
    keep = ("index", "id", "status", "trail", "weave_speed", "capsize_speed", "stable_from",
            "stable_to")
    assert [{k: r[k] for k in keep} for r in _rows(local)] == \
        [{k: r[k] for k in keep} for r in _rows(remote)]
    assert "on the Dask cluster at tcp://127.0.0.1:" in capsys.readouterr().err


def test_an_unreachable_scheduler_is_a_usage_error(tmp_path, capsys):
    pytest.importorskip("distributed")
    out = tmp_path / "out"
    assert main(["sweep", str(_trail_sweep(tmp_path)), "-o", str(out), "--scheduler",
                 "tcp://127.0.0.1:9"]) == 2
    assert "cannot reach the Dask scheduler at tcp://127.0.0.1:9" in capsys.readouterr().err


@pytest.mark.slow
def test_a_killed_sweep_resumes_without_recomputing(tmp_path, capsys):
    path = _speed_sweep(tmp_path, "{start: 3.0, stop: 6.0, count: 7}", duration=3.0)
    out = tmp_path / "out"
    command = [sys.executable, "-m", "brim_cli", "sweep", str(path), "-o", str(out),
               "--workers", "1", "--no-plots"]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               start_new_session=True)
    points = out / "points"
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline:
        if points.is_dir() and len(list(points.glob("*.json"))) >= 2:
            break
        time.sleep(0.05)
    os.killpg(process.pid, signal.SIGKILL)  # the sweep and its worker, at once
    process.wait(timeout=60)
    finished = {p.name: (p.stat().st_mtime_ns, p.read_text()) for p in points.glob("*.json")}
    assert 2 <= len(finished) < 7
    assert main(["sweep", str(path), "-o", str(out), "--workers", "1", "--no-plots"]) == 0
    assert f"{len(finished)} done before, {7 - len(finished)} computed now" in \
        capsys.readouterr().out
    for name, (mtime, text) in finished.items():  # untouched by the second run
        assert (points / name).stat().st_mtime_ns == mtime
        assert (points / name).read_text() == text
    rows = _rows(out)
    assert [r["status"] for r in rows] == ["done"] * 7
    assert [r["fell"] for r in rows[:1]] == ["True"] and rows[-1]["fell"] == "False"


def test_a_failing_point_is_recorded_and_the_sweep_goes_on(tmp_path, capsys):
    # The input log(1 - t) cannot be evaluated from t = 1 s: the longer run fails.
    path = _speed_sweep(tmp_path, "[5.0]", duration=1.5,
                        extra="\n    duration: [0.5, 1.5]")
    text = path.read_text().replace("steer_T: {type: constant, value: 0}",
                                    "steer_T: {type: expression, expression: 'log(1 - t)'}")
    path.write_text(text)
    out = tmp_path / "out"
    assert main(["sweep", str(path), "-o", str(out), "--workers", "0"]) == 1
    captured = capsys.readouterr()
    assert "2 point(s): 0 done before, 2 computed now (1 failed)" in captured.out
    short, long = _rows(out)
    assert short["status"] == "done" and short["outcome"] == "complete"
    assert long["status"] == "failed" and "could not be evaluated" in long["error"]
    assert float(long["t_end"]) < 1.0 + 1e-9
    record = json.loads((out / "points" / f"{long['id']}.json").read_text())
    assert record["status"] == "failed" and record["variables"]["duration"] == 1.5


def test_sweep_file_errors_are_located(tmp_path, capsys):
    path = _trail_sweep(tmp_path)
    path.write_text(path.read_text().replace("front_frame_d3: -cos", "front_frame_d33: -cos")
                    .replace("grid:\n    trail:", "grid:\n    initial_conditions.bicycle_u4: "
                             "[0.1]\n    trail:"))
    assert main(["sweep", str(path), "-o", str(tmp_path / "out")]) == 1
    out = capsys.readouterr().out
    assert "error: sweep.grid.initial_conditions.bicycle_u4: 'initial_conditions." \
        "bicycle_u4' is a simulation setting; this sweep computes eigenvalues" in out
    assert "error: sweep.set.front_frame_d33: 'front_frame_d33' is not a parameter of the " \
        "equations of motion; did you mean 'front_frame_d3'" in out
    assert not (tmp_path / "out").exists()


def test_a_folder_of_another_sweep_is_refused(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["sweep", str(_trail_sweep(tmp_path, "[0.08]")), "-o", str(out),
                 "--workers", "0"]) == 0
    assert main(["sweep", str(_trail_sweep(tmp_path, "[0.08, 0.09]")), "-o", str(out),
                 "--workers", "0"]) == 2
    assert "holds the results of another sweep" in capsys.readouterr().err


def test_plot_sweep_redraws_and_metrics_plot(tmp_path, capsys):
    out = tmp_path / "out"
    path = _speed_sweep(tmp_path, "[1.0, 5.0]", duration=1.0)
    assert main(["sweep", str(path), "-o", str(out), "--workers", "0", "--no-plots"]) == 0
    assert not (out / "metrics.png").exists()
    assert main(["plot-sweep", str(out)]) == 0
    assert (out / "metrics.png").read_bytes()[:4] == b"\x89PNG"
    assert main(["plot-sweep", str(tmp_path)]) == 2
