"""Regression fingerprints of model files (``brim check``).

A fingerprint says what a model is and what its equations do, independently of
how they were formed:

* ``structure``: the components and their types, the coordinates and speeds
  (independent and dependent), the constraints, bodies, inputs, reactions and
  parameter names;
* ``parameter_values``: the values the file's parameter sets give;
* ``samples``: a few seeded states that satisfy the constraints, with seeded
  parameter values (the file's, scaled by up to 5 %) and seeded inputs, and
  the state derivatives there;
* ``eigenvalues`` of upright motion at a few speeds, when the model moves
  forward;
* ``simulation`` and ``optimization``: the file's sections as data.

Comparing evaluates the *current* equations at the samples stored in the
golden file, so a change of the dependent/independent split or of the
formulation changes nothing, while a changed parameter, component or sign
shows as a named difference. The golden file sits beside the model file as
``<file name>.check.json``.
"""

from __future__ import annotations

import json
import platform
import zlib
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import sympy as sm

import brim_cli
from brim_cli.dynamics import SteadyStateError, steady_state
from brim_cli.dynamics.stability import NoForwardSpeedError, eigenvalue_sweep, forward_speed_symbol
from brim_cli.model_files.artifact import ModelArtifact
from brim_cli.naming import symbol_name

__all__ = ["CHECK_FORMAT", "Difference", "GoldenFileError", "compare", "fingerprint",
           "golden_path", "model_files", "read_golden"]

CHECK_FORMAT = 1
SEED = 1955
SAMPLES = 3
SPEEDS = (1.0, 3.0, 5.0, 7.0)
SAMPLE_SPEED = 4.0  # forward speed of the sampled states, for models that move
RTOL_VALUES = 1e-10
RTOL_NUMBERS = 1e-8
RTOL_EIGENVALUES = 1e-7


def golden_path(model_file: str | Path) -> Path:
    """``models/x.yaml`` -> ``models/x.yaml.check.json``."""
    path = Path(model_file)
    return path.with_name(path.name + ".check.json")


def _uniform(*key: Any) -> float:
    """A seeded number in [-1, 1) for a key (e.g. sample number and symbol name):
    the same for the same names whatever their order in the model."""
    seed = [SEED, *[zlib.crc32(str(k).encode()) for k in key]]
    return float(np.random.default_rng(seed).uniform(-1.0, 1.0))


def _structure(derived: ModelArtifact) -> dict[str, Any]:
    built, numeric = derived.require_built(), derived.numeric
    system = built.system
    names = lambda items: sorted(symbol_name(s) for s in items)  # noqa: E731
    return {
        "model": {"name": built.root.name, "type": type(built.root).__name__},
        "components": {name: type(obj).__name__ for name, obj in built.components.items()},
        "coordinates": {"independent": names(system.q_ind), "dependent": names(system.q_dep)},
        "speeds": {"independent": names(system.u_ind), "dependent": names(system.u_dep)},
        "auxiliary_speeds": names(system.u_aux),
        "constraints": {"holonomic": len(system.holonomic_constraints),
                        "nonholonomic": len(system.nonholonomic_constraints)},
        "bodies": sorted(b.name for b in system.bodies if b.mass != 0),
        "inputs": names(numeric.inputs), "reactions": names(numeric.reactions),
        "parameters": names(numeric.parameters),
    }


def _nominal_parameters(derived: ModelArtifact) -> dict[sm.Basic, float]:
    """The file's values; seeded ones (0.5 to 1.5) for parameters without a value."""
    values = derived.values
    return {s: float(values[s]) if s in values else 1.0 + 0.5 * _uniform("value", s)
            for s in derived.numeric.parameters}


def _state_names(numeric: Any) -> list[str]:
    return [symbol_name(s) for s in numeric.state]


def _samples(derived: ModelArtifact) -> list[dict[str, Any]]:
    return [_sample(derived, k) for k in range(SAMPLES)]


