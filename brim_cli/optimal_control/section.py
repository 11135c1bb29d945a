"""The ``optimization:`` section of a model file: its schema and its checks.

At validation the section's names and expressions are checked against the built
model (``brim optimize`` checks the rest against the equations of motion). The
section does not change the equations: editing an objective derives nothing again.
"""

from __future__ import annotations

from typing import Any

import sympy as sm

from brim_cli.model_files.sections import Section, SectionContext
from brim_cli.naming import symbol_name

__all__ = ["SECTION", "check_optimization"]

KEY = "optimization"


def _model() -> Any:
    from brim_cli.optimal_control.section_schema import optimization_class

    return optimization_class()


def check_optimization(context: SectionContext) -> None:
    """Names of the optimization section (the rest is checked by `brim optimize`)."""
    data = context.loaded.data.get(KEY)
    if not data:
        return
    from brim_cli.optimal_control.model_file import check_section

    system = context.system
    states = [symbol_name(s) for s in [*system.q, *system.u]]
    known = context.known
    dynamic = [n for n, s in known.items() if isinstance(s, sm.core.function.AppliedUndef)]
    constants = [n for n, s in known.items() if not isinstance(
        s, sm.core.function.AppliedUndef)]
    check_section(data, states, states + [n for n in dynamic if n not in states], constants,
                  lambda key, message: context.add((KEY, *key), message))


SECTION = Section(KEY, model=_model, affects_equations=False, check=check_optimization)
"""The ``optimization:`` section (``brim optimize``); it does not change the equations."""
