r"""Equations of motion as LaTeX, for Jupyter (``EquationsOfMotion._repr_latex_``).

What is shown is what `form_eoms` forms symbolically: the kinematic differential
equations, the holonomic and velocity constraints, the potential energy, and the
dynamics as the equation they are assembled into numerically,
``M(q) u' + A(q)^T lambda = F(t, q, u, r)`` with ``M = sum(m Jv^T Jv + Jw^T I Jw)``.

It stays cheap for big models: an expression is printed only when it has at
most ``max_operations`` nodes (counted with an early stop, never a full
``count_ops``), and at most ``max_lines`` equations are shown, with a note of
how many more there are. ``brim derive FILE -o DIR`` writes them all
(``equations.tex``).

Examples
--------
>>> import sympy as sm
>>> from sympy.physics.mechanics import dynamicsymbols
>>> q = dynamicsymbols("cart_q1")
>>> latex_name(q)
'\\mathrm{cart\\_q_{1}}'
"""

from __future__ import annotations

import re
from itertools import islice
from typing import Any

import sympy as sm
from sympy.printing.latex import LatexPrinter

from brim_cli.naming import symbol_name

__all__ = ["MAX_LINES", "MAX_OPERATIONS", "eoms_latex", "latex_name", "small"]

MAX_LINES = 40
"""Equations shown at most."""
MAX_OPERATIONS = 150
"""Nodes an expression may have to be printed."""


def latex_name(symbol: Any) -> str:
    """A symbol's name, upright, with a trailing number as a subscript:
    ``bike_q4`` -> ``\\mathrm{bike\\_q_{4}}``."""
    name = symbol_name(symbol)
    match = re.fullmatch(r"(.*?)(\d+)", name)
    head, number = (match.group(1), match.group(2)) if match else (name, "")
    text = head.replace("_", r"\_")
    return rf"\mathrm{{{text}_{{{number}}}}}" if number else rf"\mathrm{{{text}}}"


def small(expr: Any, limit: int = MAX_OPERATIONS) -> bool:
    """Whether ``expr`` has at most ``limit`` nodes (stops counting beyond it)."""
    nodes = sm.preorder_traversal(sm.sympify(expr))
    return sum(1 for _ in islice(nodes, limit + 1)) <= limit


class _Printer(LatexPrinter):
    """Dynamic symbols without ``(t)`` and with a dot for their time derivative."""

    def __init__(self) -> None:
        super().__init__({"mul_symbol": None})

    def _print_Symbol(self, expr: Any, style: str = "plain") -> str:
        return latex_name(expr)

    def _print_Function(self, expr: Any, exp: Any = None) -> str:
        if isinstance(expr, sm.core.function.AppliedUndef) and expr.args == (sm.Symbol("t"),):
            text = latex_name(expr)
            return rf"\left({text}\right)^{{{exp}}}" if exp else text
        return super()._print_Function(expr, exp)

    def _print_Derivative(self, expr: Any) -> str:
        (variable, count), = expr.variable_count or ((None, 0),)
        if (isinstance(expr.expr, sm.core.function.AppliedUndef) and len(expr.variable_count)
                == 1 and variable == sm.Symbol("t") and count <= 2):
            dots = r"\dot" if count == 1 else r"\ddot"
            return rf"{dots}{{{latex_name(expr.expr)}}}"
        return super()._print_Derivative(expr)


def eoms_latex(eoms: Any, max_lines: int = MAX_LINES,
               max_operations: int = MAX_OPERATIONS) -> str:
    """The LaTeX of an `EquationsOfMotion` (see the module doc), one ``aligned`` block."""
    printer = _Printer()
    t = sm.Symbol("t")
    lines: list[str] = []
    hidden = {"long": 0, "more": 0}

    def show(lhs: str, expr: Any, long: bool = False) -> None:
        if len(lines) >= max_lines:
            hidden["more"] += 1
            return
        if long or not small(expr, max_operations):
            hidden["long"] += 1
            lines.append(rf"{lhs} &= \text{{(more than {max_operations} operations)}}")
            return
        lines.append(f"{lhs} &= {printer.doprint(eoms.to_dynamic(expr))}")

    def heading(text: str, math: str = "") -> None:
        if len(lines) < max_lines:
            lines.append(rf"&\text{{{text}}}{math}")

    n_u, n_c = len(eoms.speeds_all), eoms.velocity_jacobian.shape[0]
    heading(f"dynamics ({len(eoms.bodies)} bodies, {len(eoms.loads)} loads; assembled "
            "numerically):")
    lines.append(r"M(q)\,\dot{u} + A(q)^{T} \lambda &= F(t, q, u, r), \quad "
                 r"M = \textstyle\sum_b m_b J_{v,b}^{T} J_{v,b} + J_{\omega,b}^{T} I_b "
                 rf"J_{{\omega,b}} \quad ({n_u} \times {n_u})")
    heading("kinematic differential equations:")
    for q, rate in zip(eoms.q, eoms.qdot):
        show(printer.doprint(sm.Derivative(q, t)), rate)
    if len(eoms.holonomic):
        heading("holonomic constraints:")
        for constraint in eoms.holonomic:
            show("0", constraint)
    if n_c:
        heading("velocity constraints ", r"A(q)\,u + b = 0\text{:}")
        speeds = [eoms.plain[s] for s in eoms.speeds_all]
        for i in range(n_c):
            row = eoms.velocity_jacobian[i, :]
            if not small(row, max_operations):  # cheap: never multiplied out when long
                show("0", None, long=True)
                continue
            show("0", sum((row[j] * speeds[j] for j in range(len(speeds))),
                          eoms.velocity_bias[i]))
    heading("potential energy:")
    show("V", eoms.potential_energy)
    notes = []
    if hidden["more"]:
        notes.append(f"{hidden['more']} more equations not shown")
    if hidden["long"]:
        notes.append(f"{hidden['long']} long expressions not printed")
    if notes:
        lines.append(rf"&\text{{({'; '.join(notes)}: brim derive FILE -o DIR writes them "
                     r"all to equations.tex)}")
    return "$$\n\\begin{aligned}\n" + " \\\\\n".join(lines) + "\n\\end{aligned}\n$$"
