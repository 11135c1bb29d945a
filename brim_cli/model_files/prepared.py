"""What ``brim eig`` needs of a model file, kept beside its cached derivation.

With the equations of motion cached, the slowest part of ``brim eig`` was
`build_model`: the symbolic model tree, rebuilt on every run only to check the
file's names against it, to read the parameter values (bicycleparameters and
yeadon) and to describe the upright motion. Once a file has gone through the
whole path without a problem, a `PreparedModel` records the outcome: the
parameter values in the order of the numeric equations, the `UprightMotion`,
and the model's type and name. A later run of the same inputs reads it instead.

``brim simulate`` adds what its outputs need of the model (`simulation_part`):
every parameter value by name (metadata.json, expression controllers, the
drawing), the description of every state, input and reaction (the columns of
metadata.json), and the drawing of the animation as generated numeric code of
the states, inputs and parameters with each item's style
(`brim_cli.simulation.plotter.Plotter.drawing_record`). A run with the record
builds no symbolic model; its outputs are the same as the whole path's.
``BRIM_NO_PREPARED=1`` ignores every record (benchmarks compare the two paths).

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
again and gets every diagnostic, located, as before. A file whose record is
found is not validated against the schema again (`read_prepared` needs only
`brim_cli.model_files.loader.read_model_file`): the key holds its whole data,
each value with its type, so only the data of a file that validated finds it,
and the schema's pydantic classes (half a second of every start-up) are not
built. Every other path validates first.
"""

from __future__ import annotations

import hashlib
import json
import os
import stat
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from brim_cli import limits
from brim_cli.model_files.loader import LoadedFile
from brim_cli.model_files.sections import Section

__all__ = ["PreparedModel", "RecordedModel", "read_prepared", "simulation_part",
           "write_prepared"]

FORMAT = 2


@dataclass
class PreparedModel:
    """Numeric equations, parameter values and upright motion of a model file."""

    numeric: Any  # NumericEquationsOfMotion
    values: dict  # symbol of numeric.parameters -> float
    motion: Any  # UprightMotion
    model_type: str
    model_name: str
    folder: Path  # the derivation's cache entry
    simulation: dict | None = None  # `simulation_part`, when a simulate run recorded it


class _Root:
    """The name of the model, which is all the outputs read of its root."""

    def __init__(self, name: str) -> None:
        self.name = name


class RecordedModel:
    """What ``brim simulate`` reads of a `BuiltModel`, from a prepared record.

    ``values`` holds every parameter value: the symbols of the numeric equations
    and, for the other values (read only by name), plain symbols of the same name.
    """

    def __init__(self, loaded: LoadedFile, prepared: PreparedModel) -> None:
        import sympy as sm

        part = prepared.simulation or {}
        by_name = {str(s): s for s in prepared.numeric.parameters}
        self.file = loaded
        self.root = _Root(prepared.model_name)
        self.values = {by_name[name] if name in by_name else sm.Symbol(name): value
                       for name, value in part["values"]}  # as given: 9 stays 9
        # the symbol build_model gives gravity (a recorded file had no problem with it)
        entry = loaded.data.get("gravity", {})
        name = None if entry is None else str((entry or {}).get("symbol", "g"))
        self.gravity = None if name is None else by_name.get(name, sm.Symbol(name))
        self.section_data: dict = {}  # no animation vectors: drawn by the recorded drawing
        self.drawing: dict | None = part.get("drawing")
        self._descriptions: dict[str, str] = part["descriptions"]

    def describe(self, symbol: Any) -> str:
        """Description of a state, input or reaction, as the built model gave it."""
        return self._descriptions.get(_name(symbol), "")


def _name(symbol: Any) -> str:
    import sympy as sm

    return symbol.func.__name__ if isinstance(symbol, sm.core.function.AppliedUndef) \
        else str(symbol)


def _number(value: Any) -> int | float:
    """A value as metadata.json of the whole path writes it (an int stays an int)."""
    return value if type(value) is int else float(value)


def simulation_part(built: Any, numeric: Any, drawing: dict | None) -> dict | None:
    """What a simulate run with the record needs of ``built`` (None when its values
    cannot be identified by name)."""
    import sympy as sm

    keys = sorted(built.values, key=str)
    names = [str(s) for s in keys]
    if len(set(names)) != len(names) or any(type(s) is not sm.Symbol for s in keys
                                             if s not in set(numeric.parameters)):
        return None
    signals = [*numeric.state, *numeric.inputs, *numeric.reactions]
    return {"values": [[str(s), _number(built.values[s])] for s in keys],
            "descriptions": {_name(s): built.describe(s) for s in signals},
            "drawing": drawing}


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
    # Values JSON has no type for (YAML's dates) keep their type in the key: a record is
    # only found by data that validates exactly as the recorded file's did.
    digest.update(json.dumps({
        "format": FORMAT, "derivation": derivation_key, "folder": str(base),
        "data": data,
        "limits": [limits.max_output_rows(), limits.max_sweep_points(), limits.max_speeds()],
    }, sort_keys=True, default=lambda value: [type(value).__name__, str(value)]).encode())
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


