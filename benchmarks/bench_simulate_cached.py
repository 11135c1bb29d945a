"""Wall time of a cached ``brim simulate``: the prepared record against the whole path.

Times ``brim simulate models/bicycle_rider_tutorial.yaml -o DIR`` (plots and the GIF
included) in fresh processes, the derivation cached, in two ways in the same run:

* ``record``: this checkout as it is; a file that went through before is simulated
  from its prepared record (`brim_cli.model_files.prepared`), no symbolic model;
* ``whole``: this checkout with ``BRIM_NO_PREPARED=1``, which builds the symbolic
  model from the file every time (the path before the record);
* with ``--old REV`` also that commit, checked out into a temporary git worktree.

Each has its own cache (``BRIM_CACHE_DIR`` in a temporary folder), warmed by one
run first. The runs alternate so that the machine's changing speed falls on all
of them; the best of ``--repeat`` runs of each is compared. The trajectories
must agree (to 1e-12) and the metadata must have the same keys. Also prints
where the time of the best ``record`` run went (metadata.json's timings and the
import of brim_cli, measured alone). The issue's target: under 5 s in all.

The CPU time (user + system, the forked plot drawer included) of the best run is
printed too: on a shared machine it moves less than the wall time.

Run: ``python benchmarks/bench_simulate_cached.py [--repeat 3] [--old ea2b05d]``
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FILE = "models/bicycle_rider_tutorial.yaml"
TARGET = 5.0


CPU: dict[str, list[float]] = {}


def _run(checkout: Path, cache: Path, out: Path, extra: dict[str, str]) -> tuple[float, dict]:
    environment = {**os.environ, "PYTHONPATH": str(checkout), "BRIM_CACHE_DIR": str(cache),
                   **extra}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "brim_cli", "simulate", FILE, "-o", str(out)],
                   cwd=checkout, env=environment, check=True, capture_output=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    CPU.setdefault(str(checkout) + str(extra), []).append(
        after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
    return wall, json.loads((out / "metadata.json").read_text())


def _table(path: Path) -> tuple[list[str], list[list[float]]]:
    with path.open() as handle:
        rows = list(csv.reader(handle))
    return rows[0], [[float(v) for v in row] for row in rows[1:]]


def _import_seconds(checkout: Path) -> float:
    environment = {**os.environ, "PYTHONPATH": str(checkout)}
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import brim_cli.cli.main"], cwd=checkout,
                   env=environment, check=True)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--old", help="also time this commit (a git revision)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="brim-bench-sim-") as scratch_name:
        scratch = Path(scratch_name)
        ways: dict[str, tuple[Path, Path, dict[str, str]]] = {
            "record": (ROOT, scratch / "cache-new", {}),
            "whole": (ROOT, scratch / "cache-new", {"BRIM_NO_PREPARED": "1"}),
        }
        tree = scratch / "old"
        if args.old:
            subprocess.run(["git", "worktree", "add", "--detach", str(tree), args.old],
                           cwd=ROOT, check=True, capture_output=True)
            ways[args.old] = (tree, scratch / "cache-old", {})
        try:
            for name, (checkout, cache, extra) in ways.items():  # derive; write the record
                _run(checkout, cache, scratch / f"warm-{name}", extra)
            walls: dict[str, list[float]] = {name: [] for name in ways}
            metadata: dict[str, dict] = {}
            differences: dict[str, float] = {}
            for k in range(args.repeat):
                for name, (checkout, cache, extra) in ways.items():
                    wall, meta = _run(checkout, cache, scratch / f"{name}-{k}", extra)
                    if not walls[name] or wall < min(walls[name]):
                        metadata[name] = meta
                    walls[name].append(wall)
            imports = {name: min(_import_seconds(ways[name][0]) for _ in range(3))
                       for name in ways if name != "whole"}
            reference_columns, reference = _table(scratch / "whole-0" / "trajectory.csv")
            for name in ways:
                columns, table = _table(scratch / f"{name}-0" / "trajectory.csv")
                assert columns == reference_columns, f"{name}: other columns"
                worst = max(abs(a - b) for row, other in zip(table, reference)
                            for a, b in zip(row, other))
                differences[name] = worst
                # the record and the whole path are the same numbers; another commit's
                # equations may round differently, which the rider's arms amplify
                # (1e-7 relative in the energies after 2.5 s at rtol 1e-10)
                allowed = 1e-12 if name in ("record", "whole") else 1e-3
                assert len(table) == len(reference) and worst <= allowed, (name, worst)
                assert sorted(metadata[name]) == sorted(metadata["whole"]), name
        finally:
            if args.old:
                subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=ROOT,
                               capture_output=True)
    best = {name: min(values) for name, values in walls.items()}
    print(f"brim simulate {FILE} -o DIR (derivation cached; best of {args.repeat}, runs "
          "alternated; largest difference from the whole path's trajectory: "
          + ", ".join(f"{name} {value:.1e}" for name, value in differences.items()) + ")")
    for name, value in best.items():
        checkout, _, extra = ways[name]
        cpu = min(CPU[str(checkout) + str(extra)][1:])  # the warm-up run left out
        print(f"  {name:10s} {value:6.2f} s   {best['whole'] / value:5.2f}x of whole   "
              f"CPU {cpu:5.2f} s (children included)   every run: "
              + " ".join(f"{v:.2f}" for v in walls[name]))
    timings = metadata["record"]["wall_time_s"]
    print(f"  the best record run: import brim_cli.cli.main alone {imports['record']:.2f} s, "
          f"simulation {timings['simulation']:.2f} s, outputs (CSV, plots, GIF) "
          f"{timings['outputs']:.2f} s, record read {timings.get('restore', 0):.2f} s")
    print(f"  target < {TARGET:g} s: {'met' if best['record'] < TARGET else 'NOT met'}")


if __name__ == "__main__":
    main()
