"""Whipple bicycle: model to a numeric right-hand side, brim_cli's route vs. the reference's.

Reference route (the tutorial's): ``system.form_eoms(constraint_solver="CRAMER")``
then ``lambdify(..., cse=True)`` of the full mass matrix and forcing vector, and
``solve(M, F)`` per evaluation. brim_cli's route: `brim_cli.dynamics.form_eoms`
(unconstrained pieces, constraint Jacobians) and ``compile()``, eliminating
the dependent speeds numerically.

Each route runs in a fresh interpreter (no shared sympy cache). The script
prints the times, the ratio, the operation counts, and the largest difference
of the state derivatives at the Basu-Mandal state and at random constraint-
consistent states (must be below 1e-10).

Run: ``python benchmarks/bench_whipple_eoms.py [REPEAT]`` (default 3 runs per route; the
fastest is reported).
"""

from __future__ import annotations

import json
import multiprocessing as mp
import sys
import time

import numpy as np


def build():
    import sympy as sm

    import brim_cli as bc

    bike = bc.default_whipple_bicycle("bike")
    bike.define_all()
    system = bike.to_system()
    g = sm.Symbol("g")
    system.apply_uniform_gravity(-g * bike.ground.get_normal())
    values = bike.get_param_values(bc.load_bicycle("Benchmark"))
    values[g] = 9.81
    return bike, system, values


def states(bike, system, values, numeric_rhs):
    """The Basu-Mandal state plus three random consistent states, in system order."""
    from brim_cli.dynamics import form_eoms  # only for the constraint functions

    basu_q = (0.0, -0.17447337661787718, 0.0, 0.6206670416476966, 0.3300446174593725,
              0.0, -0.2311385135743, 0.0)
    basu_u = (2.6703213326046784, -2.453592884421596e-14, -0.7830033527065,
              -0.6068425835418, 0.0119185528069, -8.912989661489, -0.4859824687093,
              -8.0133620584155)
    q_order, u_order = list(bike.q), list(bike.u)
    basu = np.array([basu_q[q_order.index(q)] for q in system.q]
                    + [basu_u[u_order.index(u)] for u in system.u])
    numeric = form_eoms(system).compile()
    p = [values[s] for s in numeric.parameters]
    rng = np.random.default_rng(0)
    result = [basu]
    n_qi, n_ui = len(system.q_ind), len(system.u_ind)
    for _ in range(3):
        x = np.zeros(len(basu))
        x[:n_qi] = rng.uniform(-0.3, 0.3, n_qi)
        x[n_qi] = 0.35
        for _ in range(30):  # Newton on the pitch
            h, jac = numeric.holonomic(0.0, x[:len(system.q)], p)
            x[n_qi] -= h[0] / jac[0, n_qi]
        nq = len(system.q)
        x[nq:nq + n_ui] = rng.uniform(-1, 1, n_ui)
        x[nq + 1] = -5.0
        _, a = numeric.velocity_constraints(0.0, x[:nq], x[nq:], p)
        x[nq + n_ui:] = np.linalg.solve(a[:, n_ui:], -a[:, :n_ui] @ x[nq:nq + n_ui])
        result.append(x)
    return result


def brim_route(queue):
    start = time.perf_counter()
    bike, system, values = build()
    t_build = time.perf_counter() - start
    from brim_cli.dynamics import form_eoms

    start = time.perf_counter()
    eoms = form_eoms(system)
    t_form = time.perf_counter() - start
    start = time.perf_counter()
    numeric = eoms.compile()
    t_compile = time.perf_counter() - start
    p = [values[s] for s in numeric.parameters]
    xs = states(bike, system, values, None)
    rhs = [numeric.rhs(0.0, x, [], p).tolist() for x in xs]
    start = time.perf_counter()
    for _ in range(2000):
        numeric.rhs(0.0, xs[0], [], p)
    t_eval = (time.perf_counter() - start) / 2000
    queue.put({"build": t_build, "form": t_form, "numeric": t_compile, "rhs": rhs,
               "eval": t_eval, "ops_pieces": eoms.count_operations(),
               "ops_code": numeric.operations})


