"""Simulation solvers on the tutorial's two model files, measured in one process.

For each file (derivation from the cache): the previous path (scipy's DOP853 with
projection at rtol 1e-8, every state derivative from the Python engine), the projection
route as it is now (the compiled state derivative), and CVODES / IDAS inside CasADi at
their default rtol 1e-10, CVODES in CasADi's virtual machine and as native C (compiled
once before it is timed); wall time, ratio to the previous path, largest constraint
residual and largest difference from a tight (rtol 1e-11) projection run.

    python benchmarks/bench_integrators.py [--repeat N]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from brim_cli.model_files.derive import derive
from brim_cli.pipeline import build_model, load_model_file
from brim_cli.simulation.run import prepare
from brim_cli.simulation.simulator import Simulator

MODELS = Path(__file__).resolve().parents[1] / "models"


def _python_engine_rhs(self: Simulator, t: float, x: np.ndarray) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    return self.numeric.rhs(t, x, self._input_values(t, x), self._p)


def measure(path: Path, repeat: int) -> None:
    import os

    run = prepare(derive(build_model(load_model_file(path))))
    sim, grid = run.simulator, run.times()
    tol = run.solver["rtol"], run.solver["atol"]
    start = time.perf_counter()
    _ = sim.numeric.compiled
    print(f"\n{path.name}: {len(grid) - 1} output intervals, rtol {tol[0]:g}; compiled graph "
          f"{time.perf_counter() - start:.2f} s")
    reference = sim.solve(grid[[0, -1]], t_eval=grid, rtol=1e-11, atol=1e-11)

    def timed(label: str, tolerance: float = 1e-8, **options) -> float:
        best, result = np.inf, None
        for _ in range(repeat):
            begin = time.perf_counter()
            result = sim.solve(grid[[0, -1]], t_eval=grid, rtol=tolerance, atol=tolerance,
                               **options)
            best = min(best, time.perf_counter() - begin)
        n = min(result.x.shape[1], reference.x.shape[1])
        error = np.max(np.abs(result.x[:, :n] - reference.x[:, :n]))
        print(f"  {label:34s} {best:8.3f} s  {result.status:9s} residual "
              f"{result.max_residual:.1e}  vs tight {error:.1e}", end="")
        return best

    original = Simulator.eval_rhs
    Simulator.eval_rhs = _python_engine_rhs
    try:
        baseline = timed("previous: DOP853 + projection, Python")
    finally:
        Simulator.eval_rhs = original
    print()
    os.environ["BRIM_NATIVE"] = "0"
    os.environ["BRIM_NATIVE_BACKGROUND"] = "0"
    rows = [("DOP853 + projection, compiled rhs", {}),
            ("cvodes, VM, rtol 1e-10", {"solver": "cvodes", "tolerance": 1e-10}),
            ("idas, VM, rtol 1e-10", {"solver": "idas", "tolerance": 1e-10}),
            ("cvodes, native C, rtol 1e-10", {"solver": "cvodes", "tolerance": 1e-10})]
    for label, options in rows:
        if "idas" in label and "rider" in path.name:
            # IDAS fails on the rider where its dependent split is singular (0.26 s),
            # after minutes: see docs/architecture.md
            print(f"  {label:34s} skipped: fails at 0.26 s (singular dependent split)")
            continue
        if "native" in label:
            os.environ["BRIM_NATIVE"] = "1"  # build (once, untimed) and use the library
            sim.solve(grid[[0, -1]], t_eval=grid[:3], solver="cvodes", rtol=1e-10,
                      atol=1e-10)
            os.environ.pop("BRIM_NATIVE")
        seconds = timed(label, **options)
        print(f"  {baseline / seconds:6.1f}x")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    for name in ("whipple_tutorial.yaml", "bicycle_rider_tutorial.yaml"):
        measure(MODELS / name, args.repeat)


if __name__ == "__main__":
    main()
