"""Bicycle-rider models: model to a numeric right-hand side, and peak memory.

1. The tutorial's bicycle-rider (suspension bicycle, upper-body rider, fixed seat,
   holonomic hand grips): brim_cli's ``form_eoms`` + ``compile`` against the
   reference route ``System.form_eoms(constraint_solver="CRAMER")`` + ``lambdify(cse=True)``
   on the same System, the baseline with a time limit (default 1800 s; the reference
   library took 43 s + 606 s on this machine).
2. A full rider with legs, spherical hips and shoulders, cranks, holonomic pedals and hand
   grips and a side-lean seat: brim_cli's route only (target: under 60 s).

Each route runs in a fresh interpreter; peak memory is that process's maximum resident
set size. When both routes finish, their state derivatives at the tutorial's initial
state are compared (must agree to 1e-8).

Run: ``python benchmarks/bench_rider_eoms.py [TIME_LIMIT_SECONDS]``
"""

from __future__ import annotations

import multiprocessing as mp
import resource
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))


def _peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _tutorial():
    import brim_cli as bc
    from conftest import defined_tutorial_bicycle_rider

    parts = defined_tutorial_bicycle_rider(bc.load_bicycle("Browser", rider="Jason"))
    inputs = [parts["disturbance"], parts["left_elbow"].symbols["T"],
              parts["right_elbow"].symbols["T"]]
    return parts, parts["system"], parts["values"], inputs


def _tutorial_state(parts, numeric, values):
    from brim_cli.dynamics import steady_state

    b, r = parts["bicycle"], parts["rider"]
    guess = {b.q[4]: 0.314, b.u[5]: -3.0 / values[b.rear_wheel.radius],
             r.left_arm.q[0]: 0.7, r.right_arm.q[0]: 0.7, r.left_shoulder.q[0]: 0.5,
             r.right_shoulder.q[0]: 0.5, r.left_shoulder.q[1]: -0.6, b.u[3]: 0.3}
    return steady_state(numeric, guess, values)


def tutorial_brim(queue):
    from brim_cli.dynamics import form_eoms

    start = time.perf_counter()
    parts, system, values, inputs = _tutorial()
    t_define = time.perf_counter() - start
    start = time.perf_counter()
    eoms = form_eoms(system)
    t_form = time.perf_counter() - start
    start = time.perf_counter()
    numeric = eoms.compile()
    t_numeric = time.perf_counter() - start
    x = _tutorial_state(parts, numeric, values)
    order = [numeric.state.index(s) for s in [*system.q, *system.u]]
    r = np.array([0.0, -10.0, 10.0])
    r_ordered = [r[inputs.index(s)] for s in numeric.inputs]
    from brim_cli.dynamics import parameter_vector

    p = parameter_vector(numeric, values)
    rhs = numeric.rhs(0.0, x, r_ordered, p)[order]
    start = time.perf_counter()
    for _ in range(200):
        numeric.rhs(0.0, x, r_ordered, p)
    queue.put({"define": t_define, "form": t_form, "numeric": t_numeric, "rhs": rhs.tolist(), "eval": (time.perf_counter() - start) / 200,
               "ops": numeric.operations, "peak_mb": _peak_mb()})


def tutorial_reference(queue):
    import warnings

    import sympy as sm

    start = time.perf_counter()
    parts, system, values, inputs = _tutorial()
    t_define = time.perf_counter() - start
    queue.put({"stage": "defined", "define": t_define})
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        system.form_eoms(constraint_solver="CRAMER")
    t_form = time.perf_counter() - start
    queue.put({"stage": "formed", "form": t_form})
    start = time.perf_counter()
    params = sorted(values, key=str)
    f = sm.lambdify((list(system.q) + list(system.u), inputs, params),
                    (system.mass_matrix_full, system.forcing_full), cse=True)
    t_numeric = time.perf_counter() - start
    queue.put({"stage": "done", "numeric": t_numeric, "peak_mb": _peak_mb()})
    # Untimed: the tutorial's initial state (solved with brim_cli) and this route's rhs.
    from brim_cli.dynamics import form_eoms

    numeric = form_eoms(system).compile()
    x = _tutorial_state(parts, numeric, values)
    x = x[[numeric.state.index(s) for s in [*system.q, *system.u]]]
    m, fo = f(x, [0.0, -10.0, 10.0], [values[s] for s in params])
    queue.put({"stage": "rhs", "rhs": np.linalg.solve(np.asarray(m, float),
                                                      np.asarray(fo, float).ravel()).tolist()})


