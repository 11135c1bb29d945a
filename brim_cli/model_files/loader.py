"""Loading a model file: read, resolve includes, validate against the data model.

Every problem found is reported together, each as a `Diagnostic` with the
file, line, column and key it belongs to; pydantic's error locations are
mapped back onto the file's keys (the tags of discriminated unions removed).
"""

from __future__ import annotations

import difflib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from brim_cli import limits
from brim_cli.core import REGISTRY
from brim_cli.model_files.sections import Section
from brim_cli.model_files.sources import (
    Diagnostic, Document, FileError, KeyPath, LoadedFile, Location, format_path, locate,
    read_document)

__all__ = ["LoadedFile", "load_model_file", "read_model_file", "suggest", "validate"]

MAX_DIAGNOSTICS = 200
"""Validation problems reported for one file (the rest are counted)."""
LIST_HINT = "('brim list-components' lists the components and their slots)"


def suggest(name: str, choices: Any) -> str:
    """``"; did you mean 'x'?"`` for a close match, else ``""``."""
    close = difflib.get_close_matches(str(name), [str(c) for c in choices], n=2, cutoff=0.6)
    return f"; did you mean {' or '.join(map(repr, close))}?" if close else ""


def _resolve_includes(document: Document, data: Any, path: KeyPath, locations: dict,
                      stack: list[Path], problems: list[Diagnostic], included: list[Path],
                      texts: dict, local: KeyPath | None = None,
                      via: tuple[Location, str] | None = None) -> Any:
    """Replace ``{file: other}`` entries under ``model`` by the other file's model.

    ``path`` is the key path in the merged data, ``local`` the same place in
    ``document`` (they differ inside an included file): problems with an include are
    reported at its ``file:`` key in the file that includes. ``via`` is the include
    of the file the user gave that leads here: a problem deeper down is reported
    there, naming where it is, so the user's own file always says where to look.
    """
    local = path if local is None else local
    if isinstance(data, dict):
        if set(data) == {"file"} and path[:1] == ("model",) and len(path) > 1:
            where = document.locate((*local, "file"))
            key = format_path((*path, "file"))
            outer = via or (where, key)

            def problem(message: str) -> None:
                if via is None:
                    problems.append(Diagnostic(where, key, message))
                else:
                    problems.append(Diagnostic(via[0], via[1], f"{message} (at {where}, "
                                                                "in an included file)"))

            if not isinstance(data["file"], str) or not data["file"].strip():
                problem("an include names a model file: {file: other.yaml}")
                return None
            if len(stack) > limits.MAX_INCLUDE_DEPTH:
                problem(f"includes nested more than {limits.MAX_INCLUDE_DEPTH} deep")
                return None
            try:
                target = (Path(document.path).parent / data["file"]).resolve()
            except (OSError, RuntimeError, ValueError) as exc:  # e.g. a symlink loop
                problem(f"cannot use included file {data['file']}: {exc}")
                return None
            if target in stack:
                chain = " -> ".join(p.name for p in [*stack[stack.index(target):], target])
                problem(f"include cycle: {chain}")
                return None
            try:
                other = read_document(target)
            except OSError as exc:
                problem(f"cannot read included file {data['file']}: {exc.strerror or exc}")
                return None
            except FileError as exc:
                first = exc.diagnostics[0]
                problem(f"included file {data['file']} cannot be used: {first.key}: "
                        f"{first.message} (at {first.location})")
                problems.extend(exc.diagnostics)
                return None
            included.append(target)
            if not isinstance(other.data, dict) or "model" not in other.data:
                problem(f"included file {data['file']} is not a model file: it has no "
                        "'model' key")
                return None
            for key_path, location in other.locations.items():
                if key_path[:1] == ("model",):
                    locations[(*path, *key_path[1:])] = location
            for key_path, text in other.texts.items():
                if key_path[:1] == ("model",):
                    texts[(*path, *key_path[1:])] = text
            return _resolve_includes(other, other.data["model"], path, locations,
                                     [*stack, target], problems, included, texts, ("model",),
                                     outer)
        return {k: _resolve_includes(document, v, (*path, k), locations, stack, problems,
                                     included, texts, (*local, k), via)
                for k, v in data.items()}
    if isinstance(data, list):
        return [_resolve_includes(document, v, (*path, i), locations, stack, problems, included,
                                  texts, (*local, i), via)
                for i, v in enumerate(data)]
    return data


_GONE = object()


