"""Model files: YAML or TOML descriptions of models, validated and built.

`load_model_file` reads and validates a file, `build_model` turns it into a
defined model with its System and parameter values. Both take the feature
sections of the file (`brim_cli.model_files.sections`); `brim_cli.pipeline`
calls them with every feature's.

The names are imported when first used, so that a command whose file went
through before (`brim_cli.model_files.prepared`) loads neither the schema
(pydantic) nor the model builder.
"""

from importlib import import_module
from typing import Any

_WHERE = {
    "BuiltModel": "build", "build_model": "build",
    "ExpressionError": "expressions", "parse_expression": "expressions",
    "LoadedFile": "loader", "load_model_file": "loader",
    "Section": "sections", "SectionContext": "sections",
    "SCHEMA_VERSION": "schema", "json_schema": "schema", "json_schema_text": "schema",
    "Diagnostic": "sources", "FileError": "sources", "Location": "sources",
}

__all__ = sorted(_WHERE)


def __getattr__(name: str) -> Any:
    if name not in _WHERE:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(import_module(f"{__name__}.{_WHERE[name]}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_WHERE])
