"""From a yeadon ``Human`` (a rider added to a bicycle) to rider parameters.

yeadon's frames have z up and y backwards; the rider here has x forward, y to
the right and z down, so vectors map by ``R = [[0, -1, 0], [-1, 0, 0], [0, 0, -1]]``
and inertias by ``R I R^T``. Distances between joint centres come from yeadon's
segment positions and the anthropometric measurements (``human.meas``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from brim_cli.parameters.values import BicycleParameterError

__all__ = ["YEADON_TO_RIDER", "human_of", "segment_inertia", "combined", "distance"]

YEADON_TO_RIDER = np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])


def human_of(bicycle: Any, needs: str = "The rider") -> Any:
    """The yeadon Human of a bicycle with a rider; a clear error without one."""
    human = getattr(bicycle, "human", None)
    if human is None:
        name = getattr(bicycle, "bicycleName", "the bicycle")
        raise BicycleParameterError(
            f"{needs} needs a rider on {name}: load it with "
            f"brim_cli.load_bicycle({name!r}, rider='Jason') (the rider's inertia is "
            "computed with yeadon).")
    return human


def to_rider_frame(inertia: Any, rotation: Any | None = None) -> np.ndarray:
    """A yeadon inertia (global frame, or a segment frame if ``rotation`` is None)
    expressed in the rider frame; ``rotation`` is yeadon's segment ``rot_mat``."""
    inertia = np.asarray(inertia, dtype=float)
    if rotation is not None:  # global -> segment frame
        rotation = np.asarray(rotation, dtype=float)
        inertia = rotation.T @ inertia @ rotation
    return YEADON_TO_RIDER @ inertia @ YEADON_TO_RIDER.T


def segment_inertia(segment: Any) -> np.ndarray:
    """Central inertia of a yeadon segment in its own frame, as a rider-frame matrix."""
    return to_rider_frame(segment.rel_inertia)


def combined(human: Any, names: tuple[str, ...], frame_of: Any) -> tuple[float, np.ndarray,
                                                                          np.ndarray]:
    """Mass, centre of mass (global) and inertia (in ``frame_of``'s frame, rider axes)."""
    mass, com, inertia = human.combine_inertia(names)
    return float(mass), np.asarray(com, dtype=float).ravel(), to_rider_frame(
        inertia, frame_of.rot_mat)


def distance(a: Any, b: Any) -> float:
    """Distance between two yeadon positions."""
    return float(np.linalg.norm(np.asarray(a, dtype=float).ravel()
                                - np.asarray(b, dtype=float).ravel()))


def inertia_values(entries: dict[tuple[int, int], Any], matrix: np.ndarray) -> dict:
    """Map a body's inertia symbols (``inertia_entries``) to a numeric matrix."""
    import sympy as sm

    return {value: float(matrix[i, j]) for (i, j), value in entries.items()
            if isinstance(value, sm.Symbol)}
