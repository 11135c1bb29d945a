"""SymBRiM's ``symbrim.core.singleton``: a class with one active instance."""

from __future__ import annotations

from typing import Any, ClassVar

__all__ = ["Singleton", "SingletonMeta"]


class SingletonMeta(type):
    """Calling the class gives its active instance, made on first use."""

    _instances: ClassVar[dict[type, object]] = {}

    def __call__(cls, *args: Any, **kwargs: Any) -> Any:
        if cls not in SingletonMeta._instances:
            SingletonMeta._instances[cls] = super().__call__(*args, **kwargs)
        return SingletonMeta._instances[cls]

    def activate(cls, instance: object) -> None:
        """Make ``instance`` the active one."""
        SingletonMeta._instances[cls] = instance

    def deactivate(cls, instance: object) -> None:
        """Drop ``instance`` as the active one; the next call makes a new one."""
        active = SingletonMeta._instances.get(cls)
        if active is None:
            return
        if active is not instance:
            raise ValueError(f"{instance!r} is not the active instance of {cls!r}.")
        del SingletonMeta._instances[cls]


class Singleton(metaclass=SingletonMeta):
    """Base of a class with one active instance (``activate`` / ``deactivate``)."""

    def activate(self) -> None:
        """Make this the active instance."""
        SingletonMeta.activate(type(self), self)

    def deactivate(self) -> None:
        """Stop being the active instance."""
        SingletonMeta.deactivate(type(self), self)
