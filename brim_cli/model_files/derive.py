"""Deriving the equations of motion of a model file, with an on-disk cache.

The cache key is a hash of the validated model (includes resolved; parameter
values, descriptions, the value of gravity and the feature sections that say they
do not change the equations left out, `brim_cli.model_files.sections`), of the versions of
sympy and Python, and of brim_cli's own source code (a hash of its ``.py`` files,
so a changed component or derivation never reads an entry made by older code). An
entry holds the numeric equations (generated code and sizes, see
`brim_cli.dynamics.runtime`) and the exported symbolic forms, so a second run
does no symbolic work. Entries are written atomically.

The cache folder is ``$BRIM_CACHE_DIR``, else ``$XDG_CACHE_HOME/brim_cli``, else
``~/.cache/brim_cli``.
"""

from __future__ import annotations

import hashlib
import json
import os
import platform
import shutil
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import sympy as sm

import brim_cli
from brim_cli import forked
from brim_cli.dynamics import NumericEquationsOfMotion, form_eoms
from brim_cli.model_files.build import BuiltModel
from brim_cli.model_files.sections import Section, non_equation_keys

__all__ = ["CACHE_FORMAT", "Derived", "cache_dir", "cache_key", "clear_cache", "derive"]

CACHE_FORMAT = 2


def cache_dir() -> Path:
    """The folder of the derived-model cache."""
    if os.environ.get("BRIM_CACHE_DIR"):
        return Path(os.environ["BRIM_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "brim_cli"


_SOURCE_HASH: str | None = None


def _source_hash() -> str:
    """Hash of brim_cli's Python source: the code that derives the equations."""
    global _SOURCE_HASH
    if _SOURCE_HASH is None:
        root = Path(brim_cli.__file__).resolve().parent
        digest = hashlib.sha256()
        for path in sorted(root.rglob("*.py")):
            digest.update(path.relative_to(root).as_posix().encode())
            digest.update(path.read_bytes())
        _SOURCE_HASH = digest.hexdigest()[:16]
    return _SOURCE_HASH


def _versions() -> dict[str, str]:
    return {"brim_cli": brim_cli.__version__, "source": _source_hash(),
            "sympy": sm.__version__, "python": platform.python_version(),
            "cache_format": str(CACHE_FORMAT)}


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
    text = json.dumps({"model": data, "versions": _versions()}, sort_keys=True,
                      default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


@dataclass
class Derived:
    """Numeric equations of a model file, and what the derivation produced."""

    built: BuiltModel
    numeric: NumericEquationsOfMotion
    key: str
    from_cache: bool
    timings: dict[str, float] = field(default_factory=dict)
    exports: dict[str, str] = field(default_factory=dict)  # file name -> text

    def parameter_vector(self) -> list[float]:
        """Parameter values in the numeric order (missing ones raise)."""
        from brim_cli.dynamics import parameter_vector

        return list(parameter_vector(self.numeric, self.built.values))


def _write_atomically(folder: Path, files: dict[str, str]) -> None:
    folder.parent.mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(dir=folder.parent, prefix=".tmp-"))
    try:
        for name, text in files.items():
            (scratch / name).write_text(text, encoding="utf-8")
        if folder.exists():
            shutil.rmtree(folder, ignore_errors=True)
        os.replace(scratch, folder)
    finally:
        if scratch.exists():
            shutil.rmtree(scratch, ignore_errors=True)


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


def derive(built: BuiltModel, *, use_cache: bool = True, progress: Any = None) -> Derived:
    """The numeric equations of a built model, from the cache when possible.

    ``progress`` is called with short messages about the phases.
    """
    from brim_cli.model_files.export import symbolic_exports

    say = progress or (lambda message: None)
    key = cache_key(built)
    folder = cache_dir() / key
    if use_cache:
        cached = _read_cache(folder)
        if cached is not None:
            record, exports = cached
            start = time.perf_counter()
            numeric = NumericEquationsOfMotion.from_dict(record)
            say(f"equations of motion from the cache ({folder})")
            return Derived(built, numeric, key, True, {"restore": time.perf_counter() - start},
                           exports)
    timings: dict[str, float] = {}
    start = time.perf_counter()
    say("forming the equations of motion")
    eoms = form_eoms(built.system)
    timings["form"] = time.perf_counter() - start
    components = [c.name for c in built.root._walk()]
    # The exported forms (symbolic.json, equations.tex: a second of printing for the
    # bicycle-rider) are written by a forked copy while this process generates the code.
    job = forked.start(lambda: symbolic_exports(eoms, components=components))
    try:
        start = time.perf_counter()
        say("generating the numeric code")
        numeric = eoms.compile()
        timings["numeric"] = time.perf_counter() - start
        exports = forked.result(job)
    finally:
        if job is not None:
            job.stop()
    if exports is None:
        exports = symbolic_exports(eoms, components=components)
    if use_cache:
        try:
            _write_atomically(folder, {"numeric.json": json.dumps(numeric.to_dict()),
                                       **exports})
        except OSError as exc:  # a read-only cache is not fatal
            say(f"could not write the cache ({exc})")
    return Derived(built, numeric, key, False, timings, exports)


def clear_cache() -> int:
    """Remove every cached derivation; returns how many were removed."""
    folder = cache_dir()
    if not folder.is_dir():
        return 0
    count = 0
    for entry in folder.iterdir():
        if entry.is_dir():
            shutil.rmtree(entry, ignore_errors=True)
            count += 1
    return count
