"""Riders and bicycle-riders: tutorial cells 8-15, 19-21 and 29, geometry, energy."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sm
import sympy.physics.mechanics as me
from sympy.physics.mechanics import PinJoint

import brim_cli as bc
from brim_cli.brim import RedundantConstraintError
from brim_cli.dynamics import form_eoms, parameter_vector, steady_state
from brim_cli.parameters.values import benchmark_parameters, measured_parameters

from conftest import (
    G, defined_tutorial_bicycle_rider, full_bicycle_rider, simulate, whipple, with_gravity)

# SymBRiM tutorial cell 29: sim_br.eval_rhs at the solved initial state, in the order
# q_ind, q_dep, u_ind, u_dep of cell 14.
CELL_29 = [3.00000000e+00, 3.26841150e-33, -5.69472114e-16, 3.00000000e-01, -8.79871551e+00,
           -0.00000000e+00, -8.73286625e+00, 0.00000000e+00, -0.00000000e+00, 1.56914295e-27,
           -2.22877858e-28, 1.39570538e-27, -4.37780608e-27, -3.28954997e-28, -1.15750563e-27,
           -1.75919306e-01, 2.42600844e+01, 1.40657668e+01, 9.59312566e+00, -5.58384985e+00,
           -1.55431223e-15, 7.92697958e-01, -7.88318230e+00, 3.49448718e+01, 1.44833210e+01,
           -1.93488172e+01, -1.44833210e+01, 1.93488172e+01, -7.45538540e+00, 7.45538540e+00]

TUTORIAL_MISSING = {  # cell 20
    "front_frame_k": "Spring stiffness of the front suspension.",
    "front_frame_d9": "Perpendicular distance from the steer axis to the suspension.",
    "seat_pitch": "Pitch angle of the pelvis w.r.t. the rear frame.",
    "left_elbow_T(t)": "Elbow torque of left_arm",
    "right_elbow_T(t)": "Elbow torque of right_arm",
    "front_frame_c": "Damping coefficient of the front suspension.",
}


@pytest.fixture(scope="module")
def tutorial(browser_jason):
    """Cells 10-15 and 19-21, with brim_cli's equations compiled once."""
    parts = defined_tutorial_bicycle_rider(browser_jason)
    bicycle_rider, rider = parts["model"], parts["rider"]
    assert len(bicycle_rider.submodels) == 2 and len(bicycle_rider.connections) == 2
    assert len(rider.left_arm.load_groups) == 1 and len(rider.right_arm.load_groups) == 1
    # [19]
    constants_br = parts["constants"]
    parts["missing"] = bicycle_rider.get_all_symbols().difference(constants_br.keys())
    parts["numeric"] = form_eoms(parts["system"]).compile()
    return parts


def test_cells_13_and_14_loads_and_split(tutorial):
    b, r = tutorial["bicycle"], tutorial["rider"]
    system = tutorial["system"]
    actuators = {a.torque for a in system.actuators}
    assert actuators == {tutorial["left_elbow"].symbols["T"], tutorial["right_elbow"].symbols["T"]}
    suspension = [ld for ld in system.loads if ld.point.name.startswith("front_frame_suspension")]
    assert len(suspension) == 2
    # Cell 14's split, which brim_cli chooses by itself.
    assert list(system.q_ind) == [*b.q[:4], *b.q[5:], *b.front_frame.q]
    assert list(system.q_dep) == [b.q[4], *r.left_shoulder.q, *r.right_shoulder.q,
                                  *r.left_arm.q, *r.right_arm.q]
    assert list(system.u_ind) == [b.u[3], *b.u[5:7], *b.front_frame.u]
    assert list(system.u_dep) == [*b.u[:3], b.u[4], b.u[7], *r.left_shoulder.u,
                                  *r.right_shoulder.u, *r.left_arm.u, *r.right_arm.u]
    system.validate_system()


def test_cells_19_to_21_parameters_and_missing_symbols(tutorial):
    assert len(tutorial["constants"]) >= 87
    missing = {str(s): s for s in tutorial["missing"]}
    assert set(missing) == set(TUTORIAL_MISSING)
    model = tutorial["model"]
    for name, text in TUTORIAL_MISSING.items():
        assert model.get_description(missing[name]) == text


def _cell_28_state(tutorial, constants, speed=3.0, roll_rate=0.3):
    b, r = tutorial["bicycle"], tutorial["rider"]
    guess = {b.q[4]: 0.314, b.u[5]: -speed / constants[b.rear_wheel.radius],
             r.left_arm.q[0]: 0.7, r.right_arm.q[0]: 0.7, r.left_shoulder.q[0]: 0.5,
             r.right_shoulder.q[0]: 0.5, r.left_shoulder.q[1]: -0.6, b.u[3]: roll_rate}
    return steady_state(tutorial["numeric"], guess, constants)


