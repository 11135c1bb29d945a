"""Choosing the dependent coordinates and speeds of an exported model.

`ModelBase.to_system` makes dependent as many coordinates as there are
holonomic constraints and as many speeds as there are velocity constraints.
The components say which ones they prefer (`BrimBase._dependent_preference`);
this module checks the choice numerically, at one random configuration, so
that the constraint Jacobian's columns of the dependent ones are independent:

* `random_values` gives every symbol of the constraints a value;
* `numeric_jacobian` evaluates the constraints' Jacobian there, through
  generated code (fast even for the long expressions of a rider's hand grips);
* `choose_dependent` picks, in the order of preference, the first columns
  that are independent;
* `apply_dependent_split` does all of it on a System.
"""

from __future__ import annotations

import random
from collections.abc import Iterable
from typing import Any

import sympy as sm
from sympy.physics.mechanics import System, dynamicsymbols, msubs

from brim_cli.core.errors import DefinitionError
from brim_cli.core.symbols import symbols_of

__all__ = ["apply_dependent_split", "choose_dependent", "kinematic_map", "numeric_jacobian",
           "random_values"]

_t = dynamicsymbols._t


def random_values(exprs: Iterable[sm.Basic], seed: int = 1) -> dict[sm.Basic, float]:
    """A value in [0.2, 0.8) for every symbol of ``exprs``, the same for the same seed.

    Examples
    --------
    >>> import sympy as sm
    >>> a, b = sm.symbols("a b")
    >>> values = random_values([a + b, a * b])
    >>> sorted(map(str, values)), all(0.2 <= v < 0.8 for v in values.values())
    (['a', 'b'], True)
    """
    rng = random.Random(seed)
    symbols: set[sm.Basic] = set()
    for expr in exprs:
        symbols |= symbols_of(expr)
    return {s: rng.uniform(0.2, 0.8) for s in sorted(symbols, key=str)}


def numeric_jacobian(exprs: sm.Matrix, variables: list[sm.Basic],
                     values: dict[sm.Basic, float], linear: bool) -> Any:
    """Jacobian at ``values``: from unit vectors for expressions linear in the
    variables, else by complex steps; through generated code (fast even for
    the long expressions of a rider's hand-grip constraints).

    Examples
    --------
    >>> import sympy as sm
    >>> x, y, a = sm.symbols("x y a")
    >>> numeric_jacobian(sm.Matrix([a * x + y]), [x, y], {x: 1.0, y: 2.0, a: 3.0},
    ...                  linear=True).tolist()
    [[3.0, 1.0]]
    """
    import numpy as np

    from brim_cli.dynamics.codegen import NumericFunction

    others = sorted(set(values) - set(variables), key=str)
    function = NumericFunction("constraints", [("x", variables), ("p", others)], list(exprs))
    p = [values[s] for s in others]
    point = np.array([values.get(v, 0.0) for v in variables])
    columns = []
    if linear:
        zero = function(np.zeros(len(variables)), p)
        for j in range(len(variables)):
            columns.append(function(np.eye(len(variables))[j], p) - zero)
    else:
        step = 1e-30
        for j in range(len(variables)):
            perturbed = point.astype(complex)
            perturbed[j] += 1j * step
            columns.append(function(perturbed, p, complex_step=True).imag / step)
    return np.array(columns).T.reshape(len(exprs), len(variables))


def choose_dependent(numeric: Any, candidates: list[sm.Basic], columns: list[sm.Basic],
                     count: int) -> list[sm.Basic] | None:
    """Greedily choose ``count`` candidates whose Jacobian columns are independent.

    ``numeric`` is the Jacobian, one column per entry of ``columns``; the
    candidates are tried in their order. Raises `DefinitionError` when the
    constraints themselves are not independent.

    Examples
    --------
    >>> import numpy as np
    >>> import sympy as sm
    >>> a, b, c = sm.symbols("a b c")
    >>> choose_dependent(np.array([[1.0, 2.0, 0.0]]), [b, a], [a, b, c], 1)
    [b]
    """
    import numpy as np

    if count == 0:
        return []
    if np.linalg.matrix_rank(numeric, tol=1e-9) < count:
        raise DefinitionError(
            f"The {count} constraints are not independent (the Jacobian has rank "
            f"{np.linalg.matrix_rank(numeric, tol=1e-9)}): some constraint repeats what "
            "others or the joints already impose; remove it or give the joints more freedom.")
    chosen: list[int] = []
    for var in candidates:
        j = columns.index(var)
        trial = [*chosen, j]
        if np.linalg.matrix_rank(numeric[:, trial], tol=1e-9) == len(trial):
            chosen = trial
        if len(chosen) == count:
            return [columns[j] for j in chosen]
    return None


def apply_dependent_split(system: System, q_pref: list[sm.Basic], u_pref: list[sm.Basic]
                          ) -> None:
    """Make dependent the preferred coordinates and speeds, as many as constraints.

    The coordinates ``q_pref`` and speeds ``u_pref`` are tried first, in their order, then
    the others from the last. The choice is checked numerically at a random
    configuration: the Jacobian columns of the dependent ones must be
    independent.
    """
    n_hol = len(system.holonomic_constraints)
    n_vel = len(system.velocity_constraints)
    if n_hol == 0 and n_vel == 0:
        return
    q_all, u_all = list(system.q), list(system.u)
    q_order = [q for q in q_pref if q in q_all] + [q for q in reversed(q_all) if q not in q_pref]
    u_order = [u for u in u_pref if u in u_all] + [u for u in reversed(u_all) if u not in u_pref]
    qdot_map = {q.diff(_t): u for q, u in kinematic_map(system).items()}
    vel = msubs(system.velocity_constraints, qdot_map, {u: 0 for u in system.u_aux})
    hol = sm.Matrix(system.holonomic_constraints)
    values = random_values([*hol, *vel, *q_all, *u_all, *system.u_aux])
    q_dep = choose_dependent(numeric_jacobian(hol, q_all, values, linear=False), q_order,
                             q_all, n_hol) if n_hol else []
    u_dep = choose_dependent(numeric_jacobian(vel, u_all, values, linear=True), u_order,
                             u_all, n_vel) if n_vel else []
    if q_dep is None or u_dep is None:  # pragma: no cover - full rank always has a choice
        raise DefinitionError("No choice of dependent coordinates and speeds makes the "
                              "constraint Jacobian invertible.")
    system.q_ind = [q for q in q_all if q not in q_dep]
    system.q_dep = q_dep
    system.u_ind = [u for u in u_all if u not in u_dep]
    system.u_dep = u_dep


def kinematic_map(system: System) -> dict[sm.Basic, sm.Expr]:
    """Solve the kinematic differential equations for the coordinate derivatives.

    Examples
    --------
    >>> from sympy.physics.mechanics import System, dynamicsymbols
    >>> q, u = dynamicsymbols("q u")
    >>> system = System()
    >>> system.add_coordinates(q)
    >>> system.add_speeds(u)
    >>> system.add_kdes(u - 2 * q.diff())
    >>> kinematic_map(system)
    {q(t): u(t)/2}
    """
    qdots = [q.diff(_t) for q in system.q]
    if not system.kdes:
        return {}
    solution = sm.solve_linear_system_LU(
        sm.Matrix(system.kdes).jacobian(qdots).row_join(
            -msubs(sm.Matrix(system.kdes), dict.fromkeys(qdots, 0))), qdots)
    return {q: solution[qd] for q, qd in zip(system.q, qdots)}
