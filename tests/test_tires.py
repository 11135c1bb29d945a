"""Tyre contact geometry: the simpler axes models give equal the generic ones."""

from __future__ import annotations

import pytest
import sympy as sm

import brim_cli as bc
from brim_cli.core import check_zero

from conftest import rolling_disc, whipple


def _generic(tire, key):
    return tire._default_axis(key)


@pytest.mark.parametrize("normal", ["-z", "+z"])
def test_whipple_rear_tire_axes_equal_the_generic_construction(normal):
    bike = whipple()
    bike.ground = bc.FlatGround("ground", normal=normal)
    bike.define_all()
    tire = bike.rear_tire
    for key in ("upward_radial", "longitudinal", "lateral"):
        given = tire._axis(key)
        generic = _generic(tire, key)
        assert check_zero(given.cross(generic)), key
        assert check_zero(given.dot(generic) - 1), key
    assert tire.on_ground and not bike.front_tire.on_ground


@pytest.mark.parametrize("normal", ["-z", "+z"])
def test_rolling_disc_axes_equal_the_generic_construction(normal):
    disc = rolling_disc()
    disc.ground = bc.FlatGround("ground", normal=normal)
    disc.define_all()
    for key in ("upward_radial", "longitudinal", "lateral"):
        assert check_zero(disc.tire._axis(key).cross(_generic(disc.tire, key))), key
        assert check_zero(disc.tire._axis(key).dot(_generic(disc.tire, key)) - 1), key


def test_camber_angle_is_the_roll_angle():
    bike = whipple()
    bike.define_all()
    camber = bike.rear_tire.camber_angle
    roll = bike.q[3]
    for angle in (0.3, -0.7):
        assert float(camber.subs({roll: angle})) == pytest.approx(angle, abs=1e-14)


def test_axes_that_do_not_match_the_geometry_are_refused():
    bike = whipple()
    bike.define_all()
    with pytest.raises(ValueError, match="does not match the contact geometry"):
        bike.front_tire.longitudinal_axis = bike.front_frame.body.frame.x
    with pytest.raises(ValueError, match="unit vector along the wheel's rotation axis"):
        bike.front_tire.wheel_axis = bike.front_frame.body.frame.x


def test_flat_ground_options():
    ground = bc.FlatGround("ground", normal="+y")
    ground.define_all()
    assert ground.get_normal() == ground.frame.y
    assert ground.get_tangent_vectors() == (ground.frame.x, ground.frame.z)
    with pytest.raises(ValueError, match="one of x, y, z"):
        bc.FlatGround("ground", normal="up")
    point = sm.physics.mechanics.Point("p")
    with pytest.raises(ValueError, match="two surface coordinates"):
        ground.set_pos_point(point, (1, 2, 3))
