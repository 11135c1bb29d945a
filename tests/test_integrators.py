"""Integration inside CasADi: CVODES on the ODE, IDAS on the index-1 DAE.

The references are the scipy projection route (DOP853, rtol 1e-10), whose
trajectories are checked against Meijaard's eigenvalues and the energy in
tests/test_simulation.py and tests/test_energy.py, and the tutorial's cell 25
(a DAE solve with rtol 1e-3 that completes 2.5 s).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from brim_cli.cli.main import main
from brim_cli.model_files.derive import derive
from brim_cli.pipeline import build_model, load_model_file
from brim_cli.simulation.controllers import SymbolicSignals
from brim_cli.simulation.run import prepare

MODELS = Path(__file__).resolve().parents[1] / "models"


@pytest.fixture(scope="module")
def whipple_file_run():
    run = prepare(derive(build_model(load_model_file(MODELS / "whipple_tutorial.yaml"))))
    grid = run.times()
    reference = run.simulator.solve(grid[[0, -1]], t_eval=grid, rtol=1e-11, atol=1e-11)
    return run, grid, reference


@pytest.mark.parametrize("solver", ["cvodes", "idas"])
def test_compiled_solvers_follow_the_scipy_route(whipple_file_run, solver):
    run, grid, reference = whipple_file_run
    result = run.simulator.solve(grid[[0, -1]], t_eval=grid, solver=solver, rtol=1e-10,
                                 atol=1e-10)
    assert result.complete and result.path == "compiled" and result.solver == solver
    assert np.max(np.abs(result.x - reference.x)) < 1e-5
    assert result.max_residual < 1e-10
    # the inputs come from the integrator: the same as the Python controllers give
    python = np.array([[f(t, x) for t, x in zip(result.t, result.x.T)]
                       for f in run.simulator.inputs.values()])
    assert np.allclose(result.inputs, python, rtol=1e-12, atol=1e-12)


def test_the_compiled_fall_event_is_located_like_scipys(tmp_path):
    text = (MODELS / "benchmark_whipple.yaml").read_text().replace(
        "duration: 5.0", "duration: 10.0").replace("forward_speed: 5.0", "forward_speed: 1.0")
    path = tmp_path / "fall.yaml"
    path.write_text(text)
    run = prepare(derive(build_model(load_model_file(path))))
    grid = run.times()
    scipy_run = run.simulator.solve(grid[[0, -1]], t_eval=grid, rtol=1e-10, atol=1e-10)
    compiled = run.simulator.solve(grid[[0, -1]], t_eval=grid, solver="cvodes", rtol=1e-10,
                                   atol=1e-10)
    assert scipy_run.status == compiled.status == "fell"
    assert compiled.events[0]["t"] == pytest.approx(scipy_run.events[0]["t"], abs=1e-5)
    assert compiled.t[-1] == pytest.approx(compiled.events[0]["t"])


def test_a_failing_compiled_solver_keeps_what_it_reached(tmp_path):
    text = (MODELS / "benchmark_whipple.yaml").read_text().replace(
        "steer_T: {type: constant, value: 0}",
        "steer_T: {type: expression, expression: 'log(1 - t)'}")
    path = tmp_path / "fail.yaml"
    path.write_text(text)
    run = prepare(derive(build_model(load_model_file(path))))
    grid = run.times()
    result = run.simulator.solve(grid[[0, -1]], t_eval=grid, solver="cvodes")
    assert result.status == "failed" and "cvodes" in result.message
    assert 0.5 < result.t[-1] <= 1.0 and result.x.shape[1] == len(result.t)
    assert np.all(np.isfinite(result.x))


def _signals(run):
    import casadi

    numeric = run.simulator.numeric
    t, x = casadi.MX.sym("t"), casadi.MX.sym("x", numeric.n_q + numeric.n_u)
    names = [s.func.__name__ for s in numeric.state]
    functions = {r.func.__name__: f for r, f in run.simulator.inputs.items()}
    return SymbolicSignals(names, functions, t, x), functions


CONTROLLERS = {
    "constant": {"type": "constant", "value": 1.5},
    "expression": {"type": "expression", "expression": "2*sin(t) + bicycle_q4**2 - g"},
    "sine": {"type": "sine", "amplitude": 2.0, "frequency": 1.3, "phase": 0.2, "offset": 0.1},
    "chirp": {"type": "chirp", "amplitude": 1.0, "f0": 0.5, "f1": 3.0, "duration": 4.0},
    "step": {"type": "step", "time": 0.7, "value": 3.0, "initial": -1.0},
    "proportional": {"type": "proportional", "signal": "bicycle_u4", "gain": -50,
                     "saturation": 10},
    "lqr": {"type": "lqr", "speed": 5.0, "saturation": 5.0},
}


@pytest.mark.parametrize("kind", sorted(CONTROLLERS))
def test_every_controller_has_the_same_symbolic_form(tmp_path, kind):
    import casadi

    entry = json.dumps(CONTROLLERS[kind])
    text = (MODELS / "benchmark_whipple.yaml").read_text().replace(
        "steer_T: {type: constant, value: 0}", f"steer_T: {entry}")
    path = tmp_path / "model.yaml"
    path.write_text(text)
    run = prepare(derive(build_model(load_model_file(path))))
    signals, functions = _signals(run)
    name = next(n for n in functions if n.endswith("steer_T"))
    expression = signals.input(name)
    function = casadi.Function("f", [signals.t, signals.x], [expression])
    rng = np.random.default_rng(3)
    x0 = run.simulator.x0
    for t in (0.0, 0.5, 0.69, 0.71, 2.0):
        x = x0 + 0.3 * rng.standard_normal(len(x0))
        assert float(function(t, x)) == pytest.approx(functions[name](t, x), rel=1e-12,
                                                      abs=1e-12)


def test_pid_and_time_series_run_compiled(tmp_path):
    series = tmp_path / "torque.csv"
    series.write_text("t,T\n0,0\n0.5,1\n1.0,-1\n1.5,0\n")
    text = (MODELS / "benchmark_whipple.yaml").read_text().replace(
        "steer_T: {type: constant, value: 0}",
        "steer_T: {type: pid, signal: bicycle_q4, rate: bicycle_u4, kp: 20, ki: 5, kd: 2}")
    text = text.replace("duration: 5.0", "duration: 2.0")
    path = tmp_path / "pid.yaml"
    path.write_text(text)
    run = prepare(derive(build_model(load_model_file(path))))
    grid = run.times()
    reference = run.simulator.solve(grid[[0, -1]], t_eval=grid, rtol=1e-11, atol=1e-11)
    compiled = run.simulator.solve(grid[[0, -1]], t_eval=grid, solver="cvodes", rtol=1e-11,
                                   atol=1e-11)
    # this PID (reading the roll) does not hold the bicycle up: both runs see it fall
    assert compiled.path == "compiled" and compiled.status == reference.status
    assert compiled.t[-1] == pytest.approx(reference.t[-1], abs=1e-6)
    n = min(len(compiled.t), len(reference.t)) - 1
    assert np.max(np.abs(compiled.x[:, :n] - reference.x[:, :n])) < 1e-5
    ts = text.replace("steer_T: {type: pid, signal: bicycle_q4, rate: bicycle_u4, kp: 20, "
                      "ki: 5, kd: 2}", "steer_T: {type: time_series, file: torque.csv, "
                      "column: T}")
    path.write_text(ts)
    run = prepare(derive(build_model(load_model_file(path))))
    reference = run.simulator.solve(grid[[0, -1]], t_eval=grid, rtol=1e-11, atol=1e-11)
    compiled = run.simulator.solve(grid[[0, -1]], t_eval=grid, solver="cvodes", rtol=1e-11,
                                   atol=1e-11)
    assert compiled.path == "compiled"
    assert np.max(np.abs(compiled.x - reference.x)) < 1e-5


def test_a_model_file_can_ask_for_idas_and_metadata_says_what_ran(tmp_path, capsys):
    text = (MODELS / "whipple_tutorial.yaml").read_text().replace(
        "  duration: 2.5\n", "  duration: 2.5\n  solver: {method: idas}\n")
    path = tmp_path / "idas.yaml"
    path.write_text(text)
    out = tmp_path / "out"
    assert main(["simulate", str(path), "-o", str(out), "--no-animation"]) == 0
    metadata = json.loads((out / "metadata.json").read_text())
    assert metadata["integration"]["solver"] == "idas"
    assert metadata["integration"]["path"] == "compiled"
    assert metadata["max_constraint_residual"] < 1e-8


@pytest.fixture(scope="module")
def rider_file_run():
    """The tutorial bicycle-rider's file (20 s to derive cold, then from the cache)."""
    run = prepare(derive(build_model(load_model_file(MODELS / "bicycle_rider_tutorial.yaml"))))
    grid = run.times()
    reference = run.simulator.solve(grid[[0, -1]], t_eval=grid, solver="cvodes", rtol=1e-10,
                                    atol=1e-10)
    assert reference.complete
    return run, grid, reference


