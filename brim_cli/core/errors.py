"""The error a model raises when it cannot be defined as configured."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from brim_cli.core.base import BrimBase

__all__ = ["DefinitionError"]


class DefinitionError(ValueError):
    """A model cannot be defined as configured; the message lists every problem.

    ``component`` and ``option``, when given, say where the problem is (a model
    file reports it at that component's option).

    Examples
    --------
    >>> error = DefinitionError("The rear wheel has no tire.", option="rear_tire")
    >>> str(error), error.option, error.component is None
    ('The rear wheel has no tire.', 'rear_tire', True)
    """

    def __init__(self, message: str, *, component: BrimBase | None = None,
                 option: str | None = None) -> None:
        super().__init__(message)
        self.component = component
        self.option = option
