"""get_param_values against dtk's benchmark_to_moore values and the SymBRiM tutorial."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sm

import brim_cli as bc
from brim_cli.dynamics import form_eoms, linearize, steady_state
from brim_cli.parameters.values import BicycleParameterError, hand_grip_offsets

from conftest import G, rolling_disc, tutorial_whipple, whipple, with_gravity

# oracles.md section 2: the benchmark bicycle in Moore's parametrization.
MOORE_BENCHMARK = {
    "front_wheel_r": 0.35, "rear_wheel_r": 0.3,
    "rear_frame_d1": 0.9534570696121849, "front_frame_d2": 0.2676445084476887,
    "front_frame_d3": 0.03207142672761929,
    "rear_frame_l1": 0.4707271515135145, "rear_frame_l2": -0.47792881146460797,
    "front_frame_l3": -0.00597083392418685, "front_frame_l4": -0.3699518200282974,
    "rear_frame_body_mass": 85.0, "rear_wheel_mass": 2.0, "front_frame_body_mass": 4.0,
    "front_wheel_mass": 3.0,
    "rear_frame_ixx": 7.178169776497895, "rear_frame_iyy": 11.0,
    "rear_frame_izz": 4.821830223502103, "rear_frame_izx": 3.8225535938357873,
    "rear_wheel_ixx": 0.0603, "rear_wheel_iyy": 0.12,
    "front_frame_ixx": 0.05841337700152972, "front_frame_iyy": 0.06,
    "front_frame_izz": 0.007586622998470264, "front_frame_izx": 0.009119225261946298,
    "front_wheel_ixx": 0.1405, "front_wheel_iyy": 0.28,
}

# SymBRiM tutorial, cell 17: Browser (bicycle only; Jason added but modelled separately),
# wheel radii renamed to Rr and Rf after define_objects.
TUTORIAL_CELL_17 = {
    "rear_frame_body_mass": 9.86, "rear_frame_l_bbx": 0.40374135119327337,
    "rear_frame_l_bbz": 0.22043802153129097, "rear_frame_ixx": 0.6473909751608555,
    "rear_frame_iyy": 1.3163960124977576, "rear_frame_izz": 0.6390248264511185,
    "rear_frame_izx": -0.16249625380874022, "rear_frame_d1": 0.963149263487593,
    "rear_frame_l1": 0.3308144077188117, "rear_frame_l2": -0.07398701275972652,
    "rear_frame_d4": 0.4225541286665965, "rear_frame_d5": -0.5493321255935064,
    "front_frame_body_mass": 3.22, "front_frame_ixx": 0.28109686661693817,
    "front_frame_iyy": 0.245827908036, "front_frame_izz": 0.06782716361036183,
    "front_frame_izx": 0.00634846730073884, "front_frame_d2": 0.4338396131640938,
    "front_frame_d3": 0.0705000000001252, "front_frame_l3": -0.07654646159268344,
    "front_frame_l4": -0.47166687226492093, "front_frame_d6": -0.17310563866173195,
    "front_frame_d7": 0.29, "front_frame_d8": -0.37486632400446973,
    "rear_wheel_mass": 3.11, "rear_wheel_ixx": 0.0904114316323,
    "rear_wheel_iyy": 0.152391250767, "Rr": 0.340958858855, "front_wheel_mass": 2.02,
    "front_wheel_ixx": 0.0883826870796, "front_wheel_iyy": 0.149221207336,
    "Rf": 0.34352982332,
}
# The reference solves for the grips with fsolve; agree to its tolerance.
FSOLVED = {"front_frame_d6", "front_frame_d8"}
# The reference recomputes the rear frame from the raw measurements; brim_cli uses the one
# benchmark set that bicycleparameters loaded (BrowserBenchmark.txt, which holds that
# computation rounded to 12 significant digits) for every part, rider taken out.
FROM_ROUNDED_FILE = {name for name in TUTORIAL_CELL_17 if name.startswith("rear_frame_")}


def _by_name(values):
    return {str(k): v for k, v in values.items()}


def test_benchmark_gives_moore_parameters(benchmark_parameters):
    bike = whipple()
    bike.define_all()
    values = _by_name(bike.get_param_values(benchmark_parameters))
    assert set(values) == set(MOORE_BENCHMARK)  # no measured data: no saddle, grips, ...
    for name, expected in MOORE_BENCHMARK.items():
        assert values[name] == pytest.approx(expected, rel=1e-14, abs=1e-15), name
    assert all(type(v) is float for v in values.values())


def test_browser_bicycle_only_matches_tutorial_cell_17(browser_jason):
    bike = tutorial_whipple("bike")
    values = _by_name(bike.get_param_values(browser_jason))
    assert set(values) == set(TUTORIAL_CELL_17)
    for name, expected in TUTORIAL_CELL_17.items():
        rel = 1e-11 if name in FSOLVED | FROM_ROUNDED_FILE else 1e-13
        assert values[name] == pytest.approx(expected, rel=rel), name
    # Every symbol the model needs has a value (tutorial cell 18), g aside.
    assert bike.get_all_symbols() - set(bike.get_param_values(browser_jason)) == set()


def test_rider_lumped_into_rear_frame_matches_bicycleparameters(browser_jason):
    """include_rider=True reproduces bicycleparameters' own linear Whipple model."""
    bike = whipple()
    system = with_gravity(bike, bike.ground)
    values = bike.get_param_values(browser_jason, include_rider=True)
    values[G] = 9.81
    assert values[bike.rear_frame.body.mass] == pytest.approx(9.86 + 83.5, rel=1e-12)
    numeric = form_eoms(system).compile()
    speeds = np.array([0.0, 1.0, 3.0, 5.0, 8.0])
    expected, _ = browser_jason.eig(speeds)
    for speed, reference in zip(speeds, expected):
        state = steady_state(numeric, bike.steady_state_guess(speed, values), values)
        got = linearize(numeric, state, values).eigenvalues()
        key = lambda z: (round(z.real, 5), z.imag)  # noqa: E731
        for a, b in zip(sorted(got, key=key), sorted(reference, key=key)):
            assert abs(a - b) < 1e-8, (speed, a, b)


