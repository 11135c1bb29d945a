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

__all__ = ["NumericFunction", "Program", "count_operations", "directional_derivative",
           "linear_jacobian"]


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


def linear_jacobian(matrix: Any, variables: Sequence[sm.Symbol]) -> sm.Matrix:
    """``matrix.jacobian(variables)`` of expressions linear in ``variables``.

    Velocities are linear in the generalized speeds (Kane's method rests on it),
    so their partial velocities are coefficients, read off in one pass over each
    expression: a sum's are the sums of its terms', a product's the product of its
    other factors and the coefficients of its one factor with speeds. sympy's
    ``diff`` instead walks the whole expression once per speed, and its product
    rule visits every factor; on the tutorial bicycle-rider this is 6x faster.
    An expression that is not linear in this sense (a speed in a power or a
    function, two factors with speeds) is differentiated by sympy as before.

    >>> x, y, a, b = sm.symbols("x y a b")
    >>> linear_jacobian(sm.Matrix([a * (x + b * y), sm.sin(a) * y + 3]), [x, y])
    Matrix([
    [a,    a*b],
    [0, sin(a)]])
    """
    variables = list(variables)
    wanted = set(variables)
    seen: dict[sm.Basic, bool] = {}

    def has(expr: sm.Basic) -> bool:  # memoized: sympy's free_symbols is not
        found = seen.get(expr)
        if found is None:
            found = expr in wanted or any(has(a) for a in expr.args)
            seen[expr] = found
        return found

    def coefficients(expr: sm.Basic) -> dict[sm.Basic, sm.Expr] | None:
        if expr in wanted:
            return {expr: sm.S.One}
        if not has(expr):
            return {}
        if expr.is_Add:
            parts: dict[sm.Basic, list[sm.Expr]] = {}
            for term in expr.args:
                found = coefficients(term)
                if found is None:
                    return None
                for var, coefficient in found.items():
                    parts.setdefault(var, []).append(coefficient)
            return {var: sm.Add(*terms) for var, terms in parts.items()}
        if expr.is_Mul:
            moving = [f for f in expr.args if has(f)]
            if len(moving) != 1:
                return None
            found = coefficients(moving[0])
            if found is None:
                return None
            rest = sm.Mul(*[f for f in expr.args if f is not moving[0]])
            return {var: rest * coefficient for var, coefficient in found.items()}
        return None

    rows = []
    for expr in matrix:
        found = coefficients(sm.sympify(expr))
        if found is None:
            rows.append([sm.sympify(expr).diff(v) for v in variables])
        else:
            rows.append([found.get(v, sm.S.Zero) for v in variables])
    shape = getattr(matrix, "shape", (len(rows), 1))
    return sm.Matrix(shape[0] * shape[1], len(variables), [e for row in rows for e in row])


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
