"""Exact Jacobians of the state derivative and the constraints, in one call.

The accelerations solve the KKT system ``K(x, r) z = k(x, r)`` with
``z = [u'; -multipliers]``. Differentiating the solve itself by automatic
differentiation (``CompiledModel.function("rhs_jacobian")``) gives a graph of
585 000 instructions for the tutorial bicycle-rider (3.5 ms a call). The
implicit-function theorem needs only the residual ``R = K z - k`` at fixed
``z``::

    dz/dx = -K^-1 dR/dx,    dz/dr = -K^-1 dR/dr

so the compiled function (``"linearization"``, 63 000 instructions, 0.5 ms)
returns ``K``, ``dR/dx``, ``dR/dr``, ``dq'/dx`` and the constraint residuals
with their Jacobian, and the small solve is done here in numpy. The result is
exact to rounding (no step size): it agrees with complex steps to 1e-13
relative (``tests/test_jacobians.py``).

Examples
--------
``exact_jacobians(numeric)(t, x, r, p)`` returns a `Jacobians` (``xdot``,
``f_x``, ``f_r``, ``constraints``, ``c_x``); `brim_cli.dynamics.linearize`
is its user, ``tests/test_jacobians.py`` its cross-check.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["ExactJacobians", "Jacobians", "available", "exact_jacobians",
           "exact_jacobians_or_none"]


def available() -> bool:
    """Whether exact Jacobians can be had (CasADi imports)."""
    from brim_cli.dynamics import compiled

    return compiled.available()


@dataclass
class Jacobians:
    """``xdot`` and its Jacobians in ``x`` and ``r``; the constraints and theirs in ``x``."""

    xdot: np.ndarray
    f_x: np.ndarray
    f_r: np.ndarray
    constraints: np.ndarray
    c_x: np.ndarray


class ExactJacobians:
    """The Jacobians of a model's equations at any point, by one compiled call.

    The compiled function comes from `brim_cli.dynamics.function_store`, so
    only the first run on a model builds the CasADi graph.
    """

    def __init__(self, numeric: Any) -> None:
        from brim_cli.dynamics.function_store import model_function

        self.n_q, self.n_u = numeric.n_q, numeric.n_u
        self.n_inputs = len(numeric.inputs)
        self.function = model_function(numeric, "linearization")

    def __call__(self, t: float, x: Any, r: Any, p: Any) -> Jacobians:
        n_x, n_u, n_r = self.n_q + self.n_u, self.n_u, self.n_inputs
        xdot, kkt, res_x, res_r, qdot_x, qdot_r, c, c_x = self.function(t, x, r, p)
        kkt = np.asarray(kkt)
        n_z = kkt.shape[0]
        # One factorization for both right-hand sides.
        rhs = np.hstack([np.asarray(res_x).reshape(n_z, n_x), np.asarray(res_r).reshape(n_z, n_r)])
        dz = -np.linalg.solve(kkt, rhs)
        f_x = np.vstack([np.asarray(qdot_x).reshape(self.n_q, n_x), dz[:n_u, :n_x]])
        f_r = np.vstack([np.asarray(qdot_r).reshape(self.n_q, n_r), dz[:n_u, n_x:]])
        c = np.asarray(c).reshape(-1)
        return Jacobians(np.asarray(xdot).reshape(-1), f_x, f_r, c,
                         np.asarray(c_x).reshape(len(c), n_x))


def exact_jacobians_or_none(numeric: Any) -> ExactJacobians | None:
    """`exact_jacobians`, or None when CasADi is missing or cannot translate the
    equations (then callers take complex steps; a warning says why, once per object)."""
    from brim_cli.dynamics.function_store import memo

    if not available():
        return None
    found = memo(numeric)
    if "exact_jacobians_error" in found:
        return None
    if "exact_jacobians" in found:
        return found["exact_jacobians"]
    try:
        return exact_jacobians(numeric)
    except (NameError, TypeError, ValueError, RuntimeError, NotImplementedError) as exc:
        found["exact_jacobians_error"] = exc
        warnings.warn(f"exact Jacobians unavailable ({type(exc).__name__}: {exc}); "
                      "using complex steps", RuntimeWarning, stacklevel=3)
        return None


def exact_jacobians(numeric: Any) -> ExactJacobians:
    """The `ExactJacobians` of ``numeric`` (made once per object)."""
    from brim_cli.dynamics.function_store import memo

    found = memo(numeric).get("exact_jacobians")
    if found is None:
        found = memo(numeric)["exact_jacobians"] = ExactJacobians(numeric)
    return found
