"""Measured bicycles and riders shipped with the package, loaded offline.

The data are the ``data/`` folder of BicycleParameters (BSD-2-Clause style
licence, see ``data/bicycleparameters/LICENSE.txt`` and ``PROVENANCE.txt``).
"""

from __future__ import annotations

import contextlib
import difflib
import io
import warnings
from importlib.resources import files
from pathlib import Path
from typing import Any

from brim_cli.parameters.values import BicycleParameterError

__all__ = ["available_bicycles", "available_riders", "data_path", "load_bicycle"]


def data_path() -> Path:
    """Folder of the bundled BicycleParameters data (``pathToData``)."""
    return Path(str(files("brim_cli.parameters").joinpath("data", "bicycleparameters")))


def available_bicycles(path: Path | None = None) -> list[str]:
    """Names of the bicycles in a data folder (default: the bundled one)."""
    root = Path(path) if path is not None else data_path()
    return sorted(p.name for p in (root / "bicycles").iterdir() if p.is_dir())


def available_riders(path: Path | None = None) -> list[str]:
    """Names of the riders in a data folder (default: the bundled one)."""
    root = Path(path) if path is not None else data_path()
    return sorted(p.name for p in (root / "riders").iterdir() if p.is_dir())


def _unknown(kind: str, name: str, known: list[str]) -> BicycleParameterError:
    close = difflib.get_close_matches(name, known, n=2)
    hint = f"; did you mean {' or '.join(map(repr, close))}?" if close else ""
    return BicycleParameterError(f"unknown {kind} {name!r}{hint} (available: "
                                 f"{', '.join(known)})")


def load_bicycle(name: str, rider: str | None = None, *, path: str | Path | None = None,
                 verbose: bool = False) -> Any:
    """A ``bicycleparameters.Bicycle``, optionally with a rider, from local data.

    Parameters
    ----------
    name : str
        Bicycle name, e.g. ``"Benchmark"`` or ``"Browser"``.
    rider : str, optional
        Rider to seat on the bicycle (``add_rider(rider, reCalc=True)``: the
        rider's inertia is computed with yeadon from the anthropometric data;
        the precomputed rider files are stale).
    path : path, optional
        A BicycleParameters data folder; default the bundled one.
    verbose : bool, optional
        Let bicycleparameters print its messages.

    Examples
    --------
    >>> bike = load_bicycle("Browser", rider="Jason")
    >>> bike.hasRider
    True
    """
    import bicycleparameters as bp

    root = Path(path) if path is not None else data_path()
    if not (root / "bicycles").is_dir():
        raise BicycleParameterError(f"{root} is not a BicycleParameters data folder "
                                    "(it has no 'bicycles' folder).")
    bicycles = available_bicycles(root)
    if name not in bicycles:
        raise _unknown("bicycle", name, bicycles)
    if rider is not None:
        riders = available_riders(root)
        if rider not in riders:
            raise _unknown("rider", rider, riders)
        config = root / "riders" / rider / "RawData" / f"{rider}{name}YeadonCFG.txt"
        if not config.exists():
            pairs = sorted(p.name[len(rider):-len("YeadonCFG.txt")] for p in
                           (root / "riders" / rider / "RawData").glob(f"{rider}*YeadonCFG.txt"))
            raise BicycleParameterError(
                f"rider {rider!r} has no configuration for bicycle {name!r} "
                f"({config.name}); {rider} can ride: {', '.join(pairs) or 'none'}")
    sink = contextlib.nullcontext() if verbose else contextlib.redirect_stdout(io.StringIO())
    with sink, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        bicycle = bp.Bicycle(name, pathToData=str(root))
        if rider is not None:
            with _pristine_yeadon_densities() as densities:
                try:
                    bicycle.add_rider(rider, reCalc=True)
                except Exception as exc:  # yeadon and bicycleparameters raise bare ones
                    raise BicycleParameterError(
                        f"cannot seat rider {rider!r} on {name!r}: bicycleparameters/yeadon "
                        f"failed: {type(exc).__name__}: {exc}") from exc
            human = getattr(bicycle, "human", None)
            if human is not None:
                # The rider keeps the densities it was scaled with, whatever loads later.
                human.segmental_densities = densities
    return bicycle


_DENSITIES: dict[str, dict[str, float]] | None = None


@contextlib.contextmanager
def _pristine_yeadon_densities() -> Any:
    """yeadon's density table, fresh for one rider.

    ``yeadon.Human.scale_human_by_mass`` scales the class-level table of
    segment densities in place, so every rider loaded in a process starts from
    the previous rider's scaled densities (the third load of Rigidcl with
    Charlie fails its mass check). Each load gets its own copy of the table as
    it was when brim_cli first saw it.
    """
    import copy

    from yeadon.human import Human

    global _DENSITIES
    if _DENSITIES is None:
        _DENSITIES = copy.deepcopy(Human.segmental_densities)
    fresh = copy.deepcopy(_DENSITIES)
    Human.segmental_densities = fresh
    try:
        yield fresh
    finally:
        Human.segmental_densities = copy.deepcopy(_DENSITIES)
