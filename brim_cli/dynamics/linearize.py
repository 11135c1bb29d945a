"""Linearization about a steady motion, reduced to the independent states.

Derivatives are exact: by default from the compiled core in one call
(`brim_cli.dynamics.jacobians`, automatic differentiation and the implicit
KKT derivative), or with ``method="complex_step"`` by complex steps
(``f(x + i h e_j)``, ``h = 1e-30``, one Python evaluation per state), which are
exact to rounding error because nothing is subtracted; the two agree to about
1e-13 relative and the tests cross-check them. The dependent coordinates and
speeds are eliminated with the implicit-function theorem on the constraints
``h(q) = 0``, ``A(q) u + b(q) = 0``::

    dx_dep/dx_ind = -(dC/dx_dep)^-1 dC/dx_ind
    A_red = df_ind/dx_ind + df_ind/dx_dep dx_dep/dx_ind
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sympy as sm

from brim_cli.dynamics.eoms import NumericEquationsOfMotion
from brim_cli.naming import symbol_name

__all__ = ["LinearizedModel", "SteadyStateError", "critical_speed", "linearize",
           "parameter_vector", "steady_state"]

_STEP = 1e-30


class SteadyStateError(RuntimeError):
    """The constraints cannot be satisfied from the given guess."""


def parameter_vector(numeric: NumericEquationsOfMotion,
                     constants: Mapping[sm.Basic, float]) -> np.ndarray:
    """Parameter values in the order of ``numeric.parameters``; names what is missing.

    When ``constants`` is a `brim_cli.parameters.values.ParameterValues`, the
    message says why each missing symbol has no value (e.g. the measurement
    the bicycle's data lack).
    """
    from brim_cli.parameters.values import missing_values_message

    missing = [s for s in numeric.parameters if s not in constants]
    if missing:
        raise ValueError("No value for: " + missing_values_message(missing, constants) + ".")
    return np.array([float(constants[s]) for s in numeric.parameters])


def _input_vector(numeric: NumericEquationsOfMotion,
                  inputs: Mapping[sm.Basic, float] | None) -> np.ndarray:
    inputs = inputs or {}
    return np.array([float(inputs.get(r, 0.0)) for r in numeric.inputs])


def _indices(all_: Sequence[sm.Basic], some: Sequence[sm.Basic]) -> list[int]:
    # A dict, not list.index: comparing sympy functions one by one costs 1 ms a call.
    where = {s: i for i, s in enumerate(all_)}
    return [where[s] for s in some]


def steady_state(numeric: NumericEquationsOfMotion, guess: Mapping[sm.Basic, float],
                 constants: Mapping[sm.Basic, float], *, t: float = 0.0,
                 tolerance: float = 1e-13, max_iterations: int = 50) -> np.ndarray:
    """A state that satisfies every constraint, from a guess.

    The independent coordinates and speeds keep their guessed values (0 if not
    given); the dependent coordinates are found by Newton's method on the
    holonomic constraints, then the dependent speeds from the (linear)
    velocity constraints.

    Returns
    -------
    numpy.ndarray
        The state ``[q, u]`` in the order of ``numeric.state``.
    """
    p = parameter_vector(numeric, constants)
    x = np.array([float(guess.get(s, 0.0)) for s in numeric.state])
    nq = numeric.n_q
    dep_q = _indices(numeric.q, numeric.q_dep)
    if numeric.n_holonomic != len(dep_q):
        raise SteadyStateError(f"{numeric.n_holonomic} holonomic constraints but "
                               f"{len(dep_q)} dependent coordinates.")
    for _ in range(max_iterations):
        if not dep_q:
            break
        residual, jacobian = numeric.holonomic(t, x[:nq], p)
        norm = np.linalg.norm(residual)
        if np.max(np.abs(residual)) < tolerance:
            break
        try:
            step = np.linalg.lstsq(jacobian[:, dep_q], residual, rcond=None)[0]
        except np.linalg.LinAlgError as exc:  # pragma: no cover - lstsq rarely fails
            raise SteadyStateError("The holonomic constraints are singular in the dependent "
                                   f"coordinates at the guess: {exc}") from None
        # Damped Newton: halve the step until the residual decreases.
        for _ in range(30):
            trial = x.copy()
            trial[dep_q] -= step
            if np.linalg.norm(numeric.holonomic(t, trial[:nq], p)[0]) < norm:
                break
            step = step / 2
        x = trial
    if dep_q:
        residual, _ = numeric.holonomic(t, x[:nq], p)
        if np.max(np.abs(residual)) > 1e3 * tolerance:
            raise SteadyStateError(
                "The holonomic constraints could not be solved for "
                f"{', '.join(map(str, numeric.q_dep))} (residual {np.max(np.abs(residual)):.2e}); "
                "give a better guess.")
    dep_u = _indices(numeric.u, numeric.u_dep)
    if numeric.n_constraints:
        if numeric.n_constraints != len(dep_u):
            raise SteadyStateError(f"{numeric.n_constraints} velocity constraints but "
                                   f"{len(dep_u)} dependent speeds.")
        u = x[nq:].copy()
        u[dep_u] = 0.0
        residual, a = numeric.velocity_constraints(t, x[:nq], u, p)
        u[dep_u] = np.linalg.solve(a[:, dep_u], -residual)
        x[nq:] = u
    return x


@dataclass
class LinearizedModel:
    """State-space model ``x' = A x + B r`` in the independent states.

    ``states`` are the independent coordinates then the independent speeds,
    ``inputs`` the input symbols; ``operating_point`` is the full state.
    """

    A: np.ndarray
    B: np.ndarray
    states: list[sm.Basic]
    inputs: list[sm.Basic]
    operating_point: dict[sm.Basic, float]
    ignorable: list[sm.Basic] = field(default_factory=list)

    def reduced(self) -> tuple[np.ndarray, list[sm.Basic]]:
        """``A`` without the ignorable states (see `find_ignorable`), and the rest."""
        ignorable = set(self.ignorable)
        keep = [i for i, s in enumerate(self.states) if s not in ignorable]
        return self.A[np.ix_(keep, keep)], [self.states[i] for i in keep]

    def eigenvalues(self, drop_ignorable: bool = True) -> np.ndarray:
        """Eigenvalues of ``A``; without the zeros of ignorable states by default."""
        matrix = self.reduced()[0] if drop_ignorable else self.A
        return np.linalg.eigvals(matrix)

    @property
    def state_names(self) -> list[str]:
        """The names of the states (the rows of ``A``), as model files write them."""
        return [symbol_name(s) for s in self.states]

    @property
    def input_names(self) -> list[str]:
        """The names of the inputs (the columns of ``B``)."""
        return [symbol_name(r) for r in self.inputs]

    def to_state_space(self) -> Any:
        """``x' = A x + B r`` as a ``scipy.signal.StateSpace`` with ``y = x``
        (``C = I``, ``D = 0``), in the order of `state_names` and `input_names`.

        Examples
        --------
        >>> import numpy as np
        >>> lin = LinearizedModel(np.array([[0.0, 1.0], [-4.0, 0.0]]),
        ...                       np.array([[0.0], [1.0]]), [], [], {})
        >>> np.sort(np.linalg.eigvals(lin.to_state_space().A).imag).round(6).tolist()
        [-2.0, 2.0]
        """
        from scipy.signal import StateSpace

        n, m = self.B.shape
        return StateSpace(self.A, self.B, np.eye(n), np.zeros((n, m)))

    def to_control(self) -> Any:
        """``x' = A x + B r`` as a python-control ``StateSpace`` with ``y = x``,
        its states, inputs and outputs named.

        Raises
        ------
        ImportError
            When python-control is not installed (``pip install "brim_cli[control]"``).
        """
        try:
            import control
        except ImportError:
            raise ImportError("LinearizedModel.to_control needs python-control: pip "
                              "install \"brim_cli[control]\"") from None
        n, m = self.B.shape
        states = self.state_names or [f"x{i}" for i in range(n)]
        inputs = self.input_names or [f"r{i}" for i in range(m)]
        return control.ss(self.A, self.B, np.eye(n), np.zeros((n, m)), states=states,
                          inputs=inputs, outputs=states)


def find_ignorable(matrix: np.ndarray, tolerance: float = 1e-10) -> list[int]:
    """Indices of states nothing depends on, found repeatedly.

    A zero column ``j`` makes ``det(A - s I) = -s det(A_jj - s I)``: state ``j``
    adds an eigenvalue 0 and can be removed exactly. Removing it can make other
    columns zero (the yaw angle once the contact positions are gone).
    """
    scale = max(1.0, float(np.max(np.abs(matrix)))) if matrix.size else 1.0
    remaining = list(range(matrix.shape[0]))
    removed: list[int] = []
    changed = True
    while changed:
        changed = False
        for j in list(remaining):
            if np.max(np.abs(matrix[remaining, j]), initial=0.0) <= tolerance * scale:
                remaining.remove(j)
                removed.append(j)
                changed = True
    return removed


METHODS = ("exact", "complex_step")


def linearize(numeric: NumericEquationsOfMotion, state: Sequence[float],
              constants: Mapping[sm.Basic, float],
              inputs: Mapping[sm.Basic, float] | None = None, *, t: float = 0.0,
              method: str = "exact") -> LinearizedModel:
    """Linearize about a constraint-consistent state (e.g. from `steady_state`).

    ``method`` is ``"exact"`` (the compiled core's Jacobians, one call; complex
    steps, with a warning, when CasADi is missing or cannot translate them) or
    ``"complex_step"`` (n + 1 evaluations of the Python engine; the cross-check).

    Examples
    --------
    See ``tests/test_whipple_oracles.py``: the Whipple bicycle reproduces the
    benchmark eigenvalues of Meijaard et al. (2007), and ``tests/test_jacobians.py``
    cross-checks the two methods.
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, not {method!r}.")
    p = parameter_vector(numeric, constants)
    r = _input_vector(numeric, inputs)
    x = np.asarray(state, dtype=float)
    nq, n = numeric.n_q, numeric.n_q + numeric.n_u
    dep = _indices(numeric.q, numeric.q_dep) + [nq + i for i in _indices(numeric.u, numeric.u_dep)]
    ind = [i for i in range(n) if i not in dep]
    exact = None
    if method == "exact":
        from brim_cli.dynamics.jacobians import exact_jacobians_or_none

        exact = exact_jacobians_or_none(numeric)
    if exact is not None:
        found = exact(t, x, r, p)
        f_x, f_r, c_x = found.f_x, found.f_r, found.c_x
    else:
        f_x, f_r, c_x = _complex_step_jacobians(numeric, t, x, r, p, bool(dep))
    if dep:
        if c_x.shape[0] != len(dep):
            raise ValueError(f"{c_x.shape[0]} constraints for {len(dep)} dependent states.")
        dep_of_ind = -np.linalg.solve(c_x[:, dep], c_x[:, ind])
        a_red = f_x[np.ix_(ind, ind)] + f_x[np.ix_(ind, dep)] @ dep_of_ind
    else:
        a_red = f_x[np.ix_(ind, ind)]
    b_red = f_r[ind, :]
    states = [numeric.state[i] for i in ind]
    ignorable = [states[i] for i in find_ignorable(a_red)]
    return LinearizedModel(a_red, b_red, states, list(numeric.inputs),
                           dict(zip(numeric.state, x.tolist())), ignorable)


def _complex_step_jacobians(numeric: NumericEquationsOfMotion, t: float, x: np.ndarray,
                            r: np.ndarray, p: np.ndarray, constrained: bool
                            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``df/dx``, ``df/dr`` and the constraint Jacobian ``dC/dx`` by complex steps."""
    nq, n = numeric.n_q, numeric.n_q + numeric.n_u

    def jacobian(func: Callable[[np.ndarray], np.ndarray], point: np.ndarray) -> np.ndarray:
        columns = []
        for j in range(len(point)):
            perturbed = point.astype(complex)
            perturbed[j] += 1j * _STEP
            columns.append(np.imag(func(perturbed)) / _STEP)
        return np.array(columns).T

    f_x = jacobian(lambda xc: numeric.rhs(t, xc, r, p, complex_step=True), x)
    f_r = (jacobian(lambda rc: numeric.rhs(t, x.astype(complex), rc, p, complex_step=True), r)
           if len(r) else np.zeros((n, 0)))

    def constraints(xc: np.ndarray) -> np.ndarray:
        parts = []
        if numeric.n_holonomic:
            parts.append(numeric.holonomic(t, xc[:nq], p, complex_step=True)[0])
        if numeric.n_constraints:
            parts.append(numeric.velocity_constraints(t, xc[:nq], xc[nq:], p,
                                                      complex_step=True)[0])
        return np.concatenate(parts) if parts else np.zeros(0, dtype=complex)

    c_x = jacobian(constraints, x) if constrained else np.zeros((0, n))
    return f_x, f_r, c_x


def critical_speed(eigenvalues_at: Callable[[float], np.ndarray], low: float, high: float,
                   mode: str) -> float:
    """Speed between ``low`` and ``high`` where a mode's real part crosses zero.

    ``mode="weave"`` follows the largest real part of the oscillatory
    eigenvalues, ``mode="capsize"`` the largest real eigenvalue.
    """
    from scipy.optimize import brentq  # 0.5 s to import: only where a speed is bracketed

    if mode not in ("weave", "capsize"):
        raise ValueError(f"mode must be 'weave' or 'capsize', not {mode!r}.")

    def growth(speed: float) -> float:
        values = eigenvalues_at(speed)
        oscillatory = np.abs(values.imag) > 1e-9
        chosen = values[oscillatory] if mode == "weave" else values[~oscillatory]
        if not chosen.size:
            raise ValueError(f"No {mode} eigenvalue at {speed} m/s.")
        return float(np.max(chosen.real))

    return float(brentq(growth, low, high, xtol=1e-14, rtol=4 * np.finfo(float).eps))
