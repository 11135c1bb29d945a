"""Linearization on the constraint manifold, on models with known answers."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sm
from sympy.physics.mechanics import (
    PinJoint, RigidBody, System, dynamicsymbols, inertia)

from brim_cli.dynamics import SteadyStateError, form_eoms, linearize, steady_state
from brim_cli.dynamics.linearize import find_ignorable


def _pendulum():
    from sympy.physics.mechanics import Torque

    q, u = dynamicsymbols("q u")
    m, l, g = sm.symbols("m l g")
    torque = dynamicsymbols("T")
    ceiling = RigidBody("ceiling")
    bob = RigidBody("bob", mass=m)
    bob.central_inertia = inertia(bob.frame, 0, 0, 0)
    system = System.from_newtonian(ceiling)
    system.add_joints(PinJoint("pin", ceiling, bob, q, u, child_point=-l * bob.frame.x,
                               joint_axis=ceiling.z))
    system.add_loads((bob.masscenter, m * g * ceiling.x))
    system.add_loads(Torque(bob.frame, torque * ceiling.z))
    return system, {m: 2.0, l: 0.5, g: 9.81}, torque


def test_pendulum_eigenvalues_and_input_matrix():
    system, values, torque = _pendulum()
    numeric = form_eoms(system).compile()
    lin = linearize(numeric, steady_state(numeric, {}, values), values)
    omega = np.sqrt(9.81 / 0.5)
    np.testing.assert_allclose(lin.A, [[0, 1], [-omega ** 2, 0]], atol=1e-14)
    np.testing.assert_allclose(lin.B, [[0], [1 / (2.0 * 0.5 ** 2)]], rtol=1e-14)
    np.testing.assert_allclose(sorted(lin.eigenvalues().imag), [-omega, omega], rtol=1e-14)
    assert lin.inputs == [torque] and lin.ignorable == []


def test_find_ignorable_removes_chains_of_zero_columns():
    a = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 2.0, -1.0]])
    # column 0 is zero; nothing else is.
    assert find_ignorable(a) == [0]
    b = np.array([[0.0, 3.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]])
    assert sorted(find_ignorable(b)) == [0, 1]


def test_steady_state_reports_unsolvable_constraints(benchmark_whipple):
    d = benchmark_whipple
    bad = dict(d.values)
    # Both wheel centres at one point and unequal radii: no pitch puts both on the ground.
    for frame, key in ((d.model.rear_frame, "d1"), (d.model.front_frame, "d2"),
                       (d.model.front_frame, "d3")):
        bad[frame.symbols[key]] = 0.0
    with pytest.raises(SteadyStateError, match="bike_q5|singular"):
        steady_state(d.numeric, {d.model.q[4]: 0.3}, bad)


def test_missing_values_are_named(benchmark_whipple):
    d = benchmark_whipple
    values = dict(d.values)
    del values[sm.Symbol("g")]
    with pytest.raises(ValueError, match="No value for: g"):
        steady_state(d.numeric, {}, values)
