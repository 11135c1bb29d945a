"""What ``brim eig`` needs of a model file, kept under its cached derivation's key.

Records are the `brim_cli.store.PREPARED` store:
``<cache>/prepared/<derivation key>/prepared-<key>.json``.

With the equations of motion cached, the slowest part of ``brim eig`` was
`build_model`: the symbolic model tree, rebuilt on every run only to check the
file's names against it, to read the parameter values (bicycleparameters and
yeadon) and to describe the upright motion. Once a file has gone through the
whole path without a problem, a record keeps the outcome: the parameter values
in the order of the numeric equations, the `UprightMotion`, and the model's type
and name. A later run of the same inputs reads it instead, as a
`brim_cli.model_files.artifact.ModelArtifact` without a symbolic model.

``brim simulate`` adds what its outputs need of the model (`_simulation_part`):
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
from pathlib import Path
from typing import Any

from brim_cli import limits
from brim_cli.model_files.artifact import ModelArtifact
from brim_cli.model_files.loader import LoadedFile
from brim_cli.model_files.sections import Section
from brim_cli.naming import symbol_name
from brim_cli.store import DERIVATIONS, PREPARED, default_file_mode, installed, write_text

__all__ = ["read_prepared", "record_key", "write_prepared"]

FORMAT = 2


def _number(value: Any) -> int | float:
    """A value as metadata.json of the whole path writes it (an int stays an int)."""
    return value if type(value) is int else float(value)


def _simulation_part(model: ModelArtifact) -> dict | None:
    """What a simulate run with the record needs of a built ``model`` (None when its
    values cannot be identified by name)."""
    import sympy as sm

    built, numeric = model.require_built(), model.numeric
    keys = sorted(built.values, key=str)
    names = [str(s) for s in keys]
    if len(set(names)) != len(names) or any(type(s) is not sm.Symbol for s in keys
                                             if s not in set(numeric.parameters)):
        return None
    signals = [*numeric.state, *numeric.inputs, *numeric.reactions]
    return {"values": [[str(s), _number(built.values[s])] for s in keys],
            "descriptions": {symbol_name(s): built.describe(s) for s in signals},
            "drawing": model.drawing}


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
                    digest.update(installed(package).encode())
            _fingerprint_tree(base / entry["data"] if entry.get("data") else bundled, digest)
        elif "parameter_set" in entry:
            _fingerprint_file(base / str(entry["parameter_set"]), digest)
    for entry in ((data.get("simulation") or {}).get("inputs") or {}).values():
        if isinstance(entry, dict) and isinstance(entry.get("file"), str):
            digest.update(f"{entry['file']}\0{_file_kind(base / entry['file'])}\0".encode())
    return digest.hexdigest()[:32]


def _disabled() -> bool:
    return os.environ.get("BRIM_NO_PREPARED", "") not in ("", "0")


def read_prepared(loaded: LoadedFile, sections: Sequence[Section], *,
                  simulation: bool = False, drawing: bool = False) -> ModelArtifact | None:
    """The recorded outcome for this file's inputs as a model without a symbolic
    model, or None (never an error); the file's equations are those of its data with
    ``sections`` (`derivation_key`).

    ``simulation`` asks for a record that a simulate run completed (`_simulation_part`),
    ``drawing`` for one with the animation's drawing too; without ``simulation`` the
    model must have a forward speed (``brim eig``).
    """
    if _disabled():
        return None
    from brim_cli.model_files.derive import derivation_key, read_numeric

    key = derivation_key(loaded.data, sections)
    folder = DERIVATIONS.path(key=key)
    try:
        record = json.loads(PREPARED.path(derivation=key, key=record_key(loaded, key)
                                          ).read_text(encoding="utf-8"))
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
        return _restore(loaded, key, record, numeric_record, simulation)
    except (OSError, ValueError, KeyError, TypeError, AttributeError, IndexError,
            SyntaxError):
        return None  # an unreadable, corrupt or foreign record: the whole path


def _restore(loaded: LoadedFile, key: str, record: dict, numeric_record: dict,
             simulation: bool) -> ModelArtifact | None:
    import sympy as sm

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
    if simulation:  # every value by name, as given (9 stays 9)
        values = {by_name[name] if name in by_name else sm.Symbol(name): value
                  for name, value in part["values"]}
    # the symbol build_model gives gravity (a recorded file had no problem with it)
    entry = loaded.data.get("gravity", {})
    name = None if entry is None else str((entry or {}).get("symbol", "g"))
    gravity = None if name is None else by_name.get(name, sm.Symbol(name))
    return ModelArtifact(
        loaded, numeric, values, key, True, str(record["model_type"]),
        str(record["model_name"]), gravity,
        descriptions=dict(part["descriptions"]) if part is not None else {},
        drawing=part.get("drawing") if part is not None else None, _motion=motion)


def write_prepared(model: ModelArtifact) -> None:
    """Record a built model whose file went through a command without a problem
    (best effort), under the ``record_key`` it was opened with.

    With ``model.record_simulation`` the record holds what a simulate run needs
    (`_simulation_part`); a record that has that part keeps it when a later run
    (``brim eig``) writes without one.
    """
    if _disabled() or model.built is None or model.record_key is None:
        return
    numeric, motion = model.numeric, model.motion
    names = [str(s) for s in numeric.parameters]
    part = _simulation_part(model) if model.record_simulation else None
    if len(set(names)) != len(names) or (motion.forward is None and part is None):
        return  # names that do not identify a symbol, or nothing to sweep: no record
    target = PREPARED.path(derivation=model.key, key=model.record_key)
    if part is None:
        try:
            part = json.loads(target.read_text(encoding="utf-8")).get("simulation")
        except (OSError, ValueError, AttributeError):
            part = None
    record = {
        "format": FORMAT, "model_type": model.model_type, "model_name": model.model_name,
        "values": {str(s): float(model.values[s]) for s in numeric.parameters},
        "motion": {"source": motion.source, "n_states": motion.n_states,
                   "description": motion.description, "forward": motion.forward,
                   "roll": motion.roll,
                   "velocity": list(motion.velocity) if motion.velocity else None},
        "simulation": part,
    }
    try:
        write_text(target, json.dumps(record), mode=default_file_mode())
    except OSError:
        pass
