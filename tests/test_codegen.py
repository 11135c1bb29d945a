"""Numeric code generation and the forward-mode bias derivatives."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sm

from brim_cli.dynamics.codegen import NumericFunction, directional_derivative


def test_real_and_complex_evaluation_agree():
    x, y, a = sm.symbols("x y a")
    exprs = [a * sm.sin(x) * sm.sqrt(1 + y ** 2), sm.cos(x) / (1 + y), sm.atan2(y, x),
             sm.exp(-x) * sm.Rational(3, 2), sm.pi * x]
    f = NumericFunction("f", [("v", [x, y]), ("p", [a])], exprs)
    real = f([0.3, 0.7], [2.0])
    expected = [float(e.subs({x: 0.3, y: 0.7, a: 2.0})) for e in exprs]
    np.testing.assert_allclose(real, expected, rtol=1e-15)
    step = 1e-30
    complex_ = f(np.array([0.3 + 1j * step, 0.7]), [2.0], complex_step=True)
    np.testing.assert_allclose(complex_.real, expected, rtol=1e-15)
    derivative = [float(sm.diff(e, x).subs({x: 0.3, y: 0.7, a: 2.0})) for e in exprs]
    np.testing.assert_allclose(complex_.imag / step, derivative, rtol=1e-13)


def test_unknown_symbols_are_refused():
    x, b = sm.symbols("x b")
    with pytest.raises(ValueError, match="not arguments: b"):
        NumericFunction("f", [("v", [x])], [x + b])


def test_generated_source_is_plain_python():
    x = sm.Symbol("x")
    f = NumericFunction("f", [("v", [x])], [sm.sin(x) ** 2 + sm.sin(x)])
    assert "import" not in f.source and "sin(v_0)" in f.source
    assert f.operations > 0


def test_directional_derivative_equals_sympy_time_derivative():
    q1, q2, u1, u2, k = sm.symbols("q1 q2 u1 u2 k")
    exprs = [sm.sin(q1) * u1 + sm.cos(q1 + q2) * u2 * k,
             sm.sqrt(1 + sm.sin(q2) ** 2) * u2, u1 * u2]
    rates = [u1, u2 * sm.cos(q1)]  # q' as a function of the state
    program = directional_derivative(exprs, [q1, q2], rates)
    values = {q1: 0.3, q2: -0.8, u1: 1.2, u2: 0.4, k: 2.5}
    got = [float(e.subs(values)) for e in program.expand()]
    expected = [float(sum(sm.diff(e, q) * r for q, r in zip([q1, q2], rates)).subs(values))
                for e in exprs]
    np.testing.assert_allclose(got, expected, rtol=1e-14)
    assert program.expand()[2] == 0


def test_the_linear_jacobian_is_sympys_where_linear_and_falls_back_elsewhere():
    from brim_cli.dynamics.codegen import linear_jacobian

    x, y, a, b = sm.symbols("x y a b")
    linear = sm.Matrix([a * (x + b * y) + sm.cos(a), sm.sin(a) * y * b, 3 + a,
                        (a + b) * (2 * x - y / a)])
    assert linear_jacobian(linear, [x, y]) == linear.jacobian([x, y])
    # a speed in a power, inside a function or in two factors: sympy's diff
    other = sm.Matrix([x**2 + y, sm.sin(x) * a, x * y, a * x])
    result = linear_jacobian(other, [x, y])
    assert result == other.jacobian([x, y])
    assert result[2, :] == sm.Matrix([[y, x]])
