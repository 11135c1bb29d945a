"""Optimal control problems from a model file's ``optimization:`` section.

`problem_from_file` turns the section (see docs/optimal_control.md) into an
`OptimalControlProblem` and a function that makes its initial guess. Every
problem found is a `FileError` located at its key; expressions go through the
whitelisting parser of `brim_cli.model_files.expressions` (nothing is executed).
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import sympy as sm

from brim_cli.model_files.loader import FileError, suggest
from brim_cli.naming import symbol_name
from brim_cli.optimal_control.problem import (Guess, InstanceConstraint, OptimalControlProblem,
                                              ProblemError, Signals, Term)

__all__ = ["FileProblem", "problem_from_file"]

SECTION = "optimization"



@dataclass
class FileProblem:
    """A model file's optimization: the problem, its guess and what the outputs need."""

    problem: OptimalControlProblem
    settings: dict[str, Any]
    make_guess: Callable[[], Guess]
    tracking: list[dict[str, Any]]
    """Per tracking term: name, signal, the target as a function of the nodes' states
    (``target(x, r) -> values``) and the state it is a function of, if one."""


class _Expressions:
    """Expression texts of the section as CasADi functions of the signals."""

    def __init__(self, state_names: list[str], input_names: list[str],
                 constants: dict[str, float]) -> None:
        self.signals = [*state_names, *input_names]
        self.constants = constants

    def compile(self, text: Any) -> tuple[Callable[[Signals], Any], list[str]]:
        """``(function(signals) -> expression, names read)``; raises ExpressionError."""
        from brim_cli.dynamics.codegen import NumericFunction
        from brim_cli.model_files.expressions import parse_expression

        used: dict[str, sm.Symbol] = {}

        def resolve(name: str) -> sm.Basic:
            if name == "t" or name in self.signals:
                return used.setdefault(name, sm.Symbol(f"signal_{name}"))
            if name in self.constants:
                return sm.Float(self.constants[name])
            raise KeyError(f"unknown name {name!r}{suggest(name, self.signals)}: expressions "
                           "read t, states, inputs and parameters")

        expr = parse_expression(text, resolve)
        names = list(used)
        function = NumericFunction("signal", [("s", [used[n] for n in names])], [expr])

        def evaluate(signals: Signals) -> Any:
            from brim_cli.dynamics.compiled import run_program

            return run_program(function.source, "signal", [signals[n] for n in names])[0]

        return evaluate, [n for n in names if n != "t"]


