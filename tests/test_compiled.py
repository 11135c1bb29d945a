"""The compiled numeric core against the Python engine it is made from.

The Python engine is the one checked against the published oracles (Meijaard,
Basu-Mandal); the compiled graph is an independent evaluation of the same
spec (CasADi's virtual machine, its own KKT solve), so agreement to rounding
at states away from equilibrium shows the translation is faithful.
"""

from __future__ import annotations

import numpy as np
from brim_cli.dynamics import parameter_vector, steady_state


def _random_states(d, count=5, seed=1):
    numeric = d.numeric
    rng = np.random.default_rng(seed)
    x0 = steady_state(numeric, {numeric.u[0]: 4.0} if numeric.u else {}, d.values)
    p = parameter_vector(numeric, d.values)
    return [numeric.engine.project(0.0, x0 + 0.2 * rng.standard_normal(len(x0)), p)
            for _ in range(count)]


def _p(d):
    return parameter_vector(d.numeric, d.values)


def test_state_derivative_agrees_with_the_python_engine(benchmark_whipple):
    d = benchmark_whipple
    numeric = d.numeric
    r = np.zeros(len(numeric.inputs))
    for x in _random_states(d):
        expected = numeric.rhs(0.0, x, r, _p(d))
        got = numeric.compiled.rhs(0.0, x, r, _p(d))
        # the two KKT solves (LU with pivoting, CasADi's symbolic QR) differ by rounding
        assert np.max(np.abs(got - expected)) <= 1e-10 * max(1.0, np.max(np.abs(expected)))


def test_exact_jacobian_agrees_with_complex_steps(benchmark_whipple):
    d = benchmark_whipple
    numeric = d.numeric
    r = np.zeros(len(numeric.inputs))
    x = _random_states(d, 1)[0]
    _, fx, fr = numeric.compiled.rhs_jacobian(0.0, x, r, _p(d))
    step = 1e-30
    for j in range(len(x)):
        xc = x.astype(complex)
        xc[j] += 1j * step
        column = np.imag(numeric.rhs(0.0, xc, r, _p(d), complex_step=True)) / step
        assert np.allclose(fx[:, j], column, rtol=1e-10, atol=1e-10), j
    assert fr.shape == (len(x), len(r))


def test_constraint_jacobian_matches_the_holonomic_one(benchmark_whipple):
    d = benchmark_whipple
    numeric = d.numeric
    x = _random_states(d, 1)[0]
    c, cx = numeric.compiled.constraint_jacobian(0.0, x, _p(d))
    h, hq = numeric.holonomic(0.0, x[:numeric.n_q], _p(d))
    assert np.max(np.abs(c)) < 1e-10  # a projected state is consistent
    assert np.allclose(cx[:numeric.n_holonomic, :numeric.n_q], hq, rtol=1e-12, atol=1e-12)
