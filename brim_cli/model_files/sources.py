"""Reading model files (YAML or TOML) with the location of every key.

YAML is composed with PyYAML's safe loader into nodes, and the nodes are
converted by hand, recording the line and column of each key; any tag other
than the standard scalar, sequence and mapping tags (``!!python/object`` ...)
is an error, so no YAML feature can construct an object. TOML is read with
``tomllib``; its keys are located by scanning the text.
"""

from __future__ import annotations

import errno
import math
import os
import re
import stat
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from brim_cli import limits

__all__ = ["Diagnostic", "Document", "FileError", "LoadedFile", "Location", "NotRegularFileError",
           "format_path", "locate", "read_document", "read_text"]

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
    texts: dict[KeyPath, str] = field(default_factory=dict)
    """The source text of plain YAML scalars that are not strings (``off``, ``1e3``)."""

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
_MERGE_TAG = "tag:yaml.org,2002:merge"
_NUMBER_TAGS = {"tag:yaml.org,2002:int", "tag:yaml.org,2002:float"}


def _mark(name: str, mark: Any) -> Location:
    return Location(name, mark.line + 1, mark.column + 1) if mark is not None else Location(name)


class _Limit(Exception):
    """A structural limit was passed at ``mark``."""

    def __init__(self, mark: Any, message: str, location: Location | None = None) -> None:
        super().__init__(message)
        self.mark = mark
        self.message = message
        self.location = location


@dataclass
class _Alias:
    """What an alias (``*name``) stands for, and where the alias itself is."""

    node: Any
    mark: Any
    anchor: str


