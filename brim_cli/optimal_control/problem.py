"""Optimal control problems on brim_cli's equations, solved by IPOPT (inside CasADi).

An `OptimalControlProblem` is the model's numeric equations (their compiled
form, `brim_cli.dynamics.compiled`), the inputs the optimizer chooses, an
objective of weighted integral terms, bounds, instance constraints and a time
grid. `OptimalControlProblem.solve` collocates it
(`brim_cli.optimal_control.transcription`) and returns an `OptimalControlSolution`.

Names are the state and input names of the model (``bicycle_q1``,
``steer_torque``), as in model files; `brim_cli.optimal_control.model_file`
builds problems from a model file's ``optimization:`` section.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sympy as sm

from brim_cli.naming import symbol_name
from brim_cli.optimal_control.transcription import (COLLOCATIONS, Block, NodeFunctions,
                                                    Transcription)

__all__ = ["Guess", "InstanceConstraint", "OptimalControlProblem", "OptimalControlSolution",
           "ProblemError", "Term"]


class ProblemError(ValueError):
    """The problem is not well posed (unknown names, empty bounds, ...).

    ``key`` is the setting it is about (e.g. ``("bounds", "bicycle_q1")``),
    relative to the ``optimization`` section of a model file.
    """

    def __init__(self, message: str, key: tuple = ()) -> None:
        super().__init__(message)
        self.key = key



@dataclass
class Term:
    """One weighted term of the objective: ``weight * integral of integrand dt``.

    ``integrand(signals) -> CasADi expression`` where ``signals`` maps every
    state and input name (and ``"t"``) to its symbol (`Signals`). Use the
    constructors `tracking`, `effort` and `integral`.
    """

    name: str
    weight: float
    integrand: Callable[[Signals], Any]
    kind: str = "integral"
    signal: str | None = None
    """For tracking terms: the tracked signal (for the plots)."""
    target: Callable[[Signals], Any] | None = None

    @classmethod
    def tracking(cls, name: str, signal: str, target: Callable[[Signals], Any] | float,
                 weight: float = 1.0) -> Term:
        """``(signal - target)^2``; ``target`` a number or a function of the signals."""
        aim = target if callable(target) else (lambda s, value=float(target): value)
        return cls(name, weight, lambda s: (s[signal] - aim(s)) ** 2, "tracking", signal, aim)

    @classmethod
    def effort(cls, name: str, inputs: Sequence[str], weight: float = 1.0) -> Term:
        """The sum of the squared inputs."""
        names = list(inputs)
        return cls(name, weight, lambda s: sum(s[n] ** 2 for n in names), "effort")

    @classmethod
    def integral(cls, name: str, integrand: Callable[[Signals], Any], weight: float = 1.0
                 ) -> Term:
        """Any integrand of the time, states and inputs."""
        return cls(name, weight, integrand)


class Signals(Mapping):
    """Time, states and inputs by name, as CasADi symbols at one point."""

    def __init__(self, values: dict[str, Any]) -> None:
        self._values = values

    def __getitem__(self, name: str) -> Any:
        return self._values[name]

    def __iter__(self) -> Any:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)


@dataclass
class InstanceConstraint:
    """Values of states or inputs at one node: ``node`` (0-based, negative from the
    end), or ``at="start"``/``"end"``, or at a ``time`` (the nearest node; fixed
    durations only). ``periodic`` names are equal at the first and last node."""

    values: dict[str, float] = field(default_factory=dict)
    node: int | None = None
    at: str | None = None
    time: float | None = None
    periodic: list[str] = field(default_factory=list)
    key: tuple = ()

    def node_index(self, nodes: int, duration: float | None) -> int:
        if self.at is not None:
            if self.at not in ("start", "end"):
                raise ProblemError(f"at must be 'start' or 'end', not {self.at!r}",
                                   (*self.key, "at"))
            return 0 if self.at == "start" else nodes - 1
        if self.time is not None:
            if duration is None:
                raise ProblemError("a constraint at a time needs a fixed duration (give a "
                                   "node instead)", (*self.key, "time"))
            if not 0 <= self.time <= duration * (1 + 1e-12):
                raise ProblemError(f"time {self.time:g} s is outside [0, {duration:g}] s",
                                   (*self.key, "time"))
            return int(round(self.time / duration * (nodes - 1)))
        if self.node is None:
            raise ProblemError("an instance constraint needs one of node, at or time",
                               self.key)
        index = self.node if self.node >= 0 else nodes + self.node
        if not 0 <= index < nodes:
            raise ProblemError(f"node {self.node} is outside the {nodes} nodes (0 to "
                               f"{nodes - 1}, or negative from the end)", (*self.key, "node"))
        return index


@dataclass
class Guess:
    """The initial guess: states ``x`` (n_states, N) and all inputs ``r``
    (n_inputs, N) at the node times, and the duration; ``source`` says whence."""

    x: np.ndarray
    r: np.ndarray
    duration: float
    source: str = ""


@dataclass
class OptimalControlSolution:
    """What IPOPT found (see `OptimalControlProblem.solve`)."""

    t: np.ndarray
    x: np.ndarray
    """States, (n_states, N)."""
    r: np.ndarray
    """All inputs, (n_inputs, N)."""
    state_names: list[str]
    input_names: list[str]
    free_inputs: list[str]
    status: str
    """``"solved"`` when IPOPT converged, else ``"not_converged"`` or ``"infeasible"``."""
    success: bool
    message: str
    """IPOPT's return status, e.g. ``Solve_Succeeded``."""
    objective: float
    objective_terms: dict[str, float]
    """Each term's weighted value by name."""
    integrals: dict[str, float]
    """Each term's unweighted integral by name."""
    iterations: int
    max_violation: float
    """Largest equality-constraint residual (collocation defects and constraints)."""
    residuals: np.ndarray
    """Per node: the largest holonomic and velocity-constraint residual, (N,)."""
    imposed_residuals: np.ndarray
    """Per node: the largest residual of the constraints the transcription imposes there
    (backward Euler: the holonomic ones and the velocity constraints that are not their
    derivatives; the rest hold to O(h)), (N,)."""
    timings: dict[str, float]
    multipliers: np.ndarray
    collocation: str
    history: list[tuple[int, float, float]] = field(default_factory=list)
    convergence: dict[str, list[float]] = field(default_factory=dict)
    """IPOPT's log per iteration (``solver.stats()["iterations"]``): ``obj`` (the
    objective), ``inf_pr`` (primal infeasibility), ``inf_du`` (dual infeasibility)
    and ``mu`` (the barrier parameter), iteration 0 first."""

    def trajectory(self, name: str) -> np.ndarray:
        """A state or input by name."""
        if name in self.state_names:
            return self.x[self.state_names.index(name)]
        return self.r[self.input_names.index(name)]


