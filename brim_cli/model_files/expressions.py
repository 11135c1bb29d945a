"""A whitelisting parser for the expressions in model files.

``(30 + 30*t)*sin(2*pi*t)`` or ``front_frame_d3 / 2``: numbers, names, ``+ - * / **``,
parentheses and a fixed set of elementary functions. The text is parsed with
Python's ``ast`` module, which only builds a syntax tree (nothing is evaluated),
and the tree is converted node by node; any other construct (attribute access,
subscripts, strings, keywords, calls of other names, ...) is an error. Nothing
in a model file is ever executed, and ``sympify`` never sees the raw text.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable
from typing import Any

import sympy as sm
from sympy.physics.mechanics import dynamicsymbols

__all__ = ["ExpressionError", "FUNCTIONS", "evaluate", "parse_expression", "names_in"]

def lane_change(x: Any, start: Any, end: Any, offset: Any) -> sm.Expr:
    """A lane change along ``x``: 0 before ``start``, ``offset`` after ``end`` and a
    half cosine between, ``offset/2 (1 - cos(pi (x - start)/(end - start)))``."""
    fraction = sm.Min(sm.Max((x - start) / (end - start), 0), 1)
    return offset / 2 * (1 - sm.cos(sm.pi * fraction))


FUNCTIONS: dict[str, Any] = {
    "sin": sm.sin, "cos": sm.cos, "tan": sm.tan, "asin": sm.asin, "acos": sm.acos,
    "atan": sm.atan, "atan2": sm.atan2, "sinh": sm.sinh, "cosh": sm.cosh, "tanh": sm.tanh,
    "exp": sm.exp, "log": sm.log, "sqrt": sm.sqrt, "abs": sm.Abs, "sign": sm.sign,
    "min": sm.Min, "max": sm.Max, "lane_change": lane_change,
}
CONSTANTS: dict[str, Any] = {"pi": sm.pi, "e": sm.E}
MAX_LENGTH = 2000
MAX_DEPTH = 60
MAX_DIGITS = 300
"""Constant numbers and constant powers may have at most this many digits (1e300)."""
MAX_EXPONENT = 1000
"""Largest exponent of a power of a non-constant base (``x**1000``)."""

_OPERATORS = {ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b,
              ast.Mult: lambda a, b: a * b, ast.Div: lambda a, b: a / b,
              ast.Pow: lambda a, b: _power(a, b)}


class ExpressionError(ValueError):
    """The text is not an allowed expression."""


def _describe(node: ast.AST) -> str:
    names = {ast.Attribute: "attribute access", ast.Subscript: "indexing",
             ast.Lambda: "a lambda", ast.Compare: "a comparison", ast.BoolOp: "and/or",
             ast.IfExp: "an if-expression", ast.JoinedStr: "an f-string",
             ast.List: "a list", ast.Tuple: "a tuple", ast.Dict: "a dict"}
    for kind, text in names.items():
        if isinstance(node, kind):
            return text
    return type(node).__name__


def _parse_tree(text: str) -> ast.Expression:
    if not isinstance(text, str):
        raise ExpressionError(f"expected an expression, got {text!r}")
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"expression longer than {MAX_LENGTH} characters")
    odd = next((c for c in text if not (c.isascii() and (c.isprintable() or c in " \t"))),
               None)
    if odd is not None:
        # Python folds look-alike letters (NFKC): 'ｘ' would silently be 'x'.
        raise ExpressionError(f"character {odd!r} is not allowed: expressions are written "
                              "in ASCII (letters, digits, + - * / ** and parentheses)")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise ExpressionError(f"not a valid expression: {exc.msg}") from None
    except (RecursionError, MemoryError, ValueError):
        raise ExpressionError("expression nested too deeply") from None
    return tree


def _check_number(value: Any) -> None:
    if isinstance(value, float) and not math.isfinite(value):
        raise ExpressionError(f"{value} is not a finite number")
    if isinstance(value, int) and len(str(abs(value))) > MAX_DIGITS:
        raise ExpressionError(f"number with more than {MAX_DIGITS} digits")


def _power(base: Any, exponent: Any) -> Any:
    """``base ** exponent``, refusing constant powers too large to compute quickly."""
    if exponent.is_Number and abs(exponent) > MAX_EXPONENT and not base.is_Number:
        raise ExpressionError(f"exponent {exponent} is larger than {MAX_EXPONENT}")
    if base.is_Number and exponent.is_Number:
        if base == 0 and exponent.is_negative:
            raise ExpressionError("division by zero (0 to a negative power)")
        if base not in (0, 1, -1):
            size = float(exponent) * math.log10(abs(float(base)))
            if abs(size) > MAX_DIGITS:
                raise ExpressionError(
                    f"the constant power {base}**{exponent} is about 10**{size:.0f}, beyond "
                    f"10**{'-' if size < 0 else ''}{MAX_DIGITS}: numbers in a model file must "
                    "be finite floating-point numbers")
    return base ** exponent


def names_in(text: str) -> set[str]:
    """Names (symbols) an expression refers to, without functions and constants."""
    tree = _parse_tree(text)
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Name) and node.id not in FUNCTIONS and node.id not in CONSTANTS:
            found.add(node.id)
    return found


def parse_expression(text: str | int | float, resolve: Callable[[str], Any] | None = None
                     ) -> sm.Expr:
    """A sympy expression from an allowed expression text.

    Parameters
    ----------
    text : str or number
        The expression.
    resolve : callable, optional
        Maps a name to its sympy object (raising ``KeyError`` for unknown names).
        By default ``t`` is time and any other name a ``Symbol`` of that name.

    Examples
    --------
    >>> parse_expression("(30 + 30*t)*sin(2*pi*t)")
    (30*t + 30)*sin(2*pi*t)
    >>> try:
    ...     parse_expression("__import__('os').system('ls')")
    ... except ExpressionError as error:
    ...     print(error)  # doctest: +ELLIPSIS
    only the functions abs, ... can be called, not attribute access
    """
    if isinstance(text, bool):
        raise ExpressionError(f"expected a number or an expression, got {text!r}")
    if isinstance(text, int | float):
        _check_number(text)
        return sm.Float(text) if isinstance(text, float) else sm.Integer(text)

    def default(name: str) -> Any:
        return dynamicsymbols._t if name == "t" else sm.Symbol(name)

    lookup = resolve or default
    tree = _parse_tree(text)

    def convert(node: ast.AST, depth: int) -> Any:
        if depth > MAX_DEPTH:
            raise ExpressionError("expression nested too deeply")
        if isinstance(node, ast.Expression):
            return convert(node.body, depth + 1)
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, int | float):
                raise ExpressionError(f"only numbers are allowed as constants, not "
                                      f"{node.value!r}"[:200])
            _check_number(node.value)
            return sm.Integer(node.value) if isinstance(node.value, int) else \
                sm.Float(node.value)
        if isinstance(node, ast.Name):
            if node.id.startswith("__"):
                raise ExpressionError(f"name {node.id!r} is not allowed")
            if node.id in CONSTANTS:
                return CONSTANTS[node.id]
            if node.id in FUNCTIONS:
                raise ExpressionError(f"function {node.id!r} must be called")
            try:
                return lookup(node.id)
            except KeyError as exc:
                raise ExpressionError(str(exc.args[0]) if exc.args else
                                      f"unknown name {node.id!r}") from None
        if isinstance(node, ast.BinOp) and type(node.op) in _OPERATORS:
            left, right = convert(node.left, depth + 1), convert(node.right, depth + 1)
            if isinstance(node.op, ast.Div) and right.is_zero:
                raise ExpressionError("division by zero")
            return _OPERATORS[type(node.op)](left, right)
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.UAdd | ast.USub):
            value = convert(node.operand, depth + 1)
            return -value if isinstance(node.op, ast.USub) else value
        if isinstance(node, ast.Call):
            allowed = ", ".join(sorted(FUNCTIONS))
            if not isinstance(node.func, ast.Name):
                raise ExpressionError(f"only the functions {allowed} can be called, not "
                                      f"{_describe(node.func)}")
            if node.func.id not in FUNCTIONS:
                raise ExpressionError(f"function {node.func.id!r} is not allowed (allowed: "
                                      f"{allowed})")
            if node.keywords or any(isinstance(a, ast.Starred) for a in node.args):
                raise ExpressionError("functions take positional arguments only")
            arguments = [convert(a, depth + 1) for a in node.args]
            try:
                return FUNCTIONS[node.func.id](*arguments)
            except TypeError:
                raise ExpressionError(f"{node.func.id}() cannot take {len(arguments)} "
                                      "argument(s)") from None
        if isinstance(node, ast.BinOp):
            raise ExpressionError(f"operator {type(node.op).__name__} is not allowed "
                                  "(allowed: + - * / **)")
        raise ExpressionError(f"{_describe(node)} is not allowed in expressions")

    result = convert(tree, 0)
    if result.has(sm.zoo, sm.oo, -sm.oo, sm.nan):
        raise ExpressionError("the expression is not finite (a division by zero, or log(0)?)")
    return result


_MATH: dict[Any, Callable[..., float]] = {
    sm.sin: math.sin, sm.cos: math.cos, sm.tan: math.tan, sm.asin: math.asin,
    sm.acos: math.acos, sm.atan: math.atan, sm.atan2: math.atan2, sm.sinh: math.sinh,
    sm.cosh: math.cosh, sm.tanh: math.tanh, sm.exp: math.exp, sm.log: math.log,
    sm.Abs: abs, sm.sign: lambda x: float(math.copysign(1, x)) if x else 0.0,
    sm.Min: min, sm.Max: max,
}


def evaluate(expr: sm.Basic | float) -> float:
    """The value of a constant expression in floating point, checked finite.

    Computed with Python floats node by node (so ``exp(exp(exp(100)))`` fails at once
    rather than working out a number of astronomical size).

    Raises
    ------
    ExpressionError
        If the expression has free symbols, divides by zero, leaves the domain of a
        function (``log(-1)``, ``sqrt(-1)``) or overflows.
    """
    def value(node: sm.Basic) -> float:
        if isinstance(node, int | float):
            return float(node)
        if node in (sm.zoo, sm.oo, -sm.oo, sm.nan):
            raise ExpressionError("the value is not finite (a division by zero?)")
        if node.is_Number:
            if node in (sm.zoo, sm.oo, -sm.oo, sm.nan):
                raise ExpressionError("the expression is not finite")
            return float(node)
        if node is sm.I:
            raise ExpressionError("the value is not a real number")
        if node is sm.pi or node is sm.E or isinstance(node, sm.NumberSymbol):
            return float(node)
        if node.is_Add:
            return math.fsum(value(a) for a in node.args)
        if node.is_Mul:
            result = 1.0
            for a in node.args:
                result *= value(a)
            return result
        if node.is_Pow:
            base, exponent = value(node.base), value(node.exp)
            if base == 0 and exponent < 0:
                raise ExpressionError("division by zero (0 to a negative power)")
            result = base ** exponent
            if isinstance(result, complex):
                raise ExpressionError(f"{node} is not a real number")
            return result
        function = _MATH.get(node.func)
        if function is not None:
            return function(*[value(a) for a in node.args])
        if node.free_symbols:
            raise ExpressionError(f"{', '.join(sorted(map(str, node.free_symbols)))} has no "
                                  "value")
        raise ExpressionError(f"cannot evaluate {node}")

    try:
        result = float(value(expr))
    except ExpressionError:
        raise
    except ZeroDivisionError:
        raise ExpressionError("division by zero") from None
    except OverflowError:
        raise ExpressionError("the value overflows (larger than 1e308)") from None
    except ValueError as exc:
        raise ExpressionError(f"outside the domain of a function ({exc})") from None
    if not math.isfinite(result):
        raise ExpressionError("the value is not finite")
    return result
