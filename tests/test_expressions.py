"""The whitelisting expression parser: nothing in a model file is executed."""

from __future__ import annotations

import pytest
import sympy as sm
from sympy.physics.mechanics import dynamicsymbols

from brim_cli.model_files.expressions import ExpressionError, names_in, parse_expression


def test_arithmetic_functions_and_time():
    t = dynamicsymbols._t
    assert parse_expression("(30 + 30*t)*sin(2*pi*t)") == (30 + 30 * t) * sm.sin(2 * sm.pi * t)
    x = sm.Symbol("front_frame_d3")
    assert parse_expression("front_frame_d3 / 2") == x / 2
    assert parse_expression("-a**2") == -sm.Symbol("a") ** 2
    assert parse_expression(3) == 3 and parse_expression(0.5) == sm.Float(0.5)
    assert names_in("sqrt(a) + b*pi") == {"a", "b"}


@pytest.mark.parametrize("text", [
    "__import__('os').system('echo hi')", "().__class__.__bases__", "x.real", "x[0]", "'text'",
    "lambda: 0", "open('f')", "eval('1')", "exec('1')", "a if b else c", "a < b", "a and b",
    "[1, 2]", "{1: 2}", "f'{a}'", "a // 2", "a % 2", "a @ b", "~a", "sin(x=1)", "sin(*a)",
    "__builtins__", "True", "1j", "sin",
])
def test_everything_else_is_refused(text):
    with pytest.raises(ExpressionError):
        parse_expression(text)


def test_limits():
    with pytest.raises(ExpressionError, match="longer than"):
        parse_expression("1+" * 2000 + "1")
    with pytest.raises(ExpressionError, match="nested too deeply|not a valid"):
        parse_expression("sin(" * 100 + "1" + ")" * 100)


def test_resolver_names_unknown_names():
    def resolve(name):
        if name == "known":
            return sm.Symbol("known")
        raise KeyError(f"unknown symbol {name!r}")

    assert parse_expression("2*known", resolve) == 2 * sm.Symbol("known")
    with pytest.raises(ExpressionError, match="unknown symbol 'other'"):
        parse_expression("other", resolve)
