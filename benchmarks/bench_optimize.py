"""The SymBRiM paper's six lane changes with `brim optimize`, beside the published table.

Each problem runs in a fresh process with an empty derivation cache (cold: the
model, its equations, the guess, IPOPT and the outputs but the figures), and
prints the optimal cost, the tracking and input costs, the mean tracking error,
the iterations, the time in IPOPT, the whole wall time and the peak memory,
each beside the paper's Table 1 (Intel i9-13900K).

The baseline measured in the same run (``--baseline``, problem 1 only): the same
NLP with CasADi's automatic differentiation of the whole graph instead of the
block-assembled Jacobian and Hessian (`OptimalControlProblem.derivatives`).

    python benchmarks/bench_optimize.py [--problems 1 2 ...] [--baseline] [--paper-legs]
    python benchmarks/bench_optimize.py --collocations

``--collocations`` solves problem 1 under each collocation and two grids, the start
constrained at node 0 (what the implicit collocations need), with MUMPS' pivot tolerance
at brim_cli's 1e-5 and at IPOPT's default 1e-6 in the same run (docs/optimal_control.md):
iterations, time in IPOPT, cost, and the order of convergence the costs show.

``--paper-legs`` adds problems 5 and 6 with the paper's own lumping of the legs into
the rear frame (``5p``, ``6p``; benchmarks/paper_legs.py), which the table used.

The paper's own pipeline (SymBRiM + opty + IPOPT) needs opty and a system IPOPT,
which brim_cli does not install; its figures on this machine are in
``../shared/spec/optimal_control.md`` (43-46 s for problem 1, 479 s for problem 5).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TABLE = {  # cost, tracking, input, mean tracking error, iterations, IPOPT s
    1: (1.579e-03, 3.267e-04, 5.011e-01, 9.526e-03, 47, 1.2),
    2: (1.434e-03, 8.676e-05, 5.392e-01, 4.909e-03, 76, 2.3),
    3: (1.276e-03, 9.468e-05, 4.726e-01, 5.128e-03, 74, 1.9),
    4: (1.288e-03, 9.494e-05, 4.772e-01, 5.135e-03, 77, 2.4),
    5: (1.253e-02, 5.175e-03, 2.948e+00, 3.792e-02, 25, 3.5),
    6: (1.656e-02, 6.864e-03, 3.883e+00, 4.367e-02, 23, 2.5),
}

_BASELINE = """
import json, sys, time
from brim_cli.cli.common import load_and_build
from brim_cli.model_files.derive import derive
from brim_cli.optimal_control.model_file import problem_from_file
fp = problem_from_file(derive(load_and_build(sys.argv[1])))
fp.problem.derivatives = sys.argv[2]
solution = fp.problem.solve(fp.make_guess())
print(json.dumps({"objective": solution.objective, "iterations": solution.iterations,
                  "ipopt": fp.problem.timings["ipopt"]}))
"""


_COLLOCATION = """
import json, sys, numpy as np
from brim_cli.cli.common import load_and_build
from brim_cli.model_files.derive import derive
from brim_cli.optimal_control.model_file import problem_from_file
from brim_cli.optimal_control.problem import Guess
fp = problem_from_file(derive(load_and_build(sys.argv[1])))
problem, guess = fp.problem, fp.make_guess()
problem.collocation, problem.nodes = sys.argv[2], int(sys.argv[3])
problem.constraints[0].node = 0
problem.ipopt_options.update({"mumps_pivtol": float(sys.argv[4]), "max_iter": 400})
old = np.linspace(0, guess.duration, guess.x.shape[1])
new = np.linspace(0, guess.duration, problem.nodes)
resample = lambda a: np.array([np.interp(new, old, row) for row in a])
solution = problem.solve(Guess(resample(guess.x), resample(guess.r), guess.duration, ""))
print(json.dumps({"objective": solution.objective, "iterations": solution.iterations,
                  "ipopt": problem.timings["ipopt"], "status": solution.status,
                  "residual": float(np.max(solution.residuals))}))
