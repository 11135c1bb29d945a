"""SymBRiM tutorial cells 1-7 and 16-18, with brim_cli in place of the reference.

The tutorial builds the default Carvallo-Whipple bicycle, renames the wheel radii,
exports it to a sympy System with gravity, a disturbance force and a steer torque,
forms the equations of motion with CRAMER, and parametrizes it with the Browser
bicycle (Jason added as rider but modelled separately).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import sympy as sm
import sympy.physics.mechanics as me

import brim_cli as sb  # the tutorial's alias for the library
from brim_cli.bicycle import RigidRearFrameMoore, WhippleBicycleMoore
from brim_cli.dynamics import form_eoms, parameter_vector, steady_state

from test_parameters import TUTORIAL_CELL_17


@pytest.fixture(scope="module")
def tutorial():
    # [2]
    bicycle_def = sb.WhippleBicycle("my_bike")
    assert type(bicycle_def) is WhippleBicycleMoore
    bicycle_def.rear_frame = sb.RigidRearFrame.from_convention("moore", "rear_frame")
    assert type(bicycle_def.rear_frame) is RigidRearFrameMoore
    bicycle_def.rear_wheel = sb.KnifeEdgeWheel("rear_wheel")
    bicycle_def.rear_tire = sb.NonHolonomicTire("rear_tire")
    bicycle_def.ground = sb.FlatGround("ground")
    bicycle_def.front_frame = sb.RigidFrontFrame("front_frame")
    bicycle_def.front_wheel = sb.KnifeEdgeWheel("front_wheel")
    bicycle_def.front_tire = sb.NonHolonomicTire("front_tire")
    assert len(bicycle_def.submodels) == 5
    assert len(bicycle_def.connections) == 2
    # [3]
    bicycle_def.define_connections()
    bicycle_def.define_objects()
    assert bicycle_def.rear_wheel.radius == sm.Symbol("rear_wheel_r")
    assert bicycle_def.front_wheel.radius == sm.Symbol("front_wheel_r")
    bicycle_def.rear_wheel.symbols["r"] = sm.Symbol("Rr")
    bicycle_def.front_wheel.symbols["r"] = sm.Symbol("Rf")
    assert bicycle_def.rear_wheel.radius == sm.Symbol("Rr")
    bicycle_def.define_kinematics()
    bicycle_def.define_loads()
    bicycle_def.define_constraints()
    # [4]
    system_def = bicycle_def.to_system()
    # [5]
    normal = bicycle_def.ground.get_normal(bicycle_def.ground.origin)
    g = sm.symbols("g")
    disturbance = me.dynamicsymbols("disturbance")
    steer_torque = me.dynamicsymbols("steer_torque")
    system_def.apply_uniform_gravity(-g * normal)
    system_def.add_loads(me.Force(bicycle_def.rear_frame.saddle.point,
                                  disturbance * bicycle_def.rear_frame.wheel_hub.axis))
    system_def.add_actuators(me.TorqueActuator(
        steer_torque, bicycle_def.rear_frame.steer_hub.axis,
        bicycle_def.rear_frame.steer_hub.frame, bicycle_def.front_frame.steer_hub.frame))
    return {"bicycle_def": bicycle_def, "system_def": system_def, "g": g,
            "disturbance": disturbance, "steer_torque": steer_torque}


def test_cell_5_loads(tutorial):
    system = tutorial["system_def"]
    g = tutorial["g"]
    frame = system.frame
    gravity = {load.point.name: load.vector for load in system.loads
               if load.vector != 0 and g in load.vector.free_symbols(frame)}
    assert set(gravity) == {"rear_wheel_masscenter", "front_wheel_masscenter",
                            "rear_frame_body_masscenter", "front_frame_body_masscenter"}
    z = tutorial["bicycle_def"].ground.frame.z
    assert gravity["rear_wheel_masscenter"] == g * sm.Symbol("rear_wheel_mass") * z
    saddle = [ld for ld in system.loads if ld.vector != 0 and tutorial["disturbance"] in
              me.find_dynamicsymbols(ld.vector, reference_frame=frame)]
    assert saddle[0].point.name == "rear_frame_saddle"
    assert saddle[0].vector == tutorial["disturbance"] * \
        tutorial["bicycle_def"].rear_frame.body.frame.y
    (actuator,) = system.actuators
    assert actuator.axis == tutorial["bicycle_def"].rear_frame.body.frame.z


def test_cell_6_split(tutorial):
    bicycle_def, system_def = tutorial["bicycle_def"], tutorial["system_def"]
    # brim_cli already chose the usual split, so validate_system passes first time.
    system_def.validate_system()
    system_def.q_ind = [*bicycle_def.q[:4], *bicycle_def.q[5:]]
    system_def.q_dep = [bicycle_def.q[4]]
    system_def.u_ind = [bicycle_def.u[3], *bicycle_def.u[5:7]]
    system_def.u_dep = [*bicycle_def.u[:3], bicycle_def.u[4], bicycle_def.u[7]]
    system_def.validate_system()


@pytest.mark.slow
def test_cell_7_cramer_and_cells_16_to_18(tutorial):
    bicycle_def, system_def, g = tutorial["bicycle_def"], tutorial["system_def"], tutorial["g"]
    # [7]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        eoms = system_def.form_eoms(constraint_solver="CRAMER")
    assert eoms.shape == (3, 1)
    # [16] bundled data instead of the download
    import bicycleparameters as bp

    data_dir = sb.parameters.data_path()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        bike_params = bp.Bicycle("Browser", pathToData=str(data_dir))
        bike_params.add_rider("Jason", reCalc=True)
    # [17]
    constants_def = bicycle_def.get_param_values(bike_params)
    constants_def[g] = 9.81
    by_name = {str(k): v for k, v in constants_def.items()}
    for name, expected in TUTORIAL_CELL_17.items():
        assert by_name[name] == pytest.approx(expected, rel=1e-11), name
    # [18]
    missing_symbols = bicycle_def.get_all_symbols().difference(constants_def.keys())
    assert missing_symbols == set()
    # The CRAMER equations and brim_cli's agree on this parametrized model (cell 23's
    # initial state: 3 m/s, pitch solved from the guess 0.314).
    numeric = form_eoms(system_def).compile()
    guess = {bicycle_def.q[4]: 0.314, bicycle_def.u[5]: -3.0 / constants_def[sm.Symbol("Rr")],
             bicycle_def.u[3]: 0.5, bicycle_def.u[6]: -0.2}
    x = steady_state(numeric, guess, constants_def)
    pitch = x[numeric.state.index(bicycle_def.q[4])]
    assert pitch == pytest.approx(0.399680398706867, abs=1e-12)  # tutorial cell 24
    inputs = [tutorial["disturbance"], tutorial["steer_torque"]]
    r = [float(10.0), float(-2.0)]
    params = sorted(constants_def, key=str)
    f = sm.lambdify((list(system_def.q) + list(system_def.u), inputs, params),
                    (system_def.mass_matrix_full, system_def.forcing_full), cse=True)
    mm, ff = f(x, r, [constants_def[s] for s in params])
    reference = np.linalg.solve(np.asarray(mm, float), np.asarray(ff, float).ravel())
    ours = numeric.rhs(0.0, x, [r[numeric.inputs.index(s)] for s in inputs],
                       parameter_vector(numeric, constants_def))
    np.testing.assert_allclose(ours, reference, rtol=1e-9, atol=1e-10)