def problem_from_file(derived: Any) -> FileProblem:
    """The optimization of a model file's model (a `ModelArtifact`).

    Raises
    ------
    FileError
        For a missing section and every problem of it, located in the file.
    """
    from brim_cli.model_files.expressions import ExpressionError
    from brim_cli.optimal_control.section_schema import optimization_class

    loaded = derived.file
    raw = loaded.data.get(SECTION)
    if not raw:
        raise FileError([loaded.diagnostic((), "the model file has no 'optimization' section "
                                               "(see docs/optimal_control.md)")])
    settings = optimization_class().model_validate(raw).model_dump()
    numeric = derived.numeric
    state_names = [symbol_name(s) for s in numeric.state]
    input_names = [symbol_name(r) for r in numeric.inputs]
    values = derived.values
    constants = {symbol_name(k): float(v) for k, v in values.items()}
    expressions = _Expressions(state_names, input_names, constants)
    problems: list[Any] = []

    def locate(key: tuple, message: str) -> None:
        problems.append(loaded.diagnostic((SECTION, *key), message))

    def known(name: str, key: tuple, choices: list[str], what: str) -> bool:
        if name in choices:
            return True
        locate(key, f"{name!r} is not {what} of the model{suggest(name, choices)}")
        return False

    free = settings["inputs"]
    fixed_entries = settings["fixed_inputs"]
    if free is None:
        free = [n for n in input_names if n not in fixed_entries]
    for i, name in enumerate(free):
        known(name, ("inputs", i), input_names, "an input")
    terms: list[Term] = []
    tracking: list[dict[str, Any]] = []
    for i, entry in enumerate(settings["objective"]):
        key = ("objective", i)
        kind = entry["type"]
        name = entry["name"] or (f"tracking_{entry['signal']}" if kind == "tracking" else
                                 f"{kind}_{i}")
        if any(t.name == name for t in terms):
            locate((*key, "name"), f"two objective terms are named {name!r}; give each a "
                                   "different name")
            continue
        weight = float(entry["weight"])
        if kind == "tracking":
            if not known(entry["signal"], (*key, "signal"), state_names + input_names,
                         "a state or input"):
                continue
            try:
                target, reads = expressions.compile(entry["target"])
            except ExpressionError as exc:
                locate((*key, "target"), str(exc))
                continue
            terms.append(Term.tracking(name, entry["signal"], target, weight))
            against = [n for n in reads if n in state_names]
            tracking.append({"name": name, "signal": entry["signal"], "target": target,
                             "against": against[0] if len(against) == 1 else None})
        elif kind == "effort":
            inputs = entry["inputs"] if entry["inputs"] is not None else list(free)
            if not all([known(n, (*key, "inputs", j), input_names, "an input")
                        for j, n in enumerate(inputs)]):
                continue
            terms.append(Term.effort(name, inputs, weight))
        else:
            try:
                integrand, _ = expressions.compile(entry["integrand"])
            except ExpressionError as exc:
                locate((*key, "integrand"), str(exc))
                continue
            terms.append(Term.integral(name, integrand, weight))
    fixed = _fixed_inputs(numeric, values, fixed_entries, loaded.path.parent, locate)
    constraints = [InstanceConstraint(values=dict(entry["values"]), node=entry["node"],
                                      at=entry["at"], time=entry["time"],
                                      periodic=list(entry["periodic"]), key=("constraints", i))
                   for i, entry in enumerate(settings["constraints"])]
    for c in constraints:
        if sum(x is not None for x in (c.node, c.at, c.time)) > 1:
            locate(c.key, "give one of node, at and time")
        elif c.values and c.node is None and c.at is None and c.time is None:
            locate(c.key, "values need a node, at: start|end, or a time")
    duration_entry = settings["duration"]
    if isinstance(duration_entry, dict):
        low, high = duration_entry["min"], duration_entry["max"]
        if low > high:
            locate(("duration",), f"min {low:g} s is above max {high:g} s")
        duration: float | tuple[float, float] = (low, high)
        guess_duration = duration_entry["guess"] or (low + high) / 2
    else:
        duration = float(duration_entry)
        guess_duration = duration
    if problems:
        raise FileError(problems)
    solver = settings["solver"]
    try:
        problem = OptimalControlProblem(
            numeric, values, terms, settings["nodes"], duration, free_inputs=free,
            fixed_inputs=fixed, bounds={k: tuple(v) for k, v in settings["bounds"].items()},
            constraints=constraints, collocation=settings["collocation"],
            consistent_start=settings["consistent_start"] is not False,
            hessian=solver["hessian"],
            tolerance=solver["tolerance"], max_iterations=solver["max_iterations"])
    except ProblemError as exc:
        raise FileError([loaded.diagnostic((SECTION, *exc.key), str(exc))]) from None

    def make_guess() -> Guess:
        return _guess(derived, problem, settings["initial_guess"], guess_duration, locate_now)

    def locate_now(key: tuple, message: str) -> FileError:
        return FileError([loaded.diagnostic((SECTION, "initial_guess", *key), message)])

    return FileProblem(problem, settings, make_guess, tracking)


def _fixed_inputs(numeric: Any, values: Any, entries: dict[str, Any], base: Path,
                  locate: Callable[[tuple, str], None]) -> dict[str, Callable[[Signals], Any]]:
    """Controllers of the inputs the optimizer does not choose, in symbolic form."""
    import casadi as ca

    from brim_cli.simulation.controllers import (ControllerError, NotSymbolic, SignalContext,
                                                 SymbolicSignals, bind_inputs,
                                                 controller_from_dict)

    if not entries:
        return {}
    context = SignalContext(numeric, values, base)
    controllers = {}
    for name, entry in entries.items():
        if name not in context.input_names:
            locate(("fixed_inputs", name), f"{name!r} is not an input of the model"
                                           f"{suggest(name, context.input_names)}")
            continue
        try:
            controllers[name] = controller_from_dict(entry)
        except (ControllerError, ValueError) as exc:
            locate(("fixed_inputs", name), str(exc))
    try:
        functions = bind_inputs(controllers, context)
    except ControllerError as exc:
        locate(("fixed_inputs", exc.input_name or ""), str(exc))
        return {}
    state_names = [symbol_name(s) for s in numeric.state]
    out: dict[str, Callable[[Signals], Any]] = {}
    for name in controllers:
        def symbolic(signals: Signals, name: str = name) -> Any:
            x = ca.vertcat(*[signals[n] for n in state_names])
            made = SymbolicSignals(state_names, functions, signals["t"], x)
            value = made.input(name)
            if made.states:
                raise NotSymbolic("a controller with its own state (a PID's integral)")
            return value

        try:  # made now so that a controller without a symbolic form is found here
            t, x = ca.SX.sym("t"), ca.SX.sym("x", len(state_names))
            symbolic(Signals({"t": t, **{n: x[i] for i, n in enumerate(state_names)}}))
        except (NotSymbolic, RuntimeError, TypeError) as exc:
            locate(("fixed_inputs", name), f"this controller cannot be a fixed input of an "
                                           f"optimization: {exc}")
            continue
        out[name] = symbolic
    return out


