"""Slots: the declared places where a component takes its submodels and connections.

A slot is a class attribute of a model or connection::

    class WhippleBicycle(BicycleBase):
        ground = ModelSlot(GroundBase, "Ground the bicycle rolls on.")
        rear_tire = ConnectionSlot(TireBase, "Contact between rear wheel and ground.")

The slot is the single source of truth about the component's structure: it
type-checks assignments, it is what the registry queries to list the
components that fit, and it is what the model-file schema is generated from.
A subclass narrows a slot by declaring one with the same name again; the slot
keeps its position in the declaration order.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any, Union

__all__ = ["ConnectionRequirement", "ConnectionSlot", "ModelRequirement", "ModelSlot", "Slot"]


class Slot:
    """A typed, described place in a component that holds another component.

    Parameters
    ----------
    types : type or iterable of types
        The component classes an assigned object must be an instance of.
    description : str, optional
        What the slot is for. Defaults to the first line of the first type's
        docstring.
    required : bool, optional
        Whether the component cannot be defined while the slot is empty.

    Examples
    --------
    >>> from brim_cli.bicycle import WhippleBicycle, KnifeEdgeWheel
    >>> WhippleBicycle.rear_wheel.required
    True
    >>> WhippleBicycle.rear_wheel.type_names
    'WheelBase'
    """

    kind: str = ""

    def __init__(self, types: type | Iterable[type], description: str | None = None,
                 *, required: bool = True) -> None:
        self.types: tuple[type, ...] = (
            (types,) if isinstance(types, type) else tuple(types))
        if not self.types or not all(isinstance(tp, type) for tp in self.types):
            raise TypeError(f"A slot needs one or more classes, not {types!r}.")
        if description is None:
            doc = self.types[0].__doc__ or ""
            description = doc.strip().splitlines()[0] if doc.strip() else ""
        self.description = description
        self.required = required
        self.name = ""
        self.owner: type | None = None

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name
        self.owner = owner

    @property
    def type_names(self) -> str:
        """Names of the accepted classes, joined with ``" or "``."""
        return " or ".join(tp.__name__ for tp in self.types)

    @property
    def full_name(self) -> str:
        """Human readable name of the slot, e.g. ``"Rear tire"``."""
        return self.name.replace("_", " ").capitalize()

    def accepts(self, obj_or_cls: Any) -> bool:
        """Whether an instance or a class fits this slot."""
        if isinstance(obj_or_cls, type):
            return issubclass(obj_or_cls, self.types)
        return isinstance(obj_or_cls, self.types)

    # SymBRiM's names for the same metadata (its ``RequirementBase``) -------------
    @property
    def attribute_name(self) -> str:
        """The slot's attribute name (SymBRiM's name for `name`)."""
        return self.name

    @property
    def hard(self) -> bool:
        """Whether the slot must be filled (SymBRiM's name for `required`)."""
        return self.required

    @property
    def type_name(self) -> str:
        """Names of the accepted classes (SymBRiM's name for `type_names`)."""
        return self.type_names

    @property
    def type_hint(self) -> Any:
        """``Union`` of the accepted classes."""
        return Union[self.types]  # noqa: UP007 - a runtime Union of a tuple

    def is_satisfied_by(self, obj_or_cls: Any) -> bool:
        """Whether an instance or a class fits (SymBRiM's name for `accepts`)."""
        return self.accepts(obj_or_cls)

    def __str__(self) -> str:
        return self.name

    # Descriptor protocol -------------------------------------------------------
    def __get__(self, instance: Any, owner: type | None = None) -> Any:
        if instance is None:
            return self
        return instance.__dict__.get(self._storage_name)

    def __set__(self, instance: Any, value: Any) -> None:
        if value is not None and not isinstance(value, self.types):
            raise TypeError(
                f"Slot '{self.name}' of {type(instance).__name__} "
                f"'{instance.name}' accepts an instance of {self.type_names}, "
                f"but got {value!r} of type {type(value).__name__}.")
        started = instance._phases_done - {"define_connections"}
        if started:
            raise RuntimeError(
                f"Slot '{self.name}' of {type(instance).__name__} "
                f"'{instance.name}' cannot change after "
                f"{sorted(started)[0]}() has run; build a new model.")
        instance.__dict__[self._storage_name] = value

    @property
    def _storage_name(self) -> str:
        return f"_slot_{self.name}"

    def __repr__(self) -> str:
        flag = "" if self.required else ", required=False"
        return f"{type(self).__name__}({self.type_names}, {self.description!r}{flag})"


class ModelSlot(Slot):
    """A slot holding a submodel."""

    kind = "model"


class ConnectionSlot(Slot):
    """A slot holding a connection between submodels of the owner."""

    kind = "connection"


class _Requirement:
    """SymBRiM's constructor for a slot: the attribute name comes first.

    ``ModelRequirement("wheel", WheelBase, hard=False)`` is the slot
    ``ModelSlot(WheelBase, required=False)`` that a class lists in its
    ``required_models``; `brim_cli.core.base.BrimBase` installs it under its
    attribute name when the class is created, exactly like a slot written as
    a class attribute.
    """

    def __init__(self, attribute_name: str, submodel_types: type | Iterable[type],
                 description: str | None = None, hard: bool = True,
                 full_name: str | None = None, type_name: str | None = None) -> None:
        attribute_name = str(attribute_name)
        if not attribute_name.isidentifier():
            raise ValueError(f"'{attribute_name}' is not a valid attribute name, because "
                             "it cannot be used as a variable name.")
        super().__init__(submodel_types, description, required=bool(hard))  # type: ignore[call-arg]
        self.name = attribute_name
        self._full_name = full_name
        self._type_name = type_name

    @property
    def full_name(self) -> str:
        return self._full_name or self.name.replace("_", " ").capitalize()

    @property
    def type_names(self) -> str:
        return self._type_name or " or ".join(tp.__name__ for tp in self.types)

    def __set_name__(self, owner: type, name: str) -> None:
        if name != self.name:
            raise ValueError(f"Requirement {self.name!r} cannot be stored as {name!r}.")
        if self.owner is None:
            self.owner = owner


class ModelRequirement(_Requirement, ModelSlot):
    """A model slot declared the SymBRiM way, in ``required_models``."""


class ConnectionRequirement(_Requirement, ConnectionSlot):
    """A connection slot declared the SymBRiM way, in ``required_connections``."""
