"""Model files: YAML or TOML descriptions of models, validated and built.

`load_model_file` reads and validates a file, `build_model` turns it into a
defined model with its System and parameter values.
"""

from brim_cli.model_files.build import BuiltModel, build_model
from brim_cli.model_files.expressions import ExpressionError, parse_expression
from brim_cli.model_files.loader import LoadedFile, load_model_file
from brim_cli.model_files.schema import SCHEMA_VERSION, json_schema, json_schema_text
from brim_cli.model_files.sources import Diagnostic, FileError, Location

__all__ = ["SCHEMA_VERSION", "BuiltModel", "Diagnostic", "ExpressionError", "FileError",
           "LoadedFile", "Location", "build_model", "json_schema", "json_schema_text",
           "load_model_file", "parse_expression"]
