"""Turn lists of sympy expressions into fast numeric Python functions.

The expressions are put through one common-subexpression elimination and
printed as straight-line Python with bare function names (``sin``, ``sqrt``),
so that the same source runs on floats (``math``) or on complex numbers
(``cmath``, used for complex-step derivatives in the linearization).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import sympy as sm
from sympy.printing.pycode import PythonCodePrinter

from brim_cli.dynamics.runtime import FUNCTIONS, CompiledFunction

__all__ = ["NumericFunction", "Program", "count_operations", "directional_derivative"]


_FUNCTIONS = FUNCTIONS


class _Printer(PythonCodePrinter):
    """Bare function names; constants by name."""

    def __init__(self) -> None:
        super().__init__({"fully_qualified_modules": False, "standard": "python3"})

    def _print_Function(self, expr: sm.Function) -> str:
        name = type(expr).__name__
        if name in _FUNCTIONS or name in ("atan2", "sign"):
            return f"{name}({', '.join(self._print(a) for a in expr.args)})"
        return super()._print_Function(expr)

    def _print_Pi(self, expr: Any) -> str:
        return "pi"

    def _print_Exp1(self, expr: Any) -> str:
        return "E"

    def _print_Pow(self, expr: sm.Pow, rational: bool = False) -> str:
        base, exp = expr.args
        if exp == sm.S.Half:
            return f"sqrt({self._print(base)})"
        if exp == -sm.S.Half:
            return f"1/sqrt({self._print(base)})"
        return super()._print_Pow(expr, rational=rational)

    def _print_Abs(self, expr: sm.Abs) -> str:
        return f"abs({self._print(expr.args[0])})"

    def _print_Rational(self, expr: sm.Rational) -> str:
        return f"{expr.p}/{expr.q}"

    def _print_Float(self, expr: sm.Float) -> str:
        return repr(float(expr))


def count_operations(expressions: Sequence[sm.Expr]) -> int:
    """Number of operations of the expressions (sympy ``count_ops``)."""
    return int(sum(sm.count_ops(e) for e in expressions))


class Program:
    """A straight-line program: assignments ``(symbol, expression)`` and outputs.

    Outputs and later assignments may use the symbols of earlier assignments.
    """

    def __init__(self, assignments: Sequence[tuple[sm.Symbol, sm.Expr]],
                 outputs: Sequence[sm.Expr]) -> None:
        self.assignments = list(assignments)
        self.outputs = list(outputs)

    def expand(self) -> list[sm.Expr]:
        """The outputs with every assignment substituted (can be large)."""
        values: dict[sm.Symbol, sm.Expr] = {}
        for sym, value in self.assignments:
            values[sym] = value.xreplace(values)
        return [sm.sympify(out).xreplace(values) for out in self.outputs]

    def count_operations(self) -> int:
        """Operations of the assignments and outputs."""
        return count_operations([v for _, v in self.assignments] + self.outputs)


def directional_derivative(expressions: Sequence[sm.Expr], variables: Sequence[sm.Symbol],
                           directions: Sequence[sm.Expr], prefix: str = "_w") -> Program:
    """Derivatives of ``expressions`` along ``variables' = directions``, as a program.

    Forward-mode differentiation of the common-subexpression form: every
    assignment ``w = f(...)`` gets ``dw = sum(df/ds * ds)``, which only
    differentiates small expressions. The outputs are the derivatives; the
    program also computes the expressions themselves on the way. This is the
    time derivative when ``variables`` are the coordinates and ``directions``
    their rates (speeds held constant).
    """
    rates: dict[sm.Basic, sm.Expr] = {v: sm.sympify(d) for v, d in zip(variables, directions)
                                      if d != 0}
    substitutions, reduced = sm.cse(list(expressions), symbols=sm.numbered_symbols(prefix),
                                    order="none")
    assignments: list[tuple[sm.Symbol, sm.Expr]] = []

    def derivative(expr: sm.Expr) -> sm.Expr:
        expr = sm.sympify(expr)
        terms = [expr.diff(s) * rates[s] for s in expr.free_symbols if s in rates]
        return sm.Add(*terms)

    for sym, value in substitutions:
        assignments.append((sym, value))
        rate = derivative(value)
        if rate != 0:
            rate_symbol = sm.Symbol(f"{sym.name}_rate")
            assignments.append((rate_symbol, rate))
            rates[sym] = rate_symbol
    return Program(assignments, [derivative(e) for e in reduced])


class NumericFunction:
    """A numeric function of groups of arguments, made from sympy expressions.

    Parameters
    ----------
    name : str
        Name of the generated function.
    arguments : sequence of (str, sequence of symbols)
        Argument groups, each passed as one array at call time.
    expressions : sequence of sympy expressions
        What the function returns, as one flat array.

    Examples
    --------
    >>> import sympy as sm
    >>> x, a = sm.symbols("x a")
    >>> f = NumericFunction("f", [("x", [x]), ("p", [a])], [a * sm.sin(x), x**2])
    >>> f([0.5], [2.0]).round(6).tolist()
    [0.958851, 0.25]
    """

    def __init__(self, name: str, arguments: Sequence[tuple[str, Sequence[sm.Basic]]],
                 expressions: Sequence[sm.Expr],
                 preamble: Sequence[tuple[sm.Symbol, sm.Expr]] = ()) -> None:
        self.name = name
        self.arguments = [(group, list(symbols)) for group, symbols in arguments]
        self.n_outputs = len(expressions)
        replacements: dict[sm.Basic, sm.Symbol] = {}
        unpack: list[str] = []
        for group, symbols in self.arguments:
            names = [f"{group}_{i}" for i in range(len(symbols))]
            replacements.update({s: sm.Symbol(n) for s, n in zip(symbols, names)})
            if names:
                unpack.append(f"    {', '.join(names)}, = {group}")
        known = set(replacements.values())
        preamble = [(sym, sm.sympify(value).xreplace(replacements)) for sym, value in preamble]
        self._check_free([v for _, v in preamble], known, [s for s, _ in preamble])
        known |= {sym for sym, _ in preamble}
        exprs = [sm.sympify(e).xreplace(replacements) for e in expressions]
        self._check_free(exprs, known)
        subexpressions, reduced = sm.cse(exprs, symbols=sm.numbered_symbols("_x"),
                                         order="none")
        printer = _Printer()
        lines = [f"def {name}({', '.join(g for g, _ in self.arguments)}):", *unpack]
        lines += [f"    {printer.doprint(sym)} = {printer.doprint(value)}"
                  for sym, value in [*preamble, *subexpressions]]
        body = ", ".join(printer.doprint(e) for e in reduced)
        lines.append(f"    return [{body}]")
        self.source = "\n".join(lines) + "\n"
        self._program = Program([*preamble, *subexpressions], list(reduced))
        self._operations: int | None = None
        self._compiled = CompiledFunction(self.source, self.name, self.n_outputs)

    @property
    def operations(self) -> int:
        """Operations of the generated straight-line code."""
        if self._operations is None:
            self._operations = self._program.count_operations()
        return self._operations

    @staticmethod
    def _check_free(exprs: list[sm.Expr], known: set[sm.Basic],
                    sequential: list[sm.Basic] | None = None) -> None:
        unknown: set[sm.Basic] = set()
        if sequential is not None:  # assignments may use the earlier ones
            known = set(known)
            for expr, sym in zip(exprs, sequential):
                unknown |= sm.sympify(expr).free_symbols - known
                known.add(sym)
            exprs = []
        for expr in exprs:
            unknown |= expr.free_symbols - known
            unknown |= {f for f in expr.atoms(sm.Function) if isinstance(
                f, sm.core.function.AppliedUndef)}
            unknown |= expr.atoms(sm.Derivative)
        if unknown:
            names = ", ".join(sorted(map(str, unknown))[:10])
            raise ValueError(f"The expressions depend on symbols that are not arguments: "
                             f"{names}.")

    def __call__(self, *args: Any, complex_step: bool = False) -> np.ndarray:
        """Evaluate; with ``complex_step=True`` the arguments may be complex."""
        return self._compiled(*args, complex_step=complex_step)
