"""Linear analysis of model files: brim eig and brim linearize against oracles §1."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from brim_cli.cli.main import main
from brim_cli.dynamics import parameter_vector, steady_state
from brim_cli.dynamics.stability import (
    NoForwardSpeedError, eigenvalue_sweep, forward_speed_symbol)
from brim_cli.model_files.derive import derive
from brim_cli.pipeline import build_model, load_model_file
from brim_cli.simulation import Simulator

from oracles import CANONICAL, CAPSIZE_SPEED, MEIJAARD, WEAVE_SPEED

MODELS = Path(__file__).resolve().parents[1] / "models"


def _sorted(values):
    values = np.asarray(values, dtype=complex)
    return values[np.lexsort((values.imag, values.real))]


def _json(capsys, *args):
    assert main(list(args)) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("name", ["benchmark_whipple.yaml", "benchmark_whipple.toml"])
def test_benchmark_file_reproduces_the_eigenvalue_table(name, capsys):
    data = _json(capsys, "eig", str(MODELS / name), "--speeds", "0:10:1", "--json")
    assert data["speeds"] == list(range(11))
    assert data["states"] == ["bicycle_q4", "bicycle_q7", "bicycle_u4", "bicycle_u7"]
    for speed, row in zip(data["speeds"], data["eigenvalues"]):
        got = _sorted([re + 1j * im for re, im in row])
        np.testing.assert_allclose(got, _sorted(MEIJAARD[speed]), atol=1e-8, rtol=0)
    assert data["weave_speed"] == pytest.approx(WEAVE_SPEED, abs=1e-8)
    assert data["capsize_speed"] == pytest.approx(CAPSIZE_SPEED, abs=1e-8)
    assert data["stable_ranges"] == [[pytest.approx(WEAVE_SPEED, abs=1e-8),
                                      pytest.approx(CAPSIZE_SPEED, abs=1e-8)]]
    at_three = dict(zip(data["modes"][3], data["eigenvalues"][3]))
    assert at_three["capsize"][0] == pytest.approx(-2.63366137253667, abs=1e-8)
    assert at_three["castor"][0] == pytest.approx(-10.35101467245920, abs=1e-8)
    assert abs(at_three["weave"][1]) == pytest.approx(2.31582447384325, abs=1e-8)


def test_benchmark_file_gives_the_canonical_matrices(capsys):
    data = _json(capsys, "linearize", str(MODELS / "benchmark_whipple.yaml"), "--speed", "5",
                 "--json")
    for name, expected in CANONICAL.items():
        np.testing.assert_allclose(data["canonical"][name], expected, atol=1e-10, rtol=0)
    got = _sorted([re + 1j * im for re, im in data["eigenvalues"]])
    np.testing.assert_allclose(got, _sorted(MEIJAARD[5]), atol=1e-8, rtol=0)
    assert "bicycle_u6" in data["ignorable"] and "bicycle_q4" not in data["ignorable"]
    assert data["inputs"] == ["steer_T"]
    a, b = np.array(data["A"]), np.array(data["B"])
    assert a.shape == (len(data["states"]),) * 2 and b.shape == (len(data["states"]), 1)
    # Steer torque accelerates the steer: (M^-1)[steer, steer] > 0.
    assert b[data["states"].index("bicycle_u7"), 0] == pytest.approx(
        np.linalg.inv(CANONICAL["M"])[1, 1], rel=1e-9)


def test_linearize_text_and_csv(capsys):
    path = str(MODELS / "benchmark_whipple.yaml")
    assert main(["linearize", path, "--speed", "5"]) == 0
    text = capsys.readouterr().out
    assert "canonical form" in text and "K2 = [[" in text and "ignorable" in text
    assert main(["linearize", path, "--speed", "5", "--csv"]) == 0
    rows = capsys.readouterr().out.splitlines()
    assert rows[0].startswith("state,A:bicycle_q1,") and rows[0].endswith(",B:steer_T")
    assert len(rows) == 11  # header + ten independent states


def test_eig_writes_the_table_and_the_plot(tmp_path, capsys):
    out = tmp_path / "eig"
    assert main(["eig", str(MODELS / "benchmark_whipple.yaml"), "--speeds", "0:10:0.5",
                 "-o", str(out)]) == 0
    stdout = capsys.readouterr().out
    assert "weave speed: 4.29238253" in stdout and "stable: 4.2924 to 6.0243 m/s" in stdout
    assert {p.name for p in out.iterdir()} == {"benchmark_whipple_eigenvalues.csv",
                                               "benchmark_whipple_eigenvalues_tidy.csv",
                                               "benchmark_whipple_eigenvalues.mat",
                                               "benchmark_whipple_eigenvalues.png"}
    rows = (out / "benchmark_whipple_eigenvalues.csv").read_text().splitlines()
    assert rows[0].startswith("speed,stable,re_1,im_1,mode_1") and len(rows) == 22
    assert rows[11].split(",")[:2] == ["5.0", "1"]  # stable at 5 m/s
    assert (out / "benchmark_whipple_eigenvalues.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.slow
def test_tutorial_bicycle_rider_matches_finite_differences_at_rest(capsys):
    path = MODELS / "bicycle_rider_tutorial.yaml"
    data = _json(capsys, "eig", str(path), "--speeds", "0,2", "--json")
    at_rest = _sorted([re + 1j * im for re, im in data["eigenvalues"][0]])
    # Independently: central differences of the simulator's right-hand side, the dependent
    # states restored by projection onto the constraints after each perturbation.
    derived = derive(build_model(load_model_file(path)))
    built, numeric = derived.built, derived.numeric
    sim = Simulator(numeric)
    sim.constants = built.values
    x0 = steady_state(numeric, built.root.steady_state_guess(0.0, built.values), built.values)
    sim._p = parameter_vector(numeric, built.values)
    dependent = {*numeric.q_dep, *numeric.u_dep}
    independent = [i for i, s in enumerate(numeric.state) if s not in dependent]
    r = np.zeros(len(numeric.inputs))
    step = 1e-6
    jacobian = np.zeros((len(independent), len(independent)))
    for column, j in enumerate(independent):
        plus, minus = x0.copy(), x0.copy()
        plus[j] += step
        minus[j] -= step
        f_plus = numeric.rhs(0.0, sim.project(plus), r, sim._p)
        f_minus = numeric.rhs(0.0, sim.project(minus), r, sim._p)
        jacobian[:, column] = (f_plus - f_minus)[independent] / (2 * step)
    fd = np.linalg.eigvals(jacobian)
    fd = _sorted(fd[np.abs(fd) > 1e-4])  # the ignorable states' zeros
    assert len(fd) == len(at_rest) == len(data["states"]) == 6
    scale = np.maximum(1.0, np.abs(at_rest))
    error = np.max(np.abs(fd - at_rest) / scale)
    print(f"largest relative difference {error:.1e}")
    assert error < 1e-6
    assert data["states"][:2] == ["bicycle_q4", "bicycle_q7"] and "front_frame_q" in \
        data["states"]


def test_library_sweep_names_the_whipple_modes(benchmark_whipple):
    d = benchmark_whipple
    sweep = eigenvalue_sweep(d.numeric, d.model, d.values, [2.0, 5.0], critical=False)
    assert sweep.modes[0] == ["castor", "capsize", "weave", "weave"]
    assert sweep.critical == {} and sweep.stable().tolist() == [False, True]


def test_models_without_forward_speed_are_refused(tmp_path, capsys):
    path = tmp_path / "trainer.yaml"
    path.write_text(
        "schema_version: 1\n"
        "model:\n"
        "  type: StationaryBicycle\n"
        "  name: trainer\n"
        "  rear_frame: {type: RigidRearFrame, name: rear_frame}\n"
        "  front_frame: {type: RigidFrontFrame, name: front_frame}\n"
        "  rear_wheel: {type: KnifeEdgeWheel, name: rear_wheel}\n"
        "  front_wheel: {type: KnifeEdgeWheel, name: front_wheel}\n"
        "gravity: {direction: rear_frame.body.frame.z}\n"
        "parameters:\n"
        "  - bicycle: Benchmark\n")
    for command in (["eig", str(path)], ["linearize", str(path), "--speed", "1"]):
        assert main(command) == 2
        err = capsys.readouterr().err
        assert "StationaryBicycle 'trainer' has no forward speed" in err
        assert "Traceback" not in err
    built = build_model(load_model_file(path))
    with pytest.raises(NoForwardSpeedError):
        forward_speed_symbol(built.root)


@pytest.mark.parametrize("speeds, message", [
    ("1:0:1", "need start <= stop"), ("0:10:0", "need step > 0"),
    ("a,b", "expected start:stop:step"), ("nan", "is not finite")])
def test_bad_speeds_are_usage_errors(speeds, message, capsys):
    assert main(["eig", str(MODELS / "benchmark_whipple.yaml"), "--speeds", speeds]) == 2
    assert message in capsys.readouterr().err


def test_bad_options_are_usage_errors(capsys):
    path = str(MODELS / "benchmark_whipple.yaml")
    assert main(["linearize", path, "--speed", "inf"]) == 2
    assert "finite" in capsys.readouterr().err
    assert main(["eig", path, "--rider", "Jason"]) == 2
    assert "model file names its parameters" in capsys.readouterr().err
    assert main(["eig", path, "--json", "--csv"]) == 2


def test_inputs_are_held_at_zero_unless_given(capsys):
    path = str(MODELS / "full_rider.yaml")
    assert main(["linearize", path, "--speed", "4", "--json"]) == 0
    captured = capsys.readouterr()
    data = json.loads(captured.out)
    assert "inputs held at 0: drive_T, lean_c, lean_k, lean_q_ref, steer_T" in captured.err
    stiff = _json(capsys, "linearize", path, "--speed", "4", "--json", "--input", "lean_k=500",
                  "--input", "lean_c=50")
    lean = data["states"].index("seat_u")
    lean_angle = data["states"].index("seat_q")
    # The seat's lean spring (stiffness and damping are inputs) now acts on the lean.
    assert stiff["A"][lean][lean_angle] < data["A"][lean][lean_angle] - 1.0
    assert main(["linearize", path, "--speed", "4", "--input", "lean_kk=5"]) == 2
    assert "did you mean 'lean_k'" in capsys.readouterr().err
    assert main(["eig", path, "--speeds", "4", "--input", "lean_k"]) == 2
    assert "give NAME=VALUE" in capsys.readouterr().err


def test_unnamed_models_say_what_the_critical_speeds_mean(capsys):
    assert main(["eig", str(MODELS / "bicycle_rider_tutorial.yaml"), "--speeds", "0:4:2"]) == 0
    out = capsys.readouterr().out
    assert "weave speed (an oscillatory mode turns stable): none between 0 and 4 m/s" in out
