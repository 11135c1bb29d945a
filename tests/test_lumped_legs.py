"""Legs lumped rigidly into the pelvis (BMD 2023 paper, problems 5 and 6).

The oracle is the rider with the legs as bodies: brim_cli's TwoPinStick legs on
spherical hips, held in the pose where the feet are on the bottom bracket (solved
here on that model), their mass properties combined with sympy.physics.mechanics.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import sympy as sm
import sympy.physics.mechanics as me
from scipy.optimize import fsolve

import brim_cli as bc
from brim_cli.brim.lumped_legs import lump_legs
from brim_cli.core.base import inertia_matrix
from brim_cli.dynamics import steady_state
from brim_cli.model_files.derive import derive
from brim_cli.pipeline import build_model, load_model_file

from conftest import whipple

MODELS = Path(__file__).resolve().parents[1] / "models"
# The paper's seat angle for the Browser: alpha = -(lam + Jason's somersault) - 0.125.
SEAT_PITCH = -(0.399680398707 + 0.175) - 0.125


def _bicycle_rider(*, lumped: bool) -> bc.BicycleRider:
    """Bicycle and upper-body rider on a fixed seat (yaw and roll 0); the legs lumped
    into the pelvis, or as bodies on spherical hips."""
    rider = bc.Rider("rider")
    rider.pelvis = bc.PlanarPelvis("pelvis", lumped_legs=lumped)
    rider.torso = bc.PlanarTorso("torso")
    rider.sacrum = bc.FixedSacrum("sacrum")
    rider.left_arm = bc.PinElbowStickLeftArm("left_arm")
    rider.right_arm = bc.PinElbowStickRightArm("right_arm")
    rider.left_shoulder = bc.FlexRotLeftShoulder("left_shoulder")
    rider.right_shoulder = bc.FlexRotRightShoulder("right_shoulder")
    if not lumped:
        rider.left_leg = bc.TwoPinStickLeftLeg("left_leg")
        rider.right_leg = bc.TwoPinStickRightLeg("right_leg")
        rider.left_hip = bc.SphericalLeftHip("left_hip")
        rider.right_hip = bc.SphericalRightHip("right_hip")
    model = bc.BicycleRider("bicycle_rider")
    model.bicycle = whipple("bicycle")
    model.rider = rider
    model.seat = bc.FixedSeat("seat")
    model.define_connections()
    model.define_objects()
    model.seat.symbols.update(yaw=0, roll=0)
    model.define_kinematics()
    model.define_loads()
    model.define_constraints()
    return model


def _number(expr, values):
    return float(sm.sympify(expr).xreplace(values))


def _vector(vector, frame, values):
    return np.array([_number(c, values) for c in vector.to_matrix(frame)])


@pytest.fixture(scope="module")
def legs_as_bodies(browser_jason):
    """The rider with legs, posed with the feet on the bottom bracket, and the mass,
    mass centre and central inertia of pelvis and legs computed by sympy."""
    model = _bicycle_rider(lumped=False)
    rider, rear = model.rider, model.bicycle.rear_frame
    values = {**model.get_param_values(browser_jason), model.seat.symbols["pitch"]: SEAT_PITCH}
    pose = {}
    for side in ("left", "right"):
        hip, leg = getattr(rider, f"{side}_hip"), getattr(rider, f"{side}_leg")
        pose.update({hip.q[1]: 0.0, hip.q[2]: 0.0, leg.q[1]: 0.0})  # in the sagittal plane
        unknowns = [hip.q[0], leg.q[0]]  # hip and knee flexion
        gap = leg.foot_interpoint.pos_from(rear.bottom_bracket)
        residual = sm.lambdify([unknowns], [_sub(gap.dot(rear.body.frame.x), values, pose),
                                            _sub(gap.dot(rear.body.frame.z), values, pose)])
        solution = fsolve(residual, [1.3, 1.5], xtol=1e-14)
        assert np.max(np.abs(residual(solution))) < 1e-14
        pose.update(dict(zip(unknowns, solution)))
    state = {**values, **pose}
    pelvis = rider.pelvis
    bodies = [pelvis.body] + [b for leg in (rider.left_leg, rider.right_leg)
                              for b in (leg.thigh, leg.shank, leg.foot)]
    mass = sum(_number(b.mass, state) for b in bodies)
    origin, frame = pelvis.body.masscenter, pelvis.frame  # the pelvis segment's mass centre
    centre = sum(_number(b.mass, state) * _vector(b.masscenter.pos_from(origin), frame, state)
                 for b in bodies) / mass
    combined = origin.locatenew("combined_mass_centre",
                                sum((c * e for c, e in zip(centre, frame)), me.Vector(0)))
    inertia = sum(_matrix(b.parallel_axis(combined).to_matrix(frame), state) for b in bodies)
    return {"model": model, "state": state, "mass": mass, "combined": combined,
            "centre": centre, "inertia": inertia,
            "knees": [pose[rider.left_leg.q[0]], pose[rider.right_leg.q[0]]]}


def _matrix(matrix, values):
    return np.array(matrix.xreplace(values).evalf().tolist(), dtype=float)


def _sub(expr, values, pose):
    return sm.sympify(expr).xreplace(pose).xreplace(values)


@pytest.fixture(scope="module")
def legs_lumped(browser_jason):
    model = _bicycle_rider(lumped=True)
    pitch = model.seat.symbols["pitch"]
    values = model.get_param_values(browser_jason, known_values={pitch: SEAT_PITCH})
    return {"model": model, "values": {**values, pitch: SEAT_PITCH}}


def test_lumped_pelvis_is_pelvis_and_posed_legs(legs_as_bodies, legs_lumped):
    pelvis = legs_lumped["model"].rider.pelvis
    values = legs_lumped["values"]
    assert values[pelvis.body.mass] == pytest.approx(legs_as_bodies["mass"], rel=1e-13)
    offset = [values[pelvis.symbols[f"com_offset_{axis}"]] for axis in "xyz"]
    np.testing.assert_allclose(offset, legs_as_bodies["centre"], rtol=0, atol=1e-12)
    inertia = np.array(inertia_matrix(pelvis.body).xreplace(values).tolist(),
                       dtype=float)
    np.testing.assert_allclose(inertia, legs_as_bodies["inertia"], rtol=0, atol=1e-12)
    # The legs shift the mass centre forward and down, by much (a point of the test).
    assert offset[0] > 0.1 and offset[2] > 0.1


def test_lumped_model_places_everything_where_the_full_model_has_it(legs_as_bodies,
                                                                     legs_lumped):
    full, lumped = legs_as_bodies["model"], legs_lumped["model"]
    state, values = legs_as_bodies["state"], legs_lumped["values"]

    def where(model, point, given):
        rear = model.bicycle.rear_frame
        return _vector(point.pos_from(rear.wheel_hub.point), rear.body.frame, given)

    pairs = [(lumped.rider.pelvis.body.masscenter, legs_as_bodies["combined"])]
    for name in ("left_hip_point", "right_hip_point", "segment_mass_center"):
        pairs.append((getattr(lumped.rider.pelvis, name), getattr(full.rider.pelvis, name)))
    pairs.append((lumped.rider.torso.body.masscenter, full.rider.torso.body.masscenter))
    for point_lumped, point_full in pairs:
        np.testing.assert_allclose(where(lumped, point_lumped, values),
                                   where(full, point_full, state), atol=1e-12,
                                   err_msg=point_lumped.name)
    # The whole system has the full rider's mass.
    total = {name: sum(_number(b.mass, given) for c in model.walk() for b in c.bodies)
             for name, model, given in (("full", full, state), ("lumped", lumped, values))}
    assert total["lumped"] == pytest.approx(total["full"], rel=1e-13)


def test_pose_is_the_papers(legs_as_bodies, legs_lumped, browser_jason):
    model = legs_lumped["model"]
    lumped = lump_legs(model, browser_jason, legs_lumped["values"])
    for pose, knee in zip(lumped.poses, legs_as_bodies["knees"]):
        assert pose.knee_flexion == pytest.approx(knee, abs=1e-12)
        # The paper's fsolve from (0.6, 1.5) (src/model.py): hip 0.657, knee 1.611.
        assert pose.hip_angle == pytest.approx(0.6575, abs=1e-3)
        assert pose.knee_flexion == pytest.approx(1.6106, abs=1e-3)
    pelvis_alone, _ = model.rider.pelvis.segment_parameters(browser_jason)
    assert lumped.legs_mass == pytest.approx(legs_as_bodies["mass"] - pelvis_alone, rel=1e-13)


def test_seat_pitch_is_the_papers_rotation_about_the_rear_wheel_axis(legs_lumped):
    model = legs_lumped["model"]
    saddle = model.bicycle.rear_frame.saddle.frame
    alpha = sm.Symbol("alpha")
    papers = me.ReferenceFrame("papers")
    papers.orient_axis(saddle, alpha, model.bicycle.rear_frame.wheel_hub.axis)  # their order
    ours = model.seat.rear_interframe.dcm(saddle).xreplace({model.seat.symbols["pitch"]: alpha})
    assert sm.simplify(ours - papers.dcm(saddle)) == sm.zeros(3, 3)


def test_without_the_seat_angle_the_pelvis_values_say_why(browser_jason, legs_lumped):
    model = legs_lumped["model"]
    pelvis = model.rider.pelvis
    values = model.get_param_values(browser_jason)
    assert pelvis.body.mass not in values
    assert "seat_pitch" in values.why_missing(pelvis.body.mass)
    # The pelvis alone never gives them: only the bicycle-rider can pose the legs.
    alone = pelvis.get_param_values(browser_jason)
    assert pelvis.body.mass not in alone and "BicycleRider" in alone.why_missing(
        pelvis.body.mass)
    assert values[pelvis.symbols["hip_width"]] == pytest.approx(0.1735)


def test_lumped_legs_must_be_a_bool():
    with pytest.raises(TypeError, match="lumped_legs"):
        bc.PlanarPelvis("pelvis", lumped_legs="yes")


def _pelvis_values(built):
    pelvis = built.components["pelvis"]
    return {str(s): built.values[s] for s in pelvis.lumped_symbols()}


def test_problem_5_file_builds_with_the_lumped_values(legs_lumped):
    built = build_model(load_model_file(MODELS / "paper_rider_base.yaml"))
    assert not built.missing_values()
    expected = {str(s): v for s, v in legs_lumped["values"].items()}
    for name, value in _pelvis_values(built).items():
        assert value == pytest.approx(expected[name], abs=1e-12), name
    assert {str(s) for s in built.extra_inputs} == {"drive_torque(t)", "steer_torque(t)"}
    assert "left_leg" not in built.components and built.values[
        built.components["seat"].symbols["pitch"]] == pytest.approx(SEAT_PITCH)


def test_the_order_of_the_parameter_entries_does_not_matter(tmp_path):
    text = (MODELS / "paper_rider_base.yaml").read_text()
    first = "  - bicycle: Browser\n    rider: Jason\n"
    start = text.index("  - values:")
    end = text.index("simulation:")
    swapped = text.replace(first, "").replace(text[start:end], text[start:end] + first)
    assert swapped.index("seat_pitch") < swapped.index("bicycle: Browser")
    path = tmp_path / "swapped.yaml"
    path.write_text(swapped)
    original = _pelvis_values(build_model(load_model_file(MODELS / "paper_rider_base.yaml")))
    assert _pelvis_values(build_model(load_model_file(path))) == original


def test_problem_5_inputs_drive_forward_and_steer_positively():
    built = build_model(load_model_file(MODELS / "paper_rider_base.yaml"))
    derived = derive(built)
    numeric = derived.numeric
    x = steady_state(numeric, built.root.steady_state_guess(5.0, built.values), built.values)
    p = derived.parameter_vector()
    names = [str(s) for s in numeric.state]
    inputs = [str(s) for s in numeric.inputs]

    def response(name):
        r = np.zeros(len(inputs))
        base = numeric.rhs(0.0, x, r, p)
        r[inputs.index(name)] = 1.0
        return dict(zip(names, numeric.rhs(0.0, x, r, p) - base))

    drive = response("drive_torque(t)")
    assert drive["bicycle_u6(t)"] < 0 and drive["bicycle_u1(t)"] > 0  # forward
    assert response("steer_torque(t)")["bicycle_u7(t)"] > 0  # the paper's T_s


def test_problem_6_file_steers_with_the_elbows():
    built = build_model(load_model_file(MODELS / "paper_rider_elbows_base.yaml"))
    assert not built.missing_values()
    inputs = {str(s) for s in built.extra_inputs} | {
        str(a.torque) for a in built.system.actuators}
    assert inputs == {"drive_torque(t)", "left_elbow_T(t)", "right_elbow_T(t)"}
