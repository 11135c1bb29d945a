"""SymBRiM's ``symbrim.core.registry``: queries over brim_cli's component classes.

SymBRiM's registry holds every component class, abstract bases included, and
``drop_abstract`` filters out the names ending in ``Base``. brim_cli's
`brim_cli.core.registry.REGISTRY` indexes only concrete classes by name (what
a model file may name); this view walks the class tree instead, so it sees
bases and classes defined in tests too. Activating another instance changes
nothing: the class tree is the one source.
"""

from __future__ import annotations

from typing import Any

from brim_cli.core.base import ConnectionBase, LoadGroupBase, ModelBase
from brim_cli.core.slots import ConnectionSlot, ModelSlot, Slot
from brim_cli.symbrim.core.singleton import Singleton

__all__ = ["Registry"]


def _all_subclasses(base: type) -> set[type]:
    """``base`` and every public class derived from it (SymBRiM registers the bases too)."""
    found: set[type] = {base}
    stack = [base]
    while stack:
        for sub in stack.pop().__subclasses__():
            if sub not in found and not sub.__name__.startswith("_"):
                found.add(sub)
                stack.append(sub)
    return found


def _drop(classes: set[type], drop_abstract: bool) -> set[type]:
    return {c for c in classes if not (drop_abstract and c.__name__.endswith("Base"))}


class Registry(Singleton):
    """Every model, connection and load-group class (SymBRiM's registry API)."""

    def register_model(self, model: type) -> None:
        """Classes register themselves when created; nothing to do."""

    register_connection = register_load_group = register_model

    @property
    def models(self) -> frozenset[type]:
        """All model classes."""
        return frozenset(_all_subclasses(ModelBase))

    @property
    def connections(self) -> frozenset[type]:
        """All connection classes."""
        return frozenset(_all_subclasses(ConnectionBase))

    @property
    def load_groups(self) -> frozenset[type]:
        """All load-group classes."""
        return frozenset(_all_subclasses(LoadGroupBase))

    def get_from_requirement(self, requirement: Slot, drop_abstract: bool = True
                             ) -> set[type]:
        """Classes that fit a requirement (a slot)."""
        if isinstance(requirement, ModelSlot):
            pool = self.models
        elif isinstance(requirement, ConnectionSlot):
            pool = self.connections
        else:
            raise TypeError(f"{requirement!r} is not a ModelRequirement or "
                            "ConnectionRequirement.")
        return _drop({c for c in pool if requirement.accepts(c)}, drop_abstract)

    def get_from_property(self, obj: Any, prop: str, drop_abstract: bool = True
                          ) -> set[type]:
        """Classes that fit the slot ``prop`` of a component (instance or class)."""
        cls = obj if isinstance(obj, type) else type(obj)
        slot = {**cls.model_slots, **cls.connection_slots}.get(prop)
        if slot is None:
            raise ValueError(f"{cls.__name__} has no requirement called {prop!r}.")
        return self.get_from_requirement(slot, drop_abstract)

    def get_matching_load_groups(self, obj: Any, drop_abstract: bool = True) -> set[type]:
        """Load-group classes that can be attached to ``obj`` (instance or class)."""
        cls = obj if isinstance(obj, type) else type(obj)
        return _drop({lg for lg in self.load_groups
                      if issubclass(cls, lg.required_parent_type)}, drop_abstract)