# Initial guesses ------------------------------------------------------------------------------
def _guess(derived: Any, problem: OptimalControlProblem, entry: dict[str, Any],
           duration: float, locate: Callable[[tuple, str], FileError]) -> Guess:
    kind = entry["type"]
    base = derived.file.path.parent
    times = np.linspace(0.0, duration, problem.nodes)
    if kind == "simulation":
        return _simulation_guess(derived, problem, entry, times, locate)
    if kind == "constant":
        x = np.zeros((len(problem.state_names), problem.nodes))
        r = np.zeros((len(problem.input_names), problem.nodes))
        for name, value in entry["values"].items():
            if name in problem.state_names:
                x[problem.state_names.index(name)] = value
            elif name in problem.input_names:
                r[problem.input_names.index(name)] = value
            else:
                raise locate(("values", name), f"{name!r} is not a state or input"
                             f"{suggest(name, problem.state_names + problem.input_names)}")
        return Guess(x, r, duration, "constant values")
    if kind == "solution":
        folder = base / entry["folder"]
        path = folder / "solution.csv"
        return _csv_guess(path, problem, None, locate, ("folder",),
                          f"the solution in {entry['folder']}")
    return _csv_guess(base / entry["file"], problem, times, locate, ("file",), entry["file"])


def _simulation_guess(derived: Any, problem: OptimalControlProblem, entry: dict[str, Any],
                      times: np.ndarray, locate: Callable[[tuple, str], FileError]) -> Guess:
    """The file's simulation section over the node times, with the overrides."""
    from brim_cli.simulation.run import simulator_for
    from brim_cli.simulation.simulator import InitializationError

    numeric = derived.numeric
    loaded = derived.file
    section = dict(loaded.data.get("simulation") or {})
    inputs = {name: {"type": "constant", "value": 0.0} for name in problem.input_names}
    inputs.update(section.get("inputs") or {})
    inputs.update(entry.get("inputs") or {})
    initial = dict(section.get("initial_conditions") or {})
    initial.update(entry.get("initial_conditions") or {})
    settings = {"duration": float(times[-1]), "initial_conditions": initial,
                "inputs": inputs, "fall": None}

    def where(key: tuple, message: str) -> Any:
        if key[:2] == ("simulation", "inputs") and len(key) > 2 and key[2] in \
                (entry.get("inputs") or {}):
            return loaded.diagnostic((SECTION, "initial_guess", "inputs", *key[2:]), message)
        if key[:2] == ("simulation", "initial_conditions") and len(key) > 2 and key[2] in \
                (entry.get("initial_conditions") or {}):
            return loaded.diagnostic((SECTION, "initial_guess", "initial_conditions",
                                      *key[2:]), message)
        return loaded.diagnostic(key, message)

    for name in entry.get("initial_conditions") or {}:
        if name != "forward_speed" and name not in problem.state_names:
            raise locate(("initial_conditions", name), f"{name!r} is not a state"
                         f"{suggest(name, problem.state_names)}")
    try:
        simulator = simulator_for(numeric, derived.motion, derived.values, settings,
                                  loaded.path.parent, where)
    except InitializationError as exc:
        raise locate(("initial_conditions",), f"the guess's initial conditions cannot satisfy "
                                              f"the constraints: {exc}") from None
    result = simulator.solve(times[[0, -1]], t_eval=times, solver="cvodes")
    x = np.asarray(result.x, dtype=float)
    reached = x.shape[1]
    r = simulator.input_history(result.t, result.x)
    if reached < len(times):  # a failed simulation: hold what it reached
        x = np.hstack([x, np.repeat(x[:, -1:], len(times) - reached, axis=1)])
        r = np.hstack([r, np.repeat(r[:, -1:], len(times) - reached, axis=1)])
    note = "" if reached == len(times) else f" (it stopped at {result.t[-1]:.3g} s; held)"
    return Guess(x, np.asarray(r, dtype=float).reshape(len(problem.input_names), -1),
                 float(times[-1]), f"a simulation of {times[-1]:g} s{note}")


