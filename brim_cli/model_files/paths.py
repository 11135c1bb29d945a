"""Dotted paths to points, frames and vectors of a defined model.

``rear_frame.saddle.point`` starts at the component named ``rear_frame`` and
follows attributes: a component's public properties and slots, an attachment's
``frame``/``point``/``axis``, a body's ``frame``/``masscenter``, a frame's
``x``/``y``/``z``. Nothing else is reachable, and no attribute name starting
with an underscore is looked up.
"""

from __future__ import annotations

import difflib
from typing import Any

from sympy.physics.mechanics import Particle, Point, ReferenceFrame, RigidBody, Vector

from brim_cli.core import Attachment, BrimBase, Hub

__all__ = ["PathError", "resolve_path"]


class PathError(ValueError):
    """A dotted path does not lead to what is needed."""


def _attributes(obj: Any) -> list[str]:
    if isinstance(obj, BrimBase):
        cls = type(obj)
        names = [n for n in dir(cls) if not n.startswith("_")
                 and isinstance(getattr(cls, n, None), property)]
        names += list(getattr(cls, "slots", lambda: {})().keys()) \
            if hasattr(cls, "slots") else []
        return sorted(set(names) - {"system", "descriptions", "symbol_info", "auxiliary_handler",
                                    "load_groups", "submodels", "connections", "bodies",
                                    "is_root", "name"})
    if isinstance(obj, Hub):
        return ["axis", "frame", "point"]
    if isinstance(obj, Attachment):
        return ["frame", "point"]
    if isinstance(obj, RigidBody):
        return ["frame", "masscenter"]
    if isinstance(obj, Particle):
        return ["masscenter"]
    if isinstance(obj, ReferenceFrame):
        return ["x", "y", "z"]
    return []


def _describe(obj: Any) -> str:
    if isinstance(obj, BrimBase):
        return f"{type(obj).__name__} {obj.name!r}"
    return f"{type(obj).__name__} {obj}"


def _coerce(obj: Any, want: str) -> Any:
    if want == "point":
        if isinstance(obj, Point):
            return obj
        if isinstance(obj, Attachment):
            return obj.point
        if isinstance(obj, RigidBody | Particle):
            return obj.masscenter
    elif want == "frame":
        if isinstance(obj, ReferenceFrame):
            return obj
        if isinstance(obj, Attachment):
            return obj.frame
        if isinstance(obj, RigidBody):
            return obj.frame
    elif want == "vector" and isinstance(obj, Vector):
        return obj
    return None


def resolve_path(text: str, components: dict[str, BrimBase], want: str) -> Any:
    """The point, frame or vector a dotted path names.

    Parameters
    ----------
    text : str
        The path; a leading ``-`` negates a vector.
    components : dict
        The model's components by name.
    want : {"point", "frame", "vector"}
        What the path must lead to.
    """
    negate = text.startswith("-")
    parts = text.lstrip("-").split(".")
    if negate and want != "vector":
        raise PathError(f"only a vector can be negated, not a {want}")
    head = parts[0]
    if head not in components:
        close = difflib.get_close_matches(head, list(components), n=2)
        hint = f"; did you mean {' or '.join(map(repr, close))}?" if close else ""
        raise PathError(f"no component is named {head!r}{hint} (components: "
                        f"{', '.join(sorted(components))})")
    obj: Any = components[head]
    for part in parts[1:]:
        allowed = _attributes(obj)
        if part not in allowed:
            close = difflib.get_close_matches(part, allowed, n=2)
            hint = f"; did you mean {' or '.join(map(repr, close))}?" if close else ""
            listing = f" (attributes: {', '.join(allowed)})" if allowed else ""
            raise PathError(f"{_describe(obj)} has no attribute {part!r}{hint}{listing}")
        try:
            obj = getattr(obj, part)
        except Exception as exc:  # a property that cannot be computed here
            raise PathError(f"{_describe(obj)}.{part} is not available: {exc}") from None
        if obj is None:
            raise PathError(f"{'.'.join(parts[:parts.index(part) + 1])} is empty")
    result = _coerce(obj, want)
    if result is None:
        raise PathError(f"{text.lstrip('-')} is a {type(obj).__name__}, not a {want}")
    return -result if negate else result