def _sample(derived: ModelArtifact, k: int) -> dict[str, Any]:
    """Sample ``k``: seeded parameter values, a consistent state near upright and seeded
    inputs, or ``{"error": ...}`` when no consistent state is found (the same for the
    same model: `compare` makes it again to check that it still fails so)."""
    numeric, root = derived.numeric, derived.require_built().root
    nominal = _nominal_parameters(derived)
    try:
        forward_speed_symbol(root)
        speed = SAMPLE_SPEED
    except NoForwardSpeedError:
        speed = 0.0
    dependent = {*numeric.q_dep, *numeric.u_dep}
    values = {s: v * (1 + 0.05 * _uniform(k, "p", s)) for s, v in nominal.items()}
    upright = dict(root.steady_state_guess(speed, values))
    x, error = None, ""
    # A rider's closed loops (hands on the grips, feet on the pedals) may have no
    # solution for a large random posture: shrink the perturbation until they do.
    for size in (1.0, 0.5, 0.25, 0.1):
        guess = dict(upright)
        for s in numeric.state:
            if s not in dependent:
                spread = size * (0.1 if s in numeric.q else 0.3)
                guess[s] = guess.get(s, 0.0) + spread * _uniform(k, "x", s)
        try:
            x = steady_state(numeric, guess, values)
            break
        except SteadyStateError as exc:
            error = str(exc)
    if x is None:
        return {"error": f"no consistent state: {error}"}
    inputs = {r: _uniform(k, "r", r) for r in numeric.inputs}
    return {
        "parameters": {symbol_name(s): v for s, v in values.items()},
        "state": dict(zip(_state_names(numeric), x.tolist())),
        "inputs": {symbol_name(r): v for r, v in inputs.items()},
    }


def _error_kind(message: str) -> str:
    """A sample's error without its numbers (a residual's last digits may move): what
    failed and for which names.

    >>> _error_kind("no consistent state: ... for bicycle_q5(t) (residual 1.97e-02)")
    'no consistent state: ... for bicycle_q5(t) (residual #)'
    """
    import re

    return re.sub(r"(?<![\w.])[-+]?\d+(\.\d*)?([eE][-+]?\d+)?(?![\w.])", "#", message)


def _compare_error_sample(derived: ModelArtifact, k: int, stored: str,
                          out: list[Difference]) -> None:
    """A golden sample that holds an error: the same sample must fail the same way."""
    again = _sample(derived, k)
    if "error" not in again:
        out.append(Difference(f"samples[{k}]", f"an error ({stored})",
                              "a consistent state", "the sample must fail as stored"))
    elif _error_kind(again["error"]) != _error_kind(stored):
        out.append(Difference(f"samples[{k}] error", stored, again["error"],
                              "the same error, its numbers aside"))


def _evaluate(derived: ModelArtifact, sample: dict[str, Any]) -> dict[str, Any]:
    """State derivatives and constraint residuals of the current model at a sample."""
    numeric = derived.numeric
    names = _state_names(numeric)
    parameters = {symbol_name(s): s for s in numeric.parameters}
    missing = [n for n in names if n not in sample["state"]]
    missing += [n for n in parameters if n not in sample["parameters"]]
    missing += [symbol_name(r) for r in numeric.inputs
                if symbol_name(r) not in sample["inputs"]]
    if missing:
        return {"error": f"the sample has no value for {', '.join(sorted(missing))}"}
    x = np.array([sample["state"][n] for n in names])
    r = np.array([sample["inputs"][symbol_name(s)] for s in numeric.inputs])
    p = np.array([sample["parameters"][symbol_name(s)] for s in numeric.parameters])
    nq = numeric.n_q
    residual = 0.0
    if numeric.n_holonomic:
        residual = max(residual, float(np.max(np.abs(numeric.holonomic(0.0, x[:nq], p)[0]))))
    if numeric.n_constraints:
        residual = max(residual, float(np.max(np.abs(
            numeric.velocity_constraints(0.0, x[:nq], x[nq:], p)[0]))))
    xdot = numeric.rhs(0.0, x, r, p)
    return {"xdot": dict(zip(names, xdot.tolist())), "residual": residual}


