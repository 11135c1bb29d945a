"""`brim simulate` on the tutorial's two model files, cold and with the cache.

With ``--reference`` the reference tutorial (both models: derive, parametrize,
initialize, simulate 2.5 s, one plot) runs in the same session, through
``../shared/reference/run.sh`` (it builds its own environment outside the
project; about 7 minutes), and the ratio is against that measured time. This
machine's speed moves by 1.5x from hour to hour, so no figure from another run
is a baseline: without the flag only brim_cli's own times are printed.
brim_cli does more work per run (three PNG plots, a GIF animation, the CSV
with energies), which is included in its times.

Printed, per model file:

* wall time of ``brim simulate FILE -o DIR`` in a fresh process with an empty
  cache (cold) and again with the derived model cached;
* the cost of one right-hand-side evaluation (microseconds, numeric code only,
  and per evaluation during the run, controllers included);
* simulated seconds per wall second of the integration.

Run: ``python benchmarks/bench_simulation.py [--reference]``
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
FILES = ["models/whipple_tutorial.yaml", "models/bicycle_rider_tutorial.yaml"]
REFERENCE_SCRIPT = ROOT.parent / "shared" / "reference" / "run.sh"


def _reference_seconds(scratch: Path) -> float:
    """Wall time of the reference tutorial, run now (its own stage total)."""
    if not REFERENCE_SCRIPT.exists():
        sys.exit(f"--reference needs {REFERENCE_SCRIPT}")
    out = scratch / "reference.json"
    subprocess.run(["bash", str(REFERENCE_SCRIPT), str(out)], check=True)
    return float(json.loads(out.read_text())["total_s"])


def _simulate(path: str, out: Path, cache: Path) -> tuple[float, dict]:
    env = {**os.environ, "BRIM_CACHE_DIR": str(cache)}
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "brim_cli", "simulate", path, "-o", str(out)],
                   cwd=ROOT, env=env, check=True, capture_output=True)
    wall = time.perf_counter() - start
    return wall, json.loads((out / "metadata.json").read_text())


def _rhs_microseconds(path: str, cache: Path) -> float:
    """One evaluation of the generated right-hand side, in a fresh process."""
    code = f"""
import os, time, numpy as np
os.environ["BRIM_CACHE_DIR"] = {str(cache)!r}
from brim_cli.model_files.derive import derive
from brim_cli.pipeline import build_model, load_model_file
from brim_cli.simulation.run import prepare
run = prepare(derive(build_model(load_model_file({path!r}))))
sim = run.simulator
x = sim.x0
r = np.zeros(len(sim.numeric.inputs))
best = np.inf
for _ in range(5):
    start = time.perf_counter()
    for _ in range(2000):
        sim.numeric.rhs(0.0, x, r, sim._p)
    best = min(best, (time.perf_counter() - start) / 2000)
print(best * 1e6)
"""
    result = subprocess.run([sys.executable, "-c", code], cwd=ROOT, check=True,
                            capture_output=True, text=True)
    return float(result.stdout.split()[-1])


def main() -> None:
    with_reference = "--reference" in sys.argv[1:]
    rows = []
    reference = None
    with tempfile.TemporaryDirectory() as scratch:
        if with_reference:
            reference = _reference_seconds(Path(scratch))
        cache = Path(scratch) / "cache"
        for path in FILES:
            cold, meta = _simulate(path, Path(scratch) / "cold", cache)
            cached, meta_cached = _simulate(path, Path(scratch) / "cached", cache)
            assert meta["status"] == "complete" and meta_cached["derived_from_cache"]
            sim_wall = meta_cached["wall_time_s"]["simulation"]
            rows.append({
                "file": path, "cold_s": cold, "cached_s": cached,
                "rhs_us": _rhs_microseconds(path, cache),
                "run_us_per_eval": 1e6 * sim_wall / meta_cached["rhs_evaluations"],
                "simulated_per_wall": (meta_cached["t_end"] - meta_cached["t_start"])
                / sim_wall,
                "residual": meta_cached["max_constraint_residual"],
            })
    print(f"{'model file':38s} {'cold s':>8s} {'cached s':>9s} {'rhs us':>8s} "
          f"{'us/eval in run':>15s} {'sim s/wall s':>13s} {'residual':>9s}")
    for r in rows:
        print(f"{r['file']:38s} {r['cold_s']:8.1f} {r['cached_s']:9.1f} {r['rhs_us']:8.1f} "
              f"{r['run_us_per_eval']:15.1f} {r['simulated_per_wall']:13.2f} "
              f"{r['residual']:9.1e}")
    total = sum(r["cold_s"] for r in rows)
    if reference is None:
        print(f"\nboth models cold: {total:.1f} s (run with --reference for the ratio "
              "against the reference tutorial, measured now)")
    else:
        print(f"\nboth models cold: {total:.1f} s against the reference tutorial's "
              f"{reference:.0f} s measured in this run: {reference / total:.1f}x faster "
              "(target: 20x)")
    print(f"bicycle-rider with the derived model cached: {rows[1]['cached_s']:.1f} s "
          "(target: under 5 s)")


if __name__ == "__main__":
    main()
