"""The central inertia of a rigid body, read from its dyadic.

Components describe and give values to their inertia symbols with these
helpers, and `brim_cli.dynamics.form_eoms` assembles the mass matrix from
them. They live at the foundation because both floors need them and neither
may reach into the other: the component framework (`brim_cli.core`) sits above
the equations (`brim_cli.dynamics`), and importing this module loads nothing
of either.

Examples
--------
>>> import sympy as sm
>>> from sympy.physics.mechanics import RigidBody, inertia
>>> body = RigidBody("wheel")
>>> ixx, iyy = sm.symbols("ixx iyy")
>>> body.central_inertia = inertia(body.frame, ixx, iyy, ixx)
>>> inertia_entries(body)
{(0, 0): ixx, (1, 1): iyy, (2, 2): ixx}
>>> inertia_matrix(body)
Matrix([
[ixx,   0,   0],
[  0, iyy,   0],
[  0,   0, ixx]])
"""

from __future__ import annotations

import sympy as sm
from sympy.physics.mechanics import RigidBody

__all__ = ["inertia_entries", "inertia_matrix"]


def inertia_entries(body: RigidBody) -> dict[tuple[int, int], sm.Expr]:
    """Upper-triangle entries ``(i, j) -> value`` of a body's central inertia matrix.

    Read from the dyadic's terms when they are in the body frame (cheap),
    otherwise from ``to_matrix``.
    """
    frame = body.frame
    basis = {frame.x: 0, frame.y: 1, frame.z: 2}
    full: dict[tuple[int, int], sm.Expr] = {}
    for coefficient, first, second in body.central_inertia.args:
        if first not in basis or second not in basis:
            matrix = body.central_inertia.to_matrix(frame)
            return {(i, j): matrix[i, j] for i in range(3) for j in range(i, 3)
                    if matrix[i, j] != 0}
        key = (basis[first], basis[second])
        full[key] = full.get(key, 0) + coefficient
    return {(i, j): value for (i, j), value in full.items() if i <= j and value != 0}


def inertia_matrix(body: RigidBody) -> sm.Matrix:
    """The central inertia matrix of ``body`` in its frame (symmetric)."""
    matrix = sm.zeros(3, 3)
    for (i, j), value in inertia_entries(body).items():
        matrix[i, j] = matrix[j, i] = value
    return matrix