class OptimalControlProblem:
    """Trajectory optimization of a model by direct collocation.

    Parameters
    ----------
    numeric : NumericEquationsOfMotion
        The model's numeric equations.
    values : mapping
        Parameter values by symbol (every parameter of ``numeric``).
    objective : list of Term
    nodes : int
        Number of nodes (at least 2).
    duration : float or (low, high)
        Fixed duration in s, or free within these bounds.
    free_inputs : list of str, optional
        Inputs the optimizer chooses; default all of the model's inputs.
    fixed_inputs : mapping, optional
        The other inputs: name -> ``function(signals) -> expression`` of the
        time and states (e.g. a controller's symbolic form).
    bounds : mapping, optional
        Name -> ``(low, high)`` for states and inputs (``None`` for unbounded);
        the duration's are given by ``duration``.
    constraints : list of InstanceConstraint, optional
    collocation : str
        ``backward_euler`` (default, as the SymBRiM paper), ``trapezoidal`` or
        ``hermite_simpson``.
    consistent_start : bool
        Backward Euler: impose all constraints at the first node too (default).
        False leaves it free as opty does, which the SymBRiM paper's table needs.
    hessian : str
        ``exact`` (default) or ``limited-memory``.
    tolerance : float
        IPOPT's ``tol``.
    max_iterations : int
    ipopt_options : mapping, optional
        More IPOPT options by name (``"mumps_pivtol"``, ``"print_level"``, ...),
        applied last.
    """

    def __init__(self, numeric: Any, values: Mapping[sm.Basic, float], objective: list[Term],
                 nodes: int, duration: float | tuple[float, float], *,
                 free_inputs: Sequence[str] | None = None,
                 fixed_inputs: Mapping[str, Callable[[Signals], Any]] | None = None,
                 bounds: Mapping[str, tuple[float | None, float | None]] | None = None,
                 constraints: Sequence[InstanceConstraint] = (),
                 collocation: str = "backward_euler", consistent_start: bool = True,
                 hessian: str = "exact",
                 tolerance: float = 1e-8, max_iterations: int = 3000,
                 ipopt_options: Mapping[str, Any] | None = None) -> None:
        from brim_cli.dynamics import parameter_vector

        self.numeric = numeric
        self.values = values
        self.state_names = [symbol_name(s) for s in numeric.state]
        self.input_names = [symbol_name(r) for r in numeric.inputs]
        self.objective = list(objective)
        self.nodes = int(nodes)
        self.duration = duration
        self.collocation = collocation
        self.consistent_start = bool(consistent_start)
        self.hessian = hessian
        self.tolerance = float(tolerance)
        self.max_iterations = int(max_iterations)
        self.ipopt_options = dict(ipopt_options or {})
        self.native_code = True
        """Evaluate the blocks' derivatives as native C when cached (a first run starts
        the compiler in the background; ``BRIM_NATIVE=0`` turns it off)."""
        self.derivatives = "blocks"
        """``"blocks"``: Jacobian and Hessian assembled from the blocks' derivatives;
        ``"graph"``: CasADi's AD of the whole NLP (the baseline of bench_optimize.py)."""
        fixed = dict(fixed_inputs or {})
        if free_inputs is None:
            free_inputs = [n for n in self.input_names if n not in fixed]
        self.free_inputs = list(free_inputs)
        self.fixed_inputs = fixed
        self.bounds = dict(bounds or {})
        self.constraints = list(constraints)
        self._check()
        self.p = np.asarray(parameter_vector(numeric, values), dtype=float)
        self._built: dict[str, Any] | None = None
        self.timings: dict[str, float] = {}

    # Checks ------------------------------------------------------------------------------
    def _known(self, name: str, key: tuple, what: str = "state or input") -> None:
        if name not in self.state_names and name not in self.input_names:
            from brim_cli.model_files.loader import suggest

            raise ProblemError(f"{name!r} is not a {what} of the model"
                               f"{suggest(name, self.state_names + self.input_names)}", key)

    def _check(self) -> None:
        if self.nodes < 2:
            raise ProblemError(f"at least 2 nodes are needed, not {self.nodes}", ("nodes",))
        if self.collocation not in COLLOCATIONS:
            raise ProblemError(f"collocation must be one of {', '.join(COLLOCATIONS)}, not "
                               f"{self.collocation!r}", ("collocation",))
        if self.hessian not in ("exact", "limited-memory"):
            raise ProblemError(f"hessian must be 'exact' or 'limited-memory', not "
                               f"{self.hessian!r}", ("solver", "hessian"))
        if isinstance(self.duration, tuple):
            low, high = self.duration
            if not (math.isfinite(low) and math.isfinite(high) and 0 < low <= high):
                raise ProblemError(f"a free duration needs 0 < min <= max, not [{low}, {high}]",
                                   ("duration",))
        elif not (math.isfinite(self.duration) and self.duration > 0):
            raise ProblemError(f"the duration must be a positive number of seconds, not "
                               f"{self.duration}", ("duration",))
        for i, name in enumerate(self.free_inputs):
            if name not in self.input_names:
                self._known(name, ("inputs", i), "input")
        for name in self.fixed_inputs:
            if name not in self.input_names:
                self._known(name, ("fixed_inputs", name), "input")
            if name in self.free_inputs:
                raise ProblemError(f"{name} is both optimized and fixed", ("fixed_inputs", name))
        missing = [n for n in self.input_names
                   if n not in self.free_inputs and n not in self.fixed_inputs]
        if missing:
            raise ProblemError(f"the input(s) {', '.join(missing)} are neither optimized nor "
                               "fixed: list them under inputs, or give each a controller under "
                               "fixed_inputs", ("inputs",))
        for name, (low, high) in self.bounds.items():
            self._known(name, ("bounds", name))
            if low is not None and high is not None and low > high:
                raise ProblemError(f"the lower bound {low:g} of {name} is above its upper "
                                   f"bound {high:g}", ("bounds", name))
        if not self.objective:
            raise ProblemError("the objective has no terms", ("objective",))
        fixed_duration = None if isinstance(self.duration, tuple) else float(self.duration)
        for c in self.constraints:
            if c.values or c.node is not None or c.at is not None or c.time is not None:
                c.node_index(self.nodes, fixed_duration)  # a periodic entry needs none
            for name in c.values:
                self._known(name, (*c.key, "values", name))
            for j, name in enumerate(c.periodic):
                self._known(name, (*c.key, "periodic", j))
        self._check_consistent(fixed_duration)

    def _check_consistent(self, fixed_duration: float | None) -> None:
        """Settings that contradict each other (a problem of the file, not of the
        solve): a fixed input bounded, constrained or periodic, a constrained value
        outside its own bounds, one value fixed twice at a node to different numbers."""
        fixed = [n for n in self.input_names if n not in self.free_inputs]
        for name in self.bounds:
            if name in fixed:
                raise ProblemError(f"{name} is a fixed input: it cannot be bounded (remove "
                                   "it from bounds, or optimize it)", ("bounds", name))
        given: dict[tuple[str, int], tuple[float, tuple]] = {}
        for c in self.constraints:
            k = c.node_index(self.nodes, fixed_duration) if c.values else 0
            for name, value in c.values.items():
                key = (*c.key, "values", name)
                if name in fixed:
                    raise ProblemError(f"{name} is a fixed input: it cannot be constrained",
                                       key)
                low, high = self.bounds.get(name, (None, None))
                if (low is not None and value < low - 1e-12) or \
                        (high is not None and value > high + 1e-12):
                    raise ProblemError(
                        f"{name} = {value:g} at node {k} is outside its bounds ["
                        f"{'-inf' if low is None else format(low, 'g')}, "
                        f"{'inf' if high is None else format(high, 'g')}]: widen "
                        f"bounds.{name} or change the value", key)
                earlier = given.setdefault((name, k), (value, c.key))
                if earlier[0] != value:
                    where = "".join(f"[{part}]" if isinstance(part, int) else f".{part}"
                                    for part in earlier[1]).lstrip(".") or "another constraint"
                    raise ProblemError(f"{name} is fixed to {earlier[0]:g} at node {k} by "
                                       f"{where} already, here to {value:g}", key)
            for j, name in enumerate(c.periodic):
                if name in fixed:
                    raise ProblemError(f"{name} is a fixed input: it cannot be periodic",
                                       (*c.key, "periodic", j))

    # The NLP ----------------------------------------------------------------------------
    @property
    def compiled(self) -> Any:
        return self.numeric.compiled

    def _signals(self, t: Any, x: Any, r: Any) -> Signals:
        values = {"t": t}
        values.update({n: x[i] for i, n in enumerate(self.state_names)})
        values.update({n: r[i] for i, n in enumerate(self.input_names)})
        return Signals(values)

    def _input_function(self) -> Any:
        import casadi as ca

        t, x = ca.SX.sym("t"), ca.SX.sym("x", len(self.state_names))
        rf = ca.SX.sym("r_free", len(self.free_inputs))
        partial = {"t": t, **{n: x[i] for i, n in enumerate(self.state_names)}}
        partial.update({n: rf[i] for i, n in enumerate(self.free_inputs)})
        signals = Signals(partial)
        entries = []
        for name in self.input_names:
            if name in self.free_inputs:
                entries.append(rf[self.free_inputs.index(name)])
            else:
                entries.append(ca.SX(self.fixed_inputs[name](signals)))
        return ca.Function("inputs", [t, x, rf], [ca.vertcat(*entries) if entries
                                                  else ca.SX(0, 1)])

    def _integrands(self) -> list[Any]:
        import casadi as ca

        t, x, r = ca.SX.sym("t"), ca.SX.sym("x", len(self.state_names)), \
            ca.SX.sym("r", len(self.input_names))
        signals = self._signals(t, x, r)
        out = []
        for i, term in enumerate(self.objective):
            try:
                value = ca.SX(term.integrand(signals))
            except KeyError as exc:
                raise ProblemError(f"the term {term.name!r} reads {exc.args[0]!r}, which is "
                                   "not a state or input", ("objective", i)) from None
            out.append(ca.Function(f"term_{i}", [t, x, r], [value]))
        return out

    def transcription(self) -> Transcription:
        start = time.perf_counter()
        compiled = self.compiled
        self.timings["compile"] = time.perf_counter() - start
        start = time.perf_counter()
        functions = NodeFunctions.of(compiled, self.p)
        result = Transcription(functions, self.p, self._input_function(), len(self.free_inputs),
                               self._integrands(), [t.weight for t in self.objective],
                               self.nodes, self.duration, self.collocation,
                               consistent_start=self.consistent_start)
        self.timings["transcription"] = time.perf_counter() - start
        return result

    def _bounds(self, tr: Transcription, nodes: int) -> tuple[np.ndarray, np.ndarray]:
        lay = tr.layout
        lower = np.full((lay.per_node, nodes), -np.inf)
        upper = np.full((lay.per_node, nodes), np.inf)
        s = lay.slices()
        x0, r0 = s["x"].start, s["r"].start
        row = {n: x0 + i for i, n in enumerate(self.state_names)}
        row.update({n: r0 + i for i, n in enumerate(self.free_inputs)})
        for name, (low, high) in self.bounds.items():
            if name not in row:
                raise ProblemError(f"{name} is a fixed input: it cannot be bounded",
                                   ("bounds", name))
            lower[row[name]] = -np.inf if low is None else low
            upper[row[name]] = np.inf if high is None else high
        fixed_duration = None if isinstance(self.duration, tuple) else float(self.duration)
        for c in self.constraints:
            if not c.values:
                continue
            k = c.node_index(nodes, fixed_duration)
            for name, value in c.values.items():
                if name not in row:
                    raise ProblemError(f"{name} is a fixed input: it cannot be constrained",
                                       (*c.key, "values", name))
                i = row[name]
                if not lower[i, k] - 1e-12 <= value <= upper[i, k] + 1e-12:
                    raise ProblemError(f"{name} = {value:g} at node {k} is outside its bounds "
                                       f"[{lower[i, k]:g}, {upper[i, k]:g}]",
                                       (*c.key, "values", name))
                lower[i, k] = upper[i, k] = value
        lower, upper = lower.reshape(-1, order="F"), upper.reshape(-1, order="F")
        if lay.free_duration:
            lower = np.append(lower, self.duration[0])
            upper = np.append(upper, self.duration[1])
        unused = tr.unused()
        lower[unused], upper[unused] = 0.0, 0.0
        return lower, upper

    def _periodic(self, tr: Transcription) -> list[Block]:
        import casadi as ca

        lay = tr.layout
        s = lay.slices()
        rows = {n: s["x"].start + i for i, n in enumerate(self.state_names)}
        rows.update({n: s["r"].start + i for i, n in enumerate(self.free_inputs)})
        pairs = []
        for c in self.constraints:
            for j, name in enumerate(c.periodic):
                if name not in rows:
                    raise ProblemError(f"{name} is a fixed input: it cannot be periodic",
                                       (*c.key, "periodic", j))
                pairs.append([rows[name], (lay.nodes - 1) * lay.per_node + rows[name]])
        if not pairs:
            return []
        v, d = ca.SX.sym("v", 2), ca.SX.sym("d", 1)
        return [Block("periodic", ca.Function("periodic", [v, d], [v[0] - v[1]]),
                      np.array(pairs), np.zeros((1, len(pairs))))]

    # Guesses ----------------------------------------------------------------------------
    def initial_vector(self, tr: Transcription, guess: Guess) -> np.ndarray:
        """The unknowns from a guess: states and inputs, with the accelerations and
        multipliers of the model's equations at each node."""
        lay, n = tr.layout, self.nodes
        x, r = np.asarray(guess.x, float), np.asarray(guess.r, float)
        if x.shape != (len(self.state_names), n) or r.shape != (len(self.input_names), n):
            raise ProblemError(f"the guess has shape {x.shape} and {r.shape}; expected "
                               f"({len(self.state_names)}, {n}) and "
                               f"({len(self.input_names)}, {n})", ("initial_guess",))
        compiled = self.compiled
        times = np.linspace(0.0, guess.duration, n)
        free = [self.input_names.index(name) for name in self.free_inputs]
        parts: dict[str, np.ndarray] = {"x": x, "r": r[free]}
        rhs = compiled.function("rhs").map(n)
        multipliers = compiled.function("multipliers").map(n)
        ud = np.asarray(rhs(times, x, r, self.p))[compiled.n_q:]
        z = -np.asarray(multipliers(times, x, r, self.p))
        ud, z = np.nan_to_num(ud), np.nan_to_num(z)
        if lay.n_z:
            parts["z"] = z.reshape(lay.n_z, n)
        if lay.n_ud:
            parts["ud"] = ud
        if lay.n_mid:
            parts["mid"] = np.vstack([(ud[:, :-1] + ud[:, 1:]) / 2,
                                      (parts["z"][:, :-1] + parts["z"][:, 1:]) / 2]) \
                if n > 1 else np.zeros((lay.n_mid, 1))
            parts["mid"] = np.hstack([parts["mid"], np.zeros((lay.n_mid, 1))])
        return lay.pack(parts, guess.duration)

    def check_constraints(self, guess: Guess) -> None:
        """Refuse instance constraints that the holonomic constraints cannot satisfy
        (e.g. a dependent coordinate fixed at an impossible value): at each such node,
        the free coordinates are fitted by Gauss-Newton from the guess."""
        import casadi as ca

        compiled = self.compiled
        nq = compiled.n_q
        if not compiled.holonomic.size1():
            return
        q = compiled.x[:nq]
        h = ca.Function("h", [compiled.x, compiled.p],
                        [compiled.holonomic, ca.jacobian(compiled.holonomic, q)])
        fixed_duration = None if isinstance(self.duration, tuple) else float(self.duration)
        for c in self.constraints:
            fixed = {self.state_names.index(n): v for n, v in c.values.items()
                     if n in self.state_names and self.state_names.index(n) < nq}
            if not fixed:
                continue
            k = c.node_index(self.nodes, fixed_duration)
            x = np.array(guess.x[:, k], dtype=float)
            for i, v in fixed.items():
                x[i] = v
            free = [i for i in range(nq) if i not in fixed]
            for _ in range(30):
                residual, jac = (np.asarray(a, dtype=float) for a in h(x, self.p))
                residual = residual.reshape(-1)
                if np.abs(residual).max() < 1e-12 or not free:
                    break
                step = np.linalg.lstsq(jac.reshape(len(residual), nq)[:, free], -residual,
                                       rcond=None)[0]
                x[free] += step
            residual = np.asarray(h(x, self.p)[0], dtype=float).reshape(-1)
            if np.abs(residual).max() > 1e-8:
                names = ", ".join(f"{self.state_names[i]} = {v:g}" for i, v in fixed.items())
                raise ProblemError(f"at node {k} the values {names} cannot satisfy the "
                                   f"holonomic constraints (residual {np.abs(residual).max():.2g}"
                                   " after fitting the other coordinates): leave the dependent "
                                   "coordinates free", (*c.key, "values"))

    # Solving ----------------------------------------------------------------------------
    def solve(self, guess: Guess, *, progress: Callable[[int, float, float], None] | None = None
              ) -> OptimalControlSolution:
        """Solve from ``guess``; ``progress(iteration, objective, infeasibility)`` is
        called at every IPOPT iteration."""
        import casadi as ca

        from brim_cli import interrupts

        self.check_constraints(guess)
        tr = self.transcription()
        start = time.perf_counter()
        nlp = tr.nlp(self._periodic(tr), native_code=self.native_code)
        w, g, f = nlp.w, nlp.g(), nlp.f()
        lower, upper = self._bounds(tr, self.nodes)
        options = {"ipopt.tol": self.tolerance, "ipopt.max_iter": self.max_iterations,
                   "ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
                   "ipopt.nlp_scaling_method": "gradient-based",
                   # MUMPS' default pivot tolerance (1e-6) lets the tiny pivots of
                   # weakly curved directions (inputs alternating between nodes) give the
                   # KKT matrix a wrong inertia: IPOPT then regularizes the Hessian at
                   # every iteration and crawls (problem 1 trapezoidal on 180 nodes: 157
                   # iterations against 17, Hermite-Simpson on 90: over 1000 against 18,
                   # problem 5: 56 against 15). 1e-4 goes too far the other way: the
                   # 60-node example of docs/optimal_control.md then stalls at a primal
                   # infeasibility of 2e-4 (bench_optimize.py --collocations).
                   "ipopt.mumps_pivtol": 1e-5,
                   "ipopt.hessian_approximation": self.hessian}
        if self.derivatives == "blocks":
            options.update(nlp.options())
        self.native_functions = list(nlp.native)
        history: list[tuple[int, float, float]] = []
        callback = _progress_callback(w.size1(), g.size1(), history, progress, lower, upper)
        options["iteration_callback"] = callback
        options.update({f"ipopt.{k}" if not k.startswith(("ipopt.", "iteration")) else k: v
                        for k, v in self.ipopt_options.items()})
        solver = ca.nlpsol("brim_optimize", "ipopt", {"x": w, "f": f, "g": g}, options)
        w0 = self.initial_vector(tr, guess)
        w0 = np.clip(w0, lower, upper)
        self.timings["nlp_setup"] = time.perf_counter() - start
        start = time.perf_counter()
        out = solver(x0=w0, lbx=lower, ubx=upper, lbg=0.0, ubg=0.0)
        interrupts.raise_if_pending()
        self.timings["ipopt"] = time.perf_counter() - start
        nlp.build_native()  # for the next run: derivatives as native code
        stats = solver.stats()
        self.stats = stats  # IPOPT's statistics (t_wall_nlp_hess_l, iterations, ...)
        start = time.perf_counter()
        wsol = np.asarray(out["x"], dtype=float).reshape(-1)
        gsol = np.asarray(out["g"], dtype=float).reshape(-1)
        values = tr.values()(wsol)
        x = np.asarray(values[0], dtype=float)
        r = np.asarray(values[1], dtype=float).reshape(len(self.input_names), self.nodes)
        duration = float(values[2])
        integrals = {t.name: float(v) for t, v in zip(self.objective, values[3:])}
        terms = {t.name: t.weight * integrals[t.name] for t in self.objective}
        parts = tr.layout.unpack(wsol)
        message = str(stats.get("return_status", ""))
        success = bool(stats.get("success", False))
        status = "solved" if success else (
            "infeasible" if "Infeasible" in message else "not_converged")
        self.timings["results"] = time.perf_counter() - start
        return OptimalControlSolution(
            t=np.linspace(0.0, duration, self.nodes), x=x, r=r,
            state_names=self.state_names, input_names=self.input_names,
            free_inputs=self.free_inputs, status=status, success=success, message=message,
            objective=float(out["f"]), objective_terms=terms, integrals=integrals,
            iterations=int(stats.get("iter_count", 0)),
            max_violation=float(np.abs(gsol).max(initial=0.0)),
            residuals=self.node_residuals(x, duration=duration),
            imposed_residuals=self.node_residuals(x, tr.functions.constraints
                                                  if self.collocation == "backward_euler"
                                                  else None, duration=duration),
            timings=dict(self.timings),
            multipliers=parts["z"], collocation=self.collocation, history=history,
            convergence={key: [float(v) for v in stats.get("iterations", {}).get(key, [])]
                         for key in ("obj", "inf_pr", "inf_du", "mu")})

    def node_residuals(self, x: np.ndarray, function: Any = None, *,
                       duration: float | None = None) -> np.ndarray:
        """The largest holonomic and velocity-constraint residual at each node (or of
        ``function(t, x, p)``), the nodes spread over ``duration``."""
        compiled = self.compiled
        n = x.shape[1]
        span = duration if duration is not None else (
            self.duration[0] if isinstance(self.duration, tuple) else self.duration)
        times = np.linspace(0.0, float(span), n)
        if function is None:
            c = compiled.function("constraints").map(n)
            residual = np.asarray(c(times, x, self.p)[0], dtype=float)
        else:
            residual = np.asarray(function.map(n)(times, x, self.p), dtype=float)
        return np.abs(residual).max(axis=0, initial=0.0) if residual.size else \
            np.zeros(x.shape[1])


