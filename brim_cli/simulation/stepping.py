"""An output grid integrated in blocks: events, failures and progress between them.

A compiled integration (`brim_cli.simulation.integrators.CompiledIntegration`)
integrates the output grid a block of output times at a time, each one call
of CVODES or IDAS taking a fraction of a second, so that Ctrl-C is acted on,
the progress is reported and a fall stops the run between blocks. Where a
block fails, what was reached is kept: the output before the time SUNDIALS
reported, else the last one a bisection on shorter grids reaches. A terminal
event (the fall of a bicycle) is located between output times on the cubic
Hermite interpolant of the states, and the state there is integrated from the
output before.

The blocks depend on the grid only, never on timings (`FIRST_BLOCK` outputs,
then `BLOCK` at a time), so that a run gives the same numbers every time.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from brim_cli import interrupts
from brim_cli.simulation.sundials import captured_stderr, failure_time, solver_message

__all__ = ["BLOCK", "FIRST_BLOCK", "BlockIntegrator", "BlockStepping", "SteppedGrid"]

FIRST_BLOCK, BLOCK = 50, 200
"""Output times per integrator call: the first block, then every other."""


class BlockIntegrator(Protocol):
    """What `BlockStepping` asks of an integration."""

    n: int
    """Number of model states (the controller states follow them)."""
    solver: str
    """The solver's name, for messages."""

    def integrate(self, t0: float, times: np.ndarray, y0: np.ndarray
                  ) -> tuple[np.ndarray, dict[str, Any]]:
        """States at ``times`` from ``y0`` at ``t0`` and the solver's statistics;
        raises RuntimeError on failure."""

    def choose_algebraic_states(self, t: float, y: np.ndarray, failed: bool = False
                                ) -> bool:
        """Choose the algebraic states again at ``(t, y)``; True when they changed."""

    def rates(self, t: float, y: np.ndarray) -> np.ndarray:
        """Rates of the states (those of the controller states need not be exact)."""


@dataclass
class SteppedGrid:
    """What `BlockStepping.run` reached: the output times and states (with the
    controller states) up to the end, an event or a failure."""

    t: np.ndarray
    y: np.ndarray  # (n_states + n_controller_states, n_times)
    status: str = "complete"
    message: str = ""
    steps: int = 0
    evaluations: int = 0
    events: list[dict[str, Any]] = field(default_factory=list)


