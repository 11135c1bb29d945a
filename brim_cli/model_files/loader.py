"""Loading a model file: read, resolve includes, validate against the data model.

Every problem found is reported together, each as a `Diagnostic` with the
file, line, column and key it belongs to; pydantic's error locations are
mapped back onto the file's keys (the tags of discriminated unions removed).
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from brim_cli.core import REGISTRY
from brim_cli.model_files.schema import SCHEMA_VERSION, entry_model, model_file_class
from brim_cli.model_files.sources import (
    Diagnostic, Document, FileError, KeyPath, Location, format_path, locate, read_document)

__all__ = ["LoadedFile", "load_model_file", "suggest"]

LIST_HINT = "('brim list-components' lists the components and their slots)"


def suggest(name: str, choices: Any) -> str:
    """``"; did you mean 'x'?"`` for a close match, else ``""``."""
    close = difflib.get_close_matches(str(name), [str(c) for c in choices], n=2, cutoff=0.6)
    return f"; did you mean {' or '.join(map(repr, close))}?" if close else ""


@dataclass
class LoadedFile:
    """A validated model file: raw data, where each key is, and the validated model."""

    path: Path
    data: dict[str, Any]
    locations: dict[KeyPath, Location]
    model: BaseModel
    included: list[Path]

    def locate(self, path: KeyPath) -> Location:
        """Location of a key path (or its longest located prefix)."""
        return locate(self.locations, path, str(self.path))

    def diagnostic(self, path: KeyPath, message: str) -> Diagnostic:
        """A diagnostic at a key path of the (merged) file."""
        return Diagnostic(self.locate(path), format_path(path), message)


def _resolve_includes(document: Document, data: Any, path: KeyPath, locations: dict,
                      stack: list[Path], problems: list[Diagnostic], included: list[Path]
                      ) -> Any:
    """Replace ``{file: other}`` entries under ``model`` by the other file's model."""
    if isinstance(data, dict):
        if set(data) == {"file"} and path[:1] == ("model",) and len(path) > 1:
            target = (Path(document.path).parent / str(data["file"])).resolve()
            where = document.locate(path)
            if target in stack:
                problems.append(Diagnostic(where, format_path(path),
                                           f"include cycle through {data['file']}"))
                return None
            try:
                other = read_document(target)
            except OSError as exc:
                problems.append(Diagnostic(where, format_path(path),
                                           f"cannot read included file {data['file']}: "
                                           f"{exc.strerror or exc}"))
                return None
            except FileError as exc:
                problems.extend(exc.diagnostics)
                return None
            included.append(target)
            if not isinstance(other.data, dict) or "model" not in other.data:
                problems.append(Diagnostic(where, format_path(path),
                                           f"included file {data['file']} has no 'model'"))
                return None
            for key, location in other.locations.items():
                if key[:1] == ("model",):
                    locations[(*path, *key[1:])] = location
            return _resolve_includes(other, other.data["model"], path, locations,
                                     [*stack, target], problems, included)
        return {k: _resolve_includes(document, v, (*path, k), locations, stack, problems,
                                     included) for k, v in data.items()}
    if isinstance(data, list):
        return [_resolve_includes(document, v, (*path, i), locations, stack, problems, included)
                for i, v in enumerate(data)]
    return data


def _data_path(data: Any, loc: tuple[Any, ...], missing: bool = False) -> KeyPath:
    """The key path of a pydantic error location, without union tags."""
    path: list[Any] = []
    current = data
    for i, part in enumerate(loc):
        if isinstance(current, dict):
            if part in current:
                path.append(part)
                current = current[part]
            elif missing and i == len(loc) - 1:
                path.append(part)  # the missing key itself
            # otherwise a union tag (the 'type' value or a model name): skip it
        elif isinstance(current, list) and isinstance(part, int) and part < len(current):
            path.append(part)
            current = current[part]
        else:
            path.append(part)
            current = None
    return tuple(path)


def _entry_fields(data: Any, path: KeyPath) -> list[str] | None:
    """Allowed keys of the mapping at ``path`` (component entries and the top level)."""
    if not path:
        return list(model_file_class().model_fields)
    current = data
    for part in path:
        try:
            current = current[part]
        except (KeyError, IndexError, TypeError):
            return None
    if isinstance(current, dict) and isinstance(current.get("type"), str) and \
            current["type"] in REGISTRY:
        return list(entry_model(REGISTRY.get(current["type"])).model_fields)
    return None


def _message(error: dict[str, Any], data: Any, path: KeyPath) -> str:
    kind, ctx = error["type"], error.get("ctx") or {}
    if kind == "union_tag_invalid":
        tag = ctx.get("tag")
        expected = [t.strip(" '") for t in str(ctx.get("expected_tags", "")).split(",")]
        if tag not in REGISTRY:
            return (f"unknown type {tag!r}{suggest(tag, expected)} (types that fit here: "
                    f"{', '.join(expected)}) {LIST_HINT}")
        return (f"type {tag!r} does not fit here; types that fit: {', '.join(expected)} "
                f"{LIST_HINT}")
    if kind == "union_tag_not_found":
        return f"missing key 'type' {LIST_HINT}"
    if kind == "extra_forbidden":
        key = path[-1] if path else "?"
        allowed = _entry_fields(data, path[:-1]) or []
        hint = suggest(key, allowed)
        listing = f" (allowed keys: {', '.join(allowed)})" if allowed else ""
        return f"unknown key {key!r}{hint}{listing}"
    if kind == "missing":
        return f"missing required key {path[-1]!r}" if path else "missing required key"
    if kind == "string_pattern_mismatch" and path and path[-1] == "name":
        return (f"{error.get('input')!r} is not a valid name: use letters, digits and "
                "underscores, not starting with a digit")
    if kind == "literal_error" and path == ("schema_version",):
        return f"schema_version must be {SCHEMA_VERSION}, not {error.get('input')!r}"
    return error["msg"]


def load_model_file(path: str | Path) -> LoadedFile:
    """Read, resolve includes and validate a model file.

    Raises
    ------
    FileError
        With every problem found, located.
    OSError
        If the file itself cannot be read.
    """
    path = Path(path)
    document = read_document(path)
    if not isinstance(document.data, dict):
        raise FileError([Diagnostic(Location(str(path)), "(file)",
                                    "a model file is a mapping with 'schema_version' and "
                                    "'model'")])
    problems: list[Diagnostic] = []
    locations = dict(document.locations)
    included: list[Path] = []
    data = _resolve_includes(document, document.data, (), locations, [path.resolve()],
                             problems, included)
    if problems:
        raise FileError(problems)
    try:
        model = model_file_class().model_validate(data)
    except ValidationError as exc:
        diagnostics = []
        seen: set[tuple[KeyPath, str]] = set()
        for error in exc.errors():
            key_path = _data_path(data, tuple(error["loc"]), error["type"] == "missing")
            message = _message(error, data, key_path)
            if (key_path, message) in seen:
                continue
            seen.add((key_path, message))
            if error["type"] == "union_tag_invalid" and (*key_path, "type") in locations:
                key_path = (*key_path, "type")
            where = locate(locations, key_path, str(path))
            diagnostics.append(Diagnostic(where, format_path(key_path), message))
        raise FileError(diagnostics) from None
    return LoadedFile(path, data, locations, model, included)
