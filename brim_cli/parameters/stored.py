"""The parameter values a measured data set gave, kept in `brim_cli.store.PARAMETERS`.

Loading a data set imports bicycleparameters (with matplotlib and SciPy's
optimizers: seconds, most of a cached ``brim sweep``'s or ``brim simulate``'s
start-up) and, with a rider, runs yeadon. The values depend only on the data
files, the model section, the values known before and the code, which the
entry's key covers (the key is the caller's: `brim_cli.model_files.build`); a
data set that fails is never stored.

An entry is one JSON file: ``{"values": {name: number}, "unavailable": {name:
reason}, "g": number or null}``, written atomically.

Examples
--------
>>> import tempfile
>>> from pathlib import Path
>>> import sympy as sm
>>> from brim_cli.parameters.values import ParameterValues
>>> a, g = sm.symbols("a g")
>>> stored = StoredValues(Path(tempfile.mkdtemp()) / "k.json")
>>> stored.write(ParameterValues({a: 1.5}), 9.81)
>>> values, data_set = stored.read({"a": a})
>>> dict(values), data_set.parameters
({a: 1.5}, {'Benchmark': {'g': 9.81}})
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from brim_cli.naming import symbol_name
from brim_cli.parameters.values import ParameterValues
from brim_cli.store import write_text

__all__ = ["StoredDataSet", "StoredValues"]


class StoredDataSet:
    """What a stored entry keeps of its data set: its ``g``, where
    `brim_cli.parameters.values.gravity_given` reads it."""

    def __init__(self, g: float) -> None:
        self.bicycleName = "stored"
        self.parameters = {"Benchmark": {"g": g}}
        self.human = None
        self.hasRider = False


class StoredValues:
    """The stored values of one data-set entry, at ``path``.

    Parameters
    ----------
    path : Path
        The entry's file (`brim_cli.store.PARAMETERS` ``.path(key=...)``).

    Symbols are kept by `brim_cli.naming.symbol_name`, as the model's table of known
    symbols names them.
    """

    def __init__(self, path: Path) -> None:
        self.path = path

    def read(self, known: dict[str, Any]) -> tuple[ParameterValues, Any] | None:
        """The values (by the symbols of ``known``) and a data set with the entry's ``g``
        (or None without one); None when there is no readable entry."""
        try:
            data = json.loads(self.path.read_text(encoding="utf-8"))
            values = ParameterValues({known[name]: float(v)
                                      for name, v in data["values"].items()})
            values.unavailable = {known[name]: str(reason)
                                  for name, reason in data["unavailable"].items()}
            g = data["g"]
        except (OSError, ValueError, KeyError, TypeError):
            return None
        return values, (None if g is None else StoredDataSet(float(g)))

    def write(self, values: ParameterValues, g: float | None) -> None:
        """Keep ``values`` and ``g`` (best effort: a cache only)."""
        name = symbol_name
        try:
            data = {"values": {name(s): float(v) for s, v in values.items()},
                    "unavailable": {name(s): str(r) for s, r in values.unavailable.items()},
                    "g": g}
            write_text(self.path, json.dumps(data))
        except (OSError, TypeError, ValueError):
            pass
