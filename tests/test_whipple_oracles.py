"""The nonlinear Whipple bicycle against published results.

Oracles (numbers copied from the publications, see shared spec oracles.md):
Meijaard, Papadopoulos, Ruina & Schwab (2007), Proc. R. Soc. A 463:1955-1982;
Basu-Mandal, Chatterjee & Papadopoulos (2007), Proc. R. Soc. A 463:1983-2003,
Table 1 converted to Moore's coordinates.
"""

from __future__ import annotations

import numpy as np
import pytest

from brim_cli.dynamics import (
    critical_speed, linearize, parameter_vector, steady_state)

from oracles import CAPSIZE_SPEED, MEIJAARD, WEAVE_SPEED

# Basu-Mandal et al. (2007) Table 1 in Moore's coordinates.
BASU_Q = (0.0, -0.17447337661787718, 0.0, 0.6206670416476966, 0.3300446174593725, 0.0,
          -0.2311385135743, 0.0)
BASU_U = (2.6703213326046784, -2.453592884421596e-14, -0.7830033527065, -0.6068425835418,
          0.0119185528069, -8.912989661489, -0.4859824687093, -8.0133620584155)
BASU_UDOT = (0.5903429412631302, -2.090870556233152, -0.8353281706376822, 7.855528112824374,
             -0.12055438978863461, -1.8472554144218631, 4.6198904039391895,
             -2.4548072904552343)


def eigenvalues(derived, speed):
    state = steady_state(derived.numeric, derived.model.steady_state_guess(speed, derived.values),
                         derived.values)
    return linearize(derived.numeric, state, derived.values).eigenvalues()


def _sorted(values):
    return sorted(np.asarray(values, dtype=complex), key=lambda z: (round(z.real, 6), z.imag))


def test_basu_mandal_state_derivatives(benchmark_whipple):
    d = benchmark_whipple
    bike, numeric = d.model, d.numeric
    q_order, u_order = list(bike.q), list(bike.u)
    x = np.array([BASU_Q[q_order.index(q)] for q in numeric.q]
                 + [BASU_U[u_order.index(u)] for u in numeric.u])
    p = parameter_vector(numeric, d.values)
    # The published state satisfies the constraints.
    assert abs(numeric.holonomic(0.0, x[:8], p)[0][0]) < 1e-12
    assert np.max(np.abs(numeric.velocity_constraints(0.0, x[:8], x[8:], p)[0])) < 1e-12
    xdot = numeric.rhs(0.0, x, [], p)
    qdot = dict(zip(numeric.q, xdot[:8]))
    for q, u in zip(q_order, BASU_U):  # q_i' = u_i
        assert qdot[q] == u
    udot = {u: xdot[8 + i] for i, u in enumerate(numeric.u)}
    for u, expected in zip(u_order, BASU_UDOT):
        assert udot[u] == pytest.approx(expected, abs=1e-10), u


def test_nominal_pitch_is_steer_axis_tilt(benchmark_whipple):
    d = benchmark_whipple
    state = steady_state(d.numeric, d.model.steady_state_guess(3.0, d.values), d.values)
    pitch = state[d.numeric.state.index(d.model.q[4])]
    assert pitch == pytest.approx(np.pi / 10, abs=1e-13)
    assert state[d.numeric.state.index(d.model.u[0])] == pytest.approx(3.0, abs=1e-12)


@pytest.mark.parametrize("speed", sorted(MEIJAARD))
def test_meijaard_eigenvalues(benchmark_whipple, speed):
    computed = eigenvalues(benchmark_whipple, float(speed))
    assert len(computed) == 4  # roll, steer and their rates; ignorable states removed
    for got, expected in zip(_sorted(computed), _sorted(MEIJAARD[speed])):
        assert abs(got - expected) < 1e-8, (speed, got, expected)


def test_ignorable_states_are_positions_yaw_wheel_angles_and_speed(benchmark_whipple):
    d = benchmark_whipple
    state = steady_state(d.numeric, d.model.steady_state_guess(5.0, d.values), d.values)
    lin = linearize(d.numeric, state, d.values)
    q, u = d.model.q, d.model.u
    assert set(lin.ignorable) == {q[0], q[1], q[2], q[5], q[7], u[5]}
    assert set(lin.reduced()[1]) == {q[3], q[6], u[3], u[6]}
    assert len(lin.eigenvalues(drop_ignorable=False)) == 10


def test_weave_and_capsize_speeds(benchmark_whipple):
    weave = critical_speed(lambda v: eigenvalues(benchmark_whipple, v), 4.0, 5.0, "weave")
    capsize = critical_speed(lambda v: eigenvalues(benchmark_whipple, v), 5.0, 7.0, "capsize")
    assert weave == pytest.approx(WEAVE_SPEED, abs=1e-8)
    assert capsize == pytest.approx(CAPSIZE_SPEED, abs=1e-8)
    # At the weave speed the weave pair is +-3.43503384866144 i.
    at_weave = eigenvalues(benchmark_whipple, WEAVE_SPEED)
    assert np.max(np.abs(at_weave.imag)) == pytest.approx(3.43503384866144, abs=1e-8)


def test_static_normal_forces(benchmark_whipple_normal_forces):
    """Benchmark bicycle upright at rest: rear 612.836470588236 N, front 309.303529411765 N."""
    d = benchmark_whipple_normal_forces
    bike = d.model
    state = steady_state(d.numeric, bike.steady_state_guess(0.0, d.values), d.values)
    forces = d.numeric.reaction_forces(0.0, state, [], parameter_vector(d.numeric, d.values))
    assert forces[bike.rear_tire.symbols["Fz"]] == pytest.approx(612.836470588236, abs=1e-8)
    assert forces[bike.front_tire.symbols["Fz"]] == pytest.approx(309.303529411765, abs=1e-8)


def test_normal_forces_change_the_motion_nothing(benchmark_whipple,
                                                 benchmark_whipple_normal_forces):
    """Computing normal forces (auxiliary speeds) leaves the state derivatives unchanged."""
    plain, with_forces = benchmark_whipple, benchmark_whipple_normal_forces
    q_order, u_order = list(plain.model.q), list(plain.model.u)
    for derived in (plain, with_forces):
        x = np.array([BASU_Q[q_order.index(q)] for q in derived.model.q]
                     + [BASU_U[u_order.index(u)] for u in derived.model.u])
        order = [list(derived.model.q).index(q) for q in derived.numeric.q] + \
            [8 + list(derived.model.u).index(u) for u in derived.numeric.u]
        xdot = derived.numeric.rhs(0.0, x[order], [],
                                   parameter_vector(derived.numeric, derived.values))
        udot = dict(zip(derived.numeric.u, xdot[8:]))
        assert [udot[u] for u in derived.model.u] == pytest.approx(BASU_UDOT, abs=1e-10)