def _angles(run, result, reference):
    """Largest differences in roll and steer angle between two runs."""
    state = [s.func.__name__ for s in run.simulator.numeric.state]
    return [float(np.max(np.abs(result.x[state.index(name)] - reference.x[state.index(name)])))
            for name in ("bicycle_q4", "bicycle_q7")]


@pytest.mark.slow
def test_idas_runs_the_bicycle_rider_like_cvodes(rider_file_run, tmp_path):
    """The tutorial's exercise (cell 31): the rider's DAE at rtol 1e-3 completes 2.5 s.

    With the model's declared dependent states IDAS stopped at 0.27 s (0.74 s at the
    tutorial's tolerances): the left arm's block of the constraint Jacobian is singular
    there. The algebraic states chosen by pivoting are well conditioned throughout."""
    run, grid, reference = rider_file_run
    loose = run.simulator.solve(grid[[0, -1]], t_eval=grid, solver="dae", rtol=1e-3,
                                atol=1e-6)
    assert loose.complete and loose.solver == "idas" and loose.t[-1] == pytest.approx(2.5)
    assert loose.max_residual < 1e-8
    # measured 6.4e-3 and 7.2e-3 rad (CVODES at the same tolerances: 1.6e-2, 2.9e-2)
    assert max(_angles(run, loose, reference)) < 2e-2
    tight = run.simulator.solve(grid[[0, -1]], t_eval=grid, solver="idas", rtol=1e-8,
                                atol=1e-8)
    assert tight.complete and tight.raw_residual < 1e-7 and tight.max_residual < 1e-8
    assert max(_angles(run, tight, reference)) < 1e-5  # measured 1.0e-6
    # the model file's solver setting, at the tutorial's tolerances, through brim simulate
    text = (MODELS / "bicycle_rider_tutorial.yaml").read_text().replace(
        "  duration: 2.5\n",
        "  duration: 2.5\n  solver: {method: idas, rtol: 1.0e-3, atol: 1.0e-6}\n")
    assert "method: idas" in text
    (tmp_path / "suspension_bicycle.yaml").write_text(
        (MODELS / "suspension_bicycle.yaml").read_text())
    path = tmp_path / "rider_idas.yaml"
    path.write_text(text)
    out = tmp_path / "out"
    assert main(["simulate", str(path), "-o", str(out), "--no-animation", "--no-plots"]) == 0
    metadata = json.loads((out / "metadata.json").read_text())
    assert metadata["integration"]["solver"] == "idas"
    assert metadata["max_constraint_residual"] < 1e-8
    chosen = metadata["integration"]["algebraic_states"]
    assert [c["t"] for c in chosen] == [0.0] and chosen[0]["condition"] < 100
    assert "bicycle_q7" in chosen[0]["dependent"]  # the steer, not the left shoulder


