"""Integration inside CasADi: CVODES on the ODE, IDAS on an index-1 DAE.

Both take the compiled equations (`brim_cli.dynamics.compiled`) and the inputs
as CasADi expressions (`controllers.SymbolicSignals`), so the integrator runs
with no Python in the loop over the whole output grid in one call. Inputs
that are plain Python functions (the tutorial's lambdas) are called back from
the integrator instead (path ``"python inputs"``: the same solvers, slower).

``cvodes``
    The state derivative ``[q', u']`` (the KKT-solved accelerations satisfy the
    differentiated constraints) with CVODES' Adams method and functional
    iterations, which need no Jacobian (a bicycle is not a stiff system); if
    that fails, again with BDF and Newton iterations on the exact Jacobian
    (stiff springs). The constraints drift by the integration error.
``idas``
    The index-1 DAE of the same equations: some coordinates and speeds are
    algebraic states defined by the holonomic and velocity constraints
    ``h(q) = 0``, ``A(q) u + b = 0``, the others differential states. The
    algebraic ones are chosen where the run starts, the best-conditioned
    columns of the constraint Jacobian (a QR factorization with column
    pivoting), not the model's declared dependent states: a fixed choice is
    singular where a closed loop cannot move its end with those coordinates (the
    tutorial rider's left arm, five times in its 2.5 s, where IDAS stopped).
    Between blocks of outputs, and where IDAS fails, they are chosen again from
    the state reached (``CompiledIntegration.splits`` lists the choices).

At the output times IDAS interpolates its steps, which satisfies the
constraints only to the tolerance; so do the CVODES states. With
``consistent=True`` (the default) each output is moved onto the constraints by
least-norm Gauss-Newton steps (the projection of the outputs; the integration
itself is not changed). The residuals before (``raw_residual``) and after
(``max_residual``) are reported.

Native code: on the compiled path the ODE of CVODES is one SX function, which
`brim_cli.dynamics.native` compiles to C (cached by its hash; 0.8 s of gcc for
the Whipple, 6-9 s for the tutorial bicycle-rider). A cached library is always
used; one worth building for this run is built now; otherwise it is built in
the background for the next run of the same model (``BRIM_NATIVE=0`` turns
native code off, ``BRIM_NATIVE=1`` builds before the run,
``BRIM_NATIVE_BACKGROUND=0`` stops background builds). Measured on the
tutorial files: 2.5 s of the Whipple in 5 ms native against 29 ms in CasADi's
virtual machine; the bicycle-rider in 70 ms against 565 ms.

A terminal event (the fall of a bicycle) is located between output times on
the cubic Hermite interpolant of the states and the state there is integrated
from the output before.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import tempfile
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sympy as sm

from brim_cli import interrupts
from brim_cli.naming import symbol_name
from brim_cli.simulation.controllers import NotSymbolic, StatefulInput, SymbolicSignals

__all__ = ["COMPILED_SOLVERS", "CompiledIntegration", "IntegrationOutcome"]

# IDAS: the algebraic states are chosen again when the current choice is this many
# times worse conditioned than the best (a factor, so that two choices of about the
# same condition do not alternate), at most this many times in a run
_RESPLIT, _MAX_SPLITS = 10.0, 50
_FIRST_BLOCK, _BLOCK = 50, 200  # output times per integrator call
# What a CompiledIntegration given ``shared`` takes from an earlier one of the same set-up
_SHARED = ("dependent", "independent", "_inputs_of", "_rhs_of", "native", "_ode", "_dae",
           "_consistent", "_integrators", "_symbols", "_daes")

COMPILED_SOLVERS = ("cvodes", "idas")


@dataclass
class IntegrationOutcome:
    """What one compiled integration produced (output columns reached so far)."""

    t: np.ndarray
    x: np.ndarray  # (n_states, n_times)
    inputs: np.ndarray  # (n_inputs, n_times)
    status: str = "complete"
    message: str = ""
    raw_residual: float = 0.0
    max_residual: float = 0.0
    steps: int = 0
    evaluations: int = 0
    events: list[dict[str, Any]] = field(default_factory=list)
    # IDAS: the algebraic states from each time on ({"t", "condition", "dependent"})
    algebraic_states: list[dict[str, Any]] = field(default_factory=list)


class CompiledIntegration:
    """An integrator over the compiled equations with the inputs applied.

    Parameters
    ----------
    numeric : NumericEquationsOfMotion
        The equations (their ``compiled`` graph is used).
    p : array
        Parameter values.
    inputs : mapping
        Input symbol -> function of ``(t, x)``, with a ``symbolic`` form where it
        has one.
    solver : {"cvodes", "idas"}
    rtol, atol, max_step
        Tolerances and largest step.
    require_compiled : bool
        Raise `NotSymbolic` instead of taking the ``"python inputs"`` path.
    shared : dict, optional
        Set-ups kept for later integrations of the same equations (a sweep's
        points): one whose inputs are the same expressions, with the same solver
        and tolerances, is taken from here instead of made again (the ODE function
        expanded and hashed for its native library, CVODES created for each output
        grid, the mapped constraints); only ``p`` and the start differ, and they are
        inputs of those functions. Without it everything is made for this object.
    """

    def __init__(self, numeric: Any, p: Sequence[float],
                 inputs: Mapping[sm.Basic, Callable[[float, np.ndarray], float]],
                 solver: str = "cvodes", rtol: float = 1e-8, atol: float = 1e-8,
                 max_step: float = np.inf, *, require_compiled: bool = False,
                 shared: dict | None = None) -> None:
        import casadi

        if solver not in COMPILED_SOLVERS:
            raise ValueError(f"solver must be one of {', '.join(COMPILED_SOLVERS)}, "
                             f"not {solver!r}")
        self.numeric, self.solver = numeric, solver
        self.p = np.asarray(p, dtype=float)
        self.rtol, self.atol, self.max_step = float(rtol), float(atol), float(max_step)
        self.splits: list[dict[str, Any]] = []  # IDAS: the algebraic states chosen in run()
        n = numeric.n_q + numeric.n_u
        self.n = n
        t, x = casadi.MX.sym("t"), casadi.MX.sym("x", n)
        p_sym = casadi.MX.sym("p", len(self.p))
        functions = {symbol_name(r): f for r, f in inputs.items()}
        names = [symbol_name(r) for r in numeric.inputs]
        signals = SymbolicSignals([symbol_name(s) for s in numeric.state], functions, t, x)
        self.path, self.note = "compiled", ""
        try:
            r = casadi.vertcat(*[signals.input(name) for name in names]) if names \
                else casadi.MX(0, 1)
        except NotSymbolic as exc:
            if require_compiled:
                raise NotSymbolic(f"{exc}; the compiled path was required: give it a "
                                  "symbolic form (a model-file controller, or a function "
                                  "with a .symbolic attribute), or allow the slower path "
                                  "(require_compiled=False)") from None
            stateful = [name for name, f in functions.items() if isinstance(f, StatefulInput)]
            if stateful:
                raise NotSymbolic(f"{exc}, and {', '.join(stateful)} have internal states: "
                                  "give every input a symbolic form, or use the "
                                  "'projection' solver") from None
            self.path, self.note = "python inputs", f"{exc}: called back from the integrator"
            signals.states, signals.rates = [], []
            self._callback = _InputCallback(numeric, inputs, n)
            r = self._callback(t, x) if names else casadi.MX(0, 1)
        self.n_controller_states = len(signals.states)
        z = casadi.vertcat(*signals.states) if signals.states else casadi.MX(0, 1)
        z_rate = casadi.vertcat(*signals.rates) if signals.rates else casadi.MX(0, 1)
        key = None
        if shared is not None and self.path == "compiled":
            # What a set-up is made of: the equations (this object; the entry keeps it,
            # so its id is not reused), the inputs and the controller states' rates as
            # expressions (their constants exactly, as serialized), the number of
            # parameters, the solver and its tolerances. The parameter values and the
            # start are not in it: they are inputs of its functions.
            import hashlib

            signal_function = casadi.Function("brim_signals", [t, x, z], [r, z_rate])
            key = (id(numeric), solver, self.rtol, self.atol, self.max_step, len(self.p),
                   hashlib.sha256(signal_function.serialize().encode()).hexdigest())
            made = shared.get(key)
            if made is not None and made[0] is numeric:
                self.__dict__.update(made[1])
                return
        self._make(numeric, t, x, z, r, z_rate, p_sym)
        if key is not None:
            if len(shared) >= 8:  # a sweep of controller settings: keep memory flat
                shared.pop(next(iter(shared)))
            shared[key] = (numeric, {name: getattr(self, name) for name in _SHARED})

    def _make(self, numeric: Any, t: Any, x: Any, z: Any, r: Any, z_rate: Any,
              p_sym: Any) -> None:
        """The functions and solver set-up of these equations and inputs (`_SHARED`)."""
        import casadi

        from brim_cli.dynamics.function_store import model_function

        n = self.n
        # The stored functions: no graph is built when they are on disk (0.8 s for the
        # tutorial bicycle-rider, see brim_cli.dynamics.function_store)
        xdot = model_function(numeric, "rhs")(t, x, r, p_sym)
        declared = _dependent(numeric)
        self._inputs_of = casadi.Function("inputs", [t, x, z, p_sym], [r])
        self._rhs_of = casadi.Function("xdot", [t, x, z, p_sym], [xdot])
        self.native = False
        self._ode = None
        self._symbols = (t, x, z, p_sym, xdot, z_rate)
        self._daes: dict[tuple[int, ...], dict[str, Any]] = {}
        self.dependent = declared  # the algebraic states of IDAS: see _split
        self.independent = [i for i in range(n) if i not in declared]
        if self.solver == "cvodes" or not declared:
            self._dae = self._shifted({"x": casadi.vertcat(x, z), "t": t, "p": p_sym,
                                       "ode": casadi.vertcat(xdot, z_rate)})
        else:
            self._use_split(tuple(declared))  # until run() chooses at the start
        if self.path == "compiled" and "alg" not in self._dae:
            self._ode = self._native_ode()
        self._consistent = _ConsistentOutputs(numeric, declared)
        self._integrators: dict[tuple, Any] = {}

    def _shifted(self, dae: dict[str, Any]) -> dict[str, Any]:
        """Blocks of output times share integrators: time from the block's start,
        tau = t - t0, with t0 a parameter after p."""
        import casadi

        t, p_sym = dae["t"], dae["p"]
        tau, start = casadi.MX.sym("tau"), casadi.MX.sym("t0")
        shifted = dict(dae, t=tau, p=casadi.vertcat(p_sym, start))
        for key in ("ode", "alg"):
            if key in shifted:
                shifted[key] = casadi.substitute(shifted[key], t, tau + start)
        return shifted

    # The split into differential and algebraic states (IDAS) ----------------------------
    def _use_split(self, dependent: tuple[int, ...]) -> None:
        """Make ``dependent`` the algebraic states of the DAE (built once per split).

        The differential states are the others: their rates are those of the ODE,
        and the algebraic ones are defined by all the constraints ``h(q) = 0``,
        ``A(q) u + b = 0``, an index-1 DAE wherever the constraint Jacobian is
        nonsingular in them (see `_split`)."""
        import casadi

        from brim_cli.dynamics.function_store import model_function

        dependent = tuple(sorted(dependent))
        independent = [i for i in range(self.n) if i not in dependent]
        dae = self._daes.get(dependent)
        if dae is None:
            t, x, z, p_sym, xdot, z_rate = self._symbols
            xd = casadi.MX.sym("xd", len(independent))
            xa = casadi.MX.sym("xa", len(dependent))
            parts: list[Any] = [None] * self.n
            for k, i in enumerate(independent):
                parts[i] = xd[k]
            for k, i in enumerate(dependent):
                parts[i] = xa[k]
            full = casadi.vertcat(*parts)
            residual = model_function(self.numeric, "constraints")(t, full, p_sym)[0]
            ode = casadi.substitute(casadi.vertcat(xdot[independent], z_rate), x, full)
            dae = self._daes[dependent] = self._shifted(
                {"x": casadi.vertcat(xd, z), "z": xa, "t": t, "p": p_sym, "ode": ode,
                 "alg": casadi.substitute(residual, x, full)})
        self._dae = dae
        self.dependent, self.independent = list(dependent), independent

    def _split(self, jacobian: np.ndarray) -> tuple[int, ...]:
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
        declared = _dependent(self.numeric)
        n_coordinates = sum(1 for i in declared if i < nq)
        coordinates = _pivoted_columns(jacobian[:nh, :nq], n_coordinates)
        speeds = _pivoted_columns(jacobian[nh:, nq:], len(declared) - n_coordinates)
        return tuple(coordinates + [nq + i for i in speeds])

    def _constraint_jacobian(self, t: float, x: np.ndarray) -> np.ndarray:
        return np.asarray(self._consistent.constraints(t, x[:self.n], self.p)[1])

    def _condition(self, jacobian: np.ndarray, split: Sequence[int]) -> float:
        """Condition number of a split: the larger one of its two diagonal blocks."""
        nq, nh = self.numeric.n_q, self.numeric.n_holonomic
        coordinates = [i for i in split if i < nq]
        speeds = [i - nq for i in split if i >= nq]
        blocks = [jacobian[:nh, :nq][:, coordinates], jacobian[nh:, nq:][:, speeds]]
        with np.errstate(all="ignore"):
            values = [np.linalg.cond(b) for b in blocks if b.size]
        worst = max(values, default=1.0)
        return float(worst) if np.isfinite(worst) else np.inf

    def _resplit(self, t: float, x: np.ndarray, failed: bool = False) -> bool:
        """Choose the algebraic states again at ``(t, x)``: at the start, where the
        current ones have become `_RESPLIT` times worse conditioned than the best,
        or where IDAS failed with them (and the best differ); True when they
        changed."""
        if "alg" not in self._dae or len(self.splits) > _MAX_SPLITS:
            return False
        jacobian = self._constraint_jacobian(t, x)
        best = self._split(jacobian)
        condition, current = self._condition(jacobian, best), np.inf
        if self.splits:
            if best == tuple(self.dependent):
                return False
            current = self._condition(jacobian, self.dependent)
            if not failed and current < _RESPLIT * condition:
                return False
        self._use_split(best)
        self.splits.append({"t": float(t),
                            "condition": condition if np.isfinite(condition) else None,
                            "dependent": [symbol_name(self.numeric.state[i]) for i in best]})
        return True

    def _native_ode(self, outputs: int = 250) -> Any:
        """The ODE as one function: native (see the module docstring) or expanded SX
        for the virtual machine; None where it has no SX form."""
        import casadi

        from brim_cli.dynamics import native

        dae, empty = self._dae, casadi.MX(0, 1)
        try:
            ode = casadi.Function("brim_ode", [dae["t"], dae["x"], empty, dae["p"], empty],
                                  [dae["ode"], empty, empty, empty], casadi.dyn_in(),
                                  casadi.dyn_out()).expand()
        except RuntimeError:  # a part without an SX form: the VM evaluates the MX graph
            return None
        notes: list[str] = []
        function = native.compiled_function(ode, evaluations=10 * outputs,
                                            progress=notes.append)
        if function is ode:  # the quick library an earlier run built in the background
            function = native.compiled_function(ode, build=False, flags=native.QUICK_FLAGS)
        if function is not ode:
            self.native = True
            return function
        if os.environ.get("BRIM_NATIVE_BACKGROUND", "1").strip() != "0":
            native.build_in_background(ode, flags=native.QUICK_FLAGS)
        return ode

    # One integrator per output grid ---------------------------------------------------
    def _options(self, stiff: bool) -> dict[str, Any]:
        options: dict[str, Any] = {"reltol": self.rtol, "abstol": self.atol,
                                   "max_num_steps": 5_000,  # per output interval
                                   "disable_internal_warnings": True,
                                   "show_eval_warnings": False}
        if self.path == "compiled":
            options["expand"] = True  # one SX graph: no MX overhead per evaluation
        if np.isfinite(self.max_step):
            options["max_step_size"] = self.max_step
        if not stiff and "alg" not in self._dae:
            options.update(linear_multistep_method="adams",
                           nonlinear_solver_iteration="functional")
        return options

    def _integrate(self, t0: float, times: np.ndarray, y0: np.ndarray
                   ) -> tuple[np.ndarray, dict[str, Any]]:
        """States (with controller states) at ``times``; raises RuntimeError on failure.

        Adams with functional iterations first; where it gives up (stiff springs, a
        near-singular configuration), this block again with BDF and Newton."""
        try:
            return self._integrate_with(t0, times, y0, stiff=False)
        except RuntimeError:
            interrupts.raise_if_pending()
            if "alg" in self._dae:
                raise  # IDAS has one method
            return self._integrate_with(t0, times, y0, stiff=True)

    def _integrate_with(self, t0: float, times: np.ndarray, y0: np.ndarray, stiff: bool
                        ) -> tuple[np.ndarray, dict[str, Any]]:
        import casadi

        plugin = "idas" if "alg" in self._dae else "cvodes"
        relative = np.asarray(times, dtype=float) - float(t0)
        key = (tuple(self.dependent), stiff, tuple(np.round(relative, 12)))
        integrator = self._integrators.get(key)
        if integrator is None:
            problem = self._dae if self._ode is None else self._ode
            options = self._options(stiff)
            if problem is not self._dae:
                options.pop("expand", None)  # already one function
            try:
                integrator = casadi.integrator("simulation", plugin, problem, 0.0,
                                               [float(v) for v in relative], options)
            except RuntimeError as exc:  # not a failure of the integration: say so
                raise ValueError(f"cannot set up the {plugin} integrator: "
                                 f"{_solver_message(exc)}") from None
            if len(self._integrators) < 16:
                self._integrators[key] = integrator
        n, nz = self.n, self.n_controller_states
        p = np.append(self.p, float(t0))
        if plugin == "cvodes":
            out = integrator(x0=y0, p=p)
            y = np.asarray(out["xf"]).reshape(n + nz, len(times))
        else:
            ind, dep = self.independent, self.dependent
            out = integrator(x0=np.concatenate([y0[ind], y0[n:]]), z0=y0[dep], p=p)
            xf = np.asarray(out["xf"]).reshape(len(ind) + nz, len(times))
            y = np.empty((n + nz, len(times)))
            y[ind], y[n:] = xf[:len(ind)], xf[len(ind):]
            y[dep] = np.asarray(out["zf"]).reshape(len(dep), len(times))
        return y, integrator.stats()

    def run(self, grid: np.ndarray, x0: np.ndarray,
            events: Sequence[tuple[str, Callable[[float, np.ndarray], float]]] = (),
            consistent: bool = True, progress: Callable[[float], None] | None = None
            ) -> IntegrationOutcome:
        """Integrate from ``x0`` at ``grid[0]`` over the output times ``grid``.

        The grid is integrated in blocks of output times, each one call of the
        integrator taking a fraction of a second, so that Ctrl-C is acted on, the
        progress is reported and a fall stops the run between blocks.
        """
        grid = np.asarray(grid, dtype=float)
        y0 = np.concatenate([np.asarray(x0, dtype=float), np.zeros(self.n_controller_states)])
        status, message, steps, evaluations = "complete", "", 0, 0
        columns, reached = [y0[:, None]], 0
        fired: list[dict[str, Any]] = []
        size = _FIRST_BLOCK
        self.splits = []
        self._resplit(grid[0], y0)  # IDAS: the best-conditioned algebraic states
        while reached < len(grid) - 1 and status == "complete":
            stop = min(reached + size, len(grid) - 1)
            block = grid[reached:stop + 1]
            failure = ""
            if reached:
                self._resplit(block[0], columns[-1][:, -1])
            try:
                with _captured_stderr() as printed:
                    y, stats = self._integrate(block[0], block[1:], columns[-1][:, -1])
            except RuntimeError as exc:  # keep what was reached; an event before it wins
                interrupts.raise_if_pending()  # CasADi may report an interrupt as an error
                good, y = self._last_good(block, columns[-1][:, -1], _failure_time(printed))
                stats, stop, block = {}, reached + good, block[:good + 1]
                last = y[:, -1] if good else columns[-1][:, -1]
                # IDAS fails where its algebraic states stop being defined by the
                # constraints: go on from the last output with better ones
                if not self._resplit(grid[stop], last, failed=True):
                    failure = (f"the {self.solver} solver failed after t = "
                               f"{grid[stop]:.4f} s: {_solver_message(exc)}"
                               f"{self._why(grid, stop, y, columns)}")
            interrupts.raise_if_pending()
            steps += int(stats.get("nsteps", 0))
            evaluations += int(stats.get("nfevals", stats.get("nres", 0)))
            previous = columns[-1][:, -1]
            for name, function in events:
                values = np.array([function(ti, yi[:self.n]) for ti, yi in zip(block[1:], y.T)])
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
            size = _BLOCK
        y = np.concatenate(columns, axis=1)
        grid = grid[:y.shape[1]]
        x = y[:self.n]
        x, raw, final = self._consistent.outputs(grid, x, self.p, consistent)
        inputs = self._input_history(grid, x, y[self.n:])
        finite = np.all(np.isfinite(x), axis=0) & np.all(np.isfinite(inputs), axis=0)
        if not np.all(finite):
            if status == "complete":
                status, message = "failed", "the state or an input is not finite"
            # outputs up to the first that is not finite (the start is kept: a run that
            # cannot take one step has one row, and brim simulate writes nothing)
            keep = max(int(np.argmin(finite)), 1)
            grid, x, inputs = grid[:keep], x[:, :keep], inputs[:, :keep]
        return IntegrationOutcome(grid, x, inputs, status, message, raw, final, steps,
                                  evaluations, fired, list(self.splits))

    def _why(self, grid: np.ndarray, stop: int, y: np.ndarray, columns: list) -> str:
        """Why the equations stopped, when it is that they cannot be evaluated beyond
        the last output: their value a little later is not finite."""
        last = y[:, -1] if y.shape[1] else columns[-1][:, -1]
        step = grid[stop + 1] - grid[stop] if stop + 1 < len(grid) else 1e-3
        with np.errstate(all="ignore"):
            for fraction in (0.5, 1.0):
                t = grid[stop] + fraction * step
                if not np.all(np.isfinite(self._rates(t, last))):
                    return (f" (the equations could not be evaluated: they are not finite at "
                            f"t = {t:.4f} s)")
        return ""

    def _input_history(self, grid: np.ndarray, x: np.ndarray, z: np.ndarray) -> np.ndarray:
        n_inputs = len(self.numeric.inputs)
        if not n_inputs or not len(grid):
            return np.zeros((n_inputs, len(grid)))
        mapped = self._inputs_of.map(len(grid))
        return np.asarray(mapped(grid[None, :], x, z, self.p)).reshape(n_inputs, len(grid))

    def _last_good(self, grid: np.ndarray, y0: np.ndarray, failed_at: float | None
                   ) -> tuple[int, np.ndarray]:
        """The last output index reachable: the output before the time the solver
        reported, else by bisection on shorter grids (each failing attempt is slow)."""
        good, states = 0, np.zeros((len(y0), 0))
        low, high = 1, len(grid) - 1  # grid[high] failed
        if failed_at is not None:
            before = int(np.searchsorted(grid, failed_at, side="left")) - 1
            if before >= 1:
                try:
                    with _captured_stderr():
                        y, _ = self._integrate(grid[0], grid[1:before + 1], y0)
                    return before, y
                except RuntimeError:
                    high = before
        for _ in range(6):  # a failing attempt is slow: at most 6
            if low >= high:
                break
            middle = (low + high) // 2
            try:
                with _captured_stderr():
                    y, _ = self._integrate(grid[0], grid[1:middle + 1], y0)
            except RuntimeError:
                high = middle
            else:
                good, states, low = middle, y, middle + 1
        return good, states

    def _locate(self, function: Callable, t0: float, y0: np.ndarray, t1: float,
                y1: np.ndarray) -> tuple[float, np.ndarray]:
        """Where ``function`` crosses zero between two outputs, and the state there."""
        n = self.n
        f0 = self._rates(t0, y0)
        f1 = self._rates(t1, y1)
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
            with _captured_stderr():
                y, _ = self._integrate(t0, np.array([t_event]), y0)
            return t_event, y[:, 0]
        except RuntimeError:
            return t_event, state(t_event)

    def _rates(self, t: float, y: np.ndarray) -> np.ndarray:
        z = y[self.n:]
        xdot = np.asarray(self._rhs_of(t, y[:self.n], z, self.p)).reshape(-1)
        if not self.n_controller_states:
            return xdot
        # the controller states' rates are not needed exactly to locate an event
        return np.concatenate([xdot, np.zeros(self.n_controller_states)])


@contextlib.contextmanager
def _captured_stderr() -> Iterator[list[str]]:
    """SUNDIALS' errors, kept from the terminal and given to the caller (the lines are
    in the list after the block).

    CasADi writes them to Python's ``sys.stderr``, which is not file descriptor 2
    in a notebook or a pytest-xdist worker (there the failure time was lost and
    `_last_good` bisected, 24 s for one failing attempt on the rider); what C code
    writes to the descriptor itself is captured as well."""
    lines: list[str] = []
    text = io.StringIO()
    try:
        saved = os.dup(2)
    except OSError:  # no file descriptor 2 (an embedded interpreter): Python's stream only
        with contextlib.redirect_stderr(text):
            yield lines
        lines.extend(text.getvalue().splitlines())
        return
    with tempfile.TemporaryFile(mode="w+b") as sink:
        os.dup2(sink.fileno(), 2)
        try:
            with contextlib.redirect_stderr(text):
                yield lines
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            lines.extend(sink.read(100_000).decode("utf-8", "replace").splitlines())
            lines.extend(text.getvalue().splitlines())


_FAILED_AT = re.compile(r"At t\s*=\s*([-+0-9.eE]+)")


def _failure_time(lines: list[str]) -> float | None:
    times = [float(m.group(1)) for line in lines for m in [_FAILED_AT.search(line)] if m]
    return min(times) if times else None


def _solver_message(exc: Exception) -> str:
    text = str(exc)
    for marker in ("returned ", "Error in"):
        if marker in text:
            tail = text.rsplit(marker, 1)[-1].strip()
            return tail.split(". Consult")[0].strip().strip('"') if marker == "returned " \
                else text.splitlines()[-1].strip()
    return text.splitlines()[-1].strip() if text else type(exc).__name__


def _dependent(numeric: Any) -> list[int]:
    """`CompiledModel.dependent` from the spec, without building the graph."""
    spec, nq = numeric.spec, numeric.n_q
    return [*spec.get("dependent_coordinates", []),
            *[nq + i for i in spec.get("dependent_speeds", [])]]


def _pivoted_columns(matrix: np.ndarray, count: int) -> list[int]:
    """The ``count`` columns a QR factorization with column pivoting takes first
    (Businger and Golub: each time the column of largest norm orthogonal to those
    taken), in increasing order.

    Examples
    --------
    >>> _pivoted_columns(np.array([[1.0, 0.0, 2.0], [0.0, 1e-9, 0.0]]), 2)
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


