"""Every spring-damper removes energy: the power of its loads is -c * (rate)^2.

SymBRiM's leg spring-damper acts about +y while the knee and ankle turn about -y, so
its damping adds energy; these tests fail for any such sign error.
"""

from __future__ import annotations

import random

import pytest
import sympy as sm
import sympy.physics.mechanics as me

import brim_cli as bc

from conftest import full_bicycle_rider

_t = me.dynamicsymbols._t


@pytest.fixture(scope="module")
def model():
    model = full_bicycle_rider(spring_dampers=True, front_frame=bc.SuspensionRigidFrontFrame)
    rider = model.rider
    groups = {
        "elbow": [bc.PinElbowSpringDamper("left_elbow_sd")],
        "leg": [bc.TwoPinLegSpringDamper("left_leg_sd")],
        "hip": [bc.SphericalHipSpringDamper("right_hip_sd")],
        "shoulder": [bc.SphericalShoulderSpringDamper("left_shoulder_sd")],
        "lean": [bc.SideLeanSeatSpringDamper("lean_sd")],
    }
    rider.left_arm.add_load_groups(*groups["elbow"])
    rider.left_leg.add_load_groups(*groups["leg"])
    rider.right_hip.add_load_groups(*groups["hip"])
    rider.left_shoulder.add_load_groups(*groups["shoulder"])
    model.seat.add_load_groups(*groups["lean"])
    model.define_all()
    system = model.to_system()
    return model, system, groups


def _power(model, system, loads):
    frame = system.frame
    power = sm.S.Zero
    for load in loads:
        if isinstance(load, me.Force):
            power += load.vector.dot(load.point.vel(frame))
        else:
            power += load.vector.dot(load.frame.ang_vel_in(frame))
    from brim_cli.core.dependents import kinematic_map as _kinematic_map

    kdes = {q.diff(_t): rate for q, rate in _kinematic_map(system).items()}
    return me.msubs(power, kdes, dict.fromkeys(system.u_aux, 0))


def _random_state(system, seed):
    rng = random.Random(seed)
    return {s: rng.uniform(-0.6, 0.6) for s in [*system.q, *system.u]}


def _evaluate(expr, values):
    return float(me.msubs(expr, values).evalf())


def _parameters(model, seed):
    rng = random.Random(seed)
    return {s: rng.uniform(0.1, 0.5) for s in model.get_all_symbols()}


@pytest.mark.parametrize("name, coordinates", [
    ("elbow", lambda r: [(r.left_arm.q[0], r.left_arm.u[0])]),
    ("leg", lambda r: list(zip(r.left_leg.q, r.left_leg.u))),
    ("hip", lambda r: list(zip(r.right_hip.q, r.right_hip.u))),
    ("shoulder", lambda r: list(zip(r.left_shoulder.q, r.left_shoulder.u))),
])
def test_joint_spring_dampers(model, name, coordinates):
    model_, system, groups = model
    group = groups[name][0]
    power = _power(model_, system, group.loads)
    pairs = coordinates(model_.rider)
    for seed in range(3):
        values = {**_parameters(model_, seed), **_random_state(system, seed)}
        s = group.symbols
        suffixes = [k[1:] for k in s if k.startswith("k")]
        # Damping only: P = -c sum(u^2) < 0.
        damping = {**values, **{s[f"k{x}"]: 0.0 for x in suffixes},
                   **{s[f"c{x}"]: 1.5 for x in suffixes}}
        expected = -1.5 * sum(values[u] ** 2 for _, u in pairs)
        assert _evaluate(power, damping) == pytest.approx(expected, rel=1e-9)
        assert expected < 0
        # Stiffness only: P = -k sum((q - q_ref) u) = -d/dt of the spring energy.
        spring = {**values, **{s[f"k{x}"]: 2.0 for x in suffixes},
                  **{s[f"c{x}"]: 0.0 for x in suffixes},
                  **{s[f"q_ref{x}"]: 0.1 for x in suffixes}}
        expected = -2.0 * sum((values[q] - 0.1) * values[u] for q, u in pairs)
        assert _evaluate(power, spring) == pytest.approx(expected, rel=1e-9)


def test_seat_lean_spring_damper(model):
    model_, system, groups = model
    group = groups["lean"][0]
    power = _power(model_, system, group.loads)
    seat = model_.seat
    values = {**_parameters(model_, 7), **_random_state(system, 7)}
    s = group.symbols
    values.update({s["k"]: 0.0, s["c"]: 1.5, s["q_ref"]: 0.0})
    assert _evaluate(power, values) == pytest.approx(-1.5 * values[seat.u[0]] ** 2, rel=1e-9)


@pytest.mark.parametrize("connection", ["hand_grips", "pedals"])
def test_spring_damper_attachments_dissipate(model, connection):
    model_, system, _ = model
    conn = getattr(model_, connection)
    power = _power(model_, system, conn.system.loads)
    for seed in range(3):
        values = {**_parameters(model_, seed), **_random_state(system, seed)}
        values[conn.symbols["k"]] = 0.0
        values[conn.symbols["c"]] = 1.5
        assert _evaluate(power, values) < 0


def test_suspension_dissipates(model):
    model_, system, _ = model
    front = model_.bicycle.front_frame
    power = _power(model_, system, front.system.loads)
    values = {**_parameters(model_, 3), **_random_state(system, 3)}
    values[front.symbols["k"]] = 0.0
    values[front.symbols["c"]] = 1.5
    assert _evaluate(power, values) == pytest.approx(-1.5 * values[front.u[0]] ** 2, rel=1e-9)


def _loads_of(component):
    if isinstance(component, bc.LoadGroupBase):
        return list(component.loads)
    system = component.system
    return [*system.loads, *(ld for act in system.actuators for ld in act.to_loads())]


def test_every_declared_spring_energy_is_the_potential_of_its_spring(model):
    """With no damping, a spring's loads do work -dV/dt, V the energy it declares.

    So trajectory.csv's potential energy (gravity plus every declared spring) makes a
    conservative model's total energy constant.
    """
    from brim_cli.core.dependents import kinematic_map as _kinematic_map

    model_, system, _ = model
    kdes = {q.diff(_t): rate for q, rate in _kinematic_map(system).items()}
    springs = [c for c in model_.walk() if c._spring_energies]
    assert {type(c).__name__ for c in springs} >= {
        "PinElbowSpringDamper", "TwoPinLegSpringDamper", "SphericalHipSpringDamper",
        "SphericalShoulderSpringDamper", "SideLeanSeatSpringDamper",
        "SpringDamperHandGrips", "SpringDamperPedals", "SuspensionRigidFrontFrameMoore"}
    for component in springs:
        power = _power(model_, system, _loads_of(component))
        energy = sm.Add(*component._spring_energies)
        rate = me.msubs(energy.diff(_t), kdes)
        rate = rate.xreplace({d: 0 for d in rate.atoms(sm.Derivative)})  # constant k, q_ref
        for seed in range(2):
            values = {**_parameters(model_, seed), **_random_state(system, seed)}
            values.update({s: 0.0 for key, s in component.symbols.items()
                           if key.startswith("c")})
            assert _evaluate(power, values) == pytest.approx(-_evaluate(rate, values),
                                                              rel=1e-9, abs=1e-12), component
