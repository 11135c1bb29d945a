"""The outputs of a compiled integration moved onto the constraints.

IDAS interpolates its steps at the output times, which satisfies the
constraints only to the tolerance; so do the CVODES states. `ConsistentOutputs`
moves each output onto the holonomic and velocity constraints by least-norm
Gauss-Newton steps, every output time in one mapped evaluation, and reports the
largest residual before and after (the integration itself is not changed).
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["ConsistentOutputs", "largest_residual"]


class ConsistentOutputs:
    """Constraint residuals of many states at once, and the states moved onto the
    constraints (least-norm Gauss-Newton steps, every output time in one mapped
    evaluation).

    Parameters
    ----------
    numeric : NumericEquationsOfMotion
        The equations (their stored ``constraints`` function is used).
    dependent : list of int
        The model's declared dependent states; without any there are no
        constraints to keep, and the outputs are returned as they are.
    """

    def __init__(self, numeric: Any, dependent: list[int]) -> None:
        self.dependent = dependent
        from brim_cli.dynamics.function_store import model_function

        self.n = numeric.n_q + numeric.n_u
        self.constraints = model_function(numeric, "constraints")
        self._mapped: dict[int, Any] = {}

    def _map(self, count: int) -> Any:
        """The constraints mapped over ``count`` states (kept: a sweep's points have
        the same grid, and making a map costs about as much as evaluating it)."""
        mapped = self._mapped.get(count)
        if mapped is None:
            if len(self._mapped) >= 8:
                self._mapped.clear()
            mapped = self._mapped[count] = self.constraints.map(count)
        return mapped

    def residual(self, grid: np.ndarray, x: np.ndarray, p: np.ndarray) -> float:
        """The largest constraint residual of the states ``x`` at the times ``grid``."""
        if not self.dependent or not len(grid):
            return 0.0
        mapped = self._map(len(grid))
        return largest_residual(np.asarray(mapped(grid[None, :], x, p)[0]))

    def outputs(self, grid: np.ndarray, x: np.ndarray, p: np.ndarray,
                consistent: bool = True) -> tuple[np.ndarray, float, float]:
        """The outputs, made consistent with ``consistent``, and the largest residual
        before and after: the numbers of `residual`, `solve`, `residual`, without
        evaluating again what the solve evaluated (its first residual is the one
        before; when it stops on a residual, that is the one after)."""
        if not self.dependent or not len(grid):
            return x, 0.0, 0.0
        if not consistent:
            raw = self.residual(grid, x, p)
            return x, raw, raw
        x, first, last = self._steps(grid, x, p)
        return x, largest_residual(first), (largest_residual(last) if last is not None else
                                    self.residual(grid, x, p))

    def solve(self, grid: np.ndarray, x: np.ndarray, p: np.ndarray,
              tolerance: float = 1e-13, iterations: int = 8) -> np.ndarray:
        """The nearest consistent states: Gauss-Newton steps of least norm in all
        states, ``dx = -J^+ c`` (well conditioned wherever the constraints are
        independent, unlike a solve for the dependent states alone, which is
        singular where the split of the dependent states is: the rider's arms)."""
        return self._steps(grid, x, p, tolerance, iterations)[0]

    def _steps(self, grid: np.ndarray, x: np.ndarray, p: np.ndarray,
               tolerance: float = 1e-13, iterations: int = 8
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """`solve`, with the residuals of the given states and of the states returned
        (None when the last step was not evaluated)."""
        x = np.array(x, dtype=float)
        mapped = self._map(len(grid))
        first = last = None
        for _ in range(iterations):
            residual, jacobian = (np.asarray(v) for v in mapped(grid[None, :], x, p))
            if first is None:
                first = residual
            if not np.all(np.isfinite(residual)) or \
                    np.max(np.abs(residual), initial=0.0) < tolerance:
                last = residual
                break
            m, count = residual.shape[0], len(grid)
            # every output at once: dx = -J^T (J J^T)^-1 c
            blocks = jacobian.reshape(m, count, self.n).transpose(1, 0, 2)
            gram = blocks @ blocks.transpose(0, 2, 1)
            try:
                weights = np.linalg.solve(gram, residual.T[:, :, None])
            except np.linalg.LinAlgError:  # dependent constraints somewhere: one by one
                weights = np.stack([np.linalg.lstsq(g, c, rcond=None)[0][:, None]
                                    for g, c in zip(gram, residual.T)])
            x -= (blocks.transpose(0, 2, 1) @ weights)[:, :, 0].T
        if first is None:  # no step asked for
            first = last = np.asarray(mapped(grid[None, :], x, p)[0])
        return x, first, last


def largest_residual(values: np.ndarray) -> float:
    """The largest finite residual (nan when none is finite)."""
    finite = values[np.isfinite(values)]
    return float(np.max(np.abs(finite))) if finite.size else float("nan")
