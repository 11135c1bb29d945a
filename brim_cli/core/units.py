"""The units a component may declare for its symbols, and what each is made of.

A component gives every symbol a unit where it declares it
(``_add_symbol(..., unit="m")``, see `brim_cli.core.base.BrimBase`); masses and
inertias of its bodies are kg and kg m^2 by themselves. A unit is one of the
strings of `UNITS`, SI throughout, so a typo is an error where the symbol is
declared rather than a wrong label in a plot. ``"1"`` is a pure number (a gear
ratio): dimensionless things say ``"1"``, never "unit not known".

Each unit maps onto powers of kilogram, metre, second and radian (`dimension`),
so that the units of an expression can be checked: the energy of a model must be
kg m^2 s^-2 whatever the parameters (``tests/test_units.py`` scales every
parameter by its unit and checks that the energy scales as a joule does). The
radian is kept as a dimension of its own: N m/rad and N m are different
declarations, and a stiffness times an angle is a torque.

Examples
--------
>>> dimension("N m/rad")
(1, 2, -2, -1)
>>> dimension("J") == dimension("N m")
True
"""

from __future__ import annotations

__all__ = ["DIMENSIONLESS", "UNITS", "check_unit", "dimension"]

DIMENSIONLESS = "1"

# Powers of (kg, m, s, rad) of every unit a symbol may declare.
UNITS: dict[str, tuple[int, int, int, int]] = {
    DIMENSIONLESS: (0, 0, 0, 0),
    "kg": (1, 0, 0, 0),
    "m": (0, 1, 0, 0),
    "s": (0, 0, 1, 0),
    "rad": (0, 0, 0, 1),
    "kg m^2": (1, 2, 0, 0),
    "m/s": (0, 1, -1, 0),
    "rad/s": (0, 0, -1, 1),
    "m/s^2": (0, 1, -2, 0),
    "N": (1, 1, -2, 0),
    "N m": (1, 2, -2, 0),
    "J": (1, 2, -2, 0),
    "N/m": (1, 0, -2, 0),
    "N s/m": (1, 0, -1, 0),
    "N m/rad": (1, 2, -2, -1),
    "N m s/rad": (1, 2, -1, -1),
}
"""Every unit a symbol may declare, with its powers of kg, m, s and rad."""


def check_unit(unit: str) -> str:
    """``unit`` if it is one of `UNITS`, else a `ValueError` that lists them.

    Examples
    --------
    >>> check_unit("kg m^2")
    'kg m^2'
    """
    if unit not in UNITS:
        raise ValueError(f"unknown unit {unit!r}; a symbol's unit is one of: "
                         f"{', '.join(repr(u) for u in UNITS)}")
    return unit


def dimension(unit: str) -> tuple[int, int, int, int]:
    """Powers of (kg, m, s, rad) of a unit of `UNITS`."""
    return UNITS[check_unit(unit)]
