"""What ``brim eig`` needs of a model file, kept beside its cached derivation.

With the equations of motion cached, the slowest part of ``brim eig`` was
`build_model`: the symbolic model tree, rebuilt on every run only to check the
file's names against it, to read the parameter values (bicycleparameters and
yeadon) and to describe the upright motion. Once a file has gone through the
whole path without a problem, a `PreparedModel` records the outcome: the
parameter values in the order of the numeric equations, the `UprightMotion`,
and the model's type and name. A later run of the same inputs reads it instead.

The record is keyed by everything the build and its checks read, so an entry
can only be the result of the same work:

* the whole validated file (includes resolved) and the folder it is in (the
  paths of parameter sets, data folders and time series are relative to it);
* the derivation's key (brim_cli's source, sympy and Python versions);
* the limits in effect (output rows, sweep points, speeds), which the checks of
  the simulation and sweep sections use;
* the contents of every parameter set and BicycleParameters data folder the
  file names, the installed bicycleparameters, yeadon and dtk that read them,
  and the kind (regular file or not) of every time series file.

Only successes are recorded: a file with any problem takes the whole path
again and gets every diagnostic, located, as before. The file itself is always
read and validated against the schema.
"""

from __future__ import annotations

import hashlib
import json
import os
import stat
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from brim_cli import limits
from brim_cli.model_files.loader import LoadedFile

__all__ = ["PreparedModel", "read_prepared", "write_prepared"]

FORMAT = 1


@dataclass
class PreparedModel:
    """Numeric equations, parameter values and upright motion of a model file."""

    numeric: Any  # NumericEquationsOfMotion
    values: dict  # symbol of numeric.parameters -> float
    motion: Any  # UprightMotion
    model_type: str
    model_name: str
    folder: Path  # the derivation's cache entry


def _fingerprint_tree(root: Path, digest: Any) -> None:
    if not root.is_dir():
        digest.update(b"\0missing")
        return
    for path in sorted(p for p in root.rglob("*") if p.is_file()):
        digest.update(path.relative_to(root).as_posix().encode() + b"\0")
        digest.update(path.read_bytes())


def _fingerprint_file(path: Path, digest: Any) -> None:
    try:
        digest.update(path.read_bytes())
    except OSError as exc:
        digest.update(f"\0unreadable {exc.errno}".encode())


def _file_kind(path: Path) -> str:
    try:
        return "regular" if stat.S_ISREG(os.stat(path).st_mode) else "other"
    except OSError as exc:
        return f"error {exc.errno}"


def _installed(package: str) -> str:
    """Where a package is installed and when, without importing it (importlib.metadata
    costs 30 ms, importing bicycleparameters 1 s): a new version changes its files."""
    from importlib.util import find_spec

    try:
        spec = find_spec(package)
        info = os.stat(spec.origin)
        return f"{package} {spec.origin} {info.st_size} {info.st_mtime_ns}\0"
    except (ImportError, AttributeError, TypeError, ValueError, OSError):
        return f"{package} none\0"


def record_key(loaded: LoadedFile, derivation_key: str) -> str:
    """Hash of everything that building and checking ``loaded`` reads."""
    base = loaded.path.resolve().parent
    data = loaded.data
    digest = hashlib.sha256()
    digest.update(json.dumps({
        "format": FORMAT, "derivation": derivation_key, "folder": str(base),
        "data": data,
        "limits": [limits.max_output_rows(), limits.max_sweep_points(), limits.max_speeds()],
    }, sort_keys=True, default=str).encode())
    bundled = None
    for entry in data.get("parameters") or []:
        if not isinstance(entry, dict):
            continue
        if "bicycle" in entry:
            if bundled is None:
                from brim_cli.parameters import data_path

                bundled = data_path()
                for package in ("bicycleparameters", "yeadon", "dtk"):
                    digest.update(_installed(package).encode())
            _fingerprint_tree(base / entry["data"] if entry.get("data") else bundled, digest)
        elif "parameter_set" in entry:
            _fingerprint_file(base / str(entry["parameter_set"]), digest)
    for entry in ((data.get("simulation") or {}).get("inputs") or {}).values():
        if isinstance(entry, dict) and isinstance(entry.get("file"), str):
            digest.update(f"{entry['file']}\0{_file_kind(base / entry['file'])}\0".encode())
    return digest.hexdigest()[:32]


def _path(folder: Path, key: str) -> Path:
    return folder / f"prepared-{key}.json"


def read_prepared(loaded: LoadedFile) -> PreparedModel | None:
    """The recorded outcome for this file's inputs, or None (never an error)."""
    from brim_cli.dynamics import NumericEquationsOfMotion
    from brim_cli.dynamics.stability import UprightMotion
    from brim_cli.model_files.derive import cache_dir, derivation_key, read_numeric

    key = derivation_key(loaded.data)
    folder = cache_dir() / key
    try:
        record = json.loads(_path(folder / "prepared", record_key(loaded, key)).read_text(
            encoding="utf-8"))
        numeric_record = read_numeric(folder)
    except (OSError, ValueError):
        return None
    if numeric_record is None or record.get("format") != FORMAT:
        return None
    numeric = NumericEquationsOfMotion.from_dict(numeric_record)
    by_name = {str(s): s for s in numeric.parameters}
    if sorted(by_name) != sorted(record["values"]) or len(by_name) != len(numeric.parameters):
        return None
    values = {by_name[name]: float(value) for name, value in record["values"].items()}
    m = record["motion"]
    motion = UprightMotion(m["source"], m["n_states"], m["description"], m["forward"],
                           m["roll"], tuple(m["velocity"]) if m["velocity"] else None)
    return PreparedModel(numeric, values, motion, record["model_type"], record["model_name"],
                         folder)


def write_prepared(loaded: LoadedFile, derivation_key: str, numeric: Any,
                   values: Any, motion: Any, model: Any) -> None:
    """Record a file that went through the whole path without a problem (best effort)."""
    from brim_cli.model_files.derive import cache_dir

    names = [str(s) for s in numeric.parameters]
    if len(set(names)) != len(names) or motion.forward is None:
        return  # names that do not identify a symbol, or nothing to sweep: no record
    record = {
        "format": FORMAT, "model_type": type(model).__name__, "model_name": model.name,
        "values": {str(s): float(values[s]) for s in numeric.parameters},
        "motion": {"source": motion.source, "n_states": motion.n_states,
                   "description": motion.description, "forward": motion.forward,
                   "roll": motion.roll,
                   "velocity": list(motion.velocity) if motion.velocity else None},
    }
    folder = cache_dir() / derivation_key / "prepared"
    target = _path(folder, record_key(loaded, derivation_key))
    try:
        folder.mkdir(parents=True, exist_ok=True)
        scratch = target.with_name(f".{target.name}.{os.getpid()}")
        scratch.write_text(json.dumps(record), encoding="utf-8")
        os.replace(scratch, target)
    except OSError:
        pass
