"""Cost of the numbers: state derivatives, Jacobians and ``brim eig``, in one run.

For the tutorial Whipple bicycle (``models/whipple_tutorial.yaml``) and the
tutorial bicycle-rider (``models/bicycle_rider_tutorial.yaml``), measured in
this process one after the other, per state:

* the Python engine (``numeric.rhs``, the path of the numpy-only export);
* CasADi's virtual machine, one call from Python per state;
* the VM mapped over 1000 states in one call (``Function.map``);
* the same mapped function compiled to C (`brim_cli.dynamics.native`, gcc
  -O1; the compile time is printed, a cached library costs none);

as ratios against the Python engine, and the Jacobians of a linearization:
exact (one compiled call, `brim_cli.dynamics.jacobians`) against complex steps
(n + 1 Python evaluations). With ``--eig-old REV`` it also times
``brim eig models/bicycle_rider_tutorial.yaml --speeds 0:10:0.1`` in fresh
processes with this checkout and with REV (checked out into a temporary git
worktree), each with its derivation cached first.

The issue's targets: batched Whipple <= 5 us per state, bicycle-rider <= 30 us;
``brim eig`` >= 5x.

Run: ``python benchmarks/bench_numeric.py [--eig-old 8ab5701] [--no-native]``
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
BATCH = 1000


def _best(call, repeat: int, rounds: int = 5) -> float:
    """Best over ``rounds`` of the mean time of ``repeat`` calls, in seconds."""
    best = float("inf")
    for _ in range(rounds):
        start = time.perf_counter()
        for _ in range(repeat):
            call()
        best = min(best, (time.perf_counter() - start) / repeat)
    return best


def _model(name: str):
    from brim_cli.dynamics import steady_state
    from brim_cli.dynamics.stability import UprightMotion
    from brim_cli.model_files.derive import derive
    from brim_cli.pipeline import build_model, load_model_file

    derived = derive(build_model(load_model_file(ROOT / "models" / name)))
    numeric, values = derived.numeric, derived.built.values
    motion = UprightMotion.of(derived.built.root, numeric)
    state = steady_state(numeric, motion.guess(numeric, 4.0, values), values)
    return derived, state


def _state_derivative(name: str, use_native: bool) -> dict[str, float]:
    import casadi

    from brim_cli.dynamics import native
    from brim_cli.dynamics.function_store import model_function

    derived, x0 = _model(name)
    numeric = derived.numeric
    p = np.array(derived.parameter_vector())
    r = np.zeros(len(numeric.inputs))
    rng = np.random.default_rng(0)
    states = x0[:, None] + 0.05 * rng.standard_normal((len(x0), BATCH))
    figures: dict[str, float] = {}
    figures["python"] = _best(lambda: numeric.rhs(0.0, x0, r, p), 200)
    rhs = model_function(numeric, "rhs")
    figures["vm_single"] = _best(lambda: rhs(0.0, x0, r, p), 200)
    mapped = rhs.map(BATCH)
    X, R, P = casadi.DM(states), casadi.DM(r), casadi.DM(p)
    figures["vm_mapped"] = _best(lambda: mapped(0.0, X, R, P), 2, 3) / BATCH
    if use_native and native.compiler() is not None:
        cached = native.library_path(mapped).is_file()
        start = time.perf_counter()
        compiled = native.compile_function(mapped)
        figures["compile"] = -1.0 if cached else time.perf_counter() - start
        difference = np.max(np.abs(np.array(compiled(0.0, X, R, P) - mapped(0.0, X, R, P))))
        figures["c_difference"] = float(difference)
        figures["c_mapped"] = _best(lambda: compiled(0.0, X, R, P), 10) / BATCH
    return figures


def _jacobians(name: str) -> dict[str, float]:
    from brim_cli.dynamics import linearize
    from brim_cli.dynamics.jacobians import exact_jacobians
    from brim_cli.dynamics.linearize import _complex_step_jacobians

    derived, x = _model(name)
    numeric, values = derived.numeric, derived.built.values
    p = np.array(derived.parameter_vector())
    r = np.zeros(len(numeric.inputs))
    exact = exact_jacobians(numeric)
    figures = {
        "exact": _best(lambda: exact(0.0, x, r, p), 20),
        "complex_step": _best(lambda: _complex_step_jacobians(numeric, 0.0, x, r, p, True), 3),
        "linearize_exact": _best(lambda: linearize(numeric, x, values), 20),
        "linearize_complex_step": _best(
            lambda: linearize(numeric, x, values, method="complex_step"), 3),
    }
    a = linearize(numeric, x, values).A
    b = linearize(numeric, x, values, method="complex_step").A
    figures["difference"] = float(np.max(np.abs(a - b)) / max(1.0, np.max(np.abs(b))))
    return figures


def _eig(old: str) -> None:
    from bench_eig import compare  # alternated runs, best of 3, outputs compared

    print()
    compare(old, 3)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--eig-old", metavar="REV", help="also time brim eig against REV")
    parser.add_argument("--no-native", action="store_true", help="skip the C compilation")
    args = parser.parse_args()
    targets = {"whipple_tutorial.yaml": 5.0, "bicycle_rider_tutorial.yaml": 30.0}
    print(f"state derivative, microseconds per state (ratio: Python engine / this); "
          f"batches of {BATCH}")
    for name, target in targets.items():
        f = _state_derivative(name, not args.no_native)
        print(f"\n{name}")
        rows = [("Python engine", "python"), ("CasADi VM, one call", "vm_single"),
                (f"CasADi VM, map({BATCH})", "vm_mapped"), (f"C (gcc -O1), map({BATCH})",
                                                            "c_mapped")]
        for label, key in rows:
            if key in f:
                print(f"  {label:26s}{f[key] * 1e6:10.2f} us{f['python'] / f[key]:8.1f}x")
        if "c_mapped" in f:
            compile_text = ("cached" if f["compile"] < 0 else f"{f['compile']:.1f} s")
            verdict = "met" if f["c_mapped"] * 1e6 <= target else "NOT met"
            print(f"  target <= {target:g} us batched: {verdict}; compile {compile_text}; "
                  f"C - VM {f['c_difference']:.1e}")
    print("\nJacobians at upright motion, 4 m/s (milliseconds)")
    for name in targets:
        j = _jacobians(name)
        print(f"  {name:30s} exact {j['exact'] * 1e3:7.2f}  complex step "
              f"{j['complex_step'] * 1e3:7.2f}  ({j['complex_step'] / j['exact']:.1f}x); "
              f"linearize {j['linearize_exact'] * 1e3:.2f} against "
              f"{j['linearize_complex_step'] * 1e3:.2f} "
              f"({j['linearize_complex_step'] / j['linearize_exact']:.1f}x); "
              f"A agrees to {j['difference']:.1e}")
    if args.eig_old:
        _eig(args.eig_old)


if __name__ == "__main__":
    main()
