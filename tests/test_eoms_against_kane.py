"""brim_cli's numeric constraint elimination against sympy's Kane's method.

For models without published numbers, the equations of motion are compared
with ``System.form_eoms(constraint_solver="CRAMER")`` (the reference route):
state derivatives at random constraint-consistent states, and the contact
normal forces against Kane's auxiliary equations.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import sympy as sm
from sympy.physics.mechanics import dynamicsymbols

import brim_cli as bc
from brim_cli.dynamics import form_eoms, parameter_vector, steady_state

from conftest import G, rolling_disc, stationary, whipple, with_gravity

_t = dynamicsymbols._t


def _values(model, parameters, rng):
    values = model.get_param_values(parameters) if parameters is not None else {}
    values[G] = 9.81
    for symbol in model.get_all_symbols():
        if symbol not in values and not isinstance(symbol, sm.core.function.AppliedUndef):
            values[symbol] = float(rng.uniform(0.05, 0.4))
    return values


def _consistent_states(model, numeric, values, rng, count=3):
    states = []
    for _ in range(count):
        guess = {s: float(rng.uniform(-0.3, 0.3)) for s in numeric.state}
        guess.update(model.steady_state_guess(float(rng.uniform(2, 6)), values)
                     if hasattr(model, "_upright_guess") else {})
        for s in numeric.state:  # perturb the steady motion
            guess[s] = guess.get(s, 0.0) + float(rng.uniform(-0.2, 0.2))
        states.append(steady_state(numeric, guess, values))
    return states


def _kane(system, values, inputs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        system.form_eoms(constraint_solver="CRAMER")
    params = sorted(values, key=str)
    state = list(system.q) + list(system.u)
    f = sm.lambdify((state, inputs, params), (system.mass_matrix_full, system.forcing_full),
                    cse=True)
    p = [values[s] for s in params]

    def rhs(x, r):
        m, fo = f(x, r, p)
        return np.linalg.solve(np.asarray(m, float), np.asarray(fo, float).ravel())

    return rhs


def _compare(model, ground, parameters, seed, *, extra=None):
    rng = np.random.default_rng(seed)
    system = with_gravity(model, ground)
    if extra:
        extra(model, system)
    numeric = form_eoms(system).compile()
    values = _values(model, parameters, rng)
    inputs = list(numeric.inputs)
    kane = _kane(system, values, inputs)
    p = parameter_vector(numeric, values)
    order = [numeric.state.index(s) for s in [*system.q, *system.u]]
    for x in _consistent_states(model, numeric, values, rng):
        r = rng.uniform(-1, 1, len(inputs))
        ours = numeric.rhs(0.0, x, r, p)
        reference = kane(x[order], r)
        np.testing.assert_allclose(ours[order], reference, rtol=1e-9, atol=1e-9)
    return numeric, system, values


@pytest.mark.slow
def test_suspension_bicycle_with_steer_torque_and_disturbance(benchmark_parameters):
    """The tutorial's suspension bicycle with its extra loads (cells 5 and 8)."""
    from sympy.physics.mechanics import Force, TorqueActuator

    def loads(bike, system):
        disturbance, steer = dynamicsymbols("disturbance steer_torque")
        system.add_loads(Force(bike.rear_frame.saddle.point,
                               disturbance * bike.rear_frame.wheel_hub.axis))
        system.add_actuators(TorqueActuator(steer, bike.rear_frame.steer_hub.axis,
                                            bike.rear_frame.steer_hub.frame,
                                            bike.front_frame.steer_hub.frame))

    bike = whipple(front_frame=bc.SuspensionRigidFrontFrame)
    numeric, _, _ = _compare(bike, bike.ground, benchmark_parameters, 1, extra=loads)
    assert {str(r) for r in numeric.inputs} == {"disturbance(t)", "steer_torque(t)"}


@pytest.mark.slow
def test_toroidal_slipping_tyres_with_force_inputs(benchmark_parameters):
    def tire(name):
        return bc.InContactTire(name, compute_normal_force=False)

    bike = whipple(rear_wheel=bc.ToroidalWheel, front_wheel=bc.ToroidalWheel, tire=tire)
    numeric, system, _ = _compare(bike, bike.ground, benchmark_parameters, 2)
    assert len(system.nonholonomic_constraints) == 0 and len(system.holonomic_constraints) == 1
    assert len(numeric.inputs) == 8  # Fx, Fy, Mx, Mz per tyre


