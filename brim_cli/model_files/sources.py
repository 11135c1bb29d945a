"""Reading model files (YAML or TOML) with the location of every key.

YAML is composed with PyYAML's safe loader into nodes, and the nodes are
converted by hand, recording the line and column of each key; any tag other
than the standard scalar, sequence and mapping tags (``!!python/object`` ...)
is an error, so no YAML feature can construct an object. TOML is read with
``tomllib``; its keys are located by scanning the text.
"""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

__all__ = ["Diagnostic", "Document", "FileError", "Location", "format_path", "locate",
           "read_document"]

KeyPath = tuple[str | int, ...]


@dataclass(frozen=True)
class Location:
    """A place in a file (1-based line and column)."""

    file: str
    line: int = 1
    column: int = 1

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


def format_path(path: KeyPath) -> str:
    """``("model", "rear_wheel", "type")`` as ``model.rear_wheel.type``; indices as ``[0]``."""
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text or "(file)"


@dataclass(frozen=True)
class Diagnostic:
    """One problem, with where it is and how to fix it."""

    location: Location
    key: str
    message: str
    severity: str = "error"

    def __str__(self) -> str:
        return f"{self.location}: {self.severity}: {self.key}: {self.message}"

    def to_json(self) -> dict[str, Any]:
        """The diagnostic as a JSON-able mapping."""
        return {"file": self.location.file, "line": self.location.line,
                "column": self.location.column, "severity": self.severity, "key": self.key,
                "message": self.message}


class FileError(Exception):
    """A model file cannot be used; ``diagnostics`` says every reason found."""

    def __init__(self, diagnostics: list[Diagnostic]) -> None:
        self.diagnostics = diagnostics
        super().__init__("\n".join(map(str, diagnostics)))


def locate(locations: dict[KeyPath, Location], path: KeyPath, name: str) -> Location:
    """Location of ``path`` in ``locations``, or of its longest prefix that has one."""
    path = tuple(path)
    while path:
        if path in locations:
            return locations[path]
        path = path[:-1]
    return locations.get((), Location(name))


@dataclass
class Document:
    """The data of a model file and the location of each key path."""

    path: Path
    data: Any
    locations: dict[KeyPath, Location] = field(default_factory=dict)

    @property
    def name(self) -> str:
        """The file name as given."""
        return str(self.path)

    def locate(self, path: KeyPath) -> Location:
        """Location of ``path``, or of its longest prefix that has one."""
        return locate(self.locations, path, self.name)

    def diagnostic(self, path: KeyPath, message: str) -> Diagnostic:
        """A diagnostic at ``path`` of this document."""
        return Diagnostic(self.locate(path), format_path(path), message)


_STANDARD_TAGS = {
    "tag:yaml.org,2002:map", "tag:yaml.org,2002:seq", "tag:yaml.org,2002:str",
    "tag:yaml.org,2002:int", "tag:yaml.org,2002:float", "tag:yaml.org,2002:bool",
    "tag:yaml.org,2002:null",
}


_NUMBER_TAGS = {"tag:yaml.org,2002:int", "tag:yaml.org,2002:float"}


def _mark(name: str, mark: Any) -> Location:
    return Location(name, mark.line + 1, mark.column + 1) if mark is not None else Location(name)


