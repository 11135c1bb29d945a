"""Deriving the equations of motion of a model file, with an on-disk cache.

The cache key is a hash of the validated model (includes resolved; parameter
values, descriptions, the value of gravity and the feature sections that say they
do not change the equations left out, `brim_cli.model_files.sections`), of the versions of
sympy and Python, and of brim_cli's own source code (a hash of its ``.py`` files,
so a changed component or derivation never reads an entry made by older code). An
entry holds the numeric equations (generated code and sizes, see
`brim_cli.dynamics.runtime`) and the exported symbolic forms, so a second run
does no symbolic work. Entries are written atomically.

Entries are the `brim_cli.store.DERIVATIONS` store: ``<cache>/<key>/`` in the
cache folder (`brim_cli.store.cache_root`: ``$BRIM_CACHE_DIR``, else
``$XDG_CACHE_HOME/brim_cli``, else ``~/.cache/brim_cli``).
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from brim_cli import forked
from brim_cli.dynamics import NumericEquationsOfMotion, form_eoms
from brim_cli.model_files.artifact import ModelArtifact
from brim_cli.model_files.build import BuiltModel
from brim_cli.model_files.sections import Section, non_equation_keys
from brim_cli.store import CACHE_FORMAT, DERIVATIONS, versions, write_folder

__all__ = ["CACHE_FORMAT", "cache_key", "derive"]


def cache_key(built: BuiltModel) -> str:
    """Hash of what determines the equations of motion of a model file (built with
    its sections)."""
    return derivation_key(built.file.data, built.sections)


def derivation_key(data: dict[str, Any], sections: Sequence[Section]) -> str:
    """`cache_key` from a loaded file's data, before (or without) building the model;
    the ``sections`` that do not affect the equations are left out."""
    left_out = {"parameters", "description", *non_equation_keys(sections)}
    data = {k: v for k, v in data.items() if k not in left_out}
    if isinstance(data.get("gravity"), dict):
        data["gravity"] = {k: v for k, v in data["gravity"].items() if k != "value"}
    text = json.dumps({"model": data, "versions": versions()}, sort_keys=True,
                      default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _read_cache(folder: Path) -> tuple[dict, dict[str, str]] | None:
    try:
        record = json.loads((folder / "numeric.json").read_text(encoding="utf-8"))
        exports = {p.name: p.read_text(encoding="utf-8") for p in folder.iterdir()
                   if p.name != "numeric.json" and not p.is_dir()}  # prepared/: not an export
        return record, exports
    except (OSError, ValueError):
        return None


def read_numeric(folder: Path) -> dict | None:
    """The numeric equations' record of a cache entry, or None."""
    try:
        return json.loads((folder / "numeric.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def _declared_units(built: BuiltModel, numeric: NumericEquationsOfMotion) -> dict[str, str]:
    """The units the model declares for the symbols of its equations, by name: kept in
    the cache entry, so a run from a prepared record labels its signals the same."""
    return built.units_by_name([*numeric.parameters, *numeric.inputs, *numeric.reactions])


def derive(built: BuiltModel, *, use_cache: bool = True, progress: Any = None
           ) -> ModelArtifact:
    """The numeric equations of a built model, from the cache when possible.

    ``progress`` is called with short messages about the phases.
    """
    from brim_cli.model_files.export import symbolic_exports

    say = progress or (lambda message: None)
    key = cache_key(built)
    folder = DERIVATIONS.path(key=key)
    if use_cache:
        cached = _read_cache(folder)
        if cached is not None:
            record, exports = cached
            start = time.perf_counter()
            numeric = NumericEquationsOfMotion.from_dict(record)
            numeric.units = _declared_units(built, numeric)
            say(f"equations of motion from the cache ({folder})")
            return ModelArtifact.of_built(built, numeric, key, True,
                                          {"restore": time.perf_counter() - start}, exports)
    timings: dict[str, float] = {}
    start = time.perf_counter()
    say("forming the equations of motion")
    eoms = form_eoms(built.system)
    timings["form"] = time.perf_counter() - start
    components = [c.name for c in built.root.walk()]
    # The exported forms (symbolic.json, equations.tex: a second of printing for the
    # bicycle-rider) are written by a forked copy while this process generates the code.
    job = forked.start(lambda: symbolic_exports(eoms, components=components))
    try:
        start = time.perf_counter()
        say("generating the numeric code")
        numeric = eoms.compile()
        numeric.units = _declared_units(built, numeric)
        timings["numeric"] = time.perf_counter() - start
        exports = forked.result(job)
    finally:
        if job is not None:
            job.stop()
    if exports is None:
        exports = symbolic_exports(eoms, components=components)
    if use_cache:
        try:
            write_folder(folder, {"numeric.json": json.dumps(numeric.to_dict()), **exports})
        except OSError as exc:  # a read-only cache is not fatal
            say(f"could not write the cache ({exc})")
    return ModelArtifact.of_built(built, numeric, key, False, timings, exports)