def _csv_guess(path: Path, problem: OptimalControlProblem, times: np.ndarray | None,
               locate: Callable[[tuple, str], FileError], key: tuple, label: str) -> Guess:
    """States (all needed) and inputs (optional) from a CSV with a t column."""
    from brim_cli.model_files.sources import NotRegularFileError, read_text

    try:
        text = read_text(path)
    except FileError as exc:
        raise locate(key, f"{label}: {exc.diagnostics[0].message}") from None
    except (NotRegularFileError, OSError) as exc:
        raise locate(key, f"cannot read {path}: {exc.strerror or exc}") from None
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        raise locate(key, f"{path} is empty")
    header = [h.strip() for h in rows[0]]
    missing = [n for n in ["t", *problem.state_names] if n not in header]
    if missing:
        raise locate(key, f"{path} has no column(s) {', '.join(missing[:6])}"
                     f"{' ...' if len(missing) > 6 else ''}: a guess needs t and every state")
    try:
        table = np.array([[float(v) for v in row] for row in rows[1:] if row], dtype=float)
    except ValueError as exc:
        raise locate(key, f"{path}: a value is not a number ({exc})") from None
    if table.ndim != 2 or table.shape[0] < 2 or table.shape[1] != len(header):
        raise locate(key, f"{path} needs at least two rows of {len(header)} numbers")
    if not np.all(np.isfinite(table)):
        raise locate(key, f"{path} has values that are not finite numbers")
    t = table[:, header.index("t")]
    if np.any(np.diff(t) <= 0):
        raise locate(key, f"{path}: the times must increase")
    if times is None:
        times = np.linspace(t[0], t[-1], problem.nodes)
    grid = times - times[0] + t[0]

    def column(name: str) -> np.ndarray:
        return np.interp(grid, t, table[:, header.index(name)])

    x = np.array([column(n) for n in problem.state_names])
    r = np.array([column(n) if n in header else np.zeros(len(grid))
                  for n in problem.input_names]).reshape(len(problem.input_names), -1)
    duration = float(times[-1] - times[0])
    if not (math.isfinite(duration) and duration > 0):
        raise locate(key, f"{path}: the times span no duration")
    return Guess(x, r, duration, label)


