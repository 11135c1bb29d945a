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

import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sympy as sm

from brim_cli import interrupts
from brim_cli.naming import symbol_name
from brim_cli.simulation.algebraic_states import AlgebraicStates, declared_dependent
from brim_cli.simulation.consistency import ConsistentOutputs
from brim_cli.simulation.controllers import NotSymbolic, StatefulInput, SymbolicSignals
from brim_cli.simulation.stepping import BlockStepping
from brim_cli.simulation.sundials import solver_message

__all__ = ["COMPILED_SOLVERS", "CompiledIntegration", "IntegrationOutcome"]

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


class InputExpressions:
    """The inputs of a compiled integration as CasADi expressions of ``t`` and ``x``.

    Every input with a symbolic form (the controllers of model files) becomes part
    of the integrator's graph (``path == "compiled"``), with the controllers'
    internal states ``z`` and their rates ``z_rate`` beside the model's. Where one
    is a plain Python function, all are called back from the integrator instead
    (``path == "python inputs"``, through ``callback``), unless that is refused.

    Raises
    ------
    NotSymbolic
        When an input has no symbolic form and ``require_compiled`` is set, or
        an input without one has internal states (they cannot be called back).
    """

    def __init__(self, numeric: Any,
                 inputs: Mapping[sm.Basic, Callable[[float, np.ndarray], float]],
                 t: Any, x: Any, require_compiled: bool = False) -> None:
        import casadi

        self.t, self.x = t, x
        n = numeric.n_q + numeric.n_u
        functions = {symbol_name(r): f for r, f in inputs.items()}
        names = [symbol_name(r) for r in numeric.inputs]
        signals = SymbolicSignals([symbol_name(s) for s in numeric.state], functions, t, x)
        self.path, self.note = "compiled", ""
        self.callback: Any = None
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
            self.callback = _InputCallback(numeric, inputs, n)
            r = self.callback(t, x) if names else casadi.MX(0, 1)
        self.r = r
        self.n_states = len(signals.states)
        self.z = casadi.vertcat(*signals.states) if signals.states else casadi.MX(0, 1)
        self.z_rate = casadi.vertcat(*signals.rates) if signals.rates else casadi.MX(0, 1)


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
        self._algebraic = AlgebraicStates(numeric)  # IDAS: the choices of run()
        n = numeric.n_q + numeric.n_u
        self.n = n
        t, x = casadi.MX.sym("t"), casadi.MX.sym("x", n)
        p_sym = casadi.MX.sym("p", len(self.p))
        signals = InputExpressions(numeric, inputs, t, x, require_compiled)
        self.path, self.note = signals.path, signals.note
        if signals.callback is not None:
            self._callback = signals.callback
        r, z, z_rate = signals.r, signals.z, signals.z_rate
        self.n_controller_states = signals.n_states
        key = None
        if shared is not None and self.path == "compiled":
            key = self._setup_key(signals)
            made = shared.get(key)
            if made is not None and made[0] is numeric:
                self.__dict__.update(made[1])
                return
        self._make(numeric, t, x, z, r, z_rate, p_sym)
        if key is not None:
            if len(shared) >= 8:  # a sweep of controller settings: keep memory flat
                shared.pop(next(iter(shared)))
            shared[key] = (numeric, {name: getattr(self, name) for name in _SHARED})

    def _setup_key(self, signals: InputExpressions) -> tuple:
        """What a set-up is made of: the equations (this object; the entry keeps it,
        so its id is not reused), the inputs and the controller states' rates as
        expressions (their constants exactly, as serialized), the number of
        parameters, the solver and its tolerances. The parameter values and the
        start are not in it: they are inputs of its functions."""
        import hashlib

        import casadi

        t, x, z = signals.t, signals.x, signals.z
        signal_function = casadi.Function("brim_signals", [t, x, z], [signals.r, signals.z_rate])
        return (id(self.numeric), self.solver, self.rtol, self.atol, self.max_step, len(self.p),
                hashlib.sha256(signal_function.serialize().encode()).hexdigest())

    def _make(self, numeric: Any, t: Any, x: Any, z: Any, r: Any, z_rate: Any,
              p_sym: Any) -> None:
        """The functions and solver set-up of these equations and inputs (`_SHARED`)."""
        import casadi

        from brim_cli.dynamics.function_store import model_function

        n = self.n
        # The stored functions: no graph is built when they are on disk (0.8 s for the
        # tutorial bicycle-rider, see brim_cli.dynamics.function_store)
        xdot = model_function(numeric, "rhs")(t, x, r, p_sym)
        declared = declared_dependent(numeric)
        self._inputs_of = casadi.Function("inputs", [t, x, z, p_sym], [r])
        self._rhs_of = casadi.Function("xdot", [t, x, z, p_sym], [xdot])
        self.native = False
        self._ode = None
        self._symbols = (t, x, z, p_sym, xdot, z_rate)
        self._daes: dict[tuple[int, ...], dict[str, Any]] = {}
        self.dependent = declared  # the algebraic states of IDAS: choose_algebraic_states
        self.independent = [i for i in range(n) if i not in declared]
        if self.solver == "cvodes" or not declared:
            self._dae = self._shifted({"x": casadi.vertcat(x, z), "t": t, "p": p_sym,
                                       "ode": casadi.vertcat(xdot, z_rate)})
        else:
            self._use_split(tuple(declared))  # until run() chooses at the start
        if self.path == "compiled" and "alg" not in self._dae:
            self._ode = self._native_ode()
        self._consistent = ConsistentOutputs(numeric, declared)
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
        nonsingular in them (see `AlgebraicStates.best`)."""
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

    @property
    def splits(self) -> list[dict[str, Any]]:
        """IDAS: the algebraic states chosen in the last `run`, each from a time on
        (see `AlgebraicStates.choices`)."""
        return self._algebraic.choices

    def _constraint_jacobian(self, t: float, x: np.ndarray) -> np.ndarray:
        return np.asarray(self._consistent.constraints(t, x[:self.n], self.p)[1])

    def choose_algebraic_states(self, t: float, x: np.ndarray, failed: bool = False) -> bool:
        """Choose the algebraic states again at ``(t, x)`` (`AlgebraicStates.choose`)
        and make them those of the DAE; True when they changed."""
        if "alg" not in self._dae or self._algebraic.exhausted:
            return False
        best = self._algebraic.choose(t, self._constraint_jacobian(t, x), self.dependent,
                                      failed)
        if best is None:
            return False
        self._use_split(best)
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

    def integrate(self, t0: float, times: np.ndarray, y0: np.ndarray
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
                                 f"{solver_message(exc)}") from None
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

        The grid is integrated in blocks of output times (`BlockStepping`), each one
        call of the integrator taking a fraction of a second, so that Ctrl-C is acted
        on, the progress is reported and a fall stops the run between blocks; the
        outputs are then made consistent (`ConsistentOutputs`).
        """
        grid = np.asarray(grid, dtype=float)
        y0 = np.concatenate([np.asarray(x0, dtype=float), np.zeros(self.n_controller_states)])
        self._algebraic.choices = []
        self.choose_algebraic_states(grid[0], y0)  # IDAS: the best-conditioned ones
        stepped = BlockStepping(self, events, progress).run(grid, y0)
        grid, y, status, message = stepped.t, stepped.y, stepped.status, stepped.message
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
        return IntegrationOutcome(grid, x, inputs, status, message, raw, final, stepped.steps,
                                  stepped.evaluations, stepped.events, list(self.splits))

    def _input_history(self, grid: np.ndarray, x: np.ndarray, z: np.ndarray) -> np.ndarray:
        n_inputs = len(self.numeric.inputs)
        if not n_inputs or not len(grid):
            return np.zeros((n_inputs, len(grid)))
        mapped = self._inputs_of.map(len(grid))
        return np.asarray(mapped(grid[None, :], x, z, self.p)).reshape(n_inputs, len(grid))

    def rates(self, t: float, y: np.ndarray) -> np.ndarray:
        """Rates of the states with the inputs applied (zero for the controller states:
        they are not needed exactly to locate an event)."""
        z = y[self.n:]
        xdot = np.asarray(self._rhs_of(t, y[:self.n], z, self.p)).reshape(-1)
        if not self.n_controller_states:
            return xdot
        # the controller states' rates are not needed exactly to locate an event
        return np.concatenate([xdot, np.zeros(self.n_controller_states)])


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