class _ConsistentOutputs:
    """Constraint residuals of many states at once, and the states moved onto the
    constraints (least-norm Gauss-Newton steps, every output time in one mapped
    evaluation)."""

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
        if not self.dependent or not len(grid):
            return 0.0
        mapped = self._map(len(grid))
        return _largest(np.asarray(mapped(grid[None, :], x, p)[0]))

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
        return x, _largest(first), (_largest(last) if last is not None else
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


def _largest(values: np.ndarray) -> float:
    """The largest finite residual (nan when none is finite)."""
    finite = values[np.isfinite(values)]
    return float(np.max(np.abs(finite))) if finite.size else float("nan")


def _callback_class() -> type:
    import casadi

    class InputCallback(casadi.Callback):
        """Python input functions ``f(t, x)`` called from inside a CasADi integrator."""

        def __init__(self, numeric: Any, inputs: Mapping, n: int) -> None:
            casadi.Callback.__init__(self)
            self._functions = [inputs[r] for r in numeric.inputs]
            self._n = n
            self.construct("python_inputs", {"enable_fd": True})

        def get_n_in(self) -> int:
            return 2

        def get_n_out(self) -> int:
            return 1

        def get_sparsity_in(self, i: int) -> Any:
            return casadi.Sparsity.dense(1 if i == 0 else self._n, 1)

        def get_sparsity_out(self, i: int) -> Any:
            return casadi.Sparsity.dense(len(self._functions), 1)

        def eval(self, arguments: list) -> list:
            t = float(arguments[0])
            x = np.asarray(arguments[1]).reshape(-1)
            return [np.array([float(f(t, x)) for f in self._functions])]

    return InputCallback


def _InputCallback(numeric: Any, inputs: Mapping, n: int) -> Any:  # noqa: N802 - a class
    return _callback_class()(numeric, inputs, n)