def reference_route(queue):
    import warnings

    import sympy as sm

    start = time.perf_counter()
    bike, system, values = build()
    t_build = time.perf_counter() - start
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        system.form_eoms(constraint_solver="CRAMER")
    t_form = time.perf_counter() - start
    start = time.perf_counter()
    params = sorted(values, key=str)
    x_syms = list(system.q) + list(system.u)
    mm, ff = system.mass_matrix_full, system.forcing_full
    eval_mm_ff = sm.lambdify((x_syms, params), (mm, ff), cse=True)
    t_compile = time.perf_counter() - start
    p = [values[s] for s in params]
    xs = states(bike, system, values, None)

    def rhs(x):
        m, f = eval_mm_ff(x, p)
        return np.linalg.solve(np.asarray(m, dtype=float), np.asarray(f, dtype=float).ravel())

    out = [rhs(x).tolist() for x in xs]
    start = time.perf_counter()
    for _ in range(200):
        rhs(xs[0])
    t_eval = (time.perf_counter() - start) / 200
    subs, reduced = sm.cse([*mm, *ff])
    ops_code = sum(sm.count_ops(e) for _, e in subs) + sum(sm.count_ops(e) for e in reduced)
    queue.put({"build": t_build, "form": t_form, "numeric": t_compile, "rhs": out,
               "eval": t_eval, "ops_code": int(ops_code)})


def run(target):
    ctx = mp.get_context("spawn")
    queue = ctx.Queue()
    proc = ctx.Process(target=target, args=(queue,))
    proc.start()
    result = queue.get()
    proc.join()
    return result


def best_of(target, repeat: int) -> dict:
    """The run with the smallest form + numeric time (timings are noisy on a shared machine)."""
    runs = [run(target) for _ in range(repeat)]
    return min(runs, key=lambda r: r["form"] + r["numeric"])


def main() -> int:
    repeat = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    ours = best_of(brim_route, repeat)
    ref = best_of(reference_route, repeat)
    diff = max(float(np.max(np.abs(np.array(a) - np.array(b))))
               for a, b in zip(ours["rhs"], ref["rhs"]))
    ours_total = ours["form"] + ours["numeric"]
    ref_total = ref["form"] + ref["numeric"]
    print("Whipple bicycle (Benchmark parameters): model to numeric right-hand side, "
          f"best of {repeat} fresh interpreters per route")
    print(f"{'':28s}{'brim_cli':>12s}{'reference':>12s}")
    print(f"{'define + to_system [s]':28s}{ours['build']:12.2f}{ref['build']:12.2f}")
    print(f"{'form equations [s]':28s}{ours['form']:12.2f}{ref['form']:12.2f}")
    print(f"{'to numeric function [s]':28s}{ours['numeric']:12.2f}{ref['numeric']:12.2f}")
    print(f"{'total form + numeric [s]':28s}{ours_total:12.2f}{ref_total:12.2f}")
    print(f"{'operations (after cse)':28s}{ours['ops_code']:12d}{ref['ops_code']:12d}")
    print(f"{'one rhs evaluation [us]':28s}{ours['eval'] * 1e6:12.1f}{ref['eval'] * 1e6:12.1f}")
    print(f"operations of brim_cli's symbolic pieces before cse: {ours['ops_pieces']}")
    print(f"ratio brim_cli / reference (form + numeric): {ours_total / ref_total:.3f} "
          f"(target <= 0.25)")
    print(f"max |x' difference| over 4 states: {diff:.2e} (must be < 1e-10)")
    print(json.dumps({"ratio": ours_total / ref_total, "max_difference": diff}))
    return 0 if diff < 1e-10 else 1


if __name__ == "__main__":
    sys.exit(main())