class _Limits(yaml.composer.Composer):
    """PyYAML's composer with limits on nesting and aliases, and the safe resolver.

    Aliases are kept as `_Alias` wrappers so that problems inside an aliased value are
    reported at the alias, and dates stay text (no implicit timestamps).
    """

    yaml_implicit_resolvers = {
        first: [(tag, regexp) for tag, regexp in resolvers
                if tag != "tag:yaml.org,2002:timestamp"]
        for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()}

    for _first in "-+0123456789.":
        # YAML 1.2 reads 1e-3 as a number (YAML 1.1 only with a dot, 1.0e-3), as people do
        yaml_implicit_resolvers.setdefault(_first, []).append((
            "tag:yaml.org,2002:float",
            re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$")))
    del _first

    def _start_counting(self) -> None:
        self.depth = 0
        self.aliases = 0
        self.nodes = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        event = self.peek_event()
        self.depth += 1
        try:
            if self.depth > limits.MAX_DEPTH:
                raise _Limit(event.start_mark, f"nested more than {limits.MAX_DEPTH} levels "
                             "deep (mappings and lists within each other)")
            if isinstance(event, yaml.AliasEvent):
                self.aliases += 1
                if self.aliases > limits.MAX_ALIASES:
                    raise _Limit(event.start_mark, f"more than {limits.MAX_ALIASES} YAML "
                                 "aliases (*name) in one file")
                return _Alias(super().compose_node(parent, index), event.start_mark,
                              event.anchor)
            self.nodes += 1
            if self.nodes > limits.MAX_VALUES:
                raise _Limit(event.start_mark, f"more than {limits.MAX_VALUES} values in "
                             "one file")
            return super().compose_node(parent, index)
        finally:
            self.depth -= 1


class _PythonLoader(_Limits, yaml.SafeLoader):
    def __init__(self, text: str) -> None:
        yaml.SafeLoader.__init__(self, text)
        self._start_counting()


try:
    from yaml._yaml import CParser
except ImportError:  # pragma: no cover - PyYAML without libyaml
    _Loader: Any = _PythonLoader
else:
    class _Loader(_Limits, yaml.constructor.SafeConstructor, yaml.resolver.Resolver,
                  CParser):
        """libyaml's scanner and parser (ten times faster) with the composer above."""

        def __init__(self, text: str) -> None:
            CParser.__init__(self, text)
            yaml.constructor.SafeConstructor.__init__(self)
            yaml.resolver.Resolver.__init__(self)
            yaml.composer.Composer.__init__(self)
            self._start_counting()


def _scalar_problem(value: Any, text: str, language: str = "YAML") -> str | None:
    if isinstance(value, float) and not math.isfinite(value):
        return (f"{text!r} is not a finite number ({language} reads it as {value}); numbers "
                "in a model file must be finite")
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 1000:
        return "integer too large (more than 300 digits)"
    return None


def _text_problem(text: str) -> str | None:
    """Text must be printable: no control characters (they can rewrite a terminal) or
    lone surrogates (they cannot be written out)."""
    for char in text:
        if (char < " " and char not in "\t\n\r") or char == "\x7f" or \
                "\ud800" <= char <= "\udfff":
            return (f"the text contains the character {char!r}, which is not printable "
                    "(a control character or a lone surrogate)")
    return None


def _read_yaml(name: str, text: str) -> Document:
    try:
        loader = _Loader(text)  # the reader checks the characters at once
    except yaml.reader.ReaderError as exc:
        character = chr(exc.character) if isinstance(exc.character, int) else exc.character
        raise FileError([Diagnostic(_offset_location(name, text, exc.position), "(file)",
                                    f"character {character!r} is not allowed in a YAML "
                                    "file")]) from None
    try:
        try:
            root = loader.get_single_node()
        except _Limit as exc:
            raise FileError([Diagnostic(_mark(name, exc.mark), "(file)", exc.message)]) \
                from None
        except yaml.MarkedYAMLError as exc:
            mark = exc.problem_mark or exc.context_mark
            where = _mark(name, mark)
            problem = exc.problem or str(exc)
            context = (exc.context or "").strip()
            if "maximum nesting depth" in problem:
                # libyaml (PyYAML >= 6.0.5) stops deep nesting itself, before our limit
                # sees it: the same limit, in our words
                raise FileError([Diagnostic(where, "(file)", f"nested more than "
                                            f"{limits.MAX_DEPTH} levels deep: flatten the "
                                            "file")]) from None
            if context.startswith("found duplicate anchor") and exc.context_mark is not None:
                problem = (f"{context.split(';')[0]} (first at line "
                           f"{exc.context_mark.line + 1}): give each anchor its own name")
            elif context and context != problem and not context.startswith("while "):
                problem = f"{problem} ({context})"
            lines = text.splitlines()
            if mark is not None and mark.line < len(lines) and \
                    lines[mark.line][mark.column:mark.column + 1] == "\t":
                problem += " (a tab: YAML indents with spaces)"
            raise FileError([Diagnostic(where, "(file)",
                                        f"YAML syntax error: {problem}")]) from None
        except yaml.reader.ReaderError as exc:
            character = chr(exc.character) if isinstance(exc.character, int) else \
                exc.character
            raise FileError([Diagnostic(_offset_location(name, text, exc.position), "(file)",
                                        f"character {character!r} is not allowed in a YAML "
                                        "file")]) from None
        except yaml.YAMLError as exc:
            raise FileError([Diagnostic(Location(name), "(file)", f"YAML error: {exc}")]) from None
        document = Document(Path(name), None)
        problems: list[Diagnostic] = []
        count = [0]

        def convert(node: Any, path: KeyPath, here: Location | None, inside: tuple) -> Any:
            count[0] += 1
            if count[0] > limits.MAX_VALUES or len(inside) > limits.MAX_DEPTH:
                where = here or _mark(name, getattr(node, "start_mark", None) or node.mark)
                if count[0] > limits.MAX_VALUES:
                    raise _Limit(None, f"the YAML aliases expand to more than "
                                 f"{limits.MAX_VALUES} values (an alias bomb?)", where)
                raise _Limit(None, f"nested more than {limits.MAX_DEPTH} levels deep "
                             "(aliases expanded)", where)
            if isinstance(node, _Alias):
                if any(node.node is outer for outer in inside):
                    problems.append(Diagnostic(
                        here or _mark(name, node.mark), format_path(path),
                        f"alias *{node.anchor} refers to a value that contains it (a "
                        "recursive alias)"))
                    return None
                return convert(node.node, path, here or _mark(name, node.mark), inside)
            at = here or _mark(name, node.start_mark)
            if node.tag not in _STANDARD_TAGS:
                problems.append(Diagnostic(
                    at, format_path(path),
                    f"YAML tag {node.tag!r} is not allowed: model files are plain data"))
                return None
            inside = (*inside, node)
            if isinstance(node, yaml.MappingNode):
                result: dict[str, Any] = {}
                for key_node, value_node in node.value:
                    key_at = here or _mark(name, getattr(key_node, "start_mark", None) or
                                           key_node.mark)
                    if isinstance(key_node, _Alias):
                        key_node = key_node.node
                    if key_node.tag == _MERGE_TAG:
                        problems.append(Diagnostic(
                            key_at, format_path((*path, "<<")),
                            "YAML merge keys ('<<:') are not supported: write the keys out, "
                            "or use an alias for a whole value (key: *anchor)"))
                        continue
                    if not isinstance(key_node, yaml.ScalarNode):
                        problems.append(Diagnostic(key_at, format_path(path),
                                                   "keys must be names, not mappings or lists"))
                        continue
                    key = str(key_node.value)
                    if key in result:
                        problems.append(Diagnostic(key_at, format_path((*path, key)),
                                                   f"duplicate key {key!r}"))
                    document.locations[(*path, key)] = key_at
                    result[key] = convert(value_node, (*path, key), here, inside)
                return result
            if isinstance(node, yaml.SequenceNode):
                items = []
                for i, item in enumerate(node.value):
                    item_node = item.node if isinstance(item, _Alias) else item
                    document.locations[(*path, i)] = here or _mark(
                        name, item.mark if isinstance(item, _Alias) else item_node.start_mark)
                    items.append(convert(item, (*path, i), here, inside))
                return items
            if node.tag in _NUMBER_TAGS and ":" in node.value:
                # YAML 1.1 reads 0:10:0.5 as a base-60 number; YAML 1.2 and people
                # read text (a speed range here).
                return node.value
            try:
                value = loader.construct_object(node, deep=True)
            except (ValueError, OverflowError):
                problems.append(Diagnostic(at, format_path(path),
                                           f"number too large: {node.value[:40]!r}..."))
                return None
            if isinstance(value, str):
                problem = _text_problem(value)
                if problem:
                    problems.append(Diagnostic(at, format_path(path), problem))
                    return None
            else:
                problem = _scalar_problem(value, node.value)
                if problem:
                    problems.append(Diagnostic(at, format_path(path), problem))
                    return None
                if not node.style:  # plain (libyaml says '', PyYAML None)
                    document.texts[path] = node.value
            return value

        document.locations[()] = Location(name)
        try:
            document.data = convert(root, (), None, ()) if root is not None else None
        except _Limit as exc:
            where = exc.location or _mark(name, exc.mark)
            raise FileError([Diagnostic(where, "(file)", exc.message)]) from None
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


def _offset_location(name: str, text: str | bytes, offset: int) -> Location:
    """Line and column of a character (or byte) offset."""
    before = text[:offset]
    newline = "\n" if isinstance(text, str) else b"\n"
    line = before.count(newline) + 1
    return Location(name, line, offset - (before.rfind(newline) + 1) + 1)


def _check_values(document: Document) -> None:
    """Numbers finite and of sane size, nesting within the limit (TOML data)."""
    problems: list[Diagnostic] = []

    def walk(value: Any, path: KeyPath) -> None:
        if len(path) > limits.MAX_DEPTH:
            raise FileError([document.diagnostic(path, f"nested more than "
                                                       f"{limits.MAX_DEPTH} levels deep")])
        if isinstance(value, dict):
            for key, item in value.items():
                walk(item, (*path, key))
        elif isinstance(value, list):
            for i, item in enumerate(value):
                walk(item, (*path, i))
        elif isinstance(value, int | float):
            problem = _scalar_problem(value, str(value), "TOML")
            if problem:
                problems.append(document.diagnostic(path, problem))
        elif isinstance(value, str):
            problem = _text_problem(value)
            if problem:
                problems.append(document.diagnostic(path, problem))
        else:
            problems.append(document.diagnostic(
                path, f"a {type(value).__name__} value is not allowed here; write it as text "
                "in quotes"))

    walk(document.data, ())
    if problems:
        raise FileError(problems)


def _toml_depth_location(name: str, text: str) -> Location:
    """Where brackets first nest deeper than the limit (roughly: strings not skipped)."""
    depth = 0
    for offset, char in enumerate(text):
        depth += char in "[{"
        depth -= char in "]}"
        if depth > limits.MAX_DEPTH:
            return _offset_location(name, text, offset)
    return Location(name)


def _read_toml(name: str, text: str) -> Document:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        match = _TOML_ERROR.search(str(exc))
        where = Location(name, int(match.group(1)), int(match.group(2))) if match else \
            Location(name)
        message = _TOML_ERROR.sub("", str(exc)).strip()
        raise FileError([Diagnostic(where, "(file)", f"TOML syntax error: {message}")]) from None
    except RecursionError:
        raise FileError([Diagnostic(_toml_depth_location(name, text), "(file)",
                                    f"nested more than {limits.MAX_DEPTH} levels deep")]) \
            from None
    except ValueError as exc:  # e.g. an integer with more digits than Python converts
        raise FileError([Diagnostic(Location(name), "(file)",
                                    f"TOML value cannot be read: {exc}")]) from None
    document = Document(Path(name), data, _locate_toml(name, text, data))
    _check_values(document)
    return document


class NotRegularFileError(OSError):
    """A path names a FIFO, device, socket or folder, not an ordinary file."""


_SUFFIXES = (".yaml", ".yml", ".toml")


def read_text(path: str | Path, name: str | None = None) -> str:
    """The text of a UTF-8 file, refusing what could block, exhaust memory or is binary.

    A FIFO, device or socket is refused before it is opened (and the file is opened
    non-blocking in case it changes in between); files larger than
    `limits.max_file_size` are refused unread. A UTF-8 byte-order mark is dropped.

    Raises
    ------
    NotRegularFileError, OSError
        If the file is missing, a folder, not a regular file or unreadable.
    FileError
        If it is too large, binary or not UTF-8 (located where the problem is).
    """
    name = str(path) if name is None else name
    info = os.stat(path)
    limit = limits.max_file_size()

    def check(info: os.stat_result) -> None:
        if stat.S_ISDIR(info.st_mode):
            raise NotRegularFileError(errno.EISDIR, "is a folder, not a file", str(path))
        if not stat.S_ISREG(info.st_mode):
            raise NotRegularFileError(errno.EINVAL, "not a regular file (a FIFO, device or "
                                      "socket); model files must be ordinary files",
                                      str(path))
        if info.st_size > limit:
            raise FileError([Diagnostic(Location(name), "(file)", (
                f"the file has {info.st_size} bytes, more than the limit of {limit} "
                f"(set BRIM_MAX_FILE_SIZE to a larger number of bytes to read it)"))])

    check(info)
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    with os.fdopen(fd, "rb") as stream:
        check(os.fstat(stream.fileno()))
        raw = stream.read(limit + 1)
    if len(raw) > limit:
        raise FileError([Diagnostic(Location(name), "(file)", (
            f"the file has more than {limit} bytes, the limit "
            f"(set BRIM_MAX_FILE_SIZE to a larger number of bytes to read it)"))])
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise FileError([Diagnostic(Location(name), "(file)",
                                    "the file is UTF-16 encoded: save it as UTF-8")])
    if raw.startswith(b"\xef\xbb\xbf"):
        raw = raw[3:]  # a UTF-8 byte-order mark (some Windows editors write one)
    nul = raw.find(b"\0")
    if nul >= 0:
        hint = " (UTF-16?)" if raw[1::2].count(0) > len(raw) // 4 else ""
        raise FileError([Diagnostic(_offset_location(name, raw, nul), "(file)",
                                    f"the file contains a NUL byte: a binary file{hint}, not "
                                    "a UTF-8 text file")])
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise FileError([Diagnostic(_offset_location(name, raw, exc.start), "(file)",
                                    f"not a UTF-8 text file (byte 0x{raw[exc.start]:02x}: "
                                    f"{exc.reason})")]) from None


def read_document(path: str | Path) -> Document:
    """Read a ``.yaml``/``.yml`` or ``.toml`` model file.

    Raises
    ------
    FileError
        For syntax errors, forbidden YAML tags, passed limits and numbers that are not
        finite, with their locations.
    OSError
        If the file cannot be read (`NotRegularFileError` for a FIFO, device or folder).
    """
    path = Path(path)
    name = str(path)
    suffix = path.suffix.lower()
    text = read_text(path)  # first: a folder or FIFO is named as such, whatever its name
    if suffix not in _SUFFIXES:
        raise FileError([Diagnostic(Location(name), "(file)",
                                    "unknown file type: model files end in .yaml, .yml or "
                                    ".toml")])
    try:
        if suffix == ".toml":
            return _read_toml(name, text)
        return _read_yaml(name, text)
    except RecursionError:
        raise FileError([Diagnostic(Location(name), "(file)",
                                    "nested too deeply to read")]) from None


@dataclass
class LoadedFile:
    """A model file: raw data, where each key is, and the validated model (None when
    only read, `brim_cli.model_files.loader.read_model_file`)."""

    path: Path
    data: dict[str, Any]
    locations: dict[KeyPath, Location]
    model: Any  # the schema's pydantic model of the file
    included: list[Path]
    texts: dict[KeyPath, str] = field(default_factory=dict)
    """Source text of plain YAML scalars that are not strings, by key path."""

    def locate(self, path: KeyPath) -> Location:
        """Location of a key path (or its longest located prefix)."""
        return locate(self.locations, path, str(self.path))

    def diagnostic(self, path: KeyPath, message: str) -> Diagnostic:
        """A diagnostic at a key path of the (merged) file."""
        return Diagnostic(self.locate(path), format_path(path), message)
