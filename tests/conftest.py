"""Shared model builders; the expensive ones are built once per session."""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any

import pytest
import sympy as sm

import brim_cli as bc
from brim_cli.dynamics import NumericEquationsOfMotion, form_eoms

warnings.filterwarnings("ignore", message="Using UFloat objects with std_dev==0")


@pytest.fixture(scope="session", autouse=True)
def _private_cache(tmp_path_factory):
    """Derivations are cached in a folder of this test session (also for subprocesses)."""
    import os

    folder = tmp_path_factory.mktemp("brim_cache")
    previous = os.environ.get("BRIM_CACHE_DIR")
    os.environ["BRIM_CACHE_DIR"] = str(folder)
    # No background C compilers behind the tests' many one-off models (the native
    # path is tested on its own, in test_native.py and test_integrators.py).
    os.environ.setdefault("BRIM_NATIVE_BACKGROUND", "0")
    yield folder
    if previous is None:
        os.environ.pop("BRIM_CACHE_DIR", None)
    else:
        os.environ["BRIM_CACHE_DIR"] = previous

G = sm.Symbol("g")


def whipple(name: str = "bike", *, front_frame: type = bc.RigidFrontFrame,
            rear_wheel: type = bc.KnifeEdgeWheel, front_wheel: type = bc.KnifeEdgeWheel,
            tire: Any = bc.NonHolonomicTire, cranks: bool = False) -> bc.WhippleBicycle:
    """A Whipple bicycle with the usual component names."""
    bike = bc.WhippleBicycle(name)
    bike.ground = bc.FlatGround("ground")
    bike.rear_frame = bc.RigidRearFrame("rear_frame")
    bike.front_frame = front_frame("front_frame")
    bike.rear_wheel = rear_wheel("rear_wheel")
    bike.front_wheel = front_wheel("front_wheel")
    bike.rear_tire = tire("rear_tire")
    bike.front_tire = tire("front_tire")
    if cranks:
        bike.cranks = bc.MasslessCranks("cranks")
    return bike


def stationary(name: str = "trainer") -> bc.StationaryBicycle:
    """A stationary bicycle with every optional part."""
    bike = bc.StationaryBicycle(name)
    bike.rear_frame = bc.RigidRearFrame("rear_frame")
    bike.front_frame = bc.RigidFrontFrame("front_frame")
    bike.rear_wheel = bc.KnifeEdgeWheel("rear_wheel")
    bike.front_wheel = bc.KnifeEdgeWheel("front_wheel")
    bike.cranks = bc.MasslessCranks("cranks")
    return bike


def rolling_disc(tire: Any = bc.NonHolonomicTire) -> bc.RollingDisc:
    """A knife-edge disc on flat ground."""
    disc = bc.RollingDisc("disc")
    disc.ground = bc.FlatGround("ground")
    disc.wheel = bc.KnifeEdgeWheel("wheel")
    disc.tire = tire("tire")
    return disc


def with_gravity(model: bc.ModelBase, ground: bc.FlatGround) -> Any:
    """Define the model, export it and apply gravity along the ground's downward normal."""
    model.define_all()
    system = model.to_system()
    system.apply_uniform_gravity(-G * ground.get_normal())
    return system


@dataclass
class Derived:
    model: Any
    system: Any
    numeric: NumericEquationsOfMotion
    values: dict


@pytest.fixture(scope="session")
def benchmark_parameters() -> Any:
    return bc.load_bicycle("Benchmark")


@pytest.fixture(scope="session")
def browser_jason() -> Any:
    return bc.load_bicycle("Browser", rider="Jason")


@pytest.fixture(scope="session")
def benchmark_whipple(benchmark_parameters: Any) -> Derived:
    """The Whipple bicycle with the benchmark parameters, equations compiled."""
    bike = whipple()
    system = with_gravity(bike, bike.ground)
    values = bike.get_param_values(benchmark_parameters)
    values[G] = 9.81
    return Derived(bike, system, form_eoms(system).compile(), values)


@pytest.fixture(scope="session")
def benchmark_whipple_normal_forces(benchmark_parameters: Any) -> Derived:
    """Whipple bicycle whose no-slip tyres also compute the contact normal forces."""
    def tire(name: str) -> bc.InContactTire:
        return bc.InContactTire(name, no_lateral_slip=True, no_longitudinal_slip=True)

    bike = whipple(tire=tire)
    system = with_gravity(bike, bike.ground)
    values = bike.get_param_values(benchmark_parameters)
    values[G] = 9.81
    return Derived(bike, system, form_eoms(system).compile(), values)


def tutorial_bicycle_rider() -> dict:
    """The tutorial's bicycle-rider (cells 8-12): suspension bicycle, upper-body rider."""
    bicycle = bc.WhippleBicycle("bicycle")
    bicycle.ground = bc.FlatGround("ground")
    bicycle.rear_wheel = bc.KnifeEdgeWheel("rear_wheel")
    bicycle.rear_frame = bc.RigidRearFrame("rear_frame")
    bicycle.front_frame = bc.SuspensionRigidFrontFrame("front_frame")
    bicycle.front_wheel = bc.KnifeEdgeWheel("front_wheel")
    bicycle.rear_tire = bc.NonHolonomicTire("rear_tire")
    bicycle.front_tire = bc.NonHolonomicTire("front_tire")
    rider = bc.Rider("rider")
    rider.pelvis = bc.PlanarPelvis("pelvis")
    rider.torso = bc.PlanarTorso("torso")
    rider.left_arm = bc.PinElbowStickLeftArm("left_arm")
    rider.right_arm = bc.PinElbowStickRightArm("right_arm")
    rider.sacrum = bc.FixedSacrum("sacrum")
    rider.left_shoulder = bc.FlexRotLeftShoulder("left_shoulder")
    rider.right_shoulder = bc.FlexRotRightShoulder("right_shoulder")
    bicycle_rider = bc.BicycleRider("bicycle_rider")
    bicycle_rider.bicycle = bicycle
    bicycle_rider.rider = rider
    bicycle_rider.seat = bc.FixedSeat("seat")
    bicycle_rider.hand_grips = bc.HolonomicHandGrips("hand_grips")
    left = bc.PinElbowTorque("left_elbow")
    right = bc.PinElbowTorque("right_elbow")
    rider.left_arm.add_load_groups(left)
    rider.right_arm.add_load_groups(right)
    return {"model": bicycle_rider, "bicycle": bicycle, "rider": rider,
            "left_elbow": left, "right_elbow": right}


