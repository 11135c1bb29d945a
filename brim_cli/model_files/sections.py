"""Feature sections of a model file: the plug-in interface.

A model file describes a model (``model``, ``gravity``, ``loads``, ...) and may
carry one section per feature that uses it, e.g. ``simulation:`` or ``sweep:``.
`brim_cli.model_files` reads, validates and builds the model only; each feature
describes its own section with a `Section` (its schema, its checks against the
built model, whether it changes the equations of motion), and whoever composes
the features passes the sections down (``sections`` arguments of
`brim_cli.model_files.loader.validate`, `brim_cli.model_files.build.build_model`,
`brim_cli.model_files.derive.derivation_key` and the schema). A file with a
section nobody passed gets an unknown-key error, as for any other unknown key.

Examples
--------
>>> from brim_cli.model_files.sections import Section
>>> notes = Section("notes", model=lambda: str, affects_equations=False)
>>> notes.key, notes.affects_equations
('notes', False)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover - annotations only
    import sympy as sm
    from sympy.physics.mechanics import System

    from brim_cli.core import BrimBase, ModelBase
    from brim_cli.model_files.sources import LoadedFile
    from brim_cli.model_files.sources import KeyPath

__all__ = ["Section", "SectionContext", "non_equation_keys"]


@dataclass(frozen=True)
class SectionContext:
    """What a section's check sees of the built model.

    Problems go to ``add(path, message)`` (``path`` a key path of the file, e.g.
    ``("simulation", "inputs", "steer_torque")``): they join the model's own
    problems in one located report.
    """

    loaded: LoadedFile
    root: ModelBase
    system: System
    components: dict[str, BrimBase]
    """The components by name (for dotted paths, `brim_cli.model_files.paths`)."""
    extra: list[sm.Basic]
    """Inputs that the file's loads and actuators add to the model's own."""
    gravity: sm.Symbol | None
    """The gravity symbol (None: no gravity)."""
    known: dict[str, sm.Basic]
    """Every coordinate, speed, symbol and input of the model (and ``extra``) by name."""
    add: Callable[[KeyPath, str], None]


@dataclass(frozen=True)
class Section:
    """One feature's section of a model file.

    Parameters
    ----------
    key
        The top-level key of the section, e.g. ``"simulation"``.
    model
        Returns the pydantic model of the section's value; called on first use
        (building pydantic classes takes time that a command without the schema
        should not pay), so it should cache what it builds.
    affects_equations
        Whether the section changes the equations of motion: a section that does
        not is left out of the derivation key (editing it derives nothing again).
    check
        ``check(context)``: checks the section against the built model, reporting
        through ``context.add``; called only when the file has the section. What
        it returns is kept in the built model's ``section_data`` under ``key``.
    message
        ``message(kind, ctx, path)``: a validation message for a pydantic error of
        kind ``kind`` (context ``ctx``) at key path ``path`` inside the section, or
        None for the generic one.
    """

    key: str
    model: Callable[[], Any]
    affects_equations: bool = True
    check: Callable[[SectionContext], Any] | None = None
    message: Callable[[str, dict[str, Any], KeyPath], str | None] | None = None


def non_equation_keys(sections: Sequence[Section]) -> set[str]:
    """The keys of the sections that do not change the equations of motion."""
    return {s.key for s in sections if not s.affects_equations}