def _progress_callback(n_w: int, n_g: int, history: list, report: Callable | None,
                       lower: np.ndarray, upper: np.ndarray) -> Any:
    """IPOPT's iteration callback: records (and reports) the objective and the largest
    residual; asks IPOPT to stop when an interrupt is pending."""
    import casadi as ca

    class Callback(ca.Callback):
        def __init__(self) -> None:
            ca.Callback.__init__(self)
            self.count = 0
            self.construct("brim_progress", {})

        def get_n_in(self) -> int:
            return ca.nlpsol_n_out()

        def get_n_out(self) -> int:
            return 1

        def get_name_in(self, i: int) -> str:
            return ca.nlpsol_out(i)

        def get_name_out(self, i: int) -> str:
            return "ret"

        def get_sparsity_in(self, i: int) -> Any:
            name = ca.nlpsol_out(i)
            if name == "f":
                return ca.Sparsity.scalar()
            if name in ("x", "lam_x"):
                return ca.Sparsity.dense(n_w)
            if name in ("g", "lam_g"):
                return ca.Sparsity.dense(n_g)
            return ca.Sparsity(0, 0)

        def eval(self, arg: list) -> list:
            from brim_cli import interrupts

            if interrupts.pending():
                return [1]  # a non-zero return asks IPOPT to stop
            g = np.asarray(arg[ca.nlpsol_out().index("g")], dtype=float)
            x = np.asarray(arg[ca.nlpsol_out().index("x")], dtype=float).reshape(-1)
            bounds = np.maximum(lower - x, x - upper).max(initial=0.0)
            infeasibility = max(float(np.abs(g).max(initial=0.0)), float(bounds))
            value = float(arg[ca.nlpsol_out().index("f")])
            history.append((self.count, value, infeasibility))
            if report is not None:
                report(self.count, value, infeasibility)
            self.count += 1
            return [0]

    return Callback()
