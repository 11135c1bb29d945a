"""Every bundled bicycle and rider parametrizes right, checked against bicycleparameters.

The oracle is bicycleparameters' own linear Whipple model (``Bicycle.eig``) on the same
data, with the data set's own gravity; a bicycle the Whipple model cannot take, or a value
whose measurements the data lack, must give an error that names the bicycle, the
measurement and the symbol.
"""

from __future__ import annotations

import numpy as np
import pytest

import brim_cli as bc
from brim_cli.dynamics import form_eoms, linearize, steady_state
from brim_cli.parameters import available_bicycles
from brim_cli.parameters.values import (
    BicycleParameterError, MissingMeasurement, ParameterValues, gravity)

from conftest import G, whipple, with_gravity

SPEEDS = np.array([0.5, 3.0, 6.0, 9.0])
# Pairs bicycleparameters can seat (a <Rider><Bike>YeadonCFG.txt), parameters.md 1.5.
RIDER_PAIRS = [("Balanceassistv1", "Jason"), ("Browser", "Jason"), ("Browserins", "Jason"),
               ("Rigid", "Jason"), ("Stratos", "Jason"), ("Rigidcl", "Charlie"),
               ("Rigidcl", "Luke"), ("Gyro", "Child")]
WHIPPLE_BICYCLES = [name for name in available_bicycles() if name != "Tms"]


@pytest.fixture(scope="module")
def lumped_whipple():
    bike = whipple()
    system = with_gravity(bike, bike.ground)
    return bike, form_eoms(system).compile()


def _largest_difference(bike, numeric, bicycle, include_rider):
    values = bike.get_param_values(bicycle, include_rider=include_rider)
    values[G] = gravity(bicycle)
    expected, _ = bicycle.eig(SPEEDS)
    worst = 0.0
    key = lambda z: (round(z.real, 6), round(z.imag, 6))  # noqa: E731
    for speed, reference in zip(SPEEDS, expected):
        state = steady_state(numeric, bike.steady_state_guess(speed, values), values)
        got = sorted(linearize(numeric, state, values).eigenvalues(), key=key)
        worst = max(worst, max(abs(a - b) for a, b in zip(got, sorted(reference, key=key))))
    return worst


@pytest.mark.parametrize("name", WHIPPLE_BICYCLES)
def test_every_bundled_bicycle_matches_bicycleparameters(lumped_whipple, name):
    bike, numeric = lumped_whipple
    assert _largest_difference(bike, numeric, bc.load_bicycle(name), False) < 1e-8


@pytest.mark.slow
@pytest.mark.parametrize("name, rider", RIDER_PAIRS)
def test_every_bicycle_rider_pair_matches_bicycleparameters(lumped_whipple, name, rider):
    bike, numeric = lumped_whipple
    bicycle = bc.load_bicycle(name, rider=rider)
    assert _largest_difference(bike, numeric, bicycle, True) < 1e-8


@pytest.mark.parametrize("name, rider", [("Browser", "Jason"), ("Balanceassistv1", "Jason"),
                                         ("Rigidcl", "Charlie")])
def test_the_bicycle_alone_is_the_loaded_set_with_the_rider_taken_out(name, rider):
    """include_rider=False after add_rider gives the same set as no rider at all."""
    bike = whipple()
    bike.define_all()
    alone = bike.get_param_values(bc.load_bicycle(name))
    unlumped = bike.get_param_values(bc.load_bicycle(name, rider=rider))
    assert set(alone) == set(unlumped)
    for symbol, value in alone.items():
        assert unlumped[symbol] == pytest.approx(value, rel=1e-12, abs=1e-13), symbol


def test_balanceassist_uses_its_own_benchmark_set_and_gravity():
    """Its Parameters file disagrees with its raw measurements by up to 7e-3; the loaded
    set (what bicycleparameters' own model uses) is the one set for every part."""
    bicycle = bc.load_bicycle("Balanceassistv1")
    assert gravity(bicycle) == 9.80665
    bike = whipple()
    bike.define_all()
    values = {str(k): v for k, v in bike.get_param_values(bicycle).items()}
    assert values["rear_frame_body_mass"] == 22.5  # the file's mB, not a recomputation
    assert values["rear_wheel_r"] == 0.34895


@pytest.mark.parametrize("name", ["Fisher", "Pista"])
def test_missing_measurements_only_matter_to_the_symbols_that_need_them(name):
    bicycle = bc.load_bicycle(name)
    bike = bc.default_whipple_bicycle("bike")
    bike.define_all()
    values = bike.get_param_values(bicycle)
    assert isinstance(values, ParameterValues)
    unavailable = {str(k): why for k, why in values.unavailable.items()}
    assert set(unavailable) == {"rear_frame_l_bbx", "rear_frame_l_bbz", "rear_frame_d4",
                                "rear_frame_d5", "front_frame_d6", "front_frame_d7",
                                "front_frame_d8"}
    assert all(name in why for why in unavailable.values())
    assert "hbb" in unavailable["rear_frame_l_bbx"] and "bottom bracket" in \
        unavailable["rear_frame_l_bbx"]
    assert "whb" in unavailable["front_frame_d6"]
    # Everything the Whipple bicycle's equations need is there.
    assert {str(s) for s in bike.get_all_symbols() - set(values)} <= set(unavailable)