@pytest.mark.slow
def test_idas_chooses_new_algebraic_states_where_the_old_ones_fail(rider_file_run,
                                                                   monkeypatch):
    """Started on the rider's declared dependent states, IDAS fails at the left arm's
    singular configuration (0.27 s) and goes on with better ones from the last output."""
    from brim_cli.simulation.algebraic_states import AlgebraicStates, declared_dependent
    from brim_cli.simulation.integrators import CompiledIntegration

    run, grid, reference = rider_file_run
    best = AlgebraicStates.best
    declared = tuple(declared_dependent(run.simulator.numeric))
    calls = []

    def declared_first(self, jacobian):
        calls.append(1)
        return declared if len(calls) == 1 else best(self, jacobian)

    monkeypatch.setattr(AlgebraicStates, "best", declared_first)
    sim = run.simulator
    integration = CompiledIntegration(sim.numeric, sim._p, sim.inputs, "idas", 1e-10, 1e-10)
    outcome = integration.run(grid[:51], sim.x0)  # 0.5 s: one block
    assert outcome.status == "complete" and outcome.t[-1] == pytest.approx(0.5)
    assert [round(s["t"], 2) for s in integration.splits] == [0.0, 0.26]
    assert "left_shoulder_q_rotation" not in integration.splits[-1]["dependent"]
    assert np.max(np.abs(outcome.x - reference.x[:, :51])) < 1e-5


