"""The names of symbols as model files, outputs and messages write them.

A coordinate, speed or input of a model is a function of time, ``bicycle_q4(t)``;
a parameter is a plain symbol, ``bicycle_rear_wheel_radius``. Model files,
trajectory.csv, metadata.json and every message name both without the ``(t)``.
This module is the one place that spells a symbol so; it imports sympy only
when it is called with a sympy object, so the start-up of a command with a
prepared record does not load sympy for it.
"""

from __future__ import annotations

from typing import Any

__all__ = ["symbol_name"]

_APPLIED_UNDEF: type | None = None  # sympy's class of functions of time, on first use


def symbol_name(symbol: Any) -> str:
    """The name of ``symbol`` as model files write it.

    Parameters
    ----------
    symbol : sympy.Basic
        A function of time (a coordinate, speed or input) or a plain symbol.

    Returns
    -------
    str
        The function's name for a function of time, ``str(symbol)`` otherwise.

    Examples
    --------
    >>> import sympy as sm
    >>> t = sm.Symbol("t")
    >>> symbol_name(sm.Function("bicycle_q4")(t))
    'bicycle_q4'
    >>> symbol_name(sm.Symbol("g"))
    'g'
    """
    global _APPLIED_UNDEF
    if _APPLIED_UNDEF is None:
        from sympy.core.function import AppliedUndef

        _APPLIED_UNDEF = AppliedUndef
    return symbol.func.__name__ if isinstance(symbol, _APPLIED_UNDEF) else str(symbol)
