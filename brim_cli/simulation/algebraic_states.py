"""Which states IDAS takes as algebraic: the best-conditioned choice, made again as the run goes.

The index-1 DAE of the equations has some coordinates and speeds as algebraic
states, defined by the holonomic and velocity constraints ``h(q) = 0``,
``A(q) u + b = 0``. They are chosen where the run starts as the
best-conditioned columns of the constraint Jacobian (a QR factorization with
column pivoting, `pivoted_columns`), not the model's declared dependent states,
and chosen again between blocks of outputs and where IDAS fails
(`AlgebraicStates.choose`). This module decides; the integrator
(`brim_cli.simulation.integrators`) builds the DAE of each choice.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from brim_cli.naming import symbol_name

__all__ = ["MAX_CHOICES", "RECHOOSE", "AlgebraicStates", "declared_dependent",
           "pivoted_columns"]

RECHOOSE = 10.0
"""The algebraic states are chosen again when the current choice is this many times
worse conditioned than the best (a factor, so that two choices of about the same
condition do not alternate)."""
MAX_CHOICES = 50
"""At most this many choices after the first in a run."""


class AlgebraicStates:
    """The choices of algebraic states in one run of a model's DAE.

    Parameters
    ----------
    numeric : NumericEquationsOfMotion
        The equations (their sizes and declared dependent states are used).

    Attributes
    ----------
    choices : list of dict
        Each choice of the run: from which time (``"t"``), its condition number
        (``"condition"``, None when infinite) and the states' names
        (``"dependent"``).
    """

    def __init__(self, numeric: Any) -> None:
        self.numeric = numeric
        self.choices: list[dict[str, Any]] = []

    @property
    def exhausted(self) -> bool:
        """Whether the run has chosen as often as it may (`MAX_CHOICES`)."""
        return len(self.choices) > MAX_CHOICES

    def best(self, jacobian: np.ndarray) -> tuple[int, ...]:
        """The best-conditioned choice of algebraic states where the constraint
        Jacobian ``d[h; A u + b]/dx`` is ``jacobian``.

        The holonomic constraints depend on the coordinates only, so the Jacobian
        of the algebraic equations in the algebraic states is block triangular,
        ``[dh/dq_d, 0; dv/dq_d, A_d]``: nonsingular when both diagonal blocks are.
        Each block takes the columns a QR factorization with column pivoting
        takes first (of ``dh/dq`` as many as the model has dependent coordinates,
        of ``A`` as many as it has dependent speeds). The model's declared
        dependent states (those its initial conditions are solved for) are one
        such choice, but a fixed one becomes singular where a closed loop passes a
        configuration in which those coordinates cannot move the loop's end: the
        tutorial rider's left arm, whose shoulder flexion and rotation are
        dependent, at 0.27, 1.25, 1.72, 2.03 and 2.47 s of its 2.5 s (condition
        numbers up to 1.3e5 on a 1 ms grid, against 15 at the start; IDAS failed
        at those times). The pivoted choice (the steer angle instead of the left
        shoulder's rotation) stays below 60 over the run.
        """
        nq, nh = self.numeric.n_q, self.numeric.n_holonomic
        declared = declared_dependent(self.numeric)
        n_coordinates = sum(1 for i in declared if i < nq)
        coordinates = pivoted_columns(jacobian[:nh, :nq], n_coordinates)
        speeds = pivoted_columns(jacobian[nh:, nq:], len(declared) - n_coordinates)
        return tuple(coordinates + [nq + i for i in speeds])

    def condition(self, jacobian: np.ndarray, split: Sequence[int]) -> float:
        """Condition number of a choice: the larger one of its two diagonal blocks."""
        nq, nh = self.numeric.n_q, self.numeric.n_holonomic
        coordinates = [i for i in split if i < nq]
        speeds = [i - nq for i in split if i >= nq]
        blocks = [jacobian[:nh, :nq][:, coordinates], jacobian[nh:, nq:][:, speeds]]
        with np.errstate(all="ignore"):
            values = [np.linalg.cond(b) for b in blocks if b.size]
        worst = max(values, default=1.0)
        return float(worst) if np.isfinite(worst) else np.inf

    def choose(self, t: float, jacobian: np.ndarray, current: Sequence[int],
               failed: bool = False) -> tuple[int, ...] | None:
        """The algebraic states to use from ``t`` on, where the constraint Jacobian is
        ``jacobian`` and ``current`` are in use; None to keep them.

        A choice is made at the start (no choice yet), where the current states have
        become `RECHOOSE` times worse conditioned than the best, or where IDAS failed
        with them (and the best differ). It is added to `choices`.
        """
        best = self.best(jacobian)
        condition = self.condition(jacobian, best)
        if self.choices:
            if best == tuple(current):
                return None
            if not failed and self.condition(jacobian, current) < RECHOOSE * condition:
                return None
        self.choices.append({"t": float(t),
                             "condition": condition if np.isfinite(condition) else None,
                             "dependent": [symbol_name(self.numeric.state[i]) for i in best]})
        return best


def declared_dependent(numeric: Any) -> list[int]:
    """The model's declared dependent states (those its initial conditions are solved
    for), as indices of the state: `CompiledModel.dependent` from the spec, without
    building the graph."""
    spec, nq = numeric.spec, numeric.n_q
    return [*spec.get("dependent_coordinates", []),
            *[nq + i for i in spec.get("dependent_speeds", [])]]


def pivoted_columns(matrix: np.ndarray, count: int) -> list[int]:
    """The ``count`` columns a QR factorization with column pivoting takes first
    (Businger and Golub: each time the column of largest norm orthogonal to those
    taken), in increasing order.

    Examples
    --------
    >>> pivoted_columns(np.array([[1.0, 0.0, 2.0], [0.0, 1e-9, 0.0]]), 2)
    [1, 2]
    """
    rest = np.array(matrix, dtype=float)
    chosen: list[int] = []
    for _ in range(min(count, rest.shape[1])):
        norms = np.einsum("ij,ij->j", rest, rest)
        norms[chosen] = -1.0
        k = int(np.argmax(norms))
        chosen.append(k)
        norm = np.sqrt(norms[k])
        if norm > 0:
            direction = rest[:, k] / norm
            rest -= np.outer(direction, direction @ rest)
    return sorted(chosen)
