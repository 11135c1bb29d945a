"""What each registered component declares, for listings and documentation.

Symbols are created in ``define_objects``, so a component's symbols are found by
building a small example around it from the slot metadata alone: every model
slot filled with the first registered class that fits, connections placed in a
model that has a slot for them, load groups attached to a component they fit.
Each example component is named after its slot, as in a real model.
"""

from __future__ import annotations

import contextlib
import io
import warnings
from functools import cache
from typing import Any

from brim_cli.core.base import BrimBase, ConnectionBase, LoadGroupBase, ModelBase
from brim_cli.core.registry import REGISTRY

__all__ = ["describe_component", "example_component"]


def _snake(name: str) -> str:
    out = ""
    for i, char in enumerate(name):
        if char.isupper() and i and not name[i - 1].isupper():
            out += "_"
        out += char.lower()
    return out


def _fill(cls: type, name: str, used: set[str], depth: int = 0) -> ModelBase:
    if depth > 6:
        raise RecursionError(f"cannot build an example of {cls.__name__}")
    obj = cls(name)
    used.add(name)
    for key, slot in cls.model_slots.items():
        for candidate in REGISTRY.candidates(slot):
            if issubclass(candidate, ModelBase) and not candidate.model_slots.get(key):
                child_name = key if key not in used else f"{name}_{key}"
                try:
                    setattr(obj, key, _fill(candidate, child_name, used, depth + 1))
                    break
                except Exception:  # noqa: BLE001 - try the next candidate
                    continue
    return obj


def _parent_for_connection(cls: type) -> tuple[type, str]:
    for model in REGISTRY.models:
        for key, slot in model.connection_slots.items():
            if slot.accepts(cls):
                return model, key
    raise LookupError(f"no model has a slot for {cls.__name__}")


def _fill_connections(model: ModelBase, skip: str | None = None) -> None:
    for key, slot in type(model).connection_slots.items():
        if key == skip or not slot.required:
            continue
        for candidate in REGISTRY.candidates(slot):
            try:
                setattr(model, key, candidate(key))
                break
            except Exception:  # noqa: BLE001
                continue
    for sub in model.submodels:
        _fill_connections(sub)


@cache
def example_component(cls: type) -> BrimBase:
    """An instance of ``cls`` with its objects defined, inside a small example model."""
    with warnings.catch_warnings(), contextlib.redirect_stdout(io.StringIO()):
        warnings.simplefilter("ignore")
        if issubclass(cls, LoadGroupBase):
            parents = [c for c in REGISTRY if c.kind != "load_group" and cls.accepts_parent(c)]
            if not parents:
                raise LookupError(f"no component accepts {cls.__name__}")
            parent_cls = parents[0]
            instance = cls(_snake(cls.__name__))
            root, parent = _example_root(parent_cls)
            parent.add_load_groups(instance)
        else:
            root, instance = _example_root(cls)
        root.define_connections()
        root.define_objects()
    return instance


def _example_root(cls: type) -> tuple[ModelBase, BrimBase]:
    if issubclass(cls, ConnectionBase):
        model_cls, key = _parent_for_connection(cls)
        root = _fill(model_cls, _snake(model_cls.__name__), set())
        instance = cls(key)
        setattr(root, key, instance)
        _fill_connections(root, skip=key)
        return root, instance
    root = _fill(cls, _snake(cls.__name__), set())
    _fill_connections(root)
    return root, root


def describe_component(cls: type) -> list[dict[str, Any]]:
    """The symbols, coordinates and speeds a component creates, with descriptions and
    units (`brim_cli.core.units`; None for a coordinate or speed, whose unit the
    equations tell)."""
    try:
        instance = example_component(cls)
    except Exception:  # noqa: BLE001 - an unusual component: list no symbols
        return []
    rows = []
    for key, info in instance._symbol_info.items():
        rows.append({"key": key, "name": str(instance.symbols[key]), "kind": info.kind,
                     "description": info.description, "unit": info.unit})
    for kind, states in (("coordinate", instance.q), ("speed", instance.u),
                         ("auxiliary speed", instance.u_aux)):
        for state in states:
            rows.append({"key": state.func.__name__[len(instance.name) + 1:],
                         "name": state.func.__name__, "kind": kind,
                         "description": instance._state_descriptions.get(state, ""),
                         "unit": None})
    for body in instance.bodies:
        for symbol, text in instance.descriptions.items():
            if symbol in instance._states():  # listed above, as a coordinate or speed
                continue
            if symbol in body.mass.free_symbols or str(symbol).startswith(instance.name):
                if not any(r["name"] == str(symbol) for r in rows):
                    rows.append({"key": str(symbol)[len(instance.name) + 1:],
                                 "name": str(symbol), "kind": "parameter",
                                 "description": text, "unit": instance.get_unit(symbol)})
    return rows