def _cell_21_constants(tutorial, k=19.4e3, c=9e3):
    front, model = tutorial["bicycle"].front_frame, tutorial["model"]
    constants = dict(tutorial["constants"])
    constants.update({front.symbols["d9"]: constants[front.symbols["d3"]],
                      front.symbols["k"]: k, front.symbols["c"]: c,
                      model.seat.symbols["pitch"]: -0.7, G: 9.81})
    return constants


def test_cell_29_state_derivative(tutorial):
    """The reference's right-hand side at the tutorial's initial state, reproduced."""
    constants = _cell_21_constants(tutorial)
    assert len(constants) == 92  # cell 28
    numeric, system = tutorial["numeric"], tutorial["system"]
    x = _cell_28_state(tutorial, constants)
    assert len(x) == 30
    order = [numeric.state.index(s) for s in [*system.q, *system.u]]
    # Elbow torques of cell 28's controller at roll rate 0.3 (saturated); no disturbance.
    inputs = {tutorial["disturbance"]: 0.0, tutorial["left_elbow"].symbols["T"]: -10.0,
              tutorial["right_elbow"].symbols["T"]: 10.0}
    r = [inputs[s] for s in numeric.inputs]
    xdot = numeric.rhs(0.0, x, r, parameter_vector(numeric, constants))[order]
    np.testing.assert_allclose(xdot, CELL_29, rtol=2e-8, atol=1e-7)


def test_nominal_geometry_matches_the_measurements(browser_jason):
    """Grips whb apart, LhbR / LhbF from the wheel centres, radii, wheelbase (Browser)."""
    bike = whipple()
    system = with_gravity(bike, bike.ground)
    values = bike.get_param_values(browser_jason)
    values[G] = 9.81
    numeric = form_eoms(system).compile()
    state = steady_state(numeric, bike.steady_state_guess(0.0, values), values)
    at = dict(zip(numeric.state, state))
    bench = benchmark_parameters(browser_jason)
    meas = measured_parameters(browser_jason)
    assert at[bike.q[4]] == pytest.approx(bench["lam"], abs=1e-12)
    frame, origin = bike.ground.frame, bike.ground.origin

    def where(point):
        vector = point.pos_from(origin).to_matrix(frame)
        return np.array(me.msubs(vector, at, values).evalf(), dtype=float).ravel()

    front = bike.front_frame
    left, right = where(front.left_hand_grip.point), where(front.right_hand_grip.point)
    rear_centre, front_centre = where(bike.rear_wheel.center), where(bike.front_wheel.center)
    rear_contact = where(bike.rear_tire.contact_point)
    front_contact = where(bike.front_tire.contact_point)
    assert np.linalg.norm(left - right) == pytest.approx(meas["whb"], abs=1e-9)
    for grip in (left, right):
        assert np.linalg.norm(grip - rear_centre) == pytest.approx(meas["LhbR"], abs=1e-9)
        assert np.linalg.norm(grip - front_centre) == pytest.approx(meas["LhbF"], abs=1e-9)
    assert np.linalg.norm(rear_centre - rear_contact) == pytest.approx(bench["rR"], abs=1e-9)
    assert np.linalg.norm(front_centre - front_contact) == pytest.approx(bench["rF"], abs=1e-9)
    assert np.linalg.norm(front_contact - rear_contact) == pytest.approx(meas["w"], abs=1e-9)
    assert abs(front_contact[2]) < 1e-12 and abs(rear_contact[2]) < 1e-12


def test_full_rider_structure():
    model = full_bicycle_rider()
    model.define_all()
    system = model.to_system()
    rider = model.rider
    assert (len(system.q), len(system.u)) == (27, 27)
    assert (len(system.holonomic_constraints), len(system.nonholonomic_constraints)) == (13, 4)
    assert len(system.velocity_constraints) == 17
    # 16 bodies with mass (the ground is massless in brim_cli).
    assert len([b for b in system.bodies if b.mass != 0]) == 16
    assert (len(system.q_ind), len(system.u_ind)) == (14, 10)
    independent = set(system.q_ind)
    for hip in (rider.left_hip, rider.right_hip):
        assert hip.q[0] in independent and not {hip.q[1], hip.q[2]} & independent
    for leg in (rider.left_leg, rider.right_leg):
        assert leg.q[0] in independent and leg.q[1] not in independent
    # A spherical shoulder with a fixed elbow moves the hand on a sphere only: the
    # elbow is dependent and one shoulder angle (the rotation) stays independent.
    for shoulder, arm in ((rider.left_shoulder, rider.left_arm),
                          (rider.right_shoulder, rider.right_arm)):
        assert shoulder.q[2] in independent and arm.q[0] not in independent
    assert model.seat.q[0] in independent


