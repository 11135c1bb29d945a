"""CasADi functions of a model kept on disk, so a second run builds no graph.

Building the compiled graph of a model (`brim_cli.dynamics.compiled`) runs the
engine's programs on CasADi symbols: 0.1 s for a Whipple bicycle, 0.8 s for
the tutorial bicycle-rider, before any function is made from it. A function
made once is stored serialized (``Function.serialize``) and read back by later
runs (the linearization function of the rider: 0.06 s).

Entries are the `brim_cli.store.CASADI` store:
``<cache>/casadi/<key>/<name>.casadi`` in the cache folder (so
``$BRIM_CACHE_DIR`` is honoured). The key hashes the engine spec, the
parameter count, CasADi's version and the source of the modules that build the
graph, so a changed translation never reads an old entry. Files are written atomically
(`brim_cli.store.write_with`); an unwritable cache only costs the rebuild.

Examples
--------
``model_function(numeric, "linearization")`` is what
`brim_cli.dynamics.jacobians` calls; ``model_function(numeric, "rhs")`` the
state derivative without building the graph when stored.
"""

from __future__ import annotations

import hashlib
import json
import weakref
from pathlib import Path
from typing import Any

from brim_cli.store import CASADI, write_with

__all__ = ["memo", "model_function", "spec_key"]

FORMAT = 1
_MEMO: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
_LOADED: dict[str, Any] = {}


def _translation_source() -> bytes:
    from brim_cli.dynamics import compiled, runtime

    return Path(compiled.__file__).read_bytes() + Path(runtime.__file__).read_bytes()


def spec_key(spec: dict[str, Any], n_parameters: int) -> str:
    """Hash of what determines a model's CasADi graph."""
    from brim_cli.dynamics.compiled import casadi

    digest = hashlib.sha256()
    digest.update(json.dumps({"spec": spec, "n_parameters": n_parameters,
                              "casadi": casadi.__version__, "format": FORMAT},
                             sort_keys=True, default=str).encode())
    digest.update(_translation_source())
    return digest.hexdigest()[:32]


def memo(numeric: Any) -> dict[str, Any]:
    """Things made from ``numeric`` in this process (not an attribute, so ``numeric``
    pickles as before and its sweep workers load from the store themselves)."""
    return _MEMO.setdefault(numeric, {})


def model_function(numeric: Any, name: str) -> Any:
    """``numeric.compiled.function(name)``, from the store when it is there.

    ``numeric`` is a `brim_cli.dynamics.eoms.NumericEquationsOfMotion`. The
    graph is built (``numeric.compiled``) only when the entry is missing.
    """
    from brim_cli.dynamics.compiled import casadi

    functions = memo(numeric)
    if name in functions:
        return functions[name]
    path = CASADI.path(key=spec_key(numeric.spec, len(numeric.parameters)), name=name)
    function = _LOADED.get(str(path))  # another copy of the same equations (a sweep point)
    if function is None and getattr(numeric, "_compiled", None) is None and path.is_file():
        try:
            function = casadi.Function.load(str(path))
        except (RuntimeError, OSError):  # a damaged entry is rebuilt
            function = None
    if function is None:
        function = numeric.compiled.function(name)
        try:
            write_with(path, function.save)
        except (OSError, RuntimeError):  # an unwritable cache costs the rebuild only
            pass
    functions[name] = _LOADED[str(path)] = function
    return function
