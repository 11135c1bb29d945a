"""The error a model raises when it cannot be defined as configured."""

from __future__ import annotations

from typing import Any

__all__ = ["DefinitionError"]


class DefinitionError(ValueError):
    """A model cannot be defined as configured; the message lists every problem.

    ``component`` (a `brim_cli.core.base.BrimBase`) and ``option``, when given, say
    where the problem is (a model file reports it at that component's option). The
    error knows no component class: every module of core may raise it.

    Examples
    --------
    >>> error = DefinitionError("The rear wheel has no tire.", option="rear_tire")
    >>> str(error), error.option, error.component is None
    ('The rear wheel has no tire.', 'rear_tire', True)
    """

    def __init__(self, message: str, *, component: Any = None,
                 option: str | None = None) -> None:
        super().__init__(message)
        self.component = component
        self.option = option