def test_pin_hips_sit_at_their_own_hip_points():
    rider = bc.Rider("rider")
    rider.pelvis = bc.PlanarPelvis("pelvis")
    rider.left_leg = bc.TwoPinStickLeftLeg("left_leg")
    rider.right_leg = bc.TwoPinStickRightLeg("right_leg")
    rider.left_hip = bc.PinLeftHip("left_hip")
    rider.right_hip = bc.PinRightHip("right_hip")
    rider.define_all()
    pelvis = rider.pelvis
    for leg, hip in ((rider.left_leg, pelvis.left_hip_point),
                     (rider.right_leg, pelvis.right_hip_point)):
        assert leg.hip_interpoint.pos_from(hip).magnitude() == 0


def test_spherical_shoulder_angular_velocity_signs():
    rider = bc.Rider("rider")
    rider.pelvis = bc.PlanarPelvis("pelvis")
    rider.torso = bc.PlanarTorso("torso")
    rider.sacrum = bc.FixedSacrum("sacrum")
    rider.left_arm = bc.PinElbowStickLeftArm("left_arm")
    rider.right_arm = bc.PinElbowStickRightArm("right_arm")
    rider.left_shoulder = bc.SphericalLeftShoulder("left_shoulder")
    rider.right_shoulder = bc.SphericalRightShoulder("right_shoulder")
    rider.define_all()
    torso = rider.torso.frame
    for shoulder, arm, signs in ((rider.left_shoulder, rider.left_arm, (1, -1, 1)),
                                 (rider.right_shoulder, rider.right_arm, (1, 1, -1))):
        omega = arm.shoulder_interframe.ang_vel_in(torso).to_matrix(torso)
        omega = omega.xreplace(dict.fromkeys(shoulder.q, 0))
        flex, add, rot = shoulder.u
        assert omega == sm.Matrix([signs[1] * add, signs[0] * flex, signs[2] * rot])


class _PinLeftShoulder(bc.LeftShoulderBase, register=False):
    """A left shoulder with flexion only (planar arm), for the constraint checks."""

    dofs = ("flexion",)

    def _define_kinematics(self):
        super()._define_kinematics()
        point, frame = self._attachment()
        self.system.add_joints(PinJoint(
            f"{self.name}_joint", self.torso.body, self.arm.shoulder, self.q[0], self.u[0],
            parent_point=point, child_point=self.arm.shoulder_interpoint,
            parent_interframe=frame, child_interframe=self.arm.shoulder_interframe,
            joint_axis=frame.y))


def _planar_legs_on_pedals():
    bike = whipple("bicycle", cranks=True)
    rider = bc.Rider("rider")
    rider.pelvis = bc.PlanarPelvis("pelvis")
    rider.left_leg = bc.TwoPinStickLeftLeg("left_leg")
    rider.right_leg = bc.TwoPinStickRightLeg("right_leg")
    rider.left_hip = bc.PinLeftHip("left_hip")
    rider.right_hip = bc.PinRightHip("right_hip")
    model = bc.BicycleRider("bicycle_rider")
    model.bicycle, model.rider = bike, rider
    model.seat = bc.FixedSeat("seat")
    model.pedals = bc.HolonomicPedals("pedals")
    model.define_connections()
    model.define_objects()
    model.seat.symbols["yaw"] = model.seat.symbols["roll"] = 0
    return model


def test_constant_constraint_mismatch_names_the_symbols():
    """Planar legs whose hip width differs from the pedal spacing can never reach."""
    model = _planar_legs_on_pedals()
    with pytest.raises(RedundantConstraintError) as info:
        model.define_kinematics()
        model.define_loads()
        model.define_constraints()
    message = str(info.value)
    assert "pedal along cranks_frame.y" in message
    assert "cranks_offset" in message and "pelvis_hip_width" in message


def test_identically_zero_constraints_are_left_out():
    model = _planar_legs_on_pedals()
    cranks = model.bicycle.cranks
    model.rider.pelvis.symbols["hip_width"] = 2 * cranks.symbols["offset"]
    model.define_kinematics()
    model.define_loads()
    model.define_constraints()
    system = model.to_system()
    # Two per foot in the sagittal plane, plus the front contact.
    assert len(system.holonomic_constraints) == 5
    assert set(system.q_dep) == {model.bicycle.q[4], *(leg.q[1] for leg in (
        model.rider.left_leg, model.rider.right_leg)), *(leg.q[0] for leg in (
            model.rider.left_leg, model.rider.right_leg))}


def test_rank_deficient_constraints_are_an_error():
    from brim_cli.core.base import DefinitionError
    from brim_cli.core.dependents import choose_dependent as _choose

    q = sm.symbols("a b c")
    with pytest.raises(DefinitionError, match="not independent"):
        _choose(np.array([[1.0, 2.0, 0.0], [2.0, 4.0, 0.0]]), list(q), list(q), 2)


