"""Modelling conventions: ``RigidRearFrame("rear_frame")`` gives the Moore frame."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

from brim_cli.core.base import ModelBase

__all__ = ["set_default_convention"]

T = TypeVar("T", bound=type)


def set_default_convention(convention: str) -> Callable[[T], T]:
    """Make instantiating exactly the decorated class create its ``convention`` variant.

    Subclasses instantiate normally. The decorated class keeps working as a
    base class and in ``isinstance`` checks.

    Examples
    --------
    >>> import brim_cli as bc
    >>> type(bc.RigidRearFrame("rear_frame")).__name__
    'RigidRearFrameMoore'
    """

    def decorator(cls: T) -> T:
        if not (isinstance(cls, type) and issubclass(cls, ModelBase)):
            raise TypeError(f"set_default_convention decorates model classes, not {cls!r}.")

        def __new__(klass: type, *args: Any, **kwargs: Any) -> Any:  # noqa: N807
            if klass is cls:
                matches = [c for c in _registered_models()
                           if issubclass(c, cls) and c.convention == convention]
                if len(matches) != 1:
                    raise ValueError(f"{cls.__name__} has no unique implementation of its "
                                     f"default convention {convention!r}.")
                klass = matches[0]
            return object.__new__(klass)

        cls.__new__ = __new__  # type: ignore[method-assign]
        cls.default_convention = convention  # type: ignore[attr-defined]
        return cls

    return decorator


def _registered_models() -> list[type]:
    from brim_cli.core.registry import REGISTRY

    return REGISTRY.models
