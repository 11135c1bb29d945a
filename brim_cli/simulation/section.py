"""The ``simulation:`` section of a model file: its schema, its checks, its messages.

The checks need the built model: names of states, inputs and signals, the output
size, the controllers' expressions and files, and the animation's vectors (which
the check resolves and the built model keeps, ``section_data["simulation"]``).
Inputs and controllers are checked again when simulating, against the inputs of
the equations of motion.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path
from typing import Any

import sympy as sm
from sympy.physics.mechanics import dynamicsymbols

from brim_cli import limits
from brim_cli.model_files.expressions import ExpressionError, names_in, parse_expression
from brim_cli.model_files.loader import suggest
from brim_cli.model_files.paths import PathError, resolve_path
from brim_cli.model_files.sections import Section, SectionContext
from brim_cli.model_files.sources import KeyPath
from brim_cli.naming import symbol_name

__all__ = ["SECTION", "check_simulation", "controller_message"]

KEY = "simulation"


def _model() -> Any:
    from brim_cli.simulation.section_schema import simulation_class

    return simulation_class()


def _is_input(symbol: sm.Basic) -> bool:
    return isinstance(symbol, sm.core.function.AppliedUndef)


def controller_message(kind: str, ctx: dict[str, Any], path: KeyPath) -> str | None:
    """The message of a controller without a known ``type`` (None: not one)."""
    if path[:2] != (KEY, "inputs"):
        return None
    from brim_cli.simulation.controllers import CONTROLLERS

    if kind == "union_tag_invalid":
        tag = ctx.get("tag")
        return (f"unknown controller type {tag!r}{suggest(tag, CONTROLLERS)} (controller "
                f"types: {', '.join(CONTROLLERS)})")
    if kind == "union_tag_not_found":
        return f"missing key 'type' (controller types: {', '.join(CONTROLLERS)})"
    return None


def check_simulation(context: SectionContext) -> list[dict[str, Any]]:
    """Names in the simulation section that the model alone can check; the resolved
    animation vectors (point, vector, name, color, scale)."""
    system, out = context.system, context
    settings = context.loaded.data.get(KEY) or {}
    states = {symbol_name(s) for s in [*system.q, *system.u]}
    if settings:
        _check_output_rows(settings, out)
        _check_controllers(settings, context)
    for name in settings.get("initial_conditions") or {}:
        if name != "forward_speed" and name not in states:
            out.add((KEY, "initial_conditions", name),
                    f"{name!r} is not a coordinate or speed of the model"
                    f"{suggest(name, sorted(states | {'forward_speed'}))}")
    roll = next((c.roll_coordinate for c in context.components.values()
                 if hasattr(c, "roll_coordinate")), None)
    given = (settings.get("initial_conditions") or {}).get(symbol_name(roll)) \
        if roll is not None else None
    fall = settings.get("fall", {})
    if isinstance(given, int | float) and fall is not None:
        from brim_cli.simulation.run import starts_fallen

        fallen = starts_fallen(symbol_name(roll), float(given),
                               float((fall or {}).get("roll_limit", 1.0)))
        if fallen:
            out.add((KEY, "initial_conditions", symbol_name(roll)), fallen)
    known = context.known

    def resolve(name: str) -> sm.Basic:
        if name == "t":
            return dynamicsymbols._t
        if name in known:
            return known[name]
        raise KeyError(f"unknown symbol {name!r}{suggest(name, known)}")

    vectors = []
    for i, entry in enumerate((settings.get("animation") or {}).get("vectors") or []):
        path = (KEY, "animation", "vectors", i)
        resolved = {}
        for key, want in (("point", "point"), ("direction", "vector")):
            try:
                resolved[key] = resolve_path(entry[key], context.components, want)
            except PathError as exc:
                out.add((*path, key), str(exc))
        try:
            resolved["magnitude"] = parse_expression(entry.get("magnitude", 1), resolve)
        except ExpressionError as exc:
            out.add((*path, "magnitude"), str(exc))
        if len(resolved) == 3:
            vectors.append({"point": resolved["point"],
                            "vector": resolved["magnitude"] * resolved["direction"],
                            "name": entry.get("name") or "",
                            "color": entry.get("color", "tab:red"),
                            "scale": float(entry.get("scale", 1.0))})
    return vectors


def _check_output_rows(settings: dict[str, Any], out: SectionContext) -> None:
    duration, step = settings.get("duration"), settings.get("output_step", 0.01)
    if not (isinstance(duration, int | float) and isinstance(step, int | float)) or \
            step <= 0 or duration <= 0:
        return  # the schema has reported it
    rows = duration / step + 1
    limit = limits.max_output_rows()
    if rows > limit:
        out.add((KEY, "output_step") if "output_step" in settings else
                (KEY, "duration"),
                f"duration {duration:g} s / output_step {step:g} s gives {rows:.4g} output "
                f"rows, more than the limit of {limit} (raise output_step, or allow more: "
                f"brim simulate --max-rows N, or BRIM_MAX_OUTPUT_ROWS=N)")


def _controller_reads(entry: dict[str, Any]) -> tuple[KeyPath, set[str]] | None:
    """The signals a controller reads and the key that names them."""
    if entry.get("type") == "expression" and isinstance(entry.get("expression"), str):
        return ("expression",), names_in(entry["expression"]) - {"t"}
    if entry.get("type") in ("proportional", "pid"):
        return ("signal",), {v for k, v in entry.items() if k in ("signal", "rate")
                             and isinstance(v, str)}
    return None


def _check_controllers(settings: dict[str, Any], context: SectionContext) -> None:
    """Controllers drive inputs of the model and read its signals; their expressions are
    safe and finite, and no input reads itself."""
    out, system, data = context, context.system, context.loaded.data
    inputs = settings.get("inputs") or {}
    base = context.loaded.path.parent
    known = context.known
    states = {symbol_name(s) for s in [*system.q, *system.u, *system.u_aux]}
    model_inputs = {n for n, s in known.items() if _is_input(s)} - states
    signals = states | model_inputs
    gravity = data.get("gravity")
    if isinstance(gravity, dict) or "gravity" not in data:
        known = {**known, str((gravity or {}).get("symbol", "g")): sm.Symbol("g")}
    reads: dict[str, set[str]] = {}
    for name, entry in inputs.items():
        path = (KEY, "inputs", name)
        if not isinstance(entry, dict):
            continue
        if name not in model_inputs:
            out.add(path, f"{name!r} is not an input of the model"
                    f"{suggest(name, sorted(model_inputs))} (inputs: "
                    f"{', '.join(sorted(model_inputs)) or 'none'})")
            continue
        for key in ("signal", "rate"):
            if entry.get("type") in ("proportional", "pid") and \
                    isinstance(entry.get(key), str) and entry[key] not in signals:
                out.add((*path, key), f"unknown signal {entry[key]!r}"
                        f"{suggest(entry[key], sorted(signals))} (signals are coordinates, "
                        "speeds and inputs by name)")
        if entry.get("type") == "expression":
            def resolve(n: str) -> sm.Basic:
                if n != "t" and n not in known and n not in signals:
                    raise ExpressionError(
                        f"unknown name {n!r}{suggest(n, sorted(signals | set(known)))} (an "
                        "expression reads t, coordinates, speeds, inputs and parameters)")
                return known.get(n) or sm.Symbol(n)

            try:
                parse_expression(entry.get("expression"), resolve)
            except ExpressionError as exc:
                out.add((*path, "expression"), str(exc))
                continue
        if entry.get("type") == "time_series" and isinstance(entry.get("file"), str):
            _check_series_file(base, entry["file"], (*path, "file"), out)
        found = _controller_reads(entry)
        if found is None:
            continue
        key, names = found
        if name in names:
            out.add((*path, *key), f"the controller of {name!r} reads {name!r} itself: an "
                    "input is computed from coordinates, speeds, time and other inputs, "
                    "not from itself")
            continue
        reads[name] = names & set(inputs)
    # loops through other inputs: a -> b -> a
    reported: set[str] = set()
    for start in reads:
        chain, current = [start], start
        while True:
            following = sorted(reads.get(current, ()))
            if not following:
                break
            current = following[0]
            if current in chain:
                loop = chain[chain.index(current):]
                if not reported & set(loop):
                    reported |= set(loop)
                    out.add((KEY, "inputs", loop[0]),
                            "the inputs depend on each other in a loop: "
                            f"{' -> '.join([*loop, current])}")
                break
            chain.append(current)


def _check_series_file(base: Path, name: str, path: KeyPath, out: SectionContext) -> None:
    """A time series is an ordinary file (reading a FIFO or device would never end)."""
    try:
        info = os.stat(base / name)
    except OSError as exc:
        out.add(path, f"cannot read time series {name}: {exc.strerror or exc}")
        return
    if not stat.S_ISREG(info.st_mode):
        out.add(path, f"time series {name} is not a regular file (a folder, FIFO, device or "
                "socket)")


SECTION = Section(KEY, model=_model, affects_equations=False, check=check_simulation,
                  message=controller_message)
"""The ``simulation:`` section (``brim simulate``); it does not change the equations."""
