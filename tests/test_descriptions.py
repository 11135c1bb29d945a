"""Every symbol, coordinate and speed of every component has a description, and every
symbol (parameter, input, reaction, mass, inertia) a unit."""

from __future__ import annotations

import pytest
import sympy as sm

import brim_cli as bc
from brim_cli.core import REGISTRY

from conftest import (
    full_bicycle_rider, rolling_disc, stationary, tutorial_bicycle_rider, whipple)


def _slipping_tire(name):
    return bc.InContactTire(name)


def _lateral_tire(name):
    return bc.InContactTire(name, no_lateral_slip=True, compute_normal_force=False)


def _tutorial_rider():
    return tutorial_bicycle_rider()["model"]


def _full_rider_with_torques():
    model = full_bicycle_rider()
    rider = model.rider
    rider.left_leg.add_load_groups(bc.TwoPinLegTorque("left_leg_torque"))
    rider.left_hip.add_load_groups(bc.SphericalHipTorque("left_hip_torque"))
    rider.left_shoulder.add_load_groups(bc.SphericalShoulderTorque("left_shoulder_torque"))
    model.seat.add_load_groups(bc.SideLeanSeatTorque("lean_torque"))
    bike = model.bicycle
    bike.add_load_groups(bc.SteerTorque("steer"), bc.RearWheelDriveTorque("drive"),
                         bc.LateralSaddleForce("disturbance"))
    return model


def _full_rider_with_spring_dampers():
    model = full_bicycle_rider(spring_dampers=True)
    rider = model.rider
    rider.right_leg.add_load_groups(bc.TwoPinLegSpringDamper("right_leg_sd"))
    rider.right_hip.add_load_groups(bc.SphericalHipSpringDamper("right_hip_sd"))
    rider.right_shoulder.add_load_groups(bc.SphericalShoulderSpringDamper("right_shoulder_sd"))
    rider.right_arm.add_load_groups(bc.PinElbowSpringDamper("right_elbow_sd"))
    model.seat.add_load_groups(bc.SideLeanSeatSpringDamper("lean_sd"))
    return model


def _pin_hips_flex_add_shoulders():
    model = full_bicycle_rider(spring_dampers=True)
    rider = model.rider
    rider.left_hip = bc.PinLeftHip("left_hip")
    rider.right_hip = bc.PinRightHip("right_hip")
    rider.left_shoulder = bc.FlexAddLeftShoulder("left_shoulder")
    rider.right_shoulder = bc.FlexAddRightShoulder("right_shoulder")
    model.seat = bc.FixedSeat("seat")
    return model


def _rider_lean():
    from brim_cli.core.testing import model_of_connection
    from brim_cli.rider import RiderLean, RiderLeanConnection

    model = model_of_connection(RiderLeanConnection)("model")
    model.rear_frame = bc.RigidRearFrameMoore("rear_frame")
    model.rider = RiderLean("rider")
    model.conn = RiderLeanConnection("rear_rider")
    return model


MODELS = {
    "tutorial_rider": _tutorial_rider,
    "full_rider_torques": _full_rider_with_torques,
    "full_rider_spring_dampers": _full_rider_with_spring_dampers,
    "pin_hips_flex_add_shoulders": _pin_hips_flex_add_shoulders,
    "whipple": lambda: whipple(cranks=True),
    "suspension_toroidal_slipping": lambda: whipple(
        front_frame=bc.SuspensionRigidFrontFrame, rear_wheel=bc.ToroidalWheel,
        front_wheel=bc.ToroidalWheel, tire=_slipping_tire),
    "lateral_only": lambda: whipple(tire=_lateral_tire),
    "stationary": stationary,
    "rolling_disc": rolling_disc,
    "rider_lean": _rider_lean,
}


def _components(model):
    return list(model.walk())


