"""`brim sweep` throughput: points per second with 1 and 2 local workers.

Each point is a 2 s simulation of the uncontrolled benchmark Whipple bicycle
(``models/benchmark_speed_sweep.yaml`` with 2 s and 16 forward speeds from 4 to
8 m/s, where it stays up). The baseline, measured in the same run, is one such
simulation alone (set up and solved from the derived model, best of three);
the overhead per point is what one more point costs a worker beyond that (the
difference between a 16-point and a 1-point sweep separates the fixed start-up).

Run: ``python benchmarks/bench_sweep.py``
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
POINTS = 16


def _sweep_file(folder: Path, points: int) -> Path:
    text = (ROOT / "models" / "benchmark_speed_sweep.yaml").read_text()
    text = text.replace("duration: 8.0", "duration: 2.0").replace(
        "initial_conditions.forward_speed: {start: 1.0, stop: 8.0, count: 15}",
        f"initial_conditions.forward_speed: {{start: 4.0, stop: 8.0, count: {points}}}")
    path = folder / f"sweep_{points}.yaml"
    path.write_text(text)
    return path


def _single_run(path: Path, cache: Path) -> float:
    """Best of three: one 2 s simulation from the derived model, in a fresh process."""
    code = f"""
import os, time
os.environ["BRIM_CACHE_DIR"] = {str(cache)!r}
from brim_cli.model_files import build_model, load_model_file
from brim_cli.model_files.derive import derive
from brim_cli.simulation.run import prepare
derived = derive(build_model(load_model_file({str(path)!r})))
best = float("inf")
for _ in range(3):
    start = time.perf_counter()
    run = prepare(derived)
    result = run.solve()
    best = min(best, time.perf_counter() - start)
assert result.complete
print(best)
"""
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                         text=True)
    return float(out.stdout.split()[-1])


def _sweep(path: Path, out: Path, workers: int, cache: Path, points: int = POINTS) -> float:
    """Wall time of ``brim sweep`` in a fresh process, start-up included."""
    env = {**os.environ, "BRIM_CACHE_DIR": str(cache)}
    start = time.perf_counter()
    result = subprocess.run([sys.executable, "-m", "brim_cli", "sweep", str(path), "-o",
                             str(out), "--workers", str(workers), "--no-plots", "--json"],
                            check=True, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - start
    counts = json.loads(result.stdout)
    assert counts["computed"] == points and counts["failed"] == 0, counts
    return wall


def main() -> None:
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch)
        cache = folder / "cache"
        path, one = _sweep_file(folder, POINTS), _sweep_file(folder, 1)
        _sweep(path, folder / "warm", 0, cache)  # derive once, so both runs use the cache
        single = _single_run(path, cache)
        walls = {n: _sweep(path, folder / f"w{n}", n, cache) for n in (1, 2)}
        fixed = {n: _sweep(one, folder / f"one{n}", n, cache, 1) for n in (1, 2)}
    print(f"baseline, one 2 s simulation alone (set-up and solve): {single:.3f} s")
    for n, wall in walls.items():
        marginal = (wall - fixed[n]) / (POINTS - 1)  # cost of one more point
        print(f"{n} worker(s): {POINTS} points in {wall:.1f} s = {POINTS / wall:.2f} points/s "
              f"(start-up {fixed[n] - marginal:.1f} s: interpreter, model file, workers); "
              f"each further point {marginal:.3f} s wall, {marginal * n:.3f} s of a worker: "
              f"overhead {marginal * n - single:+.3f} s per point "
              f"({marginal * n / single:.2f}x one run alone)")
    print(f"speed-up with 2 workers: {walls[1] / walls[2]:.2f}x overall, "
          f"{(walls[1] - fixed[1]) / (walls[2] - fixed[2]):.2f}x beyond start-up")


if __name__ == "__main__":
    main()
