"""Every problem of a model file, of every phase that can still run (``brim validate``).

A file goes through three phases: reading (YAML or TOML, includes), the schema
(`brim_cli.model_files.loader.validate`) and building the model with every
section checked against it (`brim_cli.model_files.build.build_model`). The
commands stop at the first phase with a problem; `diagnose` goes on where the
later phases can still run on the parts that passed the schema, so one run of
``brim validate`` reports, for example, a misspelt component type and a misspelt
initial condition together. It goes on only where that cannot produce problems
that are mere consequences of an earlier one:

* a feature section with a schema problem (``simulation:``, ``sweep:``,
  ``optimization:``) is left out of the later phases, with the sections that read
  it (a sweep and an optimization read the simulation section);
* ``parameters:`` and ``description:`` with a schema problem are left out (the
  model is then built without parameter values: nothing else reads them);
* a component ``type`` that is no type, with exactly one close match, is read as
  that match (the problem says so), and the later problems inside that component
  are not reported (they would be about a component the file does not name);
* any other schema problem (in the model, the loads, gravity, the split) stops
  there, as before: what comes later depends on it;
* the build checks the parameter sets after the sections: when only sections have
  problems, the model is built again without them to check the parameter sets.

Examples
--------
>>> import brim_cli.pipeline.diagnostics as d
>>> d.key_path("model.rear_tire.type"), d.key_path("loads[0].point")
(('model', 'rear_tire', 'type'), ('loads', 0, 'point'))
"""

from __future__ import annotations

import copy
import difflib
import re
from dataclasses import replace
from pathlib import Path
from typing import Any

from brim_cli.model_files import loader
from brim_cli.model_files.sources import Diagnostic, FileError, KeyPath, LoadedFile
from brim_cli.pipeline import sections

__all__ = ["diagnose", "key_path"]

DROPPABLE = ("parameters", "description")
"""Top-level keys besides the sections that nothing else of the file reads."""

READS = {"sweep": ("simulation",), "optimization": ("simulation",)}
"""The sections whose checks read another section of the file."""

_PART = re.compile(r"\[(\d+)\]|\.?([^.\[]+)")


def key_path(key: str) -> KeyPath:
    """The key path of a diagnostic's key (`brim_cli.model_files.sources.format_path`
    reversed); ``"(file)"`` is the empty path."""
    if key == "(file)":
        return ()
    return tuple(int(index) if index else name for index, name in _PART.findall(key))


def diagnose(path: str | Path) -> list[Diagnostic]:
    """Every problem found in the model file ``path``, located; empty when it is valid.

    Raises
    ------
    OSError
        When the file itself cannot be read.
    """
    try:
        loaded = loader.read_model_file(path)
    except FileError as exc:  # nothing to go on: syntax, includes
        return list(exc.diagnostics)
    try:
        validated = sections.validate(loaded)
        return _build_problems(validated, with_parameters=True, skip=())
    except FileError as exc:
        schema = list(exc.diagnostics)
    recovered = _recover(loaded, schema)
    if recovered is None:
        return schema
    validated, with_parameters, guessed, schema = recovered
    later = _build_problems(validated, with_parameters=with_parameters, skip=guessed)
    shown = {(d.location, d.key, d.message) for d in schema}
    later = [d for d in later if (d.location, d.key, d.message) not in shown]
    if later and guessed:
        schema = [replace(d, message=f"{d.message} (the checks below read it as "
                                     f"{guessed[key_path(d.key)[:-1]]!r})")
                  if key_path(d.key)[:-1] in guessed else d for d in schema]
    return schema + later


def _build_problems(validated: LoadedFile, *, with_parameters: bool,
                    skip: Any) -> list[Diagnostic]:
    """The problems of building ``validated``, except those under a path in ``skip``.

    The build checks the parameter sets last, after the sections: when every problem
    is in a section, the model is built once more without those sections, so that the
    problems of the parameter sets are reported too."""
    def keep(found: list[Diagnostic]) -> list[Diagnostic]:
        return [d for d in found if not any(key_path(d.key)[:len(p)] == p for p in skip)]

    try:
        sections.build_model(validated, with_parameters=with_parameters)
    except FileError as exc:
        found = list(exc.diagnostics)
    else:
        return []
    keys = {section.key for section in sections.SECTIONS}
    tops = {key_path(d.key)[:1] for d in found}
    if not with_parameters or not validated.data.get("parameters") or \
            not all(top and top[0] in keys for top in tops):
        return keep(found)
    data = {k: v for k, v in validated.data.items() if k not in keys}
    try:
        sections.build_model(sections.validate(LoadedFile(
            validated.path, data, validated.locations, None, validated.included,
            validated.texts)), with_parameters=True)
    except FileError as exc:
        found += [d for d in exc.diagnostics if d not in found]
    return keep(found)


def _recover(loaded: LoadedFile, schema: list[Diagnostic]
             ) -> tuple[LoadedFile, bool, dict[KeyPath, str], list[Diagnostic]] | None:
    """The file with what failed the schema left out or read as its close match, if
    it then passes the schema, else None; also whether to load parameter values, the
    components read as another type (path -> type) and the schema problems."""
    from brim_cli.core import REGISTRY

    data = copy.deepcopy(loaded.data)
    keys = {section.key for section in sections.SECTIONS}
    dropped: set[str] = set()
    guessed: dict[KeyPath, str] = {}
    for diagnostic in schema:
        path = key_path(diagnostic.key)
        if not path:
            return None
        if path[0] in keys or path[0] in DROPPABLE:
            dropped.add(path[0])
            continue
        entry = _entry(data, path[:-1]) if path[0] == "model" and path[-1] == "type" \
            else None
        given = entry.get("type") if isinstance(entry, dict) else None
        fits = [c.__name__ for c in _fitting(data, path[:-1])]
        close = difflib.get_close_matches(given, fits, n=2, cutoff=0.6) \
            if isinstance(given, str) and given not in REGISTRY else []
        if len(close) != 1:
            return None
        entry["type"] = close[0]
        guessed[path[:-1]] = close[0]
    for key, needs in READS.items():
        if dropped & set(needs):
            dropped.add(key)
    for key in dropped:
        data.pop(key, None)
    try:
        validated = sections.validate(LoadedFile(loaded.path, data, loaded.locations, None,
                                                 loaded.included, loaded.texts))
    except FileError:
        return None
    return validated, "parameters" not in dropped, guessed, schema


def _fitting(data: Any, path: KeyPath) -> list[type]:
    """The component types that fit the entry at ``path`` of the model."""
    from brim_cli.core import REGISTRY

    if path == ("model",):
        return REGISTRY.models
    parent_path = path[:-2] if len(path) > 2 and path[-2] == "load_groups" else path[:-1]
    parent = _entry(data, parent_path)
    kind = parent.get("type") if isinstance(parent, dict) else None
    if not isinstance(kind, str) or kind not in REGISTRY:
        return []
    owner = REGISTRY.get(kind)
    if parent_path != path[:-1]:
        return REGISTRY.load_groups_for(owner)
    slot = owner.slots().get(path[-1]) if hasattr(owner, "slots") else None
    return REGISTRY.candidates(slot) if slot is not None else []


def _entry(data: Any, path: KeyPath) -> Any:
    for part in path:
        try:
            data = data[part]
        except (KeyError, IndexError, TypeError):
            return None
    return data
