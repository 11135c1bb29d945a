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
