"""Labelled results: a simulation's table with names, units and descriptions.

`LabelledTable` is the table of trajectory.csv (`brim_cli.simulation.tables`)
with what each column is: its unit (`brim_cli.simulation.units.signal_units`), its
description and its kind (time, coordinate, speed, input, reaction, energy). It
gives the same numbers in four forms:

* `LabelledTable.to_xarray`: an ``xarray.Dataset`` along ``time``, one variable
  per column with CF attributes ``units`` and ``long_name``;
* `LabelledTable.to_dataframe`: a ``pandas.DataFrame`` indexed by time, the units
  and descriptions in ``DataFrame.attrs``;
* `LabelledTable.netcdf_bytes`: the same dataset as a NetCDF-3 file (64-bit
  offset) written by scipy, without xarray (``brim simulate``'s trajectory.nc);
* `LabelledTable.mat_bytes`: a MATLAB ``.mat`` file (``trajectory.mat``).

xarray, pandas and scipy.io are imported only by the methods that need them: a
command that imports this module pays nothing for them.

Units are UDUNITS strings ("rad", "m/s", "N m", "J"), which CF readers
understand; a column whose unit the model does not say (see
`brim_cli.simulation.units`) has no ``units`` attribute rather than a guess.
"""

from __future__ import annotations

import io
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from brim_cli.naming import symbol_name

__all__ = ["CONVENTIONS", "ENERGY_DESCRIPTIONS", "ENERGY_LONG_NAMES", "LabelledImportError",
           "LabelledTable", "labelled_table", "netcdf_bytes", "require"]

CONVENTIONS = "CF-1.10"

ENERGY_LONG_NAMES = {"kinetic_energy": "kinetic energy",
                     "potential_energy": "potential energy (gravity and springs)"}

INSTALL = "a dependency of brim_cli: reinstall it (pip install brim_cli)"


class LabelledImportError(ImportError):
    """xarray or pandas is missing; the message says how to install them."""


def require(package: str) -> Any:
    """Import ``package`` ("xarray" or "pandas"), or raise `LabelledImportError` saying
    how to install it."""
    try:
        if package == "xarray":
            import xarray as module
        elif package == "pandas":
            import pandas as module
        else:
            raise ValueError(f"not a package of labelled results: {package!r}")
    except ImportError:
        raise LabelledImportError(f"labelled results need {package}, {INSTALL}") from None
    return module