def test_cvodes_runs_native_code_once_it_is_built(whipple_file_run, monkeypatch, tmp_path):
    from brim_cli.dynamics import native

    if native.compiler() is None:
        pytest.skip("no C compiler on this machine")
    monkeypatch.setenv("BRIM_CACHE_DIR", str(tmp_path))
    run, grid, reference = whipple_file_run
    vm = run.simulator.solve(grid[[0, -1]], t_eval=grid, solver="cvodes", rtol=1e-10,
                             atol=1e-10)
    assert not vm.native
    monkeypatch.setenv("BRIM_NATIVE", "1")  # build before the run
    built = run.simulator.solve(grid[[0, -1]], t_eval=grid, solver="cvodes", rtol=1e-10,
                                atol=1e-10)
    assert built.native and built.complete
    monkeypatch.delenv("BRIM_NATIVE")
    cached = run.simulator.solve(grid[[0, -1]], t_eval=grid, solver="cvodes", rtol=1e-10,
                                 atol=1e-10)
    assert cached.native
    # the same arithmetic in C as in CasADi's virtual machine
    assert np.max(np.abs(cached.x - vm.x)) < 1e-12
    assert np.max(np.abs(cached.x - reference.x)) < 1e-5


def test_the_background_build_is_the_quick_library_and_the_next_run_uses_it(
        whipple_file_run, monkeypatch, tmp_path):
    """A run that does not build native code starts gcc -O0 in the background (five
    times quicker to compile than -O1 on the bicycle-rider); the next run finds it."""
    import time

    from brim_cli.dynamics import native

    if native.compiler() is None:
        pytest.skip("no C compiler on this machine")
    monkeypatch.setenv("BRIM_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("BRIM_NATIVE_BACKGROUND", "1")
    run, grid, _ = whipple_file_run
    first = run.simulator.solve(grid[[0, -1]], t_eval=grid, solver="cvodes", rtol=1e-10,
                                atol=1e-10)
    assert not first.native
    for _ in range(600):
        libraries = list((tmp_path / "native").rglob("*.so"))
        if libraries:
            break
        time.sleep(0.1)
    assert len(libraries) == 1
    second = run.simulator.solve(grid[[0, -1]], t_eval=grid, solver="cvodes", rtol=1e-10,
                                 atol=1e-10)
    assert second.native
    assert np.max(np.abs(second.x - first.x)) < 1e-12