def tutorial_whipple(name: str = "my_bike") -> bc.WhippleBicycle:
    """Tutorial cell 3: the default bicycle defined, wheel radii renamed to Rr and Rf."""
    bike = bc.default_whipple_bicycle(name)
    bike.define_connections()
    bike.define_objects()
    bike.rear_wheel.symbols["r"] = sm.Symbol("Rr")
    bike.front_wheel.symbols["r"] = sm.Symbol("Rf")
    bike.define_kinematics()
    bike.define_loads()
    bike.define_constraints()
    return bike


def defined_tutorial_bicycle_rider(bicycle_parameters: Any) -> dict:
    """Tutorial cells 12, 13 and 19-21: defined with seat yaw and roll 0, exported with
    gravity and the disturbance at the saddle, and the parameter values of cell 21."""
    import sympy.physics.mechanics as me

    parts = tutorial_bicycle_rider()
    model, bicycle = parts["model"], parts["bicycle"]
    model.define_connections()
    model.define_objects()
    model.seat.symbols["yaw"] = 0
    model.seat.symbols["roll"] = 0
    model.define_kinematics()
    model.define_loads()
    model.define_constraints()
    system = model.to_system()
    disturbance = me.dynamicsymbols("disturbance")
    system.apply_uniform_gravity(-G * bicycle.ground.get_normal(bicycle.ground.origin))
    system.add_loads(me.Force(bicycle.rear_frame.saddle.point,
                              disturbance * bicycle.rear_frame.wheel_hub.axis))
    constants = model.get_param_values(bicycle_parameters)
    front = bicycle.front_frame
    values = dict(constants)
    values.update({front.symbols["d9"]: values[front.symbols["d3"]],
                   front.symbols["k"]: 19.4e3, front.symbols["c"]: 9e3,
                   model.seat.symbols["pitch"]: -0.7, G: 9.81})
    parts.update(system=system, constants=constants, values=values, disturbance=disturbance)
    return parts


def full_bicycle_rider(*, spring_dampers: bool = False,
                       front_frame: type = bc.RigidFrontFrame) -> bc.BicycleRider:
    """A rider with legs, spherical hips and shoulders, on a leaning seat, with pedals."""
    bike = whipple("bicycle", cranks=True, front_frame=front_frame)
    rider = bc.Rider("rider")
    rider.pelvis = bc.PlanarPelvis("pelvis")
    rider.torso = bc.PlanarTorso("torso")
    rider.left_arm = bc.PinElbowStickLeftArm("left_arm")
    rider.right_arm = bc.PinElbowStickRightArm("right_arm")
    rider.left_leg = bc.TwoPinStickLeftLeg("left_leg")
    rider.right_leg = bc.TwoPinStickRightLeg("right_leg")
    rider.sacrum = bc.FixedSacrum("sacrum")
    rider.left_shoulder = bc.SphericalLeftShoulder("left_shoulder")
    rider.right_shoulder = bc.SphericalRightShoulder("right_shoulder")
    rider.left_hip = bc.SphericalLeftHip("left_hip")
    rider.right_hip = bc.SphericalRightHip("right_hip")
    model = bc.BicycleRider("bicycle_rider")
    model.bicycle = bike
    model.rider = rider
    model.seat = bc.SideLeanSeat("seat")
    if spring_dampers:
        model.hand_grips = bc.SpringDamperHandGrips("hand_grips")
        model.pedals = bc.SpringDamperPedals("pedals")
    else:
        model.hand_grips = bc.HolonomicHandGrips("hand_grips")
        model.pedals = bc.HolonomicPedals("pedals")
    return model


def simulate(numeric, x0, p, duration, r=None, rtol=1e-10, atol=1e-10, samples=41):
    """Integrate the state derivatives (no projection) with a tight tolerance."""
    import numpy as np
    from scipy.integrate import solve_ivp

    r = np.zeros(len(numeric.inputs)) if r is None else r
    return solve_ivp(lambda t, x: numeric.rhs(t, x, r, p), (0.0, duration), x0,
                     method="DOP853", rtol=rtol, atol=atol,
                     t_eval=np.linspace(0.0, duration, samples))


@pytest.fixture
def ylabels(monkeypatch) -> list[str]:
    """Every y-axis label a figure is given while the test runs (what a reader sees on
    the plots, without reading pixels)."""
    import matplotlib.axes

    labels: list[str] = []
    original = matplotlib.axes.Axes.set_ylabel

    def record(self, text, *args, **kwargs):
        labels.append(text)
        return original(self, text, *args, **kwargs)

    monkeypatch.setattr(matplotlib.axes.Axes, "set_ylabel", record)
    return labels