class BlockStepping:
    """Integrate an output grid in blocks with an integration's `BlockIntegrator` calls.

    Parameters
    ----------
    integration : BlockIntegrator
        Integrates one block and chooses the algebraic states between blocks.
    events : sequence of (name, function)
        Terminal events: the run stops where ``function(t, x)`` reaches zero.
    progress : callable, optional
        Called with the time reached after each block.
    """

    def __init__(self, integration: BlockIntegrator,
                 events: Sequence[tuple[str, Callable[[float, np.ndarray], float]]] = (),
                 progress: Callable[[float], None] | None = None) -> None:
        self.integration = integration
        self.events = events
        self.progress = progress

    def run(self, grid: np.ndarray, y0: np.ndarray) -> SteppedGrid:
        """Integrate from ``y0`` at ``grid[0]`` over the output times ``grid``."""
        integration, events, progress = self.integration, self.events, self.progress
        status, message, steps, evaluations = "complete", "", 0, 0
        columns, reached = [y0[:, None]], 0
        fired: list[dict[str, Any]] = []
        size = FIRST_BLOCK
        while reached < len(grid) - 1 and status == "complete":
            stop = min(reached + size, len(grid) - 1)
            block = grid[reached:stop + 1]
            failure = ""
            if reached:
                integration.choose_algebraic_states(block[0], columns[-1][:, -1])
            try:
                with captured_stderr() as printed:
                    y, stats = integration.integrate(block[0], block[1:], columns[-1][:, -1])
            except RuntimeError as exc:  # keep what was reached; an event before it wins
                interrupts.raise_if_pending()  # CasADi may report an interrupt as an error
                good, y = self._last_good(block, columns[-1][:, -1], failure_time(printed))
                stats, stop, block = {}, reached + good, block[:good + 1]
                last = y[:, -1] if good else columns[-1][:, -1]
                # IDAS fails where its algebraic states stop being defined by the
                # constraints: go on from the last output with better ones
                if not integration.choose_algebraic_states(grid[stop], last, failed=True):
                    failure = (f"the {integration.solver} solver failed after t = "
                               f"{grid[stop]:.4f} s: {solver_message(exc)}"
                               f"{self._why(grid, stop, y, columns)}")
            interrupts.raise_if_pending()
            steps += int(stats.get("nsteps", 0))
            evaluations += int(stats.get("nfevals", stats.get("nres", 0)))
            previous = columns[-1][:, -1]
            for name, function in events:
                values = np.array([function(ti, yi[:integration.n])
                                   for ti, yi in zip(block[1:], y.T)])
                crossed = np.flatnonzero(values <= 0)
                if len(crossed):
                    k = int(crossed[0])
                    before = previous if k == 0 else y[:, k - 1]
                    t_event, y_event = self._locate(function, block[k], before, block[k + 1],
                                                    y[:, k])
                    y = np.concatenate([y[:, :k], y_event[:, None]], axis=1)
                    grid = np.append(grid[:reached + k + 1], t_event)
                    status, message = name, f"event '{name}' at t = {t_event:.4f} s"
                    fired = [{"name": name, "t": float(t_event)}]
                    stop = reached + k + 1
                    break
            columns.append(y)
            reached = stop
            if failure and status == "complete":
                status, message = "failed", failure
            if progress is not None:
                progress(float(grid[reached]))
            # The blocks depend on the grid only, never on timings, so that a run
            # gives the same numbers every time (a sweep's points on any worker):
            # 50 outputs, then 200 at a time (one integrator set up for each size).
            # Where they end is where CVODES restarts, which moves the outputs by
            # the tolerance; an optimization started from a simulated guess can be
            # that sensitive (equal blocks made docs/optimal_control.md's example
            # stop converging), so the blocks stay as the tests were made with.
            size = BLOCK
        y = np.concatenate(columns, axis=1)
        return SteppedGrid(grid[:y.shape[1]], y, status, message, steps, evaluations, fired)

    def _why(self, grid: np.ndarray, stop: int, y: np.ndarray, columns: list) -> str:
        """Why the equations stopped, when it is that they cannot be evaluated beyond
        the last output: their value a little later is not finite."""
        last = y[:, -1] if y.shape[1] else columns[-1][:, -1]
        step = grid[stop + 1] - grid[stop] if stop + 1 < len(grid) else 1e-3
        with np.errstate(all="ignore"):
            for fraction in (0.5, 1.0):
                t = grid[stop] + fraction * step
                if not np.all(np.isfinite(self.integration.rates(t, last))):
                    return (f" (the equations could not be evaluated: they are not finite at "
                            f"t = {t:.4f} s)")
        return ""

    def _last_good(self, grid: np.ndarray, y0: np.ndarray, failed_at: float | None
                   ) -> tuple[int, np.ndarray]:
        """The last output index reachable: the output before the time the solver
        reported, else by bisection on shorter grids (each failing attempt is slow)."""
        integrate = self.integration.integrate
        good, states = 0, np.zeros((len(y0), 0))
        low, high = 1, len(grid) - 1  # grid[high] failed
        if failed_at is not None:
            before = int(np.searchsorted(grid, failed_at, side="left")) - 1
            if before >= 1:
                try:
                    with captured_stderr():
                        y, _ = integrate(grid[0], grid[1:before + 1], y0)
                    return before, y
                except RuntimeError:
                    high = before
        for _ in range(6):  # a failing attempt is slow: at most 6
            if low >= high:
                break
            middle = (low + high) // 2
            try:
                with captured_stderr():
                    y, _ = integrate(grid[0], grid[1:middle + 1], y0)
            except RuntimeError:
                high = middle
            else:
                good, states, low = middle, y, middle + 1
        return good, states

    def _locate(self, function: Callable, t0: float, y0: np.ndarray, t1: float,
                y1: np.ndarray) -> tuple[float, np.ndarray]:
        """Where ``function`` crosses zero between two outputs, and the state there."""
        n = self.integration.n
        f0 = self.integration.rates(t0, y0)
        f1 = self.integration.rates(t1, y1)
        h = t1 - t0

        def state(t: float) -> np.ndarray:  # cubic Hermite interpolant
            s = (t - t0) / h
            return ((2 * s**3 - 3 * s**2 + 1) * y0 + (s**3 - 2 * s**2 + s) * h * f0
                    + (-2 * s**3 + 3 * s**2) * y1 + (s**3 - s**2) * h * f1)

        low, high = t0, t1
        for _ in range(60):
            middle = 0.5 * (low + high)
            if function(middle, state(middle)[:n]) > 0:
                low = middle
            else:
                high = middle
            if high - low < 1e-12 * max(1.0, abs(t1)):
                break
        t_event = high
        try:
            with captured_stderr():
                y, _ = self.integration.integrate(t0, np.array([t_event]), y0)
            return t_event, y[:, 0]
        except RuntimeError:
            return t_event, state(t_event)
