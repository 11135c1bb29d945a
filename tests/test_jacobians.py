"""Exact Jacobians (compiled core, implicit KKT derivative) against complex steps.

The complex step differentiates the Python engine, the program the published
oracles check; the exact route differentiates the CasADi translation of the
same spec by AD and solves the KKT derivative. Agreement to rounding, on the
Whipple bicycle and on the tutorial bicycle-rider, at upright motion and away
from it, shows neither route is wrong.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from brim_cli.dynamics import NumericEquationsOfMotion, linearize, parameter_vector, steady_state
from brim_cli.dynamics import function_store
from brim_cli.dynamics.jacobians import exact_jacobians
from brim_cli.dynamics.stability import UprightMotion
from brim_cli.model_files.derive import derive
from brim_cli.pipeline import build_model, load_model_file

MODELS = Path(__file__).resolve().parents[1] / "models"


def _file(name):
    derived = derive(build_model(load_model_file(MODELS / name)))
    return derived, UprightMotion.of(derived.built.root, derived.numeric)


@pytest.fixture(scope="module")
def whipple_file():
    return _file("whipple_tutorial.yaml")


@pytest.fixture(scope="module")
def rider_file():
    return _file("bicycle_rider_tutorial.yaml")


def _relative(a, b):
    return np.max(np.abs(a - b), initial=0.0) / max(1.0, np.max(np.abs(b), initial=0.0))


def _cross_check(derived, motion, speeds):
    numeric, values = derived.numeric, derived.built.values
    for speed in speeds:
        state = steady_state(numeric, motion.guess(numeric, speed, values), values)
        exact = linearize(numeric, state, values)
        steps = linearize(numeric, state, values, method="complex_step")
        assert exact.states == steps.states
        assert _relative(exact.A, steps.A) < 1e-12, speed
        assert _relative(exact.B, steps.B) < 1e-12, speed
        assert exact.B.shape == (len(exact.states), len(numeric.inputs))
        np.testing.assert_allclose(np.sort_complex(exact.eigenvalues()),
                                   np.sort_complex(steps.eigenvalues()), rtol=1e-10, atol=1e-10)


def _away_from_equilibrium(derived, motion, seed=3):
    """f_x, f_r and the constraint Jacobian at a consistent but disturbed state."""
    numeric, values = derived.numeric, derived.built.values
    p = parameter_vector(numeric, values)
    x0 = steady_state(numeric, motion.guess(numeric, 4.0, values), values)
    rng = np.random.default_rng(seed)
    x = numeric.engine.project(0.0, x0 + 0.1 * rng.standard_normal(len(x0)), p)
    r = 0.5 * rng.standard_normal(len(numeric.inputs))
    got = exact_jacobians(numeric)(0.0, x, r, p)
    step = 1e-30
    np.testing.assert_allclose(got.xdot, numeric.rhs(0.0, x, r, p), rtol=1e-10, atol=1e-10)
    for j in range(len(x)):
        xc = x.astype(complex)
        xc[j] += 1j * step
        column = np.imag(numeric.rhs(0.0, xc, r.astype(complex), p, complex_step=True)) / step
        assert _relative(got.f_x[:, j], column) < 1e-11, j
    for j in range(len(r)):
        rc = r.astype(complex)
        rc[j] += 1j * step
        column = np.imag(numeric.rhs(0.0, x.astype(complex), rc, p, complex_step=True)) / step
        assert _relative(got.f_r[:, j], column) < 1e-11, j
    assert got.c_x.shape == (numeric.n_holonomic + numeric.n_constraints, len(x))


def test_whipple_exact_and_complex_step_linearizations_agree(whipple_file):
    _cross_check(*whipple_file, speeds=(0.0, 2.5, 4.3, 6.0, 10.0))


def test_whipple_jacobians_away_from_equilibrium(whipple_file):
    _away_from_equilibrium(*whipple_file)


@pytest.mark.slow
def test_bicycle_rider_exact_and_complex_step_linearizations_agree(rider_file):
    _cross_check(*rider_file, speeds=(0.5, 4.0, 8.0))


@pytest.mark.slow
def test_bicycle_rider_jacobians_away_from_equilibrium(rider_file):
    _away_from_equilibrium(*rider_file)


def test_a_second_copy_reads_the_stored_function_without_building_the_graph(
        whipple_file, tmp_path, monkeypatch):
    monkeypatch.setenv("BRIM_CACHE_DIR", str(tmp_path))
    derived, motion = whipple_file
    values = derived.built.values
    first = NumericEquationsOfMotion.from_dict(derived.numeric.to_dict())
    exact_jacobians(first)  # builds the graph and stores the function
    assert list((tmp_path / "casadi").glob("*/linearization.casadi"))
    function_store._LOADED.clear()  # as in a fresh process
    copy = NumericEquationsOfMotion.from_dict(derived.numeric.to_dict())
    state = steady_state(copy, motion.guess(copy, 3.0, values), values)
    lin = linearize(copy, state, values)
    assert getattr(copy, "_compiled", None) is None
    reference = linearize(derived.numeric, state, values, method="complex_step")
    assert _relative(lin.A, reference.A) < 1e-12


def test_an_unknown_method_is_refused(whipple_file):
    derived, motion = whipple_file
    state = steady_state(derived.numeric, motion.guess(derived.numeric, 3.0,
                                                       derived.built.values),
                         derived.built.values)
    with pytest.raises(ValueError, match="complex_step"):
        linearize(derived.numeric, state, derived.built.values, method="finite")


def test_linearize_falls_back_to_complex_steps_when_the_translation_fails(whipple_file,
                                                                          monkeypatch):
    from brim_cli.dynamics import jacobians

    derived, motion = whipple_file
    copy = NumericEquationsOfMotion.from_dict(derived.numeric.to_dict())
    values = derived.built.values

    def broken(numeric):
        raise NotImplementedError("no CasADi form of this function")

    monkeypatch.setattr(jacobians, "exact_jacobians", broken)
    state = steady_state(copy, motion.guess(copy, 3.0, values), values)
    with pytest.warns(RuntimeWarning, match="using complex steps"):
        lin = linearize(copy, state, values)
    monkeypatch.undo()
    reference = linearize(derived.numeric, state, values)
    assert _relative(lin.A, reference.A) < 1e-12
