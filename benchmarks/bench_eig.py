"""Whole-command wall time of ``brim eig``: this checkout against an older commit, one run.

Times ``brim eig models/bicycle_rider_tutorial.yaml --speeds 0:10:0.1`` in fresh
processes with this checkout and with REV (checked out into a temporary git
worktree), each with its own derivation cache (``BRIM_CACHE_DIR`` in a
temporary folder) warmed by one run first. The runs alternate, old and new, so
that the machine's changing speed (other work on its cores) falls on both; the
best of ``--repeat`` runs of each is compared, and the outputs (stdout) must be
identical. Prints the figures and the ratio; the issue's target is >= 5x
against 8ab5701.

Run: ``python benchmarks/bench_eig.py [--old 8ab5701] [--repeat 5]``
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COMMAND = ["-m", "brim_cli", "eig", "models/bicycle_rider_tutorial.yaml", "--speeds", "0:10:0.1"]
TARGET = 5.0


def _run(checkout: Path, cache: Path) -> tuple[float, float, str]:
    """Wall time, the sweep's own time (its progress line) and stdout of one run."""
    environment = {**os.environ, "PYTHONPATH": str(checkout), "BRIM_CACHE_DIR": str(cache)}
    start = time.perf_counter()
    done = subprocess.run([sys.executable, *COMMAND], cwd=checkout, env=environment,
                          capture_output=True, text=True, check=True)
    wall = time.perf_counter() - start
    found = re.search(r"linearized at \d+ speed\(s\) \(([\d.]+) s\)", done.stderr)
    return wall, float(found.group(1)) if found else float("nan"), done.stdout


_NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")


def _same_numbers(a: str, b: str, tolerance: float = 1e-8) -> float | None:
    """The largest relative difference of two outputs' numbers, or None when they
    differ in anything but the last digits (the text, the count of numbers, or a
    number by more than ``tolerance`` relative to the largest eigenvalue): another
    commit's equations may round differently."""
    if _NUMBER.sub("#", a).split() != _NUMBER.sub("#", b).split():  # -0.0 is wider
        return None
    x = [float(v) for v in _NUMBER.findall(a)]
    y = [float(v) for v in _NUMBER.findall(b)]
    scale = max([1.0, *map(abs, x)])
    worst = max([abs(u - v) for u, v in zip(x, y)], default=0.0) / scale
    return worst if len(x) == len(y) and worst <= tolerance else None


def compare(old: str, repeat: int) -> float:
    """Print old against this checkout; returns the ratio of the best wall times."""
    with tempfile.TemporaryDirectory(prefix="brim-bench-eig-") as scratch:
        tree = Path(scratch) / "old"
        subprocess.run(["git", "worktree", "add", "--detach", str(tree), old], cwd=ROOT,
                       check=True, capture_output=True)
        try:
            checkouts = {"old": (tree, Path(scratch) / "cache-old"),
                         "new": (ROOT, Path(scratch) / "cache-new")}
            outputs = {}
            for name, (checkout, cache) in checkouts.items():  # derive, and warm the caches
                _run(checkout, cache)
                outputs[name] = _run(checkout, cache)[2]
            agree = _same_numbers(outputs["old"], outputs["new"])
            if agree is None:
                raise SystemExit("the outputs of the two checkouts differ")
            walls: dict[str, list[float]] = {"old": [], "new": []}
            sweeps: dict[str, list[float]] = {"old": [], "new": []}
            for _ in range(repeat):
                for name, (checkout, cache) in checkouts.items():
                    wall, sweep, _ = _run(checkout, cache)
                    walls[name].append(wall)
                    sweeps[name].append(sweep)
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=ROOT,
                           capture_output=True)
    best = {name: min(values) for name, values in walls.items()}
    sweep = {name: min(values) for name, values in sweeps.items()}
    print(f"brim eig models/bicycle_rider_tutorial.yaml --speeds 0:10:0.1 (derivation "
          f"cached; best of {repeat}, runs alternated; outputs the same to {agree:.0e} "
          "relative)")
    print(f"  {'':18s}{old:>12s}{'this':>12s}{'ratio':>8s}")
    print(f"  {'whole command':18s}{best['old']:11.2f}s{best['new']:11.2f}s"
          f"{best['old'] / best['new']:7.1f}x")
    print(f"  {'the sweep itself':18s}{sweep['old']:11.2f}s{sweep['new']:11.2f}s"
          f"{sweep['old'] / sweep['new']:7.1f}x")
    print("  every run (s): old " + " ".join(f"{v:.2f}" for v in walls["old"])
          + "; this " + " ".join(f"{v:.2f}" for v in walls["new"]))
    ratio = best["old"] / best["new"]
    print(f"  target >= {TARGET:g}x: {'met' if ratio >= TARGET else 'NOT met'}")
    return ratio


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--old", default="8ab5701", metavar="REV",
                        help="the commit to compare with (default 8ab5701)")
    parser.add_argument("--repeat", type=int, default=5, help="timed runs of each")
    args = parser.parse_args()
    compare(args.old, args.repeat)


if __name__ == "__main__":
    main()