def _data_path(data: Any, loc: tuple[Any, ...], missing: bool = False) -> KeyPath:
    """The key path of a pydantic error location, without union tags."""
    path: list[Any] = []
    current = data
    for i, part in enumerate(loc):
        if isinstance(current, dict):
            rest = loc[i + 1:]
            # A tag can share its name with a key ({bicycle: Browser, include_rider: x} is
            # the union member "bicycle"): a key holding a scalar cannot be descended into,
            # so when a name of the location follows that is a key here, this is the tag.
            is_tag = part in current and not isinstance(current[part], dict | list) and \
                bool(rest) and rest[0] in current
            if part in current and not is_tag:
                path.append(part)
                current = current[part]
            elif missing and i == len(loc) - 1:
                path.append(part)  # the missing key itself
            # otherwise a union tag (the 'type' value or a model name): skip it
        elif isinstance(current, list) and isinstance(part, int) and part < len(current):
            path.append(part)
            current = current[part]
        elif current is _GONE or (isinstance(current, list) and isinstance(part, int)):
            path.append(part)
            current = _GONE
        # else: below a scalar or a list, a name is a member of a union (int, str ...)
    return tuple(path)


def _schema_version() -> int:
    from brim_cli.model_files.schema import SCHEMA_VERSION  # pydantic: only when needed

    return SCHEMA_VERSION


def _entry_fields(data: Any, path: KeyPath, sections: Sequence[Section]) -> list[str] | None:
    """Allowed keys of the mapping at ``path`` (component entries and the top level)."""
    from brim_cli.model_files.schema import entry_model, model_file_class

    if not path:
        return list(model_file_class(sections).model_fields)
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


def _yaml_reading(text: str, value: Any) -> str:
    if isinstance(value, bool):
        if text.lower() == str(value).lower():
            return f"YAML reads {text} as a boolean"
        return f"YAML reads {text} as {str(value).lower()} (a boolean)"
    if value is None:
        return f"YAML reads {text or 'an empty value'} as null (no value)"
    return f"YAML reads {text} as a number"


def _message(error: dict[str, Any], data: Any, path: KeyPath, sections: Sequence[Section],
             texts: dict[KeyPath, str] | None = None) -> str:
    message = _plain_message(error, data, path, sections)
    text = (texts or {}).get(path)
    value = error.get("input")
    if error["type"] in ("float_type", "int_type", "float_parsing", "int_parsing") and \
            isinstance(value, str):
        return f"expected a number, not the text {value[:40]!r}"
    type_error = error["type"].endswith("_type") or error["type"] in (
        "string_pattern_mismatch", "literal_error", "union_tag_invalid")
    if value is None and "(null)" in message:
        return message
    if text is not None and type_error and not isinstance(value, str | dict | list):
        reading = _yaml_reading(text, error.get("input"))
        if error["type"] in ("string_type", "string_pattern_mismatch", "literal_error") or \
                "str" in error["type"]:
            return f"{message}: {reading}; quote it ('{text}') to mean the text"
        return f"{message}: {reading}"
    return message


def _describe_input(value: Any) -> str:
    if value is None:
        return "nothing (null)"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, str):
        return f"the text {value[:40]!r}"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "a mapping"
    return repr(value)[:40]


def _plain_message(error: dict[str, Any], data: Any, path: KeyPath,
                   sections: Sequence[Section]) -> str:
    kind, ctx = error["type"], error.get("ctx") or {}
    for section in sections:
        if section.message is not None and path[:1] == (section.key,):
            message = section.message(kind, ctx, path)
            if message is not None:
                return message
    if kind in ("union_tag_invalid", "union_tag_not_found") and path[:1] != ("model",):
        expected = [t.strip(" '") for t in str(ctx.get("expected_tags", "")).split(",")]
        if kind == "union_tag_not_found":
            return "missing key 'type'"
        return (f"unknown type {ctx.get('tag')!r}{suggest(ctx.get('tag'), expected)} "
                f"(types here: {', '.join(expected)})")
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
        allowed = _entry_fields(data, path[:-1], sections) or []
        hint = suggest(key, allowed)
        listing = f" (allowed keys: {', '.join(allowed)})" if allowed else ""
        return f"unknown key {key!r}{hint}{listing}"
    if kind == "missing":
        return f"missing required key {path[-1]!r}" if path else "missing required key"
    if kind == "string_pattern_mismatch" and path and path[-1] in ("name", "symbol") or \
            kind == "string_pattern_mismatch" and len(path) > 1 and path[-2] in (
                "q_dependent", "u_dependent"):
        return (f"{error.get('input')!r} is not a valid name: use letters, digits and "
                "underscores, not starting with a digit or with two underscores")
    if kind == "literal_error" and path == ("schema_version",):
        return f"schema_version must be {_schema_version()}, not {error.get('input')!r}"
    if kind in ("model_type", "dict_type", "model_attributes_type", "list_type",
                "tuple_type"):
        what = "a mapping (key: value)" if kind != "list_type" and kind != "tuple_type" \
            else "a list"
        return f"expected {what}, not {_describe_input(error.get('input'))}"
    if kind == "too_long" and ctx.get("max_length") == limits.MAX_ITEMS:
        return (f"{ctx.get('actual_length')} entries, more than the limit of "
                f"{ctx.get('max_length')} for one list or mapping of a model file")
    if kind == "too_long":
        return f"expected at most {ctx.get('max_length')} entries, not {ctx.get('actual_length')}"
    if kind == "value_error":
        return error["msg"].removeprefix("Value error, ")
    return error["msg"]