def test_the_models_cover_every_registered_component():
    used = set()
    for build in MODELS.values():
        model = build()
        model.define_all()
        used |= {type(c) for c in _components(model)}
        used |= {c for t in list(used) for c in t.__mro__}
    missing = {c.__name__ for c in REGISTRY} - {c.__name__ for c in used}
    assert not missing, f"add a model using {sorted(missing)} to MODELS"


@pytest.mark.parametrize("name", sorted(MODELS))
def test_everything_is_described(name):
    model = MODELS[name]()
    model.define_all()
    undescribed = []
    needed = set(model.get_all_symbols())
    for comp in _components(model):
        needed |= set(comp.q) | set(comp.u) | set(comp.u_aux) | set(comp.symbol_info)
        for body in comp.bodies:
            needed |= body.mass.free_symbols
    for symbol in needed:
        text = model.get_description(symbol)
        if not text or not isinstance(text, str) or "docstring" in text.lower():
            undescribed.append(symbol)
    assert not undescribed, f"no description for {sorted(map(str, undescribed))}"
    # The symbols to give values to include masses and inertias (the reference forgets them).
    masses = {s for s in model.get_all_symbols() if str(s).endswith("_mass")}
    assert masses


@pytest.mark.parametrize("name", sorted(MODELS))
def test_every_symbol_has_a_unit(name):
    from brim_cli.core.units import UNITS

    model = MODELS[name]()
    model.define_all()
    needed = set(model.get_all_symbols())
    for comp in _components(model):
        needed |= set(comp.symbol_info)  # reactions too
    units = {str(s): model.get_unit(s) for s in needed}
    assert not [s for s, unit in units.items() if unit is None], f"no unit: {units}"
    assert set(units.values()) <= set(UNITS)


def test_units_follow_what_a_symbol_is():
    bike = whipple(front_frame=bc.SuspensionRigidFrontFrame)
    bike.define_all()
    assert bike.get_unit(bike.rear_wheel.radius) == "m"
    assert bike.get_unit(sm.Symbol("rear_wheel_mass")) == "kg"
    assert bike.get_unit(sm.Symbol("rear_wheel_ixx")) == "kg m^2"
    assert bike.get_unit(bike.front_frame.symbols["k"]) == "N/m"  # a linear spring
    model = _full_rider_with_spring_dampers()
    model.define_all()
    lean = next(c for c in model.walk() if c.name == "lean_sd")
    assert model.get_unit(lean.symbols["k"]) == "N m/rad"  # a torsional one


def test_wheel_inertia_descriptions_say_which_axes():
    wheel = bc.KnifeEdgeWheel("rear_wheel")
    wheel.define_all()
    ixx = sm.Symbol("rear_wheel_ixx")
    assert "x and z axes" in wheel.get_description(ixx)
    assert wheel.get_description(wheel.radius) == "Radius of the wheel."
    assert wheel.get_description(sm.Symbol("rear_wheel_mass")).startswith("Mass of the rear wheel")


def test_tire_symbols_depend_on_options():
    names = {}
    for options in ({}, {"no_lateral_slip": True}, {"no_longitudinal_slip": True},
                    {"no_lateral_slip": True, "no_longitudinal_slip": True,
                     "compute_normal_force": False}):
        bike = whipple(tire=lambda n, o=options: bc.InContactTire(n, **o))
        bike.define_all()
        names[tuple(sorted(options))] = set(bike.rear_tire.symbols)
    assert names[()] == {"Fx", "Fy", "Mz", "Mx", "Fz"}
    assert names[("no_lateral_slip",)] == {"Fx", "Mx", "Fz"}
    assert names[("no_longitudinal_slip",)] == {"Fy", "Mz", "Mx", "Fz"}
    assert names[("compute_normal_force", "no_lateral_slip", "no_longitudinal_slip")] == set()


def test_reaction_forces_are_not_symbols_to_give_values_to():
    bike = whipple(tire=bc.InContactTire)
    bike.define_all()
    symbols = bike.get_all_symbols()
    assert bike.rear_tire.symbols["Fz"] not in symbols
    assert bike.rear_tire.symbols["Fx"] in symbols
