"""The Simulator: initial conditions, inputs, integration with the constraints kept.

Solvers (``Simulator.solve(..., solver=...)``):

``"cvodes"``, ``"idas"`` (also ``"dae"``)
    Inside CasADi on the compiled equations, with no Python in the loop when
    every input has a symbolic form (the controllers of model files); see
    `brim_cli.simulation.integrators`. ``"dae"`` is the index-1 DAE in IDAS.
``"projection"`` (default), ``"solve_ivp"``
    scipy's ``solve_ivp`` on the Python engine, described below.

The state derivatives of `brim_cli.dynamics` satisfy the *differentiated*
constraints, so an integrator alone lets the constraints drift by the
integration error. The Simulator integrates from one output time to the next
and there projects the state back onto the constraints: the dependent
coordinates by Newton's method on the holonomic constraints, then the
dependent speeds from the (linear) velocity constraints. The projection costs
one small solve per output time and keeps every residual near rounding (1e-13
over 10 s of the tutorial bicycle, against 4.6e-7 without it; see
``tests/test_simulation.py``); it moves the state by no more than the
integration error, which is what has drifted.
"""

from __future__ import annotations

import copy
import time
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
import sympy as sm

from brim_cli import interrupts
from brim_cli.dynamics import (
    NumericEquationsOfMotion, SteadyStateError, form_eoms, parameter_vector, steady_state)
from brim_cli.naming import symbol_name
from brim_cli.simulation.results import ResultLabels, SimulationResult

__all__ = ["InitializationError", "SimulationResult", "Simulator"]


class InitializationError(ValueError):
    """The initial conditions cannot be made to satisfy the constraints."""