_EXPECTED = {"int_type": "an integer", "float_type": "a number", "finite_number": "a number",
             "string_type": "text", "bool_type": "true or false", "list_type": "a list",
             "dict_type": "a mapping", "model_type": "a mapping", "model_attributes_type":
             "a mapping", "tuple_type": "a list"}


def load_model_file(path: str | Path, sections: Sequence[Section]) -> LoadedFile:
    """Read, resolve includes and validate a model file with the feature ``sections``
    (`brim_cli.model_files.sections`).

    Raises
    ------
    FileError
        With every problem found, located.
    OSError
        If the file itself cannot be read.
    """
    return validate(read_model_file(path), sections)


def read_model_file(path: str | Path) -> LoadedFile:
    """Read a model file and resolve its includes, without the schema (``model`` None).

    What the commands record of a file that went through
    (`brim_cli.model_files.prepared`) is keyed by this data, so a recorded run
    needs no schema; every other use passes it through `validate` first. Raises
    as `load_model_file`.
    """
    path = Path(path)
    document = read_document(path)
    if not isinstance(document.data, dict):
        raise FileError([Diagnostic(Location(str(path)), "(file)",
                                    "a model file is a mapping with 'schema_version' and "
                                    "'model'")])
    problems: list[Diagnostic] = []
    version = document.data.get("schema_version")
    if isinstance(version, bool | float):
        problems.append(document.diagnostic(("schema_version",), (
            f"schema_version must be {_schema_version()}, not "
            f"{document.texts.get(('schema_version',), repr(version))}")))
    locations = dict(document.locations)
    texts = dict(document.texts)
    included: list[Path] = []
    data = _resolve_includes(document, document.data, (), locations, [path.resolve()],
                             problems, included, texts)
    if problems:
        raise FileError(problems)
    return LoadedFile(path, data, locations, None, included, texts)


def validate(loaded: LoadedFile, sections: Sequence[Section]) -> LoadedFile:
    """``loaded`` validated against the schema with the feature ``sections`` (its
    ``model`` set). A key of no section is an unknown key.

    Raises
    ------
    FileError
        With every problem found, located.
    """
    from pydantic import ValidationError

    from brim_cli.model_files.schema import model_file_class

    if loaded.model is not None:
        return loaded
    path, data, locations, texts = loaded.path, loaded.data, loaded.locations, loaded.texts
    try:
        model = model_file_class(sections).model_validate(data)
    except ValidationError as exc:
        diagnostics = []
        seen: set[tuple[KeyPath, str]] = set()
        errors = exc.errors()
        shown = errors[:MAX_DIAGNOSTICS]
        paths = [_data_path(data, tuple(e["loc"]), e["type"] == "missing") for e in shown]
        expected: dict[KeyPath, list[str]] = {}
        for error, key_path in zip(shown, paths):
            if len(error["loc"]) > len(key_path) and error["type"] in _EXPECTED:
                expected.setdefault(key_path, []).append(_EXPECTED[error["type"]])
        for error, key_path in zip(shown, paths):
            message = _message(error, data, key_path, sections, texts)
            kinds = list(dict.fromkeys(expected.get(key_path, [])))
            if len(kinds) > 1:  # a value that fits none of a union's members
                value = error.get("input")
                if {"an integer", "a number", "text"} <= set(kinds):
                    kinds = ["a number or an expression"]
                shown = texts.get(key_path, repr(value))
                message = f"expected {' or '.join(kinds)}, not {shown}"[:300]
                if key_path in texts:
                    message += f" ({_yaml_reading(texts[key_path], value)})"
            if (key_path, message) in seen:
                continue
            seen.add((key_path, message))
            if error["type"] == "union_tag_invalid" and (*key_path, "type") in locations:
                key_path = (*key_path, "type")
            where = locate(locations, key_path, str(path))
            diagnostics.append(Diagnostic(where, format_path(key_path), message))
        if len(errors) > len(shown):
            diagnostics.append(Diagnostic(Location(str(path)), "(file)", (
                f"{len(errors) - len(shown)} more problems not shown (the first "
                f"{MAX_DIAGNOSTICS} are)")))
        raise FileError(diagnostics) from None
    return LoadedFile(path, data, locations, model, loaded.included, texts)
