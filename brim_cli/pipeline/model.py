"""The one place that turns a model file into its model.

Every command asks `open_model` for a `ModelArtifact` and says what it needs
of it; `open_model` alone chooses how to make it:

* ``need="motion"`` (``brim eig``), ``"simulation"`` (``brim sweep``, ``brim
  simulate --no-animation``) and ``"drawing"`` (``brim simulate``): a file whose
  inputs went through the same command before without a problem is read from its
  prepared record (`brim_cli.model_files.prepared`): no symbolic model, no schema
  validation (the record's key holds the whole file);
* otherwise, and with ``need="symbolic"`` (``derive``, ``check``, ``linearize``,
  ``optimize``), the file is validated, its model built (`build`) and its equations
  derived, from the derivation cache when there (`derive`).

A model made by the full path for a need that a record can serve is recorded
by `remember`, which a command calls once its run has gone through: only
successes are recorded.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import Literal

# modules, not their functions: what a test patches in a module is what runs here
from brim_cli.model_files import derive as derivation
from brim_cli.model_files import loader, prepared
from brim_cli.model_files.artifact import ModelArtifact
from brim_cli.model_files.build import BuiltModel
from brim_cli.model_files.loader import LoadedFile
from brim_cli.pipeline import sections
from brim_cli.store import DERIVATIONS, PREPARED

__all__ = ["Need", "build", "derive", "open_model", "remember"]

Need = Literal["symbolic", "motion", "simulation", "drawing"]
"""What a command needs of a model: the symbolic model itself, or what a prepared
record holds (the upright motion; the simulation's values and descriptions; and the
animation's drawing)."""

_RECORDED: tuple[Need, ...] = ("motion", "simulation", "drawing")


def build(file: str | Path | LoadedFile, *, with_parameters: bool = True) -> BuiltModel:
    """Validate a model file (a path, or a file read but not yet validated) with every
    section, and build its model with every section checked against it.

    Raises
    ------
    FileError
        With every problem of the first stage that has any, located in the file.
    OSError
        When the file (or one it includes) cannot be read.
    """
    loaded = loader.read_model_file(file) if not isinstance(file, LoadedFile) else file
    return sections.build_model(sections.validate(loaded), with_parameters=with_parameters)


def derive(built: BuiltModel, *, use_cache: bool = True,
           progress: Callable[[str], None] | None = None) -> ModelArtifact:
    """The model of a built file: its equations derived, or read from the cache."""
    return derivation.derive(built, use_cache=use_cache, progress=progress)


def open_model(file: str | Path | LoadedFile, *, need: Need = "symbolic",
               use_cache: bool = True, progress: Callable[[str], None] | None = None,
               detail: Callable[[str], None] | None = None) -> ModelArtifact:
    """A model file's model: from its prepared record where ``need`` allows and one is
    there, else built and derived.

    Parameters
    ----------
    file : path or LoadedFile
        The model file, or the file as read (`loader.read_model_file`), not yet validated.
    need : {"symbolic", "motion", "simulation", "drawing"}
        What the command reads of the model (see the module's docstring).
    use_cache : bool
        False: no record is read or written, and the equations are derived again.
    progress : callable, optional
        Called with short messages about the phases.
    detail : callable, optional
        Called with more detail: which record or cache entry was read or missed, and
        how long each phase took (``brim --verbose``).

    Raises
    ------
    FileError
        For every problem of the file, located.
    OSError
        When the file cannot be read.
    """
    say = progress or (lambda message: None)
    tell = detail or (lambda message: None)
    start = time.perf_counter()
    loaded = loader.read_model_file(file) if not isinstance(file, LoadedFile) else file
    tell(f"read {loaded.path} ({time.perf_counter() - start:.3f} s)")
    recordable = use_cache and need in _RECORDED
    if recordable:
        start = time.perf_counter()
        model = prepared.read_prepared(loaded, sections.SECTIONS, simulation=need != "motion",
                                       drawing=need == "drawing")
        if model is not None:
            model.timings["restore"] = time.perf_counter() - start
            tell(f"prepared record: hit, store {PREPARED.name} in {PREPARED.folder()} "
                 f"({model.timings['restore']:.3f} s)")
            say(f"equations of motion from the cache ({DERIVATIONS.path(key=model.key)})")
            return model
        tell(f"prepared record: miss (store {PREPARED.name} in {PREPARED.folder()}); "
             "building the model")
    elif not use_cache:
        tell("cache not used (--no-cache): building and deriving the model")
    start = time.perf_counter()
    built = build(loaded)
    tell(f"validated and built the model ({time.perf_counter() - start:.2f} s)")
    start = time.perf_counter()
    model = derive(built, use_cache=use_cache, progress=progress)
    tell(f"derivations: {'hit' if model.from_cache else 'miss'}, store {DERIVATIONS.name} "
         f"entry {DERIVATIONS.path(key=model.key)} ({time.perf_counter() - start:.2f} s)")
    if recordable:
        # taken now: a run may change the file's data afterwards (--duration)
        model.record_key = prepared.record_key(model.file, model.key)
        model.record_simulation = need != "motion"
    return model


def remember(model: ModelArtifact) -> None:
    """Record a model that `open_model` built for a need a record can serve, once the
    command's run has gone through without a problem (best effort, never an error)."""
    prepared.write_prepared(model)