class Simulator:
    """Simulate a model's equations of motion (tutorial cells 22-30).

    Parameters
    ----------
    system : sympy.physics.mechanics.System or NumericEquationsOfMotion
        The model (its equations are formed on `initialize`) or its numeric
        equations (e.g. from a model file's cache).

    Examples
    --------
    See ``tests/test_simulation.py`` (the tutorial's simulations).
    """

    def __init__(self, system: Any) -> None:
        if isinstance(system, NumericEquationsOfMotion):
            self._system, self._numeric = None, system
        elif hasattr(system, "q") and hasattr(system, "bodies"):
            self._system, self._numeric = system, None
        else:
            raise TypeError(f"Simulator needs a sympy System or numeric equations, not "
                            f"{type(system).__name__}.")
        self._constants: dict[sm.Basic, float] = {}
        self._initial_conditions: dict[sm.Basic, float] = {}
        self._inputs: dict[sm.Basic, Callable[[float, np.ndarray], float]] = {}
        self._x0: np.ndarray | None = None
        self._p: np.ndarray | None = None
        self._result: SimulationResult | None = None
        self.events: list[tuple[str, Callable[[float, np.ndarray], float]]] = []
        # "cvodes" and "idas": a dict here keeps their set-ups for other simulators of
        # the same equations and inputs (a sweep's points; see CompiledIntegration)
        self.integrations: dict | None = None

    # Settings -------------------------------------------------------------------------
    @property
    def system(self) -> Any:
        """The System given, or None for numeric equations."""
        return self._system

    @property
    def numeric(self) -> NumericEquationsOfMotion:
        """The numeric equations (formed by `initialize` when a System was given)."""
        if self._numeric is None:
            raise RuntimeError("The equations are formed by initialize().")
        return self._numeric

    @property
    def constants(self) -> dict[sm.Basic, float]:
        """Values of the parameters."""
        return self._constants

    @constants.setter
    def constants(self, values: Mapping[sm.Basic, float]) -> None:
        self._constants = {k: float(v) for k, v in values.items()}
        self._x0 = None

    @property
    def initial_conditions(self) -> dict[sm.Basic, float]:
        """Initial coordinates and speeds; after `initialize`, the consistent ones."""
        return self._initial_conditions

    @initial_conditions.setter
    def initial_conditions(self, values: Mapping[sm.Basic, float]) -> None:
        self._initial_conditions = {k: float(v) for k, v in values.items()}
        self._x0 = None

    @property
    def inputs(self) -> dict[sm.Basic, Callable[[float, np.ndarray], float]]:
        """Input functions ``f(t, x) -> float`` by input symbol."""
        return self._inputs

    @inputs.setter
    def inputs(self, functions: Mapping[sm.Basic, Callable[[float, np.ndarray], float]]) -> None:
        for symbol, function in functions.items():
            if not callable(function):
                raise TypeError(f"The input {symbol} must be a function of (t, x).")
        self._inputs = dict(functions)

    # Initialization -----------------------------------------------------------------------
    def initialize(self) -> None:
        """Form the equations if needed and solve the dependent initial conditions."""
        if self._numeric is None:
            self._numeric = form_eoms(self._system).compile()
        numeric = self._numeric
        missing_inputs = [r for r in numeric.inputs if r not in self._inputs]
        if missing_inputs:
            raise ValueError("No input function for: "
                             f"{', '.join(map(str, missing_inputs))}; set Simulator.inputs.")
        try:
            self._p = parameter_vector(numeric, self._constants)
        except ValueError as exc:
            raise ValueError(f"{exc} Set Simulator.constants.") from None
        states = set(numeric.state)  # a list's `in` compares sympy objects one by one
        unknown = [s for s in self._initial_conditions if s not in states]
        if unknown:
            raise ValueError("Initial conditions for what is not a coordinate or speed: "
                             f"{', '.join(map(str, unknown))}.")
        bad = [f"{symbol_name(s)} = {v}" for s, v in self._initial_conditions.items()
               if not np.isfinite(v)]
        if bad:
            raise InitializationError(f"the initial conditions must be finite numbers: "
                                      f"{', '.join(bad)}.")
        parameters = set(numeric.parameters)
        bad = [f"{symbol_name(s)} = {v}" for s, v in self._constants.items()
               if s in parameters and not np.isfinite(v)]
        if bad:
            raise ValueError(f"The parameters must be finite numbers: {', '.join(bad)}.")
        self.solve_initial_conditions()

    def solve_initial_conditions(self) -> None:
        """Solve the dependent coordinates and speeds; the given values are the guess."""
        numeric = self.numeric
        try:
            x0 = steady_state(numeric, self._initial_conditions, self._constants)
        except SteadyStateError as exc:
            guess = {str(s): self._initial_conditions.get(s, 0.0) for s in numeric.q_dep}
            residual = numeric.holonomic(0.0, [self._initial_conditions.get(s, 0.0)
                                               for s in numeric.q], self._p)[0]
            worst = int(np.argmax(np.abs(residual))) if len(residual) else 0
            raise InitializationError(
                f"{exc} The guess was {guess}; holonomic constraint {worst} has the largest "
                f"residual at the guess ({residual[worst]:.3g} before solving)."
                if len(residual) else str(exc)) from None
        if not np.all(np.isfinite(x0)):
            bad = [symbol_name(s) for s, v in zip(numeric.state, x0) if not np.isfinite(v)]
            raise InitializationError(f"the consistent initial state is not finite in "
                                      f"{', '.join(bad)}.")
        self._x0 = x0
        self._initial_conditions = dict(zip(numeric.state, x0.tolist()))

    @property
    def x0(self) -> np.ndarray:
        """The consistent initial state, in ``numeric.state`` order."""
        if self._x0 is None:
            raise RuntimeError("Call initialize() first.")
        return self._x0

    # Evaluation ------------------------------------------------------------------------------
    def _input_values(self, t: float, x: np.ndarray) -> np.ndarray:
        values = np.array([float(self._inputs[r](t, x)) for r in self.numeric.inputs],
                          dtype=float)
        if not np.all(np.isfinite(values)):
            bad = [(r, v) for r, v in zip(self.numeric.inputs, values) if not np.isfinite(v)]
            raise ValueError("the input " + ", ".join(f"{symbol_name(r)} is {v}" for r, v in bad)
                             + f" at t = {t:.6g} s")
        return values

    def eval_rhs(self, t: float, x: Sequence[float]) -> np.ndarray:
        """State derivative at ``(t, x)`` with the input functions applied."""
        x = np.asarray(x, dtype=float)
        r = self._input_values(t, x)
        xdot = self.numeric.compiled.rhs(t, x, r, self._p)
        interrupts.raise_if_pending()  # a Ctrl-C that fell inside the CasADi call
        if not np.all(np.isfinite(xdot)):  # the Python engine says why (a singular KKT)
            return self.numeric.rhs(t, x, r, self._p)
        return xdot

    def input_history(self, t: np.ndarray, x: np.ndarray) -> np.ndarray:
        """Inputs along a trajectory, shape (n_inputs, n_times)."""
        result = self._result
        if result is not None and result.inputs is not None and result.t.shape == np.shape(t) \
                and np.array_equal(result.t, t) and np.array_equal(result.x, x):
            return result.inputs  # with the controllers' own states (a PID's integral)
        return np.array([self._input_values(ti, xi) for ti, xi in zip(t, x.T)]).T.reshape(
            len(self.numeric.inputs), len(t))

    def project(self, x: np.ndarray, t: float = 0.0) -> np.ndarray:
        """The nearest consistent state keeping the independent coordinates and speeds."""
        return self.numeric.engine.project(t, x, self._p)

    def residual(self, x: np.ndarray, t: float = 0.0) -> float:
        """Largest holonomic or velocity-constraint residual at a state."""
        numeric = self.numeric
        nq = numeric.n_q
        parts = [np.zeros(1)]
        if numeric.n_holonomic:
            parts.append(numeric.holonomic(t, x[:nq], self._p)[0])
        if numeric.n_constraints:
            parts.append(numeric.velocity_constraints(t, x[:nq], x[nq:], self._p)[0])
        return float(np.max(np.abs(np.concatenate(parts))))

    # Integration ------------------------------------------------------------------------------
    def solve(self, t_span: Sequence[float] | np.ndarray, *, t_eval: Sequence[float] | None = None,
              solver: str = "projection", method: str = "DOP853", rtol: float = 1e-8,
              atol: float = 1e-8, max_step: float = np.inf,
              progress: Callable[[float], None] | None = None,
              require_compiled: bool = False) -> SimulationResult:
        """Integrate; returns (and keeps, as `t` and `x`) the trajectory.

        Parameters
        ----------
        t_span : (start, stop) or array of output times
            With two numbers, outputs every 0.01 s unless ``t_eval`` is given.
        solver : {"projection", "solve_ivp", "cvodes", "idas", "dae"}
            "projection" (default) integrates between output times and projects
            onto the constraints there; "solve_ivp" integrates once without
            projection (the constraints drift by the integration error);
            "cvodes" and "idas" (or "dae") integrate inside CasADi, each output
            moved onto the constraints by least-norm steps (see
            `brim_cli.simulation.integrators`).
        method
            scipy's method for "projection" and "solve_ivp".
        rtol, atol, max_step
            Tolerances and largest step of the integrator.
        progress : callable, optional
            Called with the simulated time after each output time.
        require_compiled : bool
            "cvodes" and "idas": raise `NotSymbolic` (saying which input has no
            symbolic form) instead of calling Python inputs back from the
            integrator (the slower path, ``result.path == "python inputs"``).
        """
        solvers = ("projection", "solve_ivp", "cvodes", "idas", "dae")
        if solver not in solvers:
            raise ValueError(f"solver must be one of {', '.join(map(repr, solvers))}, not "
                             f"{solver!r}.")
        if self._x0 is None:
            self.initialize()
        grid = _output_grid(t_span, t_eval)
        if solver in ("cvodes", "idas", "dae"):
            result = self._solve_compiled(grid, "idas" if solver == "dae" else solver, rtol,
                                          atol, max_step, progress, require_compiled)
        else:
            result = self._solve_scipy(grid, solver, method, rtol, atol, max_step, progress)
        # a copy as the simulator is now names the result (SimulationResult.to_xarray)
        result.labels = ResultLabels(copy.copy(self))
        return result

    def _solve_scipy(self, grid: np.ndarray, solver: str, method: str, rtol: float,
                     atol: float, max_step: float, progress: Callable[[float], None] | None
                     ) -> SimulationResult:
        from brim_cli.simulation.scipy_integration import ScipyIntegration

        integration = ScipyIntegration(self.eval_rhs, self.project, self.residual,
                                       self._inputs, self.events, method, rtol, atol,
                                       max_step)
        result = integration.run(grid, self._x0, solver, progress)
        self._result = result
        return result

    def _solve_compiled(self, grid: np.ndarray, solver: str, rtol: float, atol: float,
                        max_step: float, progress: Callable[[float], None] | None,
                        require_compiled: bool = False) -> SimulationResult:
        from brim_cli.simulation.integrators import CompiledIntegration

        start = time.perf_counter()
        integration = CompiledIntegration(self.numeric, self._p, self._inputs, solver, rtol,
                                          atol, max_step, require_compiled=require_compiled,
                                          shared=self.integrations)
        outcome = integration.run(grid, self._x0, self.events, progress=progress)
        interrupts.raise_if_pending()
        result = SimulationResult(
            outcome.t, outcome.x, outcome.status, outcome.message,
            time.perf_counter() - start, outcome.evaluations, outcome.max_residual,
            outcome.events, solver=solver, path=integration.path,
            raw_residual=outcome.raw_residual, inputs=outcome.inputs, steps=outcome.steps,
            note=integration.note, native=integration.native,
            algebraic_states=outcome.algebraic_states)
        self._result = result
        return result

    @property
    def result(self) -> SimulationResult:
        """The last simulation."""
        if self._result is None:
            raise RuntimeError("Call solve() first.")
        return self._result

    @property
    def t(self) -> np.ndarray:
        """Output times of the last simulation."""
        return self.result.t

    @property
    def x(self) -> np.ndarray:
        """States of the last simulation, shape (n_states, n_times)."""
        return self.result.x


def _output_grid(t_span: Sequence[float] | np.ndarray, t_eval: Sequence[float] | None
                 ) -> np.ndarray:
    """The output times of `Simulator.solve`: ``t_eval``, else every 0.01 s of a
    ``(start, stop)`` span (and its stop), else the times given."""
    times = np.asarray(t_span, dtype=float)
    if t_eval is not None:
        grid = np.asarray(t_eval, dtype=float)
    elif times.size == 2:
        step = 0.01
        count = int(round((times[1] - times[0]) / step))
        grid = np.linspace(times[0], times[0] + count * step, count + 1)
        if grid[-1] < times[1] - 1e-12:
            grid = np.append(grid, times[1])
    else:
        grid = times
    if grid.size < 2 or np.any(np.diff(grid) <= 0):
        raise ValueError("Output times must increase, at least two of them.")
    return grid