def test_a_missing_measurement_is_named_where_the_value_is_needed():
    from brim_cli.dynamics.linearize import parameter_vector

    bicycle = bc.load_bicycle("Fisher")
    bike = bc.default_whipple_bicycle("bike")
    bike.define_all()
    values = bike.get_param_values(bicycle)

    class Needs:  # a numeric model that needs the bottom bracket
        parameters = [bike.rear_frame.symbols["l_bbx"]]

    with pytest.raises(ValueError, match=r"rear_frame_l_bbx \(the measurements of Fisher "
                       r"\(RawData/FisherMeasured.txt\) have no hbb, lcs, which the bottom "
                       r"bracket location needs\)"):
        parameter_vector(Needs, values)


def test_missing_measurement_error_names_bicycle_and_measurements():
    error = MissingMeasurement("Pista", ["hbb"], "the saddle location")
    assert str(error) == ("the measurements of Pista (RawData/PistaMeasured.txt) have no "
                          "hbb, which the saddle location needs")
    assert isinstance(error, BicycleParameterError)


def test_zero_wheel_radii_are_refused_clearly():
    bike = whipple()
    bike.define_all()
    with pytest.raises(BicycleParameterError, match=r"Tms has wheel radii rR = 0, rF = 0"):
        bike.get_param_values(bc.load_bicycle("Tms"))


def test_repeated_rider_loads_give_identical_values():
    """yeadon scales a class-level density table in place on every load."""
    first = bc.load_bicycle("Rigidcl", rider="Charlie")
    for _ in range(4):
        again = bc.load_bicycle("Rigidcl", rider="Charlie")
        for key, value in first.riderPar["Benchmark"].items():
            assert float(again.riderPar["Benchmark"][key]) == float(value), key
    other = bc.load_bicycle("Browser", rider="Jason")
    assert float(other.human.mass) == pytest.approx(83.5, abs=0.005)


def test_parameter_values_merge_their_reasons():
    import sympy as sm

    a, b = sm.symbols("a b")
    first = ParameterValues({a: 1.0})
    second = ParameterValues()
    second.unavailable[b] = "no data"
    first.update(second)
    assert first.why_missing(b) == "no data"
    first[b] = 2.0
    assert first.why_missing(b) is None


WHIPPLE_FILE = """schema_version: 1
model:
  type: WhippleBicycle
  name: bicycle
  ground: {{type: FlatGround, name: ground}}
  rear_frame: {{type: RigidRearFrame, name: rear_frame}}
  front_frame: {{type: RigidFrontFrame, name: front_frame}}
  rear_wheel: {{type: KnifeEdgeWheel, name: rear_wheel}}
  front_wheel: {{type: KnifeEdgeWheel, name: front_wheel}}
  rear_tire: {{type: NonHolonomicTire, name: rear_tire}}
  front_tire: {{type: NonHolonomicTire, name: front_tire}}
parameters:
  - {entry}
"""
ROUTE_CASES = [(name, None) for name in WHIPPLE_BICYCLES] + RIDER_PAIRS


def _eig_json(capsys, arguments):
    import json

    from brim_cli.cli.main import main

    capsys.readouterr()
    code = main(["eig", *arguments, "--speeds", ",".join(map(str, SPEEDS)), "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    result = json.loads(out)
    return [[complex(*z) for z in row] for row in result["eigenvalues"]]


def _assert_matches_bicycleparameters(rows, bicycle):
    expected, _ = bicycle.eig(SPEEDS)
    key = lambda z: (round(z.real, 6), round(z.imag, 6))  # noqa: E731
    for got, reference in zip(rows, expected):
        assert len(got) == 4
        for a, b in zip(sorted(got, key=key), sorted(reference, key=key)):
            assert abs(a - b) < 1e-8, (a, b)


@pytest.mark.slow
@pytest.mark.parametrize("name, rider", ROUTE_CASES)
def test_model_file_and_command_line_routes_match_bicycleparameters(name, rider, tmp_path,
                                                                    capsys):
    """The same oracle through `brim eig FILE` and `brim eig --bicycle --rider`, with the
    data set's own gravity (no gravity value in the file)."""
    bicycle = bc.load_bicycle(name, rider=rider)
    entry = f"{{bicycle: {name}" + (f", rider: {rider}, include_rider: true}}" if rider
                                    else "}")
    path = tmp_path / "bicycle.yaml"
    path.write_text(WHIPPLE_FILE.format(entry=entry))
    _assert_matches_bicycleparameters(_eig_json(capsys, [str(path)]), bicycle)
    flags = ["--bicycle", name] + (["--rider", rider] if rider else [])
    _assert_matches_bicycleparameters(_eig_json(capsys, flags), bicycle)


def test_tms_is_refused_on_every_route_with_the_reason(tmp_path, capsys):
    from brim_cli.cli.main import main

    path = tmp_path / "tms.yaml"
    path.write_text(WHIPPLE_FILE.format(entry="{bicycle: Tms}"))
    assert main(["validate", str(path)]) == 1
    out, err = capsys.readouterr()
    assert f"{path}:13:" in out and "Tms has wheel radii rR = 0, rF = 0" in out, out
    assert main(["eig", "--bicycle", "Tms", "--speeds", "1"]) == 2
    out, err = capsys.readouterr()
    assert "Tms has wheel radii" in err and "Traceback" not in out + err