def full_brim(queue):
    import sympy as sm

    from brim_cli.dynamics import form_eoms
    from conftest import full_bicycle_rider

    start = time.perf_counter()
    model = full_bicycle_rider()
    model.define_all()
    system = model.to_system()
    system.apply_uniform_gravity(-sm.Symbol("g") * model.bicycle.ground.get_normal())
    t_define = time.perf_counter() - start
    start = time.perf_counter()
    eoms = form_eoms(system)
    t_form = time.perf_counter() - start
    start = time.perf_counter()
    numeric = eoms.compile()
    t_numeric = time.perf_counter() - start
    queue.put({"define": t_define, "form": t_form, "numeric": t_numeric,
               "ops": numeric.operations, "peak_mb": _peak_mb(),
               "counts": (len(system.q), len(system.u), len(system.holonomic_constraints),
                          len(system.nonholonomic_constraints))})


def _run(target, *args):
    ctx = mp.get_context("spawn")
    queue = ctx.Queue()
    proc = ctx.Process(target=target, args=(queue, *args))
    proc.start()
    return ctx, proc, queue


def main() -> int:
    limit = float(sys.argv[1]) if len(sys.argv) > 1 else 1800.0
    _, proc, queue = _run(tutorial_brim)
    ours = queue.get()
    proc.join()
    _, proc, queue = _run(full_brim)
    full = queue.get()
    proc.join()

    start = time.perf_counter()
    _, proc, ref_queue = _run(tutorial_reference)
    ref: dict = {}
    while time.perf_counter() - start < limit:
        try:
            message = ref_queue.get(timeout=max(1.0, limit - (time.perf_counter() - start)))
        except Exception:  # noqa: BLE001 - queue.Empty at the time limit
            break
        ref.update(message)
        if message.get("stage") == "rhs":
            break
    elapsed = time.perf_counter() - start
    finished = ref.get("stage") == "rhs"
    if proc.is_alive():
        proc.terminate()
    proc.join()

    ours_total = ours["form"] + ours["numeric"]
    print("Tutorial bicycle-rider (suspension bicycle, upper-body rider, hand grips)")
    print(f"{'':30s}{'brim_cli':>12s}{'reference':>14s}")
    print(f"{'define + to_system [s]':30s}{ours['define']:12.1f}"
          f"{ref.get('define', float('nan')):14.1f}")
    print(f"{'form equations [s]':30s}{ours['form']:12.1f}"
          f"{ref.get('form', float('nan')):14.1f}")
    print(f"{'to numeric function [s]':30s}{ours['numeric']:12.1f}"
          f"{ref.get('numeric', float('nan')):14.1f}")
    if "numeric" in ref:
        ref_total = ref["form"] + ref["numeric"]
        print(f"{'total form + numeric [s]':30s}{ours_total:12.1f}{ref_total:14.1f}")
        print(f"speed-up: {ref_total / ours_total:.1f}x (target >= 20x)")
    else:
        stage = ref.get("stage", "not defined")
        print(f"{'total form + numeric [s]':30s}{ours_total:12.1f}{'> ' + str(int(limit)):>14s}")
        print(f"reference stopped at the time limit of {limit:.0f} s (stage reached: {stage}); "
              f"speed-up > {limit / ours_total:.0f}x (target >= 20x)")
    print(f"{'peak memory [MB]':30s}{ours['peak_mb']:12.0f}"
          f"{ref.get('peak_mb', float('nan')):14.0f}")
    print(f"{'operations (generated code)':30s}{ours['ops']:12d}")
    print(f"{'one rhs evaluation [us]':30s}{ours['eval'] * 1e6:12.0f}")
    if finished:
        diff = float(np.max(np.abs(np.array(ours["rhs"]) - np.array(ref["rhs"]))))
        print(f"max |x' difference| at the tutorial's initial state: {diff:.2e} (must be < 1e-8)")
    print(f"(reference run took {elapsed:.0f} s of its {limit:.0f} s limit)")
    print()
    print("Full rider with legs, pedals, hand grips and a side-lean seat "
          f"(q, u, holonomic, nonholonomic = {full['counts']})")
    total = full["form"] + full["numeric"]
    print(f"define + to_system {full['define']:.1f} s, form {full['form']:.1f} s, numeric "
          f"{full['numeric']:.1f} s: model to numeric rhs {full['define'] + total:.1f} s "
          "(target < 60 s)")
    print(f"peak memory {full['peak_mb']:.0f} MB, {full['ops']} operations")
    return 0 if (not finished or diff < 1e-8) else 1


if __name__ == "__main__":
    sys.exit(main())
