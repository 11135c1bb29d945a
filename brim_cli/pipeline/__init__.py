"""The pipeline: the one place that turns a model file into its model.

`open_model` gives every command its `ModelArtifact`, from the file's prepared
record or from a full build; `build` and `derive` are the two halves of the full
build, for the commands that report between them. `brim_cli.pipeline.sections`
composes every feature's section of the model file (`SECTIONS`) and gives the
model-file functions with them (`load_model_file`, `validate`, `build_model`,
`derivation_key`, `json_schema`). `diagnose` gives every problem of a file, of
every phase that can still run (``brim validate``).
"""

from brim_cli.pipeline.diagnostics import diagnose
from brim_cli.pipeline.model import Need, build, derive, open_model, remember
from brim_cli.pipeline.sections import (
    SECTIONS, build_model, derivation_key, json_schema, json_schema_text, load_model_file,
    validate)

__all__ = ["SECTIONS", "Need", "build", "build_model", "derivation_key", "derive", "diagnose",
           "json_schema", "json_schema_text", "load_model_file", "open_model", "remember",
           "validate"]
