"""The points of a sweep: grids and seeded random samples, resolved to overrides.

Each swept name is one of

* a parameter (a symbol name of the model): its value at the point;
* a free variable, used only in the ``set`` expressions (e.g. ``trail``);
* ``initial_conditions.<name>`` (``forward_speed`` too), ``inputs.<input>.<parameter>``
  of a controller, or ``duration``: settings of a simulation.

A point carries its resolved overrides (parameter values after the ``set``
expressions, simulation settings), so workers parse nothing. Its id is a hash
of what it computes, so a rerun recognises the points already done.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sympy as sm

from brim_cli.model_files.artifact import ModelArtifact
from brim_cli.model_files.expressions import ExpressionError, parse_expression
from brim_cli.model_files.loader import suggest
from brim_cli.model_files.sources import Diagnostic, FileError
from brim_cli.naming import symbol_name
from brim_cli.speeds import parse_speeds

__all__ = ["Point", "SweepPlan", "plan_sweep"]

_SIMULATION_PREFIXES = ("initial_conditions.", "inputs.")


@dataclass
class Point:
    """One point of a sweep."""

    index: int
    variables: dict[str, float]  # the swept names and their values
    parameters: dict[str, float]  # parameter overrides (swept and set), by name
    simulation: dict[str, Any] = field(default_factory=dict)  # the point's simulation section
    id: str = ""

    def to_json(self) -> dict[str, Any]:
        return {"index": self.index, "id": self.id, "variables": self.variables,
                "parameters": self.parameters}


@dataclass
class SweepPlan:
    """The points and what they compute."""

    compute: str
    speeds: list[float]
    variables: list[str]
    points: list[Point]
    save_trajectories: bool




def _finite(value: Any, what: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{what}: {value!r} is not a number") from None
    if not math.isfinite(number):
        raise ValueError(f"{what} must be a finite number, not {value!r}")
    return number


def _count(entry: Any) -> int:
    return int(entry["count"]) if isinstance(entry, dict) else len(entry)


def _values(entry: Any) -> list[float]:
    if isinstance(entry, dict):
        start = _finite(entry["start"], "start")
        stop = _finite(entry["stop"], "stop")
        count = int(entry["count"])
        if count < 1:
            raise ValueError(f"count must be 1 or more, not {count}")
        return np.linspace(start, stop, count).tolist()
    return [_finite(v, f"value {i}") for i, v in enumerate(entry, 1)]


def _speeds(text: Any) -> list[float]:
    if isinstance(text, list):
        return [_finite(v, f"speed {i}") for i, v in enumerate(text, 1)]
    return parse_speeds(str(text))


def plan_sweep(model: ModelArtifact, max_points: int | None = None) -> SweepPlan:
    """The points of the ``sweep:`` section of a model file's ``model`` (at most ``max_points``, default
    `brim_cli.limits.max_sweep_points`; validation refuses more already).

    Every value of a point is checked to be finite before any point is made,
    so a sweep with a bad value is refused before anything runs or is written.

    Raises
    ------
    FileError
        For unknown names, names that do not fit the computation, bad
        expressions or speeds, each located in the file.
    """
    from brim_cli import limits

    if max_points is None:
        max_points = limits.max_sweep_points()
    loaded, numeric = model.file, model.numeric
    sweep = loaded.data.get("sweep")
    if not sweep:
        raise FileError([loaded.diagnostic((), "the model file has no 'sweep' section "
                                               "(see docs/sweeps.md)")])
    problems: list[Diagnostic] = []

    def problem(path: tuple, message: str) -> None:
        problems.append(loaded.diagnostic(("sweep", *path), message))

    compute = sweep["compute"]
    simulation = loaded.data.get("simulation")
    speeds: list[float] = []
    if compute == "eigenvalues":
        if sweep.get("speeds") is None:
            problem(("compute",), "an eigenvalue sweep needs 'speeds', e.g. speeds: 0:10:0.1")
        else:
            try:
                speeds = _speeds(sweep["speeds"])
            except ValueError as exc:
                problem(("speeds",), str(exc))
    elif not simulation:
        problem(("compute",), "a simulation sweep needs the file's 'simulation' section")

    parameters = {symbol_name(s): s for s in numeric.parameters}
    if model.gravity is not None:
        parameters[symbol_name(model.gravity)] = model.gravity
    set_entries = dict(sweep.get("set") or {})
    random = sweep.get("random")
    total = 1
    for entry in [*sweep["grid"].values(), *([{"count": random["count"]}] if random else [])]:
        total *= max(1, _count(entry))
    if total > max_points:
        counts = " x ".join(str(_count(v)) for v in [*sweep["grid"].values(),
                                                      *([{"count": random["count"]}]
                                                        if random else [])])
        raise FileError([loaded.diagnostic(
            ("sweep", "grid") if sweep["grid"] else ("sweep", "random"),
            f"the sweep has {counts} = {total:.3g} points; at most {max_points} (fewer "
            "values, or brim sweep --max-points)")])
    axes: dict[str, list[float]] = {}
    for name, entry in sweep["grid"].items():
        try:
            axes[name] = _values(entry)
        except ValueError as exc:
            problem(("grid", name), str(exc))
    for name, bounds in ((random or {}).get("ranges") or {}).items():
        try:
            low, high = (_finite(b, f"the range of {name}") for b in bounds)
        except (ValueError, TypeError) as exc:
            problem(("random", "ranges", name), str(exc))
            continue
        if low > high:
            problem(("random", "ranges", name), f"the range [{low:g}, {high:g}] is reversed")
    names = [*axes, *((random or {}).get("ranges") or {})]
    check_sweep_names(sweep, simulation, parameters,
                      [symbol_name(s) for s in numeric.state], problem)
    if problems:
        raise FileError(problems)

    base = {symbol_name(s): float(v) for s, v in model.values.items()}
    grid = [dict(zip(axes, combination)) for combination in itertools.product(*axes.values())]
    if random:
        rng = np.random.default_rng(random["seed"])
        samples = [{name: float(rng.uniform(low, high))
                    for name, (low, high) in random["ranges"].items()}
                   for _ in range(random["count"])]
        grid = [{**g, **r} for g in grid for r in samples]
    points = []
    for index, variables in enumerate(grid):
        point = Point(index, {k: float(v) for k, v in variables.items()}, {})
        known = {**base}
        for name, value in point.variables.items():
            if name in parameters:
                known[name] = value
                point.parameters[name] = value
        for name, text in set_entries.items():
            scope = {**known, **point.variables}
            try:
                value = float(parse_expression(text, lambda n, s=scope: _number(n, s)))
            except (ExpressionError, TypeError, ValueError, KeyError) as exc:
                raise FileError([loaded.diagnostic(("sweep", "set", name), str(exc))]) \
                    from None
            if not math.isfinite(value):
                raise FileError([loaded.diagnostic(
                    ("sweep", "set", name), f"{text!r} is {value} at point {index} "
                    f"({', '.join(f'{k} = {v:g}' for k, v in point.variables.items())}); "
                    "a parameter must be finite")])
            known[name] = value
            point.parameters[name] = value
        if compute == "simulation" and simulation:
            point.simulation = _simulation_of(simulation, point.variables)
        point.id = _point_id(compute, speeds, point)
        points.append(point)
    return SweepPlan(compute, speeds, names, points, bool(sweep.get("save_trajectories")))


def check_sweep_names(sweep: dict[str, Any], simulation: dict[str, Any] | None,
                      parameters: Any, states: list[str], problem: Any) -> None:
    """Every swept name means something: a parameter, a name used in ``set``, or a
    simulation setting (``duration``, ``initial_conditions.X``, ``inputs.X.Y``).

    ``parameters`` are the names a sweep may set, ``states`` the coordinates and speeds;
    ``problem(path, message)`` is called for each problem (paths below ``sweep``). The
    same check runs at validation (with the model's symbols) and before a sweep (with
    the equations' parameters).
    """
    random = sweep.get("random") or {}
    grid = sweep.get("grid") or {}
    ranges = random.get("ranges") or {}
    set_entries = dict(sweep.get("set") or {})
    names = [*grid, *ranges]
    if not names:
        problem(("grid",), "nothing to sweep: give 'grid' or 'random' names")
    for name in names:
        where = ("grid", name) if name in grid else ("random", "ranges", name)
        if name in grid and name in ranges:
            problem(where, f"{name!r} is both in the grid and in the random ranges")
        if name.startswith(_SIMULATION_PREFIXES) or name == "duration":
            if sweep.get("compute") != "simulation":
                problem(where, f"{name!r} is a simulation setting; this sweep computes "
                        "eigenvalues")
            elif simulation:
                _check_simulation_name(name, simulation, states, where, problem)
        elif name not in parameters and not _used_in(name, set_entries):
            problem(where, f"{name!r} is not a parameter of the equations of motion, nor "
                    f"used in 'set'{suggest(name, parameters)}")
    for name in set_entries:
        if name not in parameters:
            problem(("set", name), f"{name!r} is not a parameter of the equations of motion"
                    f"{suggest(name, parameters)}")
        else:
            try:
                parse_expression(set_entries[name], lambda n: _known_name(
                    n, parameters, names))
            except ExpressionError as exc:
                problem(("set", name), str(exc))


def _known_name(name: str, parameters: Any, swept: list[str]) -> sm.Basic:
    if name in parameters or name in swept:
        return sm.Symbol(name)
    raise ExpressionError(f"unknown name {name!r}{suggest(name, [*parameters, *swept])} "
                          "(use swept names and parameters)")


def _used_in(name: str, expressions: dict[str, Any]) -> bool:
    found: set[str] = set()
    for text in expressions.values():
        try:
            parse_expression(text, lambda n: found.add(n) or sm.Symbol(n))
        except ExpressionError:
            pass
    return name in found


def _number(name: str, scope: dict[str, float]) -> sm.Basic:
    if name in scope:
        return sm.Float(scope[name])
    if name == "t":
        raise KeyError("'t' has no value in a sweep expression")
    raise KeyError(f"unknown name {name!r}{suggest(name, scope)} (use swept names and "
                   "parameters)")


def _check_simulation_name(name: str, simulation: dict, states: list[str], where: tuple,
                           problem: Any) -> None:
    from brim_cli.simulation.controllers import CONTROLLERS

    if name == "duration":
        return
    head, _, rest = name.partition(".")
    if head == "initial_conditions":
        if rest != "forward_speed" and rest not in states:
            problem(where, f"{rest!r} is not a coordinate or speed of the model"
                    f"{suggest(rest, [*states, 'forward_speed'])}")
        return
    input_name, _, parameter = rest.partition(".")
    inputs = simulation.get("inputs") or {}
    if input_name not in inputs:
        problem(where, f"{input_name!r} is not an input of the simulation section"
                f"{suggest(input_name, inputs)}")
        return
    kind = inputs[input_name]["type"]
    fields = [f for f in CONTROLLERS[kind].Parameters.model_fields if f != "type"]
    if parameter not in fields:
        problem(where, f"a {kind} controller has no parameter {parameter!r}"
                f"{suggest(parameter, fields)} (its parameters: {', '.join(fields)})")


def _simulation_of(simulation: dict, variables: dict[str, float]) -> dict[str, Any]:
    settings = copy.deepcopy(simulation)
    for name, value in variables.items():
        if name == "duration":
            settings["duration"] = value
        elif name.startswith("initial_conditions."):
            settings.setdefault("initial_conditions", {})[name.partition(".")[2]] = value
        elif name.startswith("inputs."):
            input_name, _, parameter = name.partition(".")[2].partition(".")
            settings["inputs"][input_name][parameter] = value
    return settings


def _point_id(compute: str, speeds: list[float], point: Point) -> str:
    text = json.dumps({"compute": compute, "speeds": speeds, "variables": point.variables,
                       "parameters": point.parameters, "simulation": point.simulation},
                      sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]
