"""Every on-disk cache of brim_cli: where it is, its stores, atomic writes, version keys.

The foundation under every package that caches (the derivations of
`brim_cli.model_files.derive`, the prepared records, the parameter values of
measured data sets, the CasADi functions and native libraries of
`brim_cli.dynamics`): none of them computes a cache path or writes a cache
file by hand. It imports only the standard library (and `versions` reads
sympy's version number).

* `cache_root`: ``$BRIM_CACHE_DIR``, else ``$XDG_CACHE_HOME/brim_cli``, else
  ``~/.cache/brim_cli``;
* `STORES`: the named stores (`DERIVATIONS`, `PREPARED`, `PARAMETERS`,
  `CASADI`, `NATIVE`), each with its folder, ``path``, ``entries``, ``size``
  and ``clear`` (see `brim_cli.store.stores`);
* `write_text`, `write_bytes`, `write_with`, `write_folder`, `scratch_folder`:
  atomic writes (see `brim_cli.store.atomic`);
* `versions`, `source_hash`, `installed`: what keys hold besides their inputs
  (see `brim_cli.store.versions`).
"""

from brim_cli.store.atomic import (
    default_file_mode, scratch_folder, write_bytes, write_folder, write_text, write_with)
from brim_cli.store.location import cache_root
from brim_cli.store.stores import (
    CASADI, DERIVATIONS, NATIVE, PARAMETERS, PREPARED, STORES, Store, UnknownStore, store)
from brim_cli.store.versions import CACHE_FORMAT, installed, source_hash, versions

__all__ = ["CACHE_FORMAT", "CASADI", "DERIVATIONS", "NATIVE", "PARAMETERS", "PREPARED",
           "STORES", "Store", "UnknownStore", "cache_root", "default_file_mode",
           "installed", "scratch_folder", "source_hash", "store", "versions", "write_bytes",
           "write_folder", "write_text", "write_with"]