def _disabled() -> bool:
    return os.environ.get("BRIM_NO_PREPARED", "") not in ("", "0")


def read_prepared(loaded: LoadedFile, sections: Sequence[Section], *,
                  simulation: bool = False, drawing: bool = False) -> PreparedModel | None:
    """The recorded outcome for this file's inputs, or None (never an error); the file's
    equations are those of its data with ``sections`` (`derivation_key`).

    ``simulation`` asks for a record that a simulate run completed (`simulation_part`),
    ``drawing`` for one with the animation's drawing too; without ``simulation`` the
    model must have a forward speed (``brim eig``).
    """
    if _disabled():
        return None
    from brim_cli.model_files.derive import cache_dir, derivation_key, read_numeric

    key = derivation_key(loaded.data, sections)
    folder = cache_dir() / key
    try:
        record = json.loads(_path(folder / "prepared", record_key(loaded, key)).read_text(
            encoding="utf-8"))
        if not isinstance(record, dict) or record.get("format") != FORMAT:
            return None
        part = record.get("simulation")
        if simulation and not (isinstance(part, dict) and (part.get("drawing") or not drawing)):
            return None
        if not simulation and record["motion"]["forward"] is None:
            return None
        numeric_record = read_numeric(folder)
        if numeric_record is None:
            return None
        return _restore(record, numeric_record, folder)
    except (OSError, ValueError, KeyError, TypeError, AttributeError, IndexError,
            SyntaxError):
        return None  # an unreadable, corrupt or foreign record: the whole path


def _restore(record: dict, numeric_record: dict, folder: Path) -> PreparedModel | None:
    from brim_cli.dynamics import NumericEquationsOfMotion
    from brim_cli.dynamics.stability import UprightMotion

    numeric = NumericEquationsOfMotion.from_dict(numeric_record)
    by_name = {str(s): s for s in numeric.parameters}
    if sorted(by_name) != sorted(record["values"]) or len(by_name) != len(numeric.parameters):
        return None
    values = {by_name[name]: float(value) for name, value in record["values"].items()}
    m = record["motion"]
    motion = UprightMotion(str(m["source"]), int(m["n_states"]), str(m["description"]),
                           m["forward"], m["roll"],
                           tuple(m["velocity"]) if m["velocity"] else None)
    part = record.get("simulation")
    if part is not None:  # checked here, so that a corrupt part is no record at all
        names = [name for name, _ in part["values"]]
        if not set(by_name) <= set(names) or not isinstance(part["descriptions"], dict):
            return None
        for _, value in part["values"]:
            if type(value) not in (int, float):
                return None
        drawing = part.get("drawing")
        if drawing is not None:  # code that does not compile, or items it does not fit
            from brim_cli.dynamics.runtime import compile_function

            compile_function(drawing["source"], drawing["name"])
            sizes = [3 * int(item["line"]) if "line" in item else 7 for item in
                     drawing["items"]] + [6 for _ in drawing["arrows"]]
            if sum(sizes) != int(drawing["n_outputs"]):
                return None
    return PreparedModel(numeric, values, motion, str(record["model_type"]),
                         str(record["model_name"]), folder, part)


def write_prepared(loaded: LoadedFile, derivation_key: str, numeric: Any,
                   values: Any, motion: Any, model: Any, simulation: dict | None = None,
                   key: str | None = None) -> None:
    """Record a file that went through the whole path without a problem (best effort).

    ``simulation`` is the `simulation_part` of a simulate run; a record that has one
    keeps it when a later run (``brim eig``) writes without one. ``key`` is the
    `record_key` of ``loaded`` taken before the run (which may change its data, e.g.
    ``--duration``); by default it is taken now.
    """
    from brim_cli.model_files.derive import cache_dir

    if _disabled():
        return
    names = [str(s) for s in numeric.parameters]
    if len(set(names)) != len(names) or (motion.forward is None and simulation is None):
        return  # names that do not identify a symbol, or nothing to sweep: no record
    folder = cache_dir() / derivation_key / "prepared"
    target = _path(folder, key or record_key(loaded, derivation_key))
    if simulation is None:
        try:
            simulation = json.loads(target.read_text(encoding="utf-8")).get("simulation")
        except (OSError, ValueError, AttributeError):
            simulation = None
    record = {
        "format": FORMAT, "model_type": type(model).__name__, "model_name": model.name,
        "values": {str(s): float(values[s]) for s in numeric.parameters},
        "motion": {"source": motion.source, "n_states": motion.n_states,
                   "description": motion.description, "forward": motion.forward,
                   "roll": motion.roll,
                   "velocity": list(motion.velocity) if motion.velocity else None},
        "simulation": simulation,
    }
    try:
        folder.mkdir(parents=True, exist_ok=True)
        scratch = target.with_name(f".{target.name}.{os.getpid()}")
        scratch.write_text(json.dumps(record), encoding="utf-8")
        os.replace(scratch, target)
    except OSError:
        pass