def check_section(data: dict[str, Any], states: list[str], signals: list[str],
                  constants: list[str], locate: Callable[[tuple, str], None]) -> None:
    """Checks of an optimization section that need only the model's names (for
    ``brim validate``): ``states``, all ``signals`` (states and inputs) and the
    parameter names; each problem reported by ``locate(key, message)`` relative
    to the section."""
    from brim_cli.model_files.expressions import ExpressionError, parse_expression

    def known(name: Any, key: tuple, choices: list[str], what: str) -> None:
        if isinstance(name, str) and name not in choices:
            locate(key, f"{name!r} is not {what} of the model{suggest(name, choices)}")

    def expression(text: Any, key: tuple) -> None:
        def resolve(name: str) -> sm.Basic:
            if name == "t" or name in signals or name in constants:
                return sm.Symbol(name)
            raise KeyError(f"unknown name {name!r}{suggest(name, signals + constants)}: "
                           "expressions read t, states, inputs and parameters")
        try:
            parse_expression(text, resolve)
        except ExpressionError as exc:
            locate(key, str(exc))

    if data.get("consistent_start") is False and \
            data.get("collocation", "backward_euler") != "backward_euler":
        locate(("consistent_start",), "a free first node is a backward_euler option: "
               f"{data.get('collocation')} imposes the constraints at every node; remove "
               "consistent_start: false")
    inputs = [n for n in signals if n not in states]
    for i, name in enumerate(data.get("inputs") or []):
        known(name, ("inputs", i), inputs, "an input")
    fixed_inputs = data.get("fixed_inputs") or {}
    for name in fixed_inputs:
        known(name, ("fixed_inputs", name), inputs, "an input")
    fixed = [n for n in fixed_inputs if n in inputs and n not in (data.get("inputs") or [])] \
        if isinstance(fixed_inputs, dict) else []

    def not_fixed(name: Any, key: tuple, what: str) -> None:
        if name in fixed:
            locate(key, f"{name} is a fixed input: it cannot be {what}")

    names: dict[str, int] = {}
    for i, term in enumerate(data.get("objective") or []):
        if not isinstance(term, dict):
            continue
        key = ("objective", i)
        name = term.get("name")
        if isinstance(name, str):
            if name in names:
                locate((*key, "name"), f"two objective terms are named {name!r} (objective"
                       f"[{names[name]}] and [{i}]); give each a different name")
            names.setdefault(name, i)
        known(term.get("signal"), (*key, "signal"), signals, "a state or input")
        for j, name in enumerate(term.get("inputs") or []):
            known(name, (*key, "inputs", j), inputs, "an input")
        for part in ("target", "integrand"):
            if part in term:
                expression(term[part], (*key, part))
    for name, pair in (data.get("bounds") or {}).items():
        known(name, ("bounds", name), signals, "a state or input")
        not_fixed(name, ("bounds", name), "bounded (remove it from bounds, or optimize it)")
        if isinstance(pair, list | tuple) and len(pair) == 2 and all(
                isinstance(v, int | float) for v in pair) and pair[0] > pair[1]:
            locate(("bounds", name), f"the lower bound {pair[0]:g} is above the upper bound "
                                     f"{pair[1]:g}")
    nodes = data.get("nodes")
    for i, entry in enumerate(data.get("constraints") or []):
        if not isinstance(entry, dict):
            continue
        key = ("constraints", i)
        for name, value in (entry.get("values") or {}).items():
            known(name, (*key, "values", name), signals, "a state or input")
            not_fixed(name, (*key, "values", name), "constrained")
            pair = (data.get("bounds") or {}).get(name)
            if isinstance(value, int | float) and isinstance(pair, list | tuple) and \
                    len(pair) == 2:
                low, high = (v if isinstance(v, int | float) else None for v in pair)
                if (low is not None and value < low) or (high is not None and value > high):
                    locate((*key, "values", name), f"{name} = {value:g} is outside its bounds "
                           f"[{'-inf' if low is None else format(low, 'g')}, "
                           f"{'inf' if high is None else format(high, 'g')}]: widen "
                           f"bounds.{name} or change the value")
        for j, name in enumerate(entry.get("periodic") or []):
            known(name, (*key, "periodic", j), signals, "a state or input")
            not_fixed(name, (*key, "periodic", j), "periodic")
        given = [k for k in ("node", "at", "time") if entry.get(k) is not None]
        if len(given) > 1:
            locate(key, f"give one of node, at and time, not {' and '.join(given)}")
        elif entry.get("values") and not given:
            locate(key, "values need a node, at: start|end, or a time")
        node = entry.get("node")
        if isinstance(node, int) and isinstance(nodes, int) and not -nodes <= node < nodes:
            locate((*key, "node"), f"node {node} is outside the {nodes} nodes (0 to "
                                   f"{nodes - 1}, or negative from the end)")
        time_ = entry.get("time")
        duration = data.get("duration")
        if isinstance(time_, int | float) and isinstance(duration, int | float) and \
                time_ > duration:
            locate((*key, "time"), f"time {time_:g} s is after the end, {duration:g} s")
        elif isinstance(time_, int | float) and isinstance(duration, dict):
            locate((*key, "time"), "a constraint at a time needs a fixed duration (give a "
                                   "node instead)")
    duration = data.get("duration")
    if isinstance(duration, dict) and isinstance(duration.get("min"), int | float) and \
            isinstance(duration.get("max"), int | float) and duration["min"] > duration["max"]:
        locate(("duration",), f"min {duration['min']:g} s is above max {duration['max']:g} s")
    guess = data.get("initial_guess") or {}
    if isinstance(guess, dict):
        for name in guess.get("initial_conditions") or {}:
            if name != "forward_speed":
                known(name, ("initial_guess", "initial_conditions", name), states, "a state")
        for name in guess.get("inputs") or {}:
            known(name, ("initial_guess", "inputs", name), inputs, "an input")
        for name in guess.get("values") or {}:
            known(name, ("initial_guess", "values", name), signals, "a state or input")
