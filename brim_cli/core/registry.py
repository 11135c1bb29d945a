"""The registry of concrete components, by class name.

Every concrete subclass of a component base registers itself when its class
statement runs. The model-file loader resolves ``type: KnifeEdgeWheel`` through
this registry; ``brim list-components`` and the file schema read it too.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from brim_cli.core.slots import Slot

__all__ = ["REGISTRY", "Registry", "UnknownComponentError"]


class UnknownComponentError(KeyError):
    """No registered component has the requested name."""

    def __init__(self, name: str, suggestions: list[str]) -> None:
        self.name = name
        self.suggestions = suggestions
        hint = f"; did you mean {' or '.join(map(repr, suggestions))}?" if suggestions else ""
        super().__init__(f"unknown component type {name!r}{hint} "
                         "('brim list-components' lists them all)")

    def __str__(self) -> str:
        return str(self.args[0])


class Registry:
    """Concrete component classes by name.

    Examples
    --------
    >>> from brim_cli import REGISTRY
    >>> REGISTRY.get("KnifeEdgeWheel").__name__
    'KnifeEdgeWheel'
    >>> sorted(c.__name__ for c in REGISTRY.candidates(
    ...     REGISTRY.get("WhippleBicycle").rear_tire))
    ['InContactTire', 'NonHolonomicTire']
    """

    def __init__(self) -> None:
        self._classes: dict[str, type] = {}

    def register(self, cls: type) -> None:
        """Add a concrete component class under its name.

        A built-in component's name cannot be taken by another class (a model
        file's ``type: KnifeEdgeWheel`` must mean the built-in one). A class of
        one's own may be defined again under its name, as a notebook or a test
        does: the newest one is then the registered one, as in SymBRiM.
        """
        old = self._classes.get(cls.__name__)
        if old is not None and old is not cls and _is_builtin(old):
            raise ValueError(
                f"Two component classes are named {cls.__name__!r}: "
                f"{old.__module__}.{old.__qualname__} and "
                f"{cls.__module__}.{cls.__qualname__}. Rename one, or declare the "
                "new one with `register=False`.")
        self._classes[cls.__name__] = cls

    def get(self, name: str) -> type:
        """The registered class called ``name``, or `UnknownComponentError`."""
        try:
            return self._classes[name]
        except KeyError:
            raise UnknownComponentError(
                name, difflib.get_close_matches(name, self._classes, n=3)) from None

    def __contains__(self, name: object) -> bool:
        return name in self._classes

    def __iter__(self) -> Iterator[type]:
        return iter(sorted(self._classes.values(), key=lambda c: c.__name__))

    def _of_kind(self, kind: str) -> list[type]:
        return [cls for cls in self if cls.kind == kind]

    @property
    def models(self) -> list[type]:
        """Registered model classes."""
        return self._of_kind("model")

    @property
    def connections(self) -> list[type]:
        """Registered connection classes."""
        return self._of_kind("connection")

    @property
    def load_groups(self) -> list[type]:
        """Registered load-group classes."""
        return self._of_kind("load_group")

    def candidates(self, slot: Slot) -> list[type]:
        """Registered classes that fit ``slot``."""
        return [cls for cls in self if slot.accepts(cls)]

    def load_groups_for(self, parent: Any) -> list[type]:
        """Registered load groups that can be attached to ``parent`` (object or class)."""
        return [lg for lg in self.load_groups if lg.accepts_parent(parent)]

    @contextmanager
    def isolated(self) -> Iterator[Registry]:
        """Register classes created inside the block only temporarily (for tests)."""
        saved = dict(self._classes)
        try:
            yield self
        finally:
            self._classes = saved


def _is_builtin(cls: type) -> bool:
    module = cls.__module__
    return module.startswith("brim_cli.") and not module.startswith(
        ("brim_cli.symbrim", "brim_cli.core.testing"))


REGISTRY = Registry()