def test_stationary_bicycle_with_cranks(benchmark_parameters):
    bike = stationary()
    bike.define_all()
    system = bike.to_system()
    from sympy.physics.mechanics import Force

    system.add_loads(Force(bike.cranks.left_pedal_point, -G * bike.rear_frame.body.frame.z))
    numeric = form_eoms(system).compile()
    rng = np.random.default_rng(3)
    values = _values(bike, None, rng)
    kane = _kane(system, values, [])
    p = parameter_vector(numeric, values)
    x = rng.uniform(-1, 1, len(numeric.state))
    np.testing.assert_allclose(numeric.rhs(0.0, x, [], p), kane(x, []), rtol=1e-10, atol=1e-12)


def test_rolling_disc():
    disc = rolling_disc()
    _compare(disc, disc.ground, None, 4)


def test_rolling_disc_normal_force_formula():
    """oracles.md 5: Fz = m (g - r (u4^2 cos q4 + sin q4 u4'))."""
    disc = rolling_disc(lambda name: bc.InContactTire(name, no_lateral_slip=True,
                                                      no_longitudinal_slip=True))
    system = with_gravity(disc, disc.ground)
    numeric = form_eoms(system).compile()
    m, r = 1.23, 0.45
    wheel = disc.wheel
    ixx, iyy = sm.symbols("wheel_ixx wheel_iyy")
    values = {wheel.body.mass: m, wheel.radius: r, G: 9.81, ixx: m * r ** 2 / 4,
              iyy: m * r ** 2 / 2}
    p = parameter_vector(numeric, values)
    for roll, roll_rate in ((0.3, 0.7), (-0.5, -1.1), (0.0, 2.0)):
        guess = {disc.q[3]: roll, disc.u[3]: roll_rate, disc.u[2]: 0.4, disc.u[4]: -5.0}
        x = steady_state(numeric, guess, values)
        u4_dot = numeric.rhs(0.0, x, [], p)[numeric.state.index(disc.u[3])]
        fz = numeric.reaction_forces(0.0, x, [], p)[disc.tire.symbols["Fz"]]
        expected = m * (9.81 - r * (roll_rate ** 2 * np.cos(roll) + np.sin(roll) * u4_dot))
        assert fz == pytest.approx(expected, rel=1e-12)


@pytest.mark.slow
def test_normal_forces_against_kanes_auxiliary_equations(benchmark_parameters):
    """In a moving, rolled, steered state the normal forces equal Kane's auxiliary equations."""
    def tire(name):
        return bc.InContactTire(name, no_lateral_slip=True, no_longitudinal_slip=True)

    bike = whipple(tire=tire)
    system = with_gravity(bike, bike.ground)
    numeric = form_eoms(system).compile()
    rng = np.random.default_rng(5)
    values = _values(bike, benchmark_parameters, rng)
    p = parameter_vector(numeric, values)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        system.form_eoms(constraint_solver="CRAMER")
    aux = system.eom_method.auxiliary_eqs
    reactions = [bike.rear_tire.symbols["Fz"], bike.front_tire.symbols["Fz"]]
    udots = [sm.Symbol(f"{u.func.__name__}_dot") for u in system.u]
    aux = aux.xreplace(dict(zip([u.diff(_t) for u in system.u], udots)))
    state = list(system.q) + list(system.u)
    params = sorted(values, key=str)
    f = sm.lambdify((state, udots, reactions, params), aux, cse=True)
    for x in _consistent_states(bike, numeric, values, rng, count=2):
        forces = numeric.reaction_forces(0.0, x, [], p)
        order = [numeric.state.index(s) for s in state]
        xdot = numeric.rhs(0.0, x, [], p)
        udot = [xdot[numeric.state.index(u)] for u in system.u]
        residual = np.asarray(f(x[order], udot, [forces[r] for r in reactions],
                                [values[s] for s in params]), float)
        assert np.max(np.abs(residual)) < 1e-8


def test_suspension_force_oracle():
    """oracles.md 5: k = 1000, c = 50: 15 N up the steer axis at (0.02, -0.1), 25 N at (0.02, 0.1)."""
    bike = whipple(front_frame=bc.SuspensionRigidFrontFrame)
    bike.define_all()
    frame = bike.front_frame
    loads = {load.point: load.vector for load in bike.front_frame.system.loads}
    up = -frame.body.frame.z  # the steer axis points down
    k, c = frame.symbols["k"], frame.symbols["c"]
    for (q, u), expected in (((0.02, -0.1), 15.0), ((0.02, 0.1), 25.0)):
        values = {k: 1000, c: 50, frame.q[0]: q, frame.u[0]: u}
        on_stanchions = float(loads[frame.suspension_stanchions].dot(up).subs(values))
        on_lowers = float(loads[frame.suspension_lowers].dot(up).subs(values))
        assert on_stanchions == pytest.approx(expected, abs=1e-12)
        assert on_lowers == pytest.approx(-expected, abs=1e-12)
