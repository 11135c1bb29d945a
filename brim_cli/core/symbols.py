"""The symbols an expression depends on, and which values are a symbol by themselves."""

from __future__ import annotations

from typing import Any

import sympy as sm
from sympy.physics.mechanics import dynamicsymbols, find_dynamicsymbols

__all__ = ["is_named", "symbols_of"]

_t = dynamicsymbols._t


def symbols_of(expr: Any) -> set[sm.Basic]:
    """Free symbols and dynamic symbols of an expression, without time.

    Examples
    --------
    >>> import sympy as sm
    >>> from sympy.physics.mechanics import dynamicsymbols
    >>> q, m = dynamicsymbols("q"), sm.Symbol("m")
    >>> sorted(map(str, symbols_of(m * q + sm.Symbol("t"))))
    ['m', 'q(t)']
    """
    expr = sm.sympify(expr)
    found = set(find_dynamicsymbols(expr)) if expr.has(_t) else set()
    found |= {s for s in expr.free_symbols if s != _t}
    return found


def is_named(value: Any) -> bool:
    """Whether ``value`` is one symbol or one dynamic symbol of time (not an expression).

    Examples
    --------
    >>> import sympy as sm
    >>> from sympy.physics.mechanics import dynamicsymbols
    >>> is_named(sm.Symbol("r")), is_named(dynamicsymbols("q")), is_named(2 * sm.Symbol("r"))
    (True, True, False)
    """
    return isinstance(value, sm.Symbol) or (
        isinstance(value, sm.core.function.AppliedUndef) and value.args == (_t,))
