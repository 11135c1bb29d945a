"""Rich display of a component in Jupyter: its tree and its symbol table as HTML.

`component_html` is what ``BrimBase._repr_html_`` shows: the tree of submodels,
connections and load groups (each with its slot, type and name; empty slots
marked), then one row per symbol of the whole tree: name, kind, component,
description, value and unit. A value is known when the component fixed it (a seat's
``symbols["yaw"] = 0``) or when ``values`` (e.g. what `get_param_values`
returned) holds it. Only the standard library and sympy: the display costs
nothing to import.

Examples
--------
>>> import brim_cli as bc
>>> wheel = bc.KnifeEdgeWheel("rear_wheel")
>>> wheel.define_all()
>>> "Radius of the wheel." in component_html(wheel)
True
"""

from __future__ import annotations

import html
from typing import Any

import sympy as sm

from brim_cli.core.base import PHASES
from brim_cli.naming import symbol_name

__all__ = ["MAX_ROWS", "component_html", "symbol_rows"]

MAX_ROWS = 200
"""Symbol rows shown at most; a note says how many more there are."""

_KIND_LABELS = {"model": "model", "connection": "connection", "load_group": "load group"}


def _label(component: Any) -> str:
    return f"{type(component).__name__} {component.name!r}"


def _state_kind(component: Any, symbol: Any) -> str:
    if symbol in set(component.q):
        return "coordinate"
    if symbol in set(component.u):
        return "speed"
    if symbol in set(component.u_aux):
        return "auxiliary speed"
    return "mass or inertia"


def _number(value: Any) -> str:
    try:
        return f"{float(value):.6g}"
    except (TypeError, ValueError):
        return str(value)


def symbol_rows(component: Any, values: dict | None = None) -> list[tuple[str, ...]]:
    """One row per symbol of the tree: ``(name, kind, component, description, value,
    unit)``.

    ``value`` is ``""`` when not known, ``unit`` when the component declares none
    (coordinates and speeds: the equations tell theirs). Fixed symbols (a key the
    user set to a number) come with their number.
    """
    values = values or {}
    rows: list[tuple[str, ...]] = []
    seen: set[Any] = set()
    for comp in component.walk():
        info = comp.symbol_info
        for symbol, entry in info.items():
            if symbol in seen:
                continue
            seen.add(symbol)
            value = values.get(symbol)
            rows.append((symbol_name(symbol), entry.kind, comp.name, entry.description,
                         "" if value is None else _number(value), entry.unit or ""))
        for key, value in comp.symbols.items():  # keys fixed to a value
            entry = comp._symbol_info.get(key)
            if entry is None or comp.symbols[key] in info:
                continue
            if isinstance(value, sm.Basic) and value.free_symbols:
                continue
            rows.append((f"{comp.name}_{key}", f"{entry.kind} (fixed)", comp.name,
                         entry.description, _number(value), entry.unit or ""))
        units = comp.units
        for symbol, description in comp.descriptions.items():
            if symbol in seen:
                continue
            seen.add(symbol)
            value = values.get(symbol)
            rows.append((symbol_name(symbol), _state_kind(comp, symbol), comp.name,
                         description, "" if value is None else _number(value),
                         units.get(symbol, "")))
    return rows


_STYLE = ("<style>.brim-model table{border-collapse:collapse;font-size:90%}"
          ".brim-model td,.brim-model th{padding:1px 8px;text-align:left}"
          ".brim-model ul{margin:0 0 0.5em 0;padding-left:1.2em}</style>")


def component_html(component: Any, values: dict | None = None,
                   max_rows: int = MAX_ROWS) -> str:
    """HTML of a component: its tree and a table of its symbols (see module doc)."""
    esc = html.escape
    kind = _KIND_LABELS.get(component.kind, component.kind)
    phases = ", ".join(_phases(component)) or "none"
    parts = [_STYLE, '<div class="brim-model">',
             f"<p><b>{esc(_label(component))}</b> ({esc(kind)}; phases done: {esc(phases)})</p>",
             f"<ul>{_tree_html(component)}</ul>"]
    rows = symbol_rows(component, values)
    if not rows:
        parts.append("<p>No symbols yet: they are made by <code>define_objects()</code> "
                     "(or <code>define_all()</code>).</p>")
    else:
        parts.append(f"<p>{len(rows)} symbols</p><table><tr><th>symbol</th><th>kind</th>"
                     "<th>component</th><th>description</th><th>value</th><th>unit</th></tr>")
        for row in rows[:max_rows]:
            parts.append("<tr>" + "".join(f"<td>{esc(cell)}</td>" for cell in row) + "</tr>")
        parts.append("</table>")
        if len(rows) > max_rows:
            parts.append(f"<p>... and {len(rows) - max_rows} more symbols "
                         "(<code>get_all_symbols()</code> lists them all).</p>")
    parts.append("</div>")
    return "".join(parts)


def _tree_html(component: Any, slot: str = "") -> str:
    esc = html.escape
    kind = _KIND_LABELS.get(component.kind, component.kind)
    head = f"{esc(slot)}: " if slot else ""
    items = []
    for name in (*getattr(component, "model_slots", {}),
                 *getattr(component, "connection_slots", {})):
        child = getattr(component, name, None)
        items.append(f"<li>{esc(name)}: <i>(empty)</i></li>" if child is None
                     else _tree_html(child, name))
    items += [_tree_html(group, "load group") for group in component.load_groups]
    inner = f"<ul>{''.join(items)}</ul>" if items else ""
    return f"<li>{head}<code>{esc(_label(component))}</code> <i>{esc(kind)}</i>{inner}</li>"


def _phases(component: Any) -> list[str]:
    done = component._phases_done
    return [phase.removeprefix("define_") for phase in PHASES if phase in done]
