"""The pipeline: from a model file to what the commands need (above the features).

`brim_cli.pipeline.sections` registers every feature's section of the model file.
"""

from brim_cli.pipeline.sections import (
    SECTIONS, build_model, derivation_key, json_schema, json_schema_text, load_model_file,
    validate)

__all__ = ["SECTIONS", "build_model", "derivation_key", "json_schema", "json_schema_text",
           "load_model_file", "validate"]
