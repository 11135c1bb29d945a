"""Every symbol, coordinate and speed of every component has a description."""

from __future__ import annotations

import pytest
import sympy as sm

import brim_cli as bc
from brim_cli.core import REGISTRY

from conftest import rolling_disc, stationary, whipple


def _slipping_tire(name):
    return bc.InContactTire(name)


def _lateral_tire(name):
    return bc.InContactTire(name, no_lateral_slip=True, compute_normal_force=False)


MODELS = {
    "whipple": lambda: whipple(cranks=True),
    "suspension_toroidal_slipping": lambda: whipple(
        front_frame=bc.SuspensionRigidFrontFrame, rear_wheel=bc.ToroidalWheel,
        front_wheel=bc.ToroidalWheel, tire=_slipping_tire),
    "lateral_only": lambda: whipple(tire=_lateral_tire),
    "stationary": stationary,
    "rolling_disc": rolling_disc,
}


def _components(model):
    return list(model._walk())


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
