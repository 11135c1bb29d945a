"""scipy's ``solve_ivp`` on the Python engine: the ``"projection"`` and ``"solve_ivp"`` solvers.

``"projection"`` integrates from one output time to the next and there projects
the state back onto the constraints (see `brim_cli.simulation.simulator`);
``"solve_ivp"`` integrates the whole span in one call and lets the constraints
drift by the integration error. Inputs with internal states (a PID's integral)
are integrated beside the model: their states follow the model's in ``y``.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from brim_cli.simulation.controllers import StatefulInput
from brim_cli.simulation.results import SimulationResult

__all__ = ["ScipyIntegration"]


class ScipyIntegration:
    """One run of scipy's ``solve_ivp`` with the Simulator's functions.

    Parameters
    ----------
    rhs : callable
        The state derivative ``rhs(t, x)`` with the inputs applied
        (`Simulator.eval_rhs`).
    project : callable
        The nearest consistent state ``project(x, t)`` (`Simulator.project`).
    residual : callable
        The largest constraint residual ``residual(x, t)`` (`Simulator.residual`).
    inputs : mapping
        The input functions; the `StatefulInput` among them have states.
    events : sequence of (name, function)
        Terminal events ``function(t, x)``.
    method, rtol, atol, max_step
        scipy's method, tolerances and largest step.
    """

    def __init__(self, rhs: Callable[[float, np.ndarray], np.ndarray],
                 project: Callable[[np.ndarray, float], np.ndarray],
                 residual: Callable[[np.ndarray, float], float],
                 inputs: Mapping[Any, Callable[[float, np.ndarray], float]],
                 events: Sequence[tuple[str, Callable[[float, np.ndarray], float]]],
                 method: str = "DOP853", rtol: float = 1e-8, atol: float = 1e-8,
                 max_step: float = np.inf) -> None:
        self.model_rhs, self.model_project, self.model_residual = rhs, project, residual
        self.named_events = list(events)
        self.method, self.rtol, self.atol, self.max_step = method, rtol, atol, max_step
        self.stateful = [f for f in inputs.values() if isinstance(f, StatefulInput)]
        self.offsets = np.cumsum([0, *[f.n_states for f in self.stateful]])
        self.evaluations = 0
        self.n = 0

    # The model and the inputs' states in one vector y -----------------------------------
    def unpack(self, y: np.ndarray) -> np.ndarray:
        """The model's state of ``y``; the inputs' states are given to the inputs."""
        n = self.n
        for f, start_, stop_ in zip(self.stateful, self.offsets[:-1], self.offsets[1:]):
            f.z = y[n + start_:n + stop_]
        return y[:n]

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """The rate of ``y`` (counted in `evaluations`)."""
        self.evaluations += 1
        x = self.unpack(y)
        xdot = self.model_rhs(t, x)
        if not self.stateful:
            return xdot
        return np.concatenate([xdot, *[f.derivative(t, x) for f in self.stateful]])

    def project(self, y: np.ndarray, t: float) -> np.ndarray:
        """``y`` with the model's state moved onto the constraints."""
        return np.concatenate([self.model_project(y[:self.n], t), y[self.n:]])

    def _events(self) -> list[Callable[[float, np.ndarray], float]]:
        n = self.n
        events = []
        for name, function in self.named_events:
            def event(t: float, y: np.ndarray, f=function) -> float:
                return f(t, y[:n])
            event.terminal = True  # type: ignore[attr-defined]
            event.__name__ = name
            events.append(event)
        return events

    # The runs --------------------------------------------------------------------------
    def run(self, grid: np.ndarray, x0: np.ndarray, solver: str = "projection",
            progress: Callable[[float], None] | None = None) -> SimulationResult:
        """Integrate from ``x0`` at ``grid[0]`` over the output times ``grid`` with
        ``solver`` ("projection" or "solve_ivp")."""
        self.n = n = len(x0)
        self.evaluations = 0
        y0 = np.concatenate([x0, np.zeros(self.offsets[-1])])
        events = self._events()
        # scipy.integrate costs 0.5-1 s to import: only the scipy paths load it
        from scipy.integrate import solve_ivp

        start = time.perf_counter()
        if solver == "solve_ivp":
            states, reached, status, message, fired = self._once(solve_ivp, grid, y0, events)
        else:
            states, reached, status, message, fired = self._projected(solve_ivp, grid, y0,
                                                                       events, progress)
        y_all = np.array(states).T
        x_all, t_all = y_all[:n], np.array(reached)
        self.unpack(y_all[:, -1])
        return SimulationResult(
            t_all, x_all, status, message, time.perf_counter() - start, self.evaluations,
            max(self.model_residual(xi, ti) for ti, xi in zip(t_all, x_all.T)), fired,
            solver=f"{self.method} ({solver})", path="python")

    def _once(self, solve_ivp: Callable, grid: np.ndarray, y0: np.ndarray, events: list
              ) -> tuple[list, list, str, str, list]:
        """One call of solve_ivp over the whole grid (the constraints drift)."""
        states = [y0.copy()]
        reached = [grid[0]]
        status, message, fired = "complete", "", []
        try:
            solution = solve_ivp(self.rhs, (grid[0], grid[-1]), y0, method=self.method,
                                 rtol=self.rtol, atol=self.atol, t_eval=grid,
                                 events=events or None, max_step=self.max_step)
        except (ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
            solution = None  # without output times between, only the start is kept
            status = "failed"
            message = f"the equations could not be evaluated: {type(exc).__name__}: {exc}"
        if solution is not None:
            states = list(solution.y.T)
            reached = list(solution.t)
        if solution is not None and solution.status == 1:
            index = next(i for i, e in enumerate(solution.t_events) if len(e))
            status, message = self.named_events[index][0], \
                f"event '{self.named_events[index][0]}' at t = " \
                f"{solution.t_events[index][0]:.4f} s"
            fired.append({"name": status, "t": float(solution.t_events[index][0])})
        elif solution is not None and solution.status < 0:
            status, message = "failed", solution.message
        return states, reached, status, message, fired

    def _projected(self, solve_ivp: Callable, grid: np.ndarray, y0: np.ndarray,
                   events: list, progress: Callable[[float], None] | None
                   ) -> tuple[list, list, str, str, list]:
        """From one output time to the next, each state projected onto the constraints."""
        states = [y0.copy()]
        reached = [grid[0]]
        status, message, fired = "complete", "", []
        x = y0.copy()
        for t0, t1 in zip(grid[:-1], grid[1:]):
            try:
                solution = solve_ivp(self.rhs, (t0, t1), x, method=self.method, rtol=self.rtol,
                                     atol=self.atol, events=events or None,
                                     max_step=self.max_step)
            except (ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
                status = "failed"
                message = f"the equations could not be evaluated after t = {t0:.4f} s: " \
                          f"{type(exc).__name__}: {exc}"
                break
            if solution.status < 0:
                status = "failed"
                message = f"the solver failed at t = {solution.t[-1]:.4f} s: " \
                          f"{solution.message}"
                break
            if solution.status == 1:
                index = next(i for i, e in enumerate(solution.t_events) if len(e))
                t_event = float(solution.t_events[index][0])
                x_event = self.project(solution.y_events[index][0], t_event)
                states.append(x_event)
                reached.append(t_event)
                status = self.named_events[index][0]
                message = f"event '{status}' at t = {t_event:.4f} s"
                fired.append({"name": status, "t": t_event})
                break
            try:
                x = self.project(solution.y[:, -1], t1)
            except np.linalg.LinAlgError as exc:
                status, message = "failed", f"the constraints became singular at t = " \
                    f"{t1:.4f} s: {exc}"
                break
            if not np.all(np.isfinite(x)):
                status, message = "failed", f"the state is not finite at t = {t1:.4f} s"
                break
            states.append(x)
            reached.append(t1)
            if progress is not None:
                progress(t1)
        return states, reached, status, message, fired
