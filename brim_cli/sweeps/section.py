"""The ``sweep:`` section of a model file: its schema and its checks.

At validation the swept names are checked against the model's symbols (``brim
sweep`` checks them again against the equations' parameters), with the size of
the sweep and its expressions.
"""

from __future__ import annotations

from typing import Any

import sympy as sm

from brim_cli import limits
from brim_cli.model_files.sections import Section, SectionContext
from brim_cli.naming import symbol_name
from brim_cli.speeds import parse_speeds
from brim_cli.sweeps.points import check_sweep_names

__all__ = ["SECTION", "check_sweep"]

KEY = "sweep"


def _model() -> Any:
    from brim_cli.sweeps.section_schema import SweepSettings

    return SweepSettings


def check_sweep(context: SectionContext) -> None:
    """The size of a sweep, its names (against the model's symbols) and its
    expressions."""
    loaded, root, system, out = context.loaded, context.root, context.system, context
    sweep = loaded.data.get(KEY)
    if not isinstance(sweep, dict):
        return
    parameters = {symbol_name(s) for s in root.get_all_symbols()
                  if not isinstance(s, sm.core.function.AppliedUndef)}
    if context.gravity is not None:
        parameters.add(str(context.gravity))
    check_sweep_names(sweep, loaded.data.get("simulation"), sorted(parameters),
                      [symbol_name(s) for s in [*system.q, *system.u]],
                      lambda path, message: out.add((KEY, *path), message))
    points, largest, largest_count = 1, None, 0
    for name, axis in (sweep.get("grid") or {}).items():
        count = int(axis.get("count", 1)) if isinstance(axis, dict) else \
            len(axis) if isinstance(axis, list) else 1
        if count > largest_count:
            largest, largest_count = name, count
        if isinstance(axis, dict):
            points *= int(axis.get("count", 1))
            if axis.get("start", 0) > axis.get("stop", 0):
                out.add((KEY, "grid", name, "start"),
                        f"the range of {name!r} is reversed: start {axis['start']} > stop "
                        f"{axis['stop']}; write start <= stop")
        elif isinstance(axis, list):
            if not axis:
                out.add((KEY, "grid", name), "an empty list of values")
            points *= max(len(axis), 1)
    random = sweep.get("random")
    if isinstance(random, dict):
        points *= int(random.get("count", 1))
        for name, (low, high) in (random.get("ranges") or {}).items():
            if low > high:
                out.add((KEY, "random", "ranges", name),
                        f"the range of {name!r} is reversed: [{low}, {high}]; write "
                        f"[{high}, {low}] (low, high)")
    limit = limits.max_sweep_points()
    if points > limit:
        out.add((KEY, "grid", largest) if largest is not None else (KEY, "random"),
                f"the sweep has {points:.4g} points, more than the limit of {limit} (fewer "
                "values, or allow more: brim sweep --max-points N, or "
                "BRIM_MAX_SWEEP_POINTS=N)")
    speeds = sweep.get("speeds")
    if isinstance(speeds, str):
        try:
            parse_speeds(speeds)
        except (ValueError, OverflowError) as exc:
            out.add((KEY, "speeds"), str(exc) if isinstance(exc, ValueError) else
                    f"{speeds!r} gives too many speeds (at most 100000)")
    elif isinstance(speeds, list) and not speeds:
        out.add((KEY, "speeds"), "an empty list of speeds")


SECTION = Section(KEY, model=_model, affects_equations=False, check=check_sweep)
"""The ``sweep:`` section (``brim sweep``); it does not change the equations."""