def _eigenvalues(derived: ModelArtifact) -> dict[str, Any] | None:
    try:
        forward_speed_symbol(derived.require_built().root)
    except NoForwardSpeedError:
        return None
    values = {**derived.values, **_nominal_parameters(derived)}
    try:
        sweep = eigenvalue_sweep(derived.numeric, derived.require_built().root, values, SPEEDS,
                                 critical=False)
    except (ValueError, RuntimeError) as exc:
        return {"error": f"cannot linearize: {exc}"}
    return {"speeds": list(SPEEDS),
            "values": [[[float(e.real), float(e.imag)] for e in row]
                       for row in sweep.eigenvalues]}


def fingerprint(derived: ModelArtifact) -> dict[str, Any]:
    """The fingerprint of a derived model file (see the module docstring)."""
    samples = _samples(derived)
    for sample in samples:
        if "error" not in sample:
            sample.update(_evaluate(derived, sample))
    simulation = derived.file.data.get("simulation")
    return {
        "format": CHECK_FORMAT,
        "made_by": {"brim_cli": brim_cli.__version__, "sympy": sm.__version__,
                    "numpy": np.__version__, "python": platform.python_version()},
        "structure": _structure(derived),
        "parameter_values": {symbol_name(s): float(v) for s, v in sorted(
            derived.values.items(), key=lambda item: str(item[0]))},
        "samples": samples,
        "eigenvalues": _eigenvalues(derived),
        "simulation": json.loads(json.dumps(simulation, default=str)) if simulation else None,
        "optimization": _section(derived, "optimization"),
    }


def _section(derived: ModelArtifact, name: str) -> Any:
    data = derived.file.data.get(name)
    return json.loads(json.dumps(data, default=str)) if data else None


@dataclass
class Difference:
    """One quantity that differs from the golden file."""

    quantity: str
    expected: Any
    got: Any
    tolerance: str = "exact"

    def __str__(self) -> str:
        return (f"{self.quantity}: expected {_show(self.expected)}, got {_show(self.got)} "
                f"(tolerance: {self.tolerance})")


def _show(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.12g}"
    if isinstance(value, list) and len(value) > 6:
        return "[" + ", ".join(map(_show, value[:6])) + f", ... ({len(value)} items)]"
    if isinstance(value, list):
        return "[" + ", ".join(map(_show, value)) + "]"
    return "-" if value is None else str(value)


def _close(expected: float, got: float, rtol: float, scale: float = 1.0) -> bool:
    return abs(got - expected) <= rtol * max(scale, abs(expected))


def _compare_data(expected: Any, got: Any, where: str, out: list[Difference]) -> None:
    """Exact comparison of nested data, naming the keys that differ."""
    if isinstance(expected, dict) and isinstance(got, dict):
        for key in sorted(set(expected) | set(got), key=str):
            name = f"{where}.{key}" if where else str(key)
            if key not in got:
                out.append(Difference(name, expected[key], None))
            elif key not in expected:
                out.append(Difference(name, None, got[key]))
            else:
                _compare_data(expected[key], got[key], name, out)
    elif isinstance(expected, list) and isinstance(got, list) and \
            all(isinstance(v, str) for v in [*expected, *got]):
        removed = [v for v in expected if v not in got]
        added = [v for v in got if v not in expected]
        if removed or added:
            out.append(Difference(where, expected, got, "exact; " + "; ".join(
                part for part in (f"removed {', '.join(removed)}" if removed else "",
                                  f"added {', '.join(added)}" if added else "") if part)))
    elif isinstance(expected, float | int) and isinstance(got, float | int) and \
            not isinstance(expected, bool):
        if not _close(float(expected), float(got), RTOL_VALUES, 0.0) and expected != got:
            out.append(Difference(where, expected, got, f"{RTOL_VALUES:g} relative"))
    elif expected != got:
        out.append(Difference(where, expected, got))


def _pair(expected: list[complex], got: list[complex]) -> tuple[list[int], list[int]]:
    from scipy.optimize import linear_sum_assignment

    cost = np.abs(np.subtract.outer(np.array(expected), np.array(got)))
    return linear_sum_assignment(cost)