@dataclass
class LabelledTable:
    """A simulation's columns with their units, descriptions and kinds.

    ``table`` is ``(len(columns), n_times)``; its first column is the time ``t``.
    ``units[i]`` is None where the unit is not known. ``attrs`` are the global
    attributes of the dataset (model, solver, status, ...).

    Examples
    --------
    >>> import numpy as np
    >>> table = LabelledTable(["t", "x"], np.array([[0.0, 0.5], [1.0, 2.0]]),
    ...                       ["s", "m"], ["Time.", "Position."], ["time", "coordinate"])
    >>> table.column("x").tolist(), table.unit("x")
    ([1.0, 2.0], 'm')
    """

    columns: list[str]
    table: np.ndarray
    units: list[str | None]
    descriptions: list[str]
    kinds: list[str]
    attrs: dict[str, Any] = field(default_factory=dict)

    def column(self, name: str) -> np.ndarray:
        """The values of one column."""
        return self.table[self.columns.index(name)]

    def unit(self, name: str) -> str | None:
        """The unit of one column (None: not known)."""
        return self.units[self.columns.index(name)]

    @property
    def time(self) -> np.ndarray:
        """The output times."""
        return self.table[0]

    def variables(self) -> list[tuple[str, np.ndarray, dict[str, Any]]]:
        """``(name, values, attributes)`` of every column after the time, with CF
        attributes (``units`` only where known, ``long_name``, ``kind``)."""
        out = []
        for name, values, unit, text, kind in zip(self.columns[1:], self.table[1:],
                                                  self.units[1:], self.descriptions[1:],
                                                  self.kinds[1:]):
            attrs: dict[str, Any] = {}
            if unit:
                attrs["units"] = unit
            long_name = ENERGY_LONG_NAMES.get(name) or _short(text) or name
            attrs["long_name"] = long_name
            if text and text.strip() != long_name:
                attrs["comment"] = text.strip()
            attrs["kind"] = kind
            out.append((name, values, attrs))
        return out

    def to_xarray(self) -> Any:
        """The table as an ``xarray.Dataset`` along ``time`` (needs xarray)."""
        xr = require("xarray")
        data = {name: ("time", np.asarray(values), attrs)
                for name, values, attrs in self.variables()}
        return xr.Dataset(data, coords={"time": ("time", self.time, TIME_ATTRS)},
                          attrs=self.global_attrs())

    def to_dataframe(self) -> Any:
        """The table as a ``pandas.DataFrame`` indexed by ``time`` (needs pandas).

        ``frame.attrs`` holds ``units`` and ``long_names`` by column and the
        dataset's global attributes.
        """
        pd = require("pandas")
        variables = self.variables()
        frame = pd.DataFrame({name: values for name, values, _ in variables},
                             index=pd.Index(self.time, name="time"))
        frame.attrs.update(self.global_attrs())
        frame.attrs["units"] = {"time": "s", **{n: a["units"] for n, _, a in variables
                                               if "units" in a}}
        frame.attrs["long_names"] = {n: a["long_name"] for n, _, a in variables}
        return frame

    def column_records(self) -> list[dict[str, Any]]:
        """``name``, ``unit`` and ``description`` of every column (metadata.json's
        ``columns``)."""
        return [{"name": n, "unit": u, "description": d}
                for n, u, d in zip(self.columns, self.units, self.descriptions)]

    def global_attrs(self) -> dict[str, Any]:
        """The dataset's global attributes: ``Conventions`` first, then ``attrs``."""
        return {"Conventions": CONVENTIONS, **self.attrs}

    def netcdf_bytes(self) -> bytes:
        """The dataset as a NetCDF-3 (64-bit offset) file, written by scipy.io
        without xarray; ``xarray.open_dataset`` reads it as `to_xarray` makes it."""
        variables = {"time": (("time",), self.time, TIME_ATTRS)}
        for name, values, attrs in self.variables():
            variables[name] = (("time",), values, attrs)
        return netcdf_bytes({"time": len(self.time)}, variables, self.global_attrs())

    def mat_bytes(self) -> bytes:
        """A MATLAB .mat file (version 5): one variable per column (``t`` the time),
        and the structs ``units`` and ``descriptions`` by column name, ``info`` the
        global attributes (``brim_units`` and so on where a column has that name);
        ``columns`` is a cell array of the names in order."""
        from scipy.io import savemat

        data: dict[str, Any] = {name: np.asarray(values, dtype=float)[:, None]
                                for name, values in zip(self.columns, self.table)}
        about = {"units": {n: (u or "") for n, u in zip(self.columns, self.units)},
                 "descriptions": dict(zip(self.columns, self.descriptions)),
                 "columns": np.array(self.columns, dtype=object),
                 "info": {k: v for k, v in self.global_attrs().items() if k.isidentifier()}}
        for key, value in about.items():  # a column of that name keeps its name
            data[key if key not in data else f"brim_{key}"] = value
        buffer = io.BytesIO()
        savemat(buffer, data, long_field_names=True, do_compression=True, oned_as="column")
        return buffer.getvalue()


TIME_ATTRS = {"units": "s", "long_name": "time", "axis": "T"}


def _short(text: str) -> str:
    """A description as a long_name: without its closing full stop."""
    text = " ".join(text.split())
    return text[:-1] if text.endswith(".") and text.count(".") == 1 else text


def labelled_table(simulator: Any, result: Any,
                   describe: Callable[[Any], str] | Mapping[Any, str] | None = None,
                   attrs: Mapping[str, Any] | None = None) -> LabelledTable:
    """The columns of trajectory.csv for ``result``, with their units, descriptions
    and kinds.

    Parameters
    ----------
    simulator : brim_cli.simulation.simulator.Simulator
        The simulator that made ``result`` (its equations, parameters and inputs).
    result : brim_cli.simulation.results.SimulationResult
        The trajectory.
    describe : callable or mapping, optional
        The description of a symbol: a function of the symbol (a model file's
        ``ModelArtifact.describe``) or a mapping by symbol or by name (a
        component's ``descriptions``). Without one, long names are the names.
    attrs : mapping, optional
        Global attributes to add (model name, model file).
    """
    from brim_cli.simulation.tables import trajectory_table
    from brim_cli.simulation.units import signal_units

    columns, table = trajectory_table(simulator, result)
    numeric = simulator.numeric
    units = signal_units(numeric, simulator._p)  # this package's simulator, as tables.py
    kinds_by_name = {"t": "time", "kinetic_energy": "energy", "potential_energy": "energy",
                     **{symbol_name(s): "coordinate" for s in numeric.q},
                     **{symbol_name(s): "speed" for s in numeric.u},
                     **{symbol_name(s): "input" for s in numeric.inputs},
                     **{symbol_name(s): "reaction" for s in numeric.reactions}}
    symbols = {symbol_name(s): s for s in [*numeric.state, *numeric.inputs,
                                           *numeric.reactions]}
    text = _describer(describe)
    descriptions = []
    for name in columns:
        if name == "t":
            descriptions.append("Time.")
        elif name in ENERGY_DESCRIPTIONS:
            descriptions.append(ENERGY_DESCRIPTIONS[name])
        else:
            descriptions.append(text(symbols[name], name) if name in symbols else "")
    info = {"brim_cli_version": _version(), "solver": result.solver,
            "integration_path": result.path, "status": result.status,
            "message": result.message,
            "max_constraint_residual": float(result.max_residual), **(attrs or {})}
    return LabelledTable(columns, table, [units.get(n) for n in columns], descriptions,
                         [kinds_by_name.get(n, "") for n in columns], info)


