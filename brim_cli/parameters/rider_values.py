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

__all__ = ["YEADON_TO_RIDER", "body_inertia_values", "body_inertia_values_from_yeadon",
           "combined", "distance", "human_of", "segment_inertia"]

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


_COMPONENTS = {"ixx": (0, 0), "iyy": (1, 1), "izz": (2, 2), "ixy": (0, 1), "iyz": (1, 2),
               "izx": (0, 2), "iyx": (0, 1), "izy": (1, 2), "ixz": (0, 2)}


def body_inertia_values(body: Any, *values: Any, **components: Any) -> dict:
    """Values for the entries of a body's central inertia, keyed by those entries.

    ``values`` are ``ixx, iyy, izz, ixy, iyz, izx`` in that order (as many as
    given), or a single 3 x 3 matrix; ``components`` name entries (``ixz`` is
    ``izx``, ...). The keys are the elements of the body's inertia matrix in its
    own frame (its inertia symbols); entries that are zero there are left out.

    Examples
    --------
    >>> from sympy.physics.mechanics import RigidBody
    >>> values = body_inertia_values(RigidBody("b"), 1, 2, izx=3)
    >>> {str(k): v for k, v in values.items()}
    {'b_ixx': 1, 'b_iyy': 2, 'b_izx': 3}
    """
    if values and np.size(values[0]) == 9:
        matrix = np.asarray(values[0]).reshape(3, 3)
        given = {name: matrix[_COMPONENTS[name]] for name in
                 ("ixx", "iyy", "izz", "ixy", "iyz", "izx")}
    else:
        given = dict(zip(("ixx", "iyy", "izz", "ixy", "iyz", "izx"), values))
    unknown = set(components) - set(_COMPONENTS)
    if unknown:
        raise TypeError(f"unknown inertia components {sorted(unknown)}; "
                        f"use {sorted(_COMPONENTS)}")
    given.update(components)
    entries = body.central_inertia.to_matrix(body.frame)
    out: dict = {}
    for name, value in given.items():
        entry = entries[_COMPONENTS[name]]
        if entry != 0:
            out[entry] = value
    return out


def body_inertia_values_from_yeadon(body: Any, inertia: Any) -> dict:
    """`body_inertia_values` of a yeadon inertia (z up, y backwards) in rider axes."""
    return body_inertia_values(body, to_rider_frame(inertia))
