"""The named stores of the cache folder: one per kind of cached thing.

===========  ===================================================  ============================
store        layout in the cache folder                           what an entry is
===========  ===================================================  ============================
derivations  ``<key>/`` (``numeric.json`` and the exports)        a model file's equations
prepared     ``prepared/<derivation key>/prepared-<key>.json``    a file's recorded outcome
parameters   ``parameters/<key>.json``                            a data set's values
casadi       ``casadi/<key>/<name>.casadi``                       a serialized CasADi function
native       ``native/<key>/<name>.so``                           a compiled C library
===========  ===================================================  ============================

The stores do not overlap: a derivation is every folder at the top of the cache
that is not another store's folder (nor a scratch folder, whose name starts
with a dot), so every file is counted by one store only. `Store.size` counts
the whole tree of what a store owns (scratch files of unfinished writes
included); `Store.clear` removes it and returns how many entries went.

Examples
--------
>>> import os, tempfile
>>> os.environ["BRIM_CACHE_DIR"], previous = tempfile.mkdtemp(), os.environ.get("BRIM_CACHE_DIR")
>>> path = PARAMETERS.path(key="0123")
>>> path.relative_to(cache_root()).as_posix()
'parameters/0123.json'
>>> _ = path.parent.mkdir(parents=True), path.write_text("{}")
>>> [(s.name, len(s.entries()), s.size()) for s in STORES.values()][:3]
[('derivations', 0, 0), ('prepared', 0, 0), ('parameters', 1, 2)]
>>> PARAMETERS.clear(), PARAMETERS.entries()
(1, [])
>>> if previous is None: del os.environ["BRIM_CACHE_DIR"]
... else: os.environ["BRIM_CACHE_DIR"] = previous
"""

from __future__ import annotations

import os
import re
import shutil
from dataclasses import dataclass
from pathlib import Path

from brim_cli.store.location import cache_root

__all__ = ["CASADI", "DERIVATIONS", "NATIVE", "PARAMETERS", "PREPARED", "STORES", "Store",
           "UnknownStore", "store"]


class UnknownStore(KeyError):
    """No store has that name (the message lists the names)."""

    def __str__(self) -> str:
        return str(self.args[0])


@dataclass(frozen=True)
class Store:
    """One kind of cached thing, in its own part of the cache folder.

    Parameters
    ----------
    name : str
        What ``brim cache clear --store`` calls it.
    description : str
        What an entry is, for ``brim cache info``.
    subfolder : str or None
        Its folder in the cache folder; None: the cache folder itself, where an
        entry is every top-level folder no other store owns (the derivations).
    layout : str
        An entry's path in `folder`, with ``{fields}`` that `path` fills in.
    """

    name: str
    description: str
    subfolder: str | None
    layout: str

    def folder(self) -> Path:
        """Where this store's entries are (it need not exist yet)."""
        root = cache_root()
        return root if self.subfolder is None else root / self.subfolder

    def path(self, **fields: str) -> Path:
        """The path of the entry that ``fields`` name (see `layout`).

        Examples
        --------
        >>> CASADI.path(key="k", name="rhs").relative_to(cache_root()).as_posix()
        'casadi/k/rhs.casadi'
        """
        return self.folder() / self.layout.format(**fields)

    def _owned(self) -> list[Path]:
        """The top-level paths this store owns: its folder, or (derivations) its entries."""
        if self.subfolder is not None:
            folder = self.folder()
            return [folder] if folder.is_dir() else []
        return self.entries()

    def entries(self) -> list[Path]:
        """Every entry of the store, sorted (scratch files of unfinished writes left out)."""
        folder = self.folder()
        if not folder.is_dir():
            return []
        if self.subfolder is None:
            others = {s.subfolder for s in STORES.values() if s.subfolder is not None}
            return sorted(p for p in folder.iterdir() if p.is_dir() and not p.is_symlink()
                          and p.name not in others and not p.name.startswith("."))
        pattern = re.sub(r"\{[^}]*\}", "*", self.layout)
        return sorted(p for p in folder.glob(pattern)
                      if not any(part.startswith(".") for part in
                                 p.relative_to(folder).parts))

    def size(self) -> int:
        """Bytes of every file this store owns, over the whole tree (links not followed)."""
        total = 0
        for top in self._owned():
            for base, _, names in os.walk(top):
                for name in names:
                    try:
                        total += os.lstat(os.path.join(base, name)).st_size
                    except OSError:  # removed meanwhile
                        pass
        return total

    def clear(self) -> int:
        """Remove everything this store owns; returns how many entries were removed."""
        count = len(self.entries())
        for top in self._owned():
            shutil.rmtree(top, ignore_errors=True)
        return count


DERIVATIONS = Store("derivations", "the equations of motion of a model file", None, "{key}")
PREPARED = Store("prepared", "a model file's recorded outcome (brim eig, brim simulate)",
                 "prepared", "{derivation}/prepared-{key}.json")
PARAMETERS = Store("parameters", "the parameter values of a measured data set",
                   "parameters", "{key}.json")
CASADI = Store("casadi", "a serialized CasADi function of a model", "casadi",
               "{key}/{name}.casadi")
NATIVE = Store("native", "a CasADi function compiled to C", "native", "{key}/{name}.so")

STORES: dict[str, Store] = {s.name: s for s in
                            (DERIVATIONS, PREPARED, PARAMETERS, CASADI, NATIVE)}
"""Every store, by name, in the order ``brim cache info`` lists them."""


def store(name: str) -> Store:
    """The store called ``name``.

    Raises
    ------
    UnknownStore
        No store has that name; the message lists the names.

    Examples
    --------
    >>> store("native").subfolder
    'native'
    >>> store("nope")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    brim_cli.store.stores.UnknownStore: unknown store 'nope' (the stores: derivations, ...)
    """
    try:
        return STORES[name]
    except KeyError:
        raise UnknownStore(f"unknown store {name!r} (the stores: "
                           f"{', '.join(STORES)})") from None