@pytest.mark.slow
def test_tutorial_bicycle_rider_conserves_energy(tutorial):
    """No damping, stiffness or inputs: the total mechanical energy stays constant."""
    constants = _cell_21_constants(tutorial, k=0.0, c=0.0)
    numeric = tutorial["numeric"]
    x0 = _cell_28_state(tutorial, constants, speed=8.0, roll_rate=1e-3)
    p = parameter_vector(numeric, constants)
    r = np.zeros(len(numeric.inputs))
    solution = simulate(numeric, x0, p, 2.0)
    assert solution.status == 0, solution.message
    energy = np.array([numeric.kinetic_energy(0.0, x, r, p) + numeric.potential_energy(0.0, x, p)
                       for x in solution.y.T])
    assert np.max(np.abs(energy - energy[0])) / abs(energy[0]) < 1e-6
    roll = solution.y[numeric.state.index(tutorial["bicycle"].q[3])]
    assert np.max(np.abs(roll)) < 0.3  # upright all along


@pytest.fixture(scope="module")
def full_rider(browser_jason):
    model = full_bicycle_rider()
    system = with_gravity(model, model.bicycle.ground)
    numeric = form_eoms(system).compile()
    bike = model.bicycle
    values = model.get_param_values(browser_jason)
    values.update({bike.symbols["gear_ratio"]: 2.0, bike.cranks.symbols["radius"]: 0.17,
                   bike.cranks.symbols["offset"]: 0.15, model.seat.symbols["alpha"]: -0.7,
                   G: 9.81})
    return model, system, numeric, values


def _full_rider_state(model, numeric, values, speed=8.0, roll_rate=1e-3):
    bike, rider = model.bicycle, model.rider
    guess = {bike.q[4]: 0.314, bike.u[5]: -speed / values[bike.rear_wheel.radius],
             bike.u[3]: roll_rate, rider.left_arm.q[0]: 0.7, rider.right_arm.q[0]: 0.7,
             rider.left_shoulder.q[0]: 0.5, rider.right_shoulder.q[0]: 0.5,
             rider.left_hip.q[0]: 0.9, rider.right_hip.q[0]: 0.9, rider.left_leg.q[0]: 1.5,
             rider.right_leg.q[0]: 1.5}
    return steady_state(numeric, guess, values)


@pytest.mark.slow
def test_full_rider_with_legs_conserves_energy(full_rider):
    model, _, numeric, values = full_rider
    x0 = _full_rider_state(model, numeric, values)
    p = parameter_vector(numeric, values)
    r = np.zeros(len(numeric.inputs))
    solution = simulate(numeric, x0, p, 2.0)
    assert solution.status == 0, solution.message
    energy = np.array([numeric.kinetic_energy(0.0, x, r, p) + numeric.potential_energy(0.0, x, p)
                       for x in solution.y.T])
    assert np.max(np.abs(energy - energy[0])) / abs(energy[0]) < 1e-6
    crank_turns = (solution.y[numeric.state.index(model.bicycle.q[5]), -1]
                   / values[model.bicycle.symbols["gear_ratio"]] / (2 * math.pi))
    assert abs(crank_turns) > 0.5  # the legs pedal along
    holonomic = [np.max(np.abs(numeric.holonomic(0.0, x[:numeric.n_q], p)[0]))
                 for x in solution.y.T]
    assert max(holonomic) < 1e-6


def test_registered_load_groups():
    names = {cls.__name__ for cls in bc.REGISTRY.load_groups}
    assert names == {
        "PinElbowTorque", "PinElbowSpringDamper", "TwoPinLegTorque", "TwoPinLegSpringDamper",
        "SphericalHipTorque", "SphericalHipSpringDamper", "SphericalShoulderTorque",
        "SphericalShoulderSpringDamper", "SideLeanSeatTorque", "SideLeanSeatSpringDamper",
        "SteerTorque", "RearWheelDriveTorque", "LateralSaddleForce"}
    assert {c.__name__ for c in bc.REGISTRY.load_groups_for(bc.SideLeanSeat)} == {
        "SideLeanSeatTorque", "SideLeanSeatSpringDamper"}


def test_hand_grip_rates_are_the_constraint_derivatives(tutorial):
    system = tutorial["system"]
    t = me.dynamicsymbols._t
    holonomic = list(system.holonomic_constraints)
    rates = list(system.velocity_constraints)
    grips = [h for h in holonomic if h.has(tutorial["rider"].left_arm.q[0])
             or h.has(tutorial["rider"].right_arm.q[0])]
    assert len(grips) == 6
    for constraint in grips:
        assert constraint.diff(t) in rates