ENERGY_DESCRIPTIONS = {
    "kinetic_energy": "Kinetic energy u^T M u / 2 of every body.",
    "potential_energy": "Potential energy: gravity's (zero with every coordinate at zero) "
                        "plus every spring's k x^2 / 2, so that kinetic plus potential is "
                        "constant for a model without damping, inputs or friction.",
}


def _describer(describe: Any) -> Callable[[Any, str], str]:
    if describe is None:
        return lambda symbol, name: ""
    if callable(describe):
        return lambda symbol, name: describe(symbol) or ""
    by_name = {symbol_name(k) if not isinstance(k, str) else k: v
               for k, v in dict(describe).items()}
    return lambda symbol, name: by_name.get(name, "")


def _version() -> str:
    import brim_cli

    return brim_cli.__version__


def netcdf_bytes(dimensions: Mapping[str, int],
                 variables: Mapping[str, tuple[tuple[str, ...], Any, Mapping[str, Any]]],
                 attrs: Mapping[str, Any]) -> bytes:
    """A NetCDF-3 file (64-bit offset format) in memory, written by scipy.io.

    ``variables`` maps a name to ``(dimensions, values, attributes)``. Values are
    numbers (written as doubles, bools and integers as 32-bit integers) or strings
    (a sequence of str: a character array with one more dimension
    ``<name>_length`` and ``_Encoding = "utf-8"``, which xarray decodes to str).
    String attributes are written as UTF-8; None and empty attributes are left out.

    Examples
    --------
    >>> import numpy as np
    >>> data = netcdf_bytes({"time": 2}, {"x": (("time",), np.array([1.0, 2.0]),
    ...                                         {"units": "m"})}, {"title": "two"})
    >>> data[:4]
    b'CDF\\x02'
    """
    from scipy.io import netcdf_file

    buffer = io.BytesIO()
    out = netcdf_file(buffer, "w", version=2, maskandscale=False)
    for name, size in dimensions.items():
        out.createDimension(name, size)
    for key, value in attrs.items():
        if value is not None and value != "":
            setattr(out, key, _attribute(value))
    for name, (dims, values, attributes) in variables.items():
        array = np.asarray(values)
        extra: dict[str, Any] = {}
        if array.dtype.kind in "USO":
            encoded = [str(v).encode("utf-8") for v in array.ravel()]
            width = max(1, *map(len, encoded)) if encoded else 1
            length = f"{name}_length"
            out.createDimension(length, width)
            array = np.array(encoded, dtype=f"S{width}").reshape(array.shape)
            array = array[..., None].view("S1").reshape(*array.shape, width)
            dims, typecode, extra = (*dims, length), "c", {"_Encoding": "utf-8"}
        elif array.dtype.kind in "biu":
            array, typecode = array.astype(">i4"), "i"
        else:
            array, typecode = array.astype(">f8"), "d"
        variable = out.createVariable(name, typecode, tuple(dims))
        variable[...] = array
        for key, value in {**attributes, **extra}.items():
            if value is not None and value != "":
                setattr(variable, key, _attribute(value))
    out.flush()
    data = buffer.getvalue()
    out.close()
    return data


def _attribute(value: Any) -> Any:
    """An attribute value as scipy's writer takes it: text as UTF-8 bytes, numbers
    as 64-bit floats or 32-bit integers (bools as 0 or 1)."""
    if isinstance(value, str):
        return value.encode("utf-8")
    if isinstance(value, (bool, np.bool_)):
        return np.asarray(int(value), dtype=">i4")
    if isinstance(value, (int, np.integer)):
        return np.asarray(value, dtype=">i4")
    if isinstance(value, (float, np.floating)):
        return np.asarray(value, dtype=">f8")
    return str(value).encode("utf-8")
