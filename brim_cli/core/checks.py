"""Numeric checks of symbolic expressions."""

from __future__ import annotations

import random
from typing import Any

import sympy as sm
from sympy.physics.mechanics import dynamicsymbols, find_dynamicsymbols

__all__ = ["check_zero", "random_eval", "require_expressible"]

_t = dynamicsymbols._t


def check_zero(expr: Any, n_evaluations: int = 5, atol: float = 1e-10, seed: int = 0) -> bool:
    """Whether ``expr`` is zero at random values of all its symbols.

    Symbols and dynamic symbols (and their derivatives) get values in
    [0.1, 0.9); a scalar, Vector or Matrix is accepted.

    Examples
    --------
    >>> import sympy as sm
    >>> x = sm.Symbol("x")
    >>> check_zero(sm.sin(x)**2 + sm.cos(x)**2 - 1)
    True
    """
    from sympy.physics.vector import Vector

    if isinstance(expr, Vector):
        frames = {part[1] for part in expr.args}
        return all(check_zero(expr.to_matrix(frame), n_evaluations, atol, seed)
                   for frame in list(frames)[:1]) if frames else True
    expr = sm.Matrix([expr]) if not isinstance(expr, sm.MatrixBase) else sm.Matrix(expr)
    derivatives = sorted(expr.atoms(sm.Derivative), key=str)
    dummies = {d: sm.Dummy() for d in derivatives}
    expr = expr.xreplace(dummies)
    symbols = sorted(set(find_dynamicsymbols(expr)) | (expr.free_symbols - {_t}), key=str)
    rng = random.Random(seed)
    for _ in range(n_evaluations):
        values = {s: rng.uniform(0.1, 0.9) for s in symbols}
        values[_t] = rng.uniform(0.1, 0.9)
        numeric = expr.xreplace(values).evalf()
        if any(abs(complex(v)) > atol for v in numeric):
            return False
    return True


def random_eval(expr: Any, prec: int = 7, method: str = "lambdify", seed: int | None = None
                ) -> Any:
    """``expr`` evaluated at uniform random values in [0, 1) of all its symbols.

    Symbols, dynamic symbols and their derivatives all get values; the result
    is rounded to ``prec`` digits. ``method`` is ``"lambdify"`` (fast for long
    expressions) or ``"evalf"``. Anything that is not a sympy object is
    returned as it is.

    Examples
    --------
    >>> import sympy as sm
    >>> x = sm.Symbol("x")
    >>> random_eval(sm.sin(x)**2 + sm.cos(x)**2, prec=6)
    1.0
    """
    if not isinstance(expr, sm.Basic):
        return expr
    if method not in ("lambdify", "evalf"):
        raise NotImplementedError(f"Method {method!r} is not implemented; use 'lambdify' "
                                  "or 'evalf'.")
    rng = random.Random(seed)
    derivatives = {d: sm.Dummy() for d in sorted(expr.atoms(sm.Derivative), key=str)}
    expr = expr.xreplace(derivatives)
    # Dynamic symbols become plain ones first, so that a symbol named t of the
    # expression's own (sum(symbols("a:z"))) gets a value like any other.
    functions = {f: sm.Dummy() for f in sorted(find_dynamicsymbols(expr), key=str)}
    expr = expr.xreplace(functions)
    # Sorted by the original names, so that a seed gives the same values every call.
    original = {dummy: str(key) for key, dummy in (*derivatives.items(), *functions.items())}
    symbols = sorted(expr.free_symbols, key=lambda sym: original.get(sym, str(sym)))
    values = [rng.random() for _ in symbols]
    if method == "lambdify":
        value = sm.lambdify(symbols, expr, cse=True)(*values)
        try:
            return round(float(value), prec)
        except TypeError:  # complex or an array
            return round(value, prec)
    return round(expr.evalf(prec, subs=dict(zip(symbols, values))), prec)


def require_expressible(vector: Any, frame: Any, what: str) -> None:
    """Raise ``ValueError`` unless ``vector`` can be expressed in ``frame``.

    A geometry setter (a pelvis interpoint, a lean axis) calls this so that a vector
    in a frame the component is not yet connected to fails where it is set, not
    deep inside define_kinematics.
    """
    try:
        vector.express(frame)
    except ValueError as error:
        raise ValueError(f"{what} must be expressible in {frame}.") from error