def _read_yaml(name: str, text: str) -> Document:
    loader = yaml.SafeLoader(text)
    try:
        try:
            root = loader.get_single_node()
        except yaml.MarkedYAMLError as exc:
            where = _mark(name, exc.problem_mark or exc.context_mark)
            raise FileError([Diagnostic(where, "(file)",
                                        f"YAML syntax error: {exc.problem or exc}")]) from None
        except yaml.YAMLError as exc:
            raise FileError([Diagnostic(Location(name), "(file)", f"YAML error: {exc}")]) from None
        document = Document(Path(name), None)
        problems: list[Diagnostic] = []

        def convert(node: Any, path: KeyPath) -> Any:
            if node.tag not in _STANDARD_TAGS:
                problems.append(Diagnostic(
                    _mark(name, node.start_mark), format_path(path),
                    f"YAML tag {node.tag!r} is not allowed: model files are plain data"))
                return None
            if isinstance(node, yaml.MappingNode):
                result: dict[str, Any] = {}
                for key_node, value_node in node.value:
                    if not isinstance(key_node, yaml.ScalarNode):
                        problems.append(Diagnostic(_mark(name, key_node.start_mark),
                                                   format_path(path), "keys must be names"))
                        continue
                    key = str(key_node.value)
                    where = _mark(name, key_node.start_mark)
                    if key in result:
                        problems.append(Diagnostic(where, format_path((*path, key)),
                                                   f"duplicate key {key!r}"))
                    document.locations[(*path, key)] = where
                    result[key] = convert(value_node, (*path, key))
                return result
            if isinstance(node, yaml.SequenceNode):
                items = []
                for i, item in enumerate(node.value):
                    document.locations[(*path, i)] = _mark(name, item.start_mark)
                    items.append(convert(item, (*path, i)))
                return items
            if node.tag in _NUMBER_TAGS and ":" in node.value:
                # YAML 1.1 reads 0:10:0.5 as a base-60 number; YAML 1.2 and people
                # read text (a speed range here).
                return node.value
            return loader.construct_object(node, deep=True)

        document.locations[()] = Location(name)
        document.data = convert(root, ()) if root is not None else None
        if problems:
            raise FileError(problems)
        return document
    finally:
        loader.dispose()


_TOML_ERROR = re.compile(r"\(at line (\d+), column (\d+)\)")
_TOML_TABLE = re.compile(r"^\s*(\[\[?)\s*([^\]]+?)\s*\]\]?\s*(#.*)?$")
_TOML_KEY = re.compile(r"^\s*([A-Za-z0-9_.\"' -]+?)\s*=")


def _toml_key_parts(text: str) -> list[str]:
    return [part.strip().strip("\"'") for part in text.split(".")]


def _locate_toml(name: str, text: str, data: Any) -> dict[KeyPath, Location]:
    """Best-effort locations of tables and keys (tomllib does not give them)."""
    locations: dict[KeyPath, Location] = {(): Location(name)}
    current: KeyPath = ()
    array_counts: dict[KeyPath, int] = {}
    for number, line in enumerate(text.splitlines(), start=1):
        table = _TOML_TABLE.match(line)
        if table:
            parts = tuple(_toml_key_parts(table.group(2)))
            if table.group(1) == "[[":
                index = array_counts.get(parts, 0)
                array_counts[parts] = index + 1
                current = (*parts, index)
            else:
                current = parts
            column = line.index("[") + 1
            locations.setdefault(parts, Location(name, number, column))
            locations[current] = Location(name, number, column)
            continue
        key = _TOML_KEY.match(line)
        if key:
            parts = tuple(_toml_key_parts(key.group(1)))
            column = len(line) - len(line.lstrip()) + 1
            locations[(*current, *parts)] = Location(name, number, column)
            # keys of an inline table on the same line
            for inner in re.finditer(r"[{,]\s*([A-Za-z0-9_]+)\s*=", line):
                locations.setdefault((*current, *parts, inner.group(1)),
                                     Location(name, number, inner.start(1) + 1))
    return locations


def _read_toml(name: str, text: str) -> Document:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        match = _TOML_ERROR.search(str(exc))
        where = Location(name, int(match.group(1)), int(match.group(2))) if match else \
            Location(name)
        message = _TOML_ERROR.sub("", str(exc)).strip()
        raise FileError([Diagnostic(where, "(file)", f"TOML syntax error: {message}")]) from None
    return Document(Path(name), data, _locate_toml(name, text, data))


def read_document(path: str | Path) -> Document:
    """Read a ``.yaml``/``.yml`` or ``.toml`` model file.

    Raises
    ------
    FileError
        For syntax errors and forbidden YAML tags, with their locations.
    OSError
        If the file cannot be read.
    """
    path = Path(path)
    name = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise FileError([Diagnostic(Location(name), "(file)", f"not a UTF-8 text file "
                                    f"(byte {exc.start}: {exc.reason})")]) from None
    if path.suffix.lower() == ".toml":
        return _read_toml(name, text)
    if path.suffix.lower() in (".yaml", ".yml"):
        return _read_yaml(name, text)
    raise FileError([Diagnostic(Location(name), "(file)",
                                "unknown file type: model files end in .yaml, .yml or .toml")])