"""
CASES = [("backward_euler", 180), ("trapezoidal", 90), ("trapezoidal", 180),
         ("hermite_simpson", 45), ("hermite_simpson", 90)]


def collocations() -> None:
    """Problem 1 under each collocation, with both pivot tolerances (see the docstring)."""
    model = ROOT / "models" / "paper_lane_change_1.yaml"
    print(f"\nproblem 1, start at node 0 | pivtol 1e-5: iterations, IPOPT s, cost, largest "
          f"residual | pivtol 1e-6 (IPOPT's default; at most 400 iterations): iterations, "
          f"IPOPT s, cost")
    costs = {}
    for collocation, nodes in CASES:
        row = []
        for pivtol in ("1e-5", "1e-6"):
            done = subprocess.run([sys.executable, "-c", _COLLOCATION, str(model), collocation,
                                   str(nodes), pivtol], capture_output=True, text=True,
                                  check=True)
            row.append(json.loads(done.stdout.strip().splitlines()[-1]))
        new, old = row
        costs[collocation, nodes] = new["objective"]
        print(f"{collocation:>16} {nodes:>4} | {new['iterations']:>4} {new['ipopt']:>6.1f} "
              f"{new['objective']:.6e} {new['residual']:.0e} {new['status']} | "
              f"{old['iterations']:>4} {old['ipopt']:>6.1f} {old['objective']:.6e} "
              f"{old['status']}")
    best = costs["hermite_simpson", 90]
    coarse = costs["trapezoidal", 90] - best
    fine = costs["trapezoidal", 180] - best
    print(f"trapezoid's cost error against Hermite-Simpson on 90 nodes: {coarse:.3e} on 90, "
          f"{fine:.3e} on 180 nodes: ratio {coarse / fine:.2f} (second order: 4)")


def _model(problem: int | str) -> Path:
    if isinstance(problem, str):  # "5p": the paper's own lumping of the legs
        return ROOT / "benchmarks" / f"paper_lane_change_{problem[:-1]}_paper_legs.yaml"
    return ROOT / "models" / f"paper_lane_change_{problem}.yaml"


def cold(problem: int | str) -> dict:
    """One cold `brim optimize` in a fresh process with its own cache."""
    model = _model(problem)
    with tempfile.TemporaryDirectory() as folder:
        env = {**os.environ, "BRIM_CACHE_DIR": str(Path(folder) / "cache"),
               "BRIM_NATIVE_BACKGROUND": "0"}
        before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        start = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "brim_cli", "optimize", str(model), "-o",
                               str(Path(folder) / "out"), "--no-plots", "--no-animation"],
                              capture_output=True, text=True, env=env)
        wall = time.perf_counter() - start
        peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        if done.returncode not in (0, 1):
            raise SystemExit(f"problem {problem}: brim optimize failed:\n{done.stderr[-2000:]}")
        metadata = json.loads((Path(folder) / "out" / "metadata.json").read_text())
    metadata["wall"] = wall
    metadata["peak_mb"] = max(peak, before) / 1024  # kB on Linux
    return metadata


def baseline(problem: int) -> None:
    model = ROOT / "models" / f"paper_lane_change_{problem}.yaml"
    results = {}
    for mode in ("graph", "blocks"):
        done = subprocess.run([sys.executable, "-c", _BASELINE, str(model), mode],
                              capture_output=True, text=True, check=True)
        results[mode] = json.loads(done.stdout.strip().splitlines()[-1])
    graph, blocks = results["graph"], results["blocks"]
    print(f"\nproblem {problem}, time in IPOPT: whole-graph AD {graph['ipopt']:.2f} s "
          f"({graph['iterations']} iterations), blocks {blocks['ipopt']:.2f} s "
          f"({blocks['iterations']}): {graph['ipopt'] / blocks['ipopt']:.1f}x; objectives "
          f"{graph['objective']:.6e} and {blocks['objective']:.6e}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--problems", type=int, nargs="*", default=list(TABLE))
    parser.add_argument("--baseline", action="store_true")
    parser.add_argument("--paper-legs", action="store_true", help="also problems 5 and 6 "
                        "with the paper's lumping of the legs (benchmarks/paper_legs.py)")
    parser.add_argument("--collocations", action="store_true", help="problem 1 under each "
                        "collocation, with both MUMPS pivot tolerances")
    args = parser.parse_args()
    if args.collocations:
        collocations()
        return
    problems: list[int | str] = list(args.problems)
    if args.paper_legs:
        problems += ["5p", "6p"]
    print(f"{'#':>2} {'cost (table)':>24} {'tracking':>20} {'input':>16} {'error (m)':>20} "
          f"{'iter':>8} {'IPOPT s':>12} {'all s':>6} {'peak MB':>8}")
    for number in problems:
        m = cold(number)
        cost, tracking, effort, error, iterations, ipopt = TABLE[int(str(number)[0])]
        path = m["integrals"]["path"]
        rms = m["tracking"]["path"]["rms_error"]

        def pair(ours: float, theirs: float) -> str:
            return f"{ours:.4e} ({100 * (ours / theirs - 1):+.1f}%)"

        print(f"{str(number):>2} {pair(m['objective'], cost):>24} {pair(path, tracking):>20} "
              f"{m['integrals']['inputs']:>8.4f} ({100 * (m['integrals']['inputs'] / effort - 1):+.1f}%) "
              f"{pair(rms, error):>20} {m['iterations']:>3} ({iterations:>2}) "
              f"{m['wall_times']['ipopt']:>5.1f} ({ipopt:>3.1f}) {m['wall']:>6.1f} "
              f"{m['peak_mb']:>8.0f}  {m['status']}")
    if args.baseline:
        baseline(1)


if __name__ == "__main__":
    main()
