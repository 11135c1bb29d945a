"""The model file with every feature's section: the one place that names them.

`brim_cli.model_files` reads, validates and builds the model only; each feature
owns its section (`brim_cli.model_files.sections.Section`). `SECTIONS` registers
them, in the order of the file's schema, and the functions here are the model-file
functions with these sections, for the callers that do not choose sections.

Examples
--------
>>> from brim_cli.pipeline.sections import SECTIONS
>>> [section.key for section in SECTIONS]
['simulation', 'sweep', 'optimization']
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from brim_cli.optimal_control.section import SECTION as OPTIMIZATION
from brim_cli.simulation.section import SECTION as SIMULATION
from brim_cli.sweeps.section import SECTION as SWEEP

if TYPE_CHECKING:  # pragma: no cover - annotations only
    from brim_cli.model_files.build import BuiltModel
    from brim_cli.model_files.loader import LoadedFile

__all__ = ["SECTIONS", "build_model", "derivation_key", "json_schema", "json_schema_text",
           "load_model_file", "validate"]

SECTIONS = (SIMULATION, SWEEP, OPTIMIZATION)
"""Every feature's section of a model file, in the schema's order."""


def load_model_file(path: str | Path) -> LoadedFile:
    """Read, resolve includes and validate a model file (every section).

    Raises
    ------
    FileError
        With every problem found, located.
    OSError
        If the file itself cannot be read.
    """
    from brim_cli.model_files import loader

    return loader.load_model_file(path, SECTIONS)


def validate(loaded: LoadedFile) -> LoadedFile:
    """A read model file validated against the schema with every section.

    Raises
    ------
    FileError
        With every problem found, located.
    """
    from brim_cli.model_files import loader

    return loader.validate(loaded, SECTIONS)


def build_model(loaded: LoadedFile, with_parameters: bool = True) -> BuiltModel:
    """The model of a validated file, built, with every section checked against it.

    Raises
    ------
    FileError
        With every problem of the first stage that has any.
    """
    from brim_cli.model_files import build

    return build.build_model(loaded, SECTIONS, with_parameters=with_parameters)


def derivation_key(data: dict[str, Any]) -> str:
    """The key of the equations of a file's data, without the sections that do not
    affect them (all three today)."""
    from brim_cli.model_files import derive

    return derive.derivation_key(data, SECTIONS)


def json_schema() -> dict[str, Any]:
    """The JSON Schema of model files."""
    from brim_cli.model_files import schema

    return schema.json_schema(SECTIONS)


def json_schema_text() -> str:
    """The JSON Schema as committed in ``schemas/brim-model.schema.json``."""
    from brim_cli.model_files import schema

    return schema.json_schema_text(SECTIONS)