def _compare_eigenvalues(expected: Any, got: Any, out: list[Difference]) -> None:
    if expected is None or got is None or "error" in expected or "error" in got:
        if expected != got:
            out.append(Difference("eigenvalues", expected, got))
        return
    for speed, exp_row, got_row in zip(expected["speeds"], expected["values"], got["values"]):
        exp = [complex(re, im) for re, im in exp_row]
        new = [complex(re, im) for re, im in got_row]
        where = f"eigenvalues at {speed:g} m/s"
        if len(exp) != len(new):
            out.append(Difference(where, exp_row, got_row, "same count"))
            continue
        rows, cols = _pair(exp, new)
        for i, j in zip(rows, cols):
            if abs(exp[i] - new[j]) > RTOL_EIGENVALUES * max(1.0, abs(exp[i])):
                out.append(Difference(where, _complex(exp[i]), _complex(new[j]),
                                      f"{RTOL_EIGENVALUES:g} relative"))


def _complex(value: complex) -> str:
    return f"{value.real:.10g}{value.imag:+.10g}i" if value.imag else f"{value.real:.10g}"


class GoldenFileError(ValueError):
    """A golden file that is not one: not a regular file, not JSON, the wrong shape."""


def _reject_constant(name: str) -> float:
    raise ValueError(f"{name} is not a number a golden file holds")


def _shape_problem(data: Any) -> str | None:
    """What is wrong with the shape of a golden file's data, or None."""
    import math

    def numbers(mapping: Any, where: str) -> str | None:
        if not isinstance(mapping, dict):
            return f"{where} is not a mapping"
        for key, value in mapping.items():
            if isinstance(value, bool) or not isinstance(value, int | float) or \
                    not math.isfinite(value):
                return f"{where}.{key} is not a finite number"
        return None

    if not isinstance(data, dict):
        return f"it holds a {type(data).__name__}, not a mapping"
    if data.get("format") != CHECK_FORMAT:
        return None  # compare() reports the format, with the advice to refresh
    for key in ("structure", "parameter_values", "samples"):
        if key not in data:
            return f"it has no {key!r}"
    if not isinstance(data["structure"], dict):
        return "'structure' is not a mapping"
    problem = numbers(data["parameter_values"], "parameter_values")
    if problem:
        return problem
    if not isinstance(data["samples"], list):
        return "'samples' is not a list"
    for k, sample in enumerate(data["samples"]):
        where = f"samples[{k}]"
        if not isinstance(sample, dict):
            return f"{where} is not a mapping"
        if "error" in sample:
            if not isinstance(sample["error"], str):
                return f"{where}.error is not a text"
            continue
        for key in ("parameters", "state", "inputs", "xdot"):
            problem = numbers(sample.get(key), f"{where}.{key}")
            if problem:
                return problem
        residual = sample.get("residual")
        if isinstance(residual, bool) or not isinstance(residual, int | float) or \
                not math.isfinite(residual):
            return f"{where}.residual is not a finite number"
    eigenvalues = data.get("eigenvalues")
    if eigenvalues is not None:
        if not isinstance(eigenvalues, dict):
            return "'eigenvalues' is not a mapping"
        if "error" not in eigenvalues:
            speeds, rows = eigenvalues.get("speeds"), eigenvalues.get("values")
            if not isinstance(speeds, list) or not isinstance(rows, list) or \
                    len(speeds) != len(rows):
                return "'eigenvalues' needs lists 'speeds' and 'values' of one length"
            for speed, row in zip(speeds, rows):
                if isinstance(speed, bool) or not isinstance(speed, int | float) or \
                        not isinstance(row, list):
                    return "'eigenvalues' has a speed or a row of the wrong kind"
                for pair in row:
                    if not (isinstance(pair, list) and len(pair) == 2 and all(
                            isinstance(v, int | float) and not isinstance(v, bool)
                            and math.isfinite(v) for v in pair)):
                        return f"an eigenvalue at {speed} m/s is not [real, imaginary]"
    return None


