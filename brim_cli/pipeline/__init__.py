"""The pipeline: the one place that turns a model file into its model.

`open_model` gives every command its `ModelArtifact`, from the file's prepared
record or from a full build; `build` and `derive` are the two halves of the full
build, for the commands that report between them.
"""

from brim_cli.pipeline.model import Need, build, derive, open_model, remember

__all__ = ["Need", "build", "derive", "open_model", "remember"]
