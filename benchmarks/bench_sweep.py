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

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
POINTS = 16
LAST_CPU = [0.0]  # CPU seconds of the last sweep, its worker processes included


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
from brim_cli.model_files.derive import derive
from brim_cli.pipeline import build_model, load_model_file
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
                         text=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    return float(out.stdout.split()[-1])


def _sweep(path: Path, out: Path, workers: int, cache: Path, points: int = POINTS,
           checkout: Path = ROOT) -> float:
    """Wall time of ``brim sweep`` in a fresh process, start-up included."""
    env = {**os.environ, "BRIM_CACHE_DIR": str(cache), "PYTHONPATH": str(checkout)}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    result = subprocess.run([sys.executable, "-m", "brim_cli", "sweep", str(path), "-o",
                             str(out), "--workers", str(workers), "--no-plots", "--json"],
                            check=True, capture_output=True, text=True, env=env,
                            cwd=checkout)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    LAST_CPU[0] = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    counts = json.loads(result.stdout)
    assert counts["computed"] == points and counts["failed"] == 0, counts
    return wall


def compare_old(old: str, repeat: int) -> None:
    """Points per second of the 16-point sweep on ``old`` and on this checkout."""
    with tempfile.TemporaryDirectory(prefix="brim-bench-sweep-") as scratch:
        folder = Path(scratch)
        tree = folder / "old"
        subprocess.run(["git", "worktree", "add", "--detach", str(tree), old], cwd=ROOT,
                       check=True, capture_output=True)
        try:
            path = _sweep_file(folder, POINTS)
            checkouts = {"old": (tree, folder / "cache-old"), "new": (ROOT, folder / "cache-new")}
            for name, (checkout, cache) in checkouts.items():  # derive once, warm the cache
                _sweep(path, folder / f"warm-{name}", 0, cache, checkout=checkout)
            walls: dict[tuple[str, int], list[float]] = {}
            cpus: dict[tuple[str, int], list[float]] = {}
            runs = 0
            for _ in range(repeat):
                for workers in (1, 2):
                    for name, (checkout, cache) in checkouts.items():
                        runs += 1
                        walls.setdefault((name, workers), []).append(_sweep(
                            path, folder / f"run{runs}", workers, cache, checkout=checkout))
                        cpus.setdefault((name, workers), []).append(LAST_CPU[0])
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=ROOT,
                           capture_output=True)
    print(f"brim sweep, {POINTS} two-second simulations, whole command (best of {repeat}, "
          f"runs alternated), against {old}:")
    for workers in (1, 2):
        best = {name: min(walls[name, workers]) for name in ("old", "new")}
        print(f"  {workers} worker(s): {old} {POINTS / best['old']:.2f} points/s "
              f"({best['old']:.1f} s), this {POINTS / best['new']:.2f} points/s "
              f"({best['new']:.1f} s): {best['old'] / best['new']:.1f}x; every run (s): old "
              + " ".join(f"{v:.1f}" for v in walls["old", workers]) + ", this "
              + " ".join(f"{v:.1f}" for v in walls["new", workers]))
        # the best run of each is the least loaded one; under a changing load one lucky
        # run moves it, the medians less so
        median = {name: statistics.median(walls[name, workers]) for name in ("old", "new")}
        print(f"    medians: {old} {median['old']:.1f} s, this {median['new']:.1f} s: "
              f"{median['old'] / median['new']:.1f}x")
        cpu = {name: min(cpus[name, workers]) for name in ("old", "new")}
        print(f"    CPU time of the command and its workers: {old} {cpu['old']:.1f} s, "
              f"this {cpu['new']:.1f} s: {cpu['old'] / cpu['new']:.1f}x")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--old", metavar="REV", help="also run the sweeps on REV")
    parser.add_argument("--repeat", type=int, default=2, help="timed runs of each")
    args = parser.parse_args()
    if args.old:
        compare_old(args.old, args.repeat)
        print()
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch)
        cache = folder / "cache"
        path, one = _sweep_file(folder, POINTS), _sweep_file(folder, 1)
        # derive once, so both runs use the cache; each file once, so that both find
        # their prepared record (brim_cli.model_files.prepared: it is kept per file)
        _sweep(path, folder / "warm", 0, cache)
        _sweep(one, folder / "warm-one", 0, cache, 1)
        single = _single_run(path, cache)
        # Best of --repeat, the 16-point and 1-point sweeps alternated: their difference
        # (15 points, under a second) is smaller than one run's noise on a shared machine.
        walls: dict[int, float] = {}
        fixed: dict[int, float] = {}
        for run in range(args.repeat):
            for n in (1, 2):
                walls[n] = min(walls.get(n, float("inf")),
                               _sweep(path, folder / f"w{n}-{run}", n, cache))
                fixed[n] = min(fixed.get(n, float("inf")),
                               _sweep(one, folder / f"one{n}-{run}", n, cache, 1))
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