def read_golden(path: str | Path) -> dict[str, Any]:
    """The data of a golden file, checked for shape.

    Raises
    ------
    FileNotFoundError
        When there is no golden file.
    GoldenFileError
        When the path is not a regular file, or not JSON of a golden file's
        shape (including NaN or infinite numbers); the message says why.
    PermissionError, OSError
        When it cannot be read.
    """
    import os
    import stat

    path = Path(path)
    mode = os.stat(path).st_mode  # FileNotFoundError when there is none
    if stat.S_ISDIR(mode):
        raise GoldenFileError("it is a folder, not a file")
    if not stat.S_ISREG(mode):
        raise GoldenFileError("it is not a regular file (a pipe or a device)")
    if os.path.getsize(path) > 200_000_000:
        raise GoldenFileError("it is larger than 200 MB")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise GoldenFileError(f"it is not UTF-8 text ({exc.reason} at byte {exc.start})") \
            from None
    try:
        data = json.loads(text, parse_constant=_reject_constant)
    except RecursionError:
        raise GoldenFileError("it is not valid JSON: nested too deeply") from None
    except ValueError as exc:
        raise GoldenFileError(f"it is not valid JSON: {exc}") from None
    problem = _shape_problem(data)
    if problem:
        raise GoldenFileError(f"it is not a golden file of brim check: {problem}")
    return data


def compare(golden: dict[str, Any], derived: ModelArtifact) -> list[Difference]:
    """Differences between a golden fingerprint and the model file as it is now."""
    out: list[Difference] = []
    if golden.get("format") != CHECK_FORMAT:
        return [Difference("format", golden.get("format"), CHECK_FORMAT,
                           "refresh the golden file with brim check --update")]
    _compare_data(golden["structure"], _structure(derived), "structure", out)
    values = {symbol_name(s): float(v) for s, v in derived.values.items()}
    _compare_data(golden["parameter_values"], values, "parameter_values", out)
    evaluable = 0
    for k, sample in enumerate(golden["samples"]):
        if "error" in sample:
            _compare_error_sample(derived, k, sample["error"], out)
            continue
        evaluable += 1
        result = _evaluate(derived, sample)
        if "error" in result:
            out.append(Difference(f"samples[{k}]", "evaluable", result["error"]))
            continue
        if result["residual"] > max(1e-9, 1e3 * sample["residual"]):
            out.append(Difference(f"samples[{k}] constraint residual", sample["residual"],
                                  result["residual"], "the stored state must stay consistent"))
        scale = max([1.0, *map(abs, sample["xdot"].values())])
        for name, expected in sample["xdot"].items():
            got = result["xdot"].get(name)
            if got is None:
                out.append(Difference(f"samples[{k}].xdot.{name}", expected, None))
            elif not _close(expected, got, RTOL_NUMBERS, scale):
                out.append(Difference(f"samples[{k}].xdot.{name}", expected, got,
                                      f"{RTOL_NUMBERS:g} of {scale:.3g}"))
    if not evaluable:
        count = len(golden["samples"])
        out.append(Difference("samples", "at least one consistent state",
                              f"none of {count} (all errors)" if count else "none",
                              "a golden file must check the state derivatives somewhere"))
    _compare_eigenvalues(golden.get("eigenvalues"), _eigenvalues(derived), out)
    simulation = derived.file.data.get("simulation")
    _compare_data(golden.get("simulation"),
                  json.loads(json.dumps(simulation, default=str)) if simulation else None,
                  "simulation", out)
    _compare_data(golden.get("optimization"), _section(derived, "optimization"),
                  "optimization", out)
    return out


def model_files(paths: Iterable[str | Path]) -> list[Path]:
    """Model files named or found in the named folders (``*.yaml``, ``*.yml``, ``*.toml``)."""
    found: list[Path] = []
    for path in map(Path, paths):
        if path.is_dir():
            found += sorted(p for p in path.iterdir()
                            if p.suffix.lower() in (".yaml", ".yml", ".toml") and p.is_file())
        else:
            found.append(path)
    return found