def test_bicycle_only_and_with_rider_differ_only_in_the_rear_frame(browser_jason):
    bike = whipple()
    bike.define_all()
    alone = bike.get_param_values(browser_jason)
    lumped = bike.get_param_values(browser_jason, include_rider=True)
    changed = {str(k) for k in alone if not np.isclose(alone[k], lumped[k], rtol=1e-9)}
    assert changed and all(name.startswith("rear_frame_") for name in changed)
    assert {"rear_frame_body_mass", "rear_frame_l1", "rear_frame_l2"} <= changed


def test_unknown_bicycle_suggests_names():
    with pytest.raises(BicycleParameterError, match="did you mean 'Browser'"):
        bc.load_bicycle("Browsr")


def test_rider_without_configuration_for_that_bicycle():
    with pytest.raises(BicycleParameterError, match="Jason can ride: .*Browser"):
        bc.load_bicycle("Benchmark", rider="Jason")


def test_unknown_rider():
    with pytest.raises(BicycleParameterError, match="unknown rider 'Jasn'"):
        bc.load_bicycle("Browser", rider="Jasn")


def test_missing_measurements_are_reported(benchmark_parameters):
    with pytest.raises(BicycleParameterError, match="Benchmark has no raw measurements"):
        hand_grip_offsets(benchmark_parameters)


def test_wheel_needs_its_position(benchmark_parameters):
    wheel = bc.KnifeEdgeWheel("wheel")
    wheel.define_all()
    with pytest.raises(ValueError, match="position='rear' or position='front'"):
        wheel.get_param_values(benchmark_parameters)


def test_not_a_bicycle():
    bike = whipple()
    bike.define_all()
    with pytest.raises(BicycleParameterError, match="load_bicycle"):
        bike.get_param_values({"rR": 0.3})


def test_bundled_data_ships_with_licence():
    from brim_cli.parameters import data_path

    root = data_path()
    assert (root / "LICENSE.txt").read_text().startswith("Copyright")
    assert "BicycleParameters" in (root / "PROVENANCE.txt").read_text()
    assert "Browser" in bc.available_bicycles() and "Jason" in bc.available_riders()
    # bicycleparameters breaks on any extra file in a Parameters folder.
    for folder in (root / "bicycles").glob("*/Parameters"):
        assert all(p.suffix == ".txt" for p in folder.iterdir()), folder


def test_rolling_disc_is_parametrized_as_the_rear_wheel(benchmark_parameters):
    disc = rolling_disc()
    disc.define_all()
    values = _by_name(disc.get_param_values(benchmark_parameters))
    assert values == {"wheel_mass": 2.0, "wheel_ixx": 0.0603, "wheel_iyy": 0.12,
                      "wheel_r": 0.3}
