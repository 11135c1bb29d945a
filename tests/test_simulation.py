"""Simulation: tutorial cells 22-30, benchmark stability, falls, constraints, controllers."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import sympy as sm
import sympy.physics.mechanics as me

import brim_cli as bc
from brim_cli.cli.main import main
from brim_cli.dynamics import linearize, steady_state
from brim_cli.model_files.derive import derive
from brim_cli.pipeline import build_model, load_model_file
from brim_cli.simulation import InitializationError, Simulator
from brim_cli.simulation.run import prepare

from conftest import G, defined_tutorial_bicycle_rider, tutorial_whipple
from oracles import MEIJAARD

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"


def disturbance_function(t, x):
    return (30 + 30 * t) * np.sin(t * 2 * np.pi)


@pytest.fixture(scope="module")
def whipple_simulation(browser_jason):
    """Tutorial cells 22-25 with brim_cli."""
    bike = tutorial_whipple()
    system = bike.to_system()
    disturbance, steer = me.dynamicsymbols("disturbance steer_torque")
    system.apply_uniform_gravity(-G * bike.ground.get_normal(bike.ground.origin))
    system.add_loads(me.Force(bike.rear_frame.saddle.point,
                              disturbance * bike.rear_frame.wheel_hub.axis))
    system.add_actuators(me.TorqueActuator(steer, bike.rear_frame.steer_hub.axis,
                                           bike.rear_frame.steer_hub.frame,
                                           bike.front_frame.steer_hub.frame))
    constants = bike.get_param_values(browser_jason)
    constants[G] = 9.81
    # [22]-[23]
    sim = Simulator(system)
    sim.constants = constants
    sim.initial_conditions = {
        **{xi: 0.0 for xi in system.q.col_join(system.u)},
        bike.q[4]: 0.314,
        bike.u[5]: -3.0 / constants[bike.rear_wheel.radius],
    }
    roll_rate_idx = len(system.q) + system.u[:].index(bike.u[3])
    max_roll_rate, max_torque = 0.2, 10
    sim.inputs = {
        disturbance: disturbance_function,
        steer: lambda t, x: -max_torque * max(-1, min(x[roll_rate_idx] / max_roll_rate, 1)),
    }
    # [24]
    sim.initialize()
    return bike, system, sim


def test_cell_24_initial_conditions(whipple_simulation):
    bike, _, sim = whipple_simulation
    ic = sim.initial_conditions
    assert ic[bike.q[4]] == pytest.approx(0.399680398706867, abs=1e-12)
    assert ic[bike.u[5]] == pytest.approx(-8.79871551094032, abs=1e-12)
    assert ic[bike.u[0]] == pytest.approx(3.0, abs=1e-12)
    assert ic[bike.u[7]] == pytest.approx(-8.732866250175556, abs=1e-12)
    assert abs(ic[bike.u[4]]) < 1e-12


def test_cell_25_the_controller_keeps_the_bicycle_up(whipple_simulation):
    bike, system, sim = whipple_simulation
    result = sim.solve(np.arange(0, 2.5, 0.01))
    assert result.complete and sim.t[-1] == pytest.approx(2.49)
    roll = sim.x[list(system.q).index(bike.q[3])]
    assert np.max(np.abs(roll)) < 0.1
    assert result.max_residual < 1e-8


def test_cell_25_the_dae_solver_completes_with_consistent_states(whipple_simulation):
    bike, system, sim = whipple_simulation
    result = sim.solve(np.arange(0, 2.5, 0.01), solver="dae", rtol=1e-3, atol=1e-6)
    assert result.complete and sim.t[-1] == pytest.approx(2.49)
    assert result.solver == "idas" and result.path == "python inputs"  # the cell's lambdas
    assert result.max_residual < 1e-8
    reference = sim.solve(np.arange(0, 2.5, 0.01), rtol=1e-10, atol=1e-10)
    roll = list(system.q).index(bike.q[3])
    # rtol 1e-3 of a saturating controller: close, not equal
    assert np.max(np.abs(result.x[roll] - reference.x[roll])) < 0.05


def test_the_compiled_path_can_be_required(whipple_simulation):
    """The cell's lambdas have no symbolic form: asked for the compiled path, the
    simulator says which input and how to fix it instead of calling Python back."""
    from brim_cli.simulation.controllers import NotSymbolic

    _, _, sim = whipple_simulation
    with pytest.raises(NotSymbolic, match="the compiled path was required"):
        sim.solve(np.arange(0, 0.1, 0.01), solver="cvodes", require_compiled=True)


def test_constraints_hold_for_ten_seconds(whipple_simulation):
    """The reference's DAE run stops at 1.63 s; the projection keeps every residual tiny."""
    _, _, sim = whipple_simulation
    result = sim.solve((0.0, 10.0))
    assert result.complete and result.t[-1] == pytest.approx(10.0)
    assert result.max_residual < 1e-8
    drift = sim.solve((0.0, 10.0), solver="solve_ivp")
    assert drift.max_residual > 10 * result.max_residual  # what the projection removes


@pytest.mark.slow
def test_cells_27_to_30_bicycle_rider(browser_jason):
    parts = defined_tutorial_bicycle_rider(browser_jason)
    system_br, constants_br = parts["system"], parts["values"]
    bicycle, rider = parts["bicycle"], parts["rider"]
    sim_br = Simulator(system_br)
    assert sim_br.system is system_br
    sim_br.constants = constants_br
    sim_br.initial_conditions = {
        **{xi: 0.0 for xi in system_br.q.col_join(system_br.u)},
        bicycle.q[4]: 0.314,
        bicycle.u[5]: -3.0 / constants_br[bicycle.rear_wheel.radius],
        rider.left_arm.q[0]: 0.7, rider.right_arm.q[0]: 0.7,
        rider.left_shoulder.q[0]: 0.5, rider.right_shoulder.q[0]: 0.5,
        rider.left_shoulder.q[1]: -0.6,
        bicycle.u[3]: 0.3,
    }
    roll_rate_idx = len(system_br.q) + system_br.u[:].index(bicycle.u[3])

    def excitation(x):
        return max(-1, min(x[roll_rate_idx] / 0.2, 1))

    sim_br.inputs = {
        parts["disturbance"]: disturbance_function,
        parts["left_elbow"].symbols["T"]: lambda t, x: -10 * excitation(x),
        parts["right_elbow"].symbols["T"]: lambda t, x: 10 * excitation(x),
    }
    assert len(sim_br.constants) == 92
    assert len(sim_br.initial_conditions) == 30
    assert len(sim_br.inputs) == 3
    sim_br.initialize()
    result = sim_br.solve((0, 2.5), t_eval=np.arange(0, 2.5, 0.01))
    assert result.complete and sim_br.t[-1] == pytest.approx(2.49)
    roll = sim_br.x[list(system_br.q).index(bicycle.q[3])]
    assert np.max(np.abs(roll)) < 0.5
    assert result.max_residual < 1e-8
    # cell 31, the exercise: the DAE at the tutorial's tolerances, the lambdas called back
    dae = sim_br.solve(np.arange(0, 2.5, 0.01), solver="dae", rtol=1e-3, atol=1e-6)
    assert dae.complete and dae.path == "python inputs" and dae.t[-1] == pytest.approx(2.49)
    assert dae.max_residual < 1e-8
    dae_roll = dae.x[list(system_br.q).index(bicycle.q[3])]
    assert np.max(np.abs(dae_roll - roll)) < 2e-2  # measured 6.3e-3 against CVODES at 1e-10


def _file_run(name):
    return prepare(derive(build_model(load_model_file(MODELS / name))))


def test_the_model_file_gives_the_same_trajectory(whipple_simulation):
    bike, system, sim = whipple_simulation
    grid = np.linspace(0, 2.5, 251)
    expected = sim.solve(grid)
    run = _file_run("whipple_tutorial.yaml")
    result = run.solve()  # the file's own grid (2.5 s every 0.01 s) and solver settings
    np.testing.assert_allclose(result.t, grid, atol=1e-12)
    by_name = {str(s): i for i, s in enumerate(run.simulator.numeric.state)}
    order = [by_name[str(s)] for s in sim.numeric.state]
    np.testing.assert_allclose(result.x[order], expected.x, atol=1e-6, rtol=0)


@pytest.mark.slow
def test_the_bicycle_rider_file_gives_the_python_trajectory(browser_jason):
    run = _file_run("bicycle_rider_tutorial.yaml")
    parts = defined_tutorial_bicycle_rider(browser_jason)
    bicycle, rider = parts["bicycle"], parts["rider"]
    sim = Simulator(run.simulator.numeric)  # the same equations, set up in Python
    sim.constants = parts["values"]
    sim.initial_conditions = {
        bicycle.q[4]: 0.314, bicycle.u[5]: -3.0 / parts["values"][bicycle.rear_wheel.radius],
        rider.left_arm.q[0]: 0.7, rider.right_arm.q[0]: 0.7, rider.left_shoulder.q[0]: 0.5,
        rider.right_shoulder.q[0]: 0.5, rider.left_shoulder.q[1]: -0.6, bicycle.u[3]: 0.3}
    index = sim.numeric.state.index(bicycle.u[3])

    def excitation(x):
        return max(-1, min(x[index] / 0.2, 1))

    sim.inputs = {parts["disturbance"]: disturbance_function,
                  parts["left_elbow"].symbols["T"]: lambda t, x: -10 * excitation(x),
                  parts["right_elbow"].symbols["T"]: lambda t, x: 10 * excitation(x)}
    sim.initialize()
    grid = np.linspace(0, 2.5, 251)
    expected = sim.solve(grid, rtol=1e-11, atol=1e-11)  # DOP853 + projection, tight
    result = run.solve()  # the file's default: CVODES at 1e-10, compiled
    assert result.path == "compiled"
    np.testing.assert_allclose(result.t, grid, atol=1e-12)
    # CVODES at 1e-10 is within 1e-5 of the tight run on this model (the near-singular
    # arms amplify its drift; bench_integrators.py): the same trajectory to that accuracy
    np.testing.assert_allclose(result.x, expected.x, atol=5e-5, rtol=0)


def _benchmark_roll(d, speed, duration=6.0, roll_rate=0.5):
    bike = d.model
    sim = Simulator(d.numeric)
    sim.constants = d.values
    guess = bike.steady_state_guess(speed, d.values)
    guess[bike.u[3]] = roll_rate
    sim.initial_conditions = guess
    sim.inputs = {}
    sim.initialize()
    result = sim.solve(np.linspace(0, duration, 601), rtol=1e-10, atol=1e-10)
    states = d.numeric.state
    travel = -result.x[states.index(bike.u[5])] * d.values[bike.rear_wheel.radius]
    return (result.t, result.x[states.index(bike.q[3])], result.x[states.index(bike.q[6])],
            travel)


def _fit_weave(t, roll):
    """Fit a decaying oscillation plus a real mode to the roll angle (after 1 s)."""
    from scipy.optimize import curve_fit

    keep = t > 1.0
    t, roll = t[keep], roll[keep]
    spectrum = np.abs(np.fft.rfft(roll - roll.mean()))
    frequencies = np.fft.rfftfreq(len(t), t[1] - t[0]) * 2 * np.pi
    omega0 = frequencies[np.argmax(spectrum[1:]) + 1]

    def model(t, a, b, sigma, omega, c, lam):
        return np.exp(sigma * t) * (a * np.cos(omega * t) + b * np.sin(omega * t)) + \
            c * np.exp(lam * t)

    parameters, _ = curve_fit(model, t, roll, p0=[0.01, 0.01, 0.0, omega0, 0.01, -0.1],
                              maxfev=20000)
    return parameters[2], parameters[3]


def test_benchmark_weave_decays_at_5_and_grows_at_3_mps(benchmark_whipple):
    # The weave of Meijaard et al. (2007), table 2, at 5 m/s.
    d = benchmark_whipple
    weave = MEIJAARD[5][1]
    assert weave.real < 0 < weave.imag
    t, roll, steer, travel = _benchmark_roll(d, 5.0)
    assert np.max(np.abs(roll[t > 5.0])) < 0.2 * np.max(np.abs(roll))
    assert np.max(np.abs(steer[t > 5.0])) < 0.2 * np.max(np.abs(steer))
    # The 0.5 rad/s kick adds energy: the bicycle then travels at about 5.02 m/s, where
    # the weave decays 2 % faster. Compared with the linearization at the speed it travels
    # at, the weave read off the roll signal agrees within 2 %.
    speed = float(np.mean(travel[t > 1.0]))
    assert 5.005 < speed < 5.05
    state = steady_state(d.numeric, d.model.steady_state_guess(speed, d.values), d.values)
    eigenvalues = linearize(d.numeric, state, d.values).eigenvalues()
    at_speed = eigenvalues[np.argmax(eigenvalues.imag)]
    sigma, omega = _fit_weave(t, roll)
    assert omega == pytest.approx(at_speed.imag, rel=0.02)
    assert sigma == pytest.approx(at_speed.real, rel=0.02)
    # A 0.05 rad/s kick hardly changes the speed: the weave is table 2's within 0.2 %.
    t, roll, _, _ = _benchmark_roll(d, 5.0, roll_rate=0.05)
    sigma, omega = _fit_weave(t, roll)
    assert omega == pytest.approx(weave.imag, rel=0.002)
    assert sigma == pytest.approx(weave.real, rel=0.002)
    t3, roll3, steer3, _ = _benchmark_roll(d, 3.0, duration=3.0)
    assert np.max(np.abs(roll3[t3 > 2.5])) > 2 * np.max(np.abs(roll3[t3 < 0.5]))


def _write_model(tmp_path, name, edit):
    text = (MODELS / name).read_text()
    path = tmp_path / name
    path.write_text(edit(text))
    return path


def test_a_falling_bicycle_stops_and_says_so(tmp_path, capsys):
    path = _write_model(tmp_path, "benchmark_whipple.yaml", lambda s: s.replace(
        "duration: 5.0", "duration: 10.0").replace("forward_speed: 5.0", "forward_speed: 1.0"))
    out = tmp_path / "out"
    assert main(["simulate", str(path), "-o", str(out), "--no-animation"]) == 1
    err = capsys.readouterr().err
    assert "stopped early: event 'fell' at t =" in err
    metadata = json.loads((out / "metadata.json").read_text())
    assert metadata["status"] == "fell" and metadata["complete"] is False
    t_fall = metadata["events"][0]["t"]
    assert 0 < t_fall < 10
    rows = (out / "trajectory.csv").read_text().splitlines()
    assert float(rows[-1].split(",")[0]) == pytest.approx(t_fall)


def test_a_run_that_cannot_start_writes_nothing(tmp_path, capsys):
    path = _write_model(tmp_path, "benchmark_whipple.yaml", lambda s: s.replace(
        "  - bicycle: Benchmark", "  - bicycle: Benchmark\n  - values: {rear_frame_d1: 0, "
        "front_frame_d2: 0, front_frame_d3: 0}"))
    out = tmp_path / "out"
    assert main(["simulate", str(path), "-o", str(out)]) == 2
    assert "cannot satisfy the constraints" in capsys.readouterr().err
    assert not out.exists()


def test_a_failing_solver_exits_2_and_keeps_what_it_reached(tmp_path, capsys):
    path = _write_model(tmp_path, "benchmark_whipple.yaml", lambda s: s.replace(
        "steer_T: {type: constant, value: 0}",
        "steer_T: {type: expression, expression: 'log(1 - t)'}"))
    out = tmp_path / "out"
    assert main(["simulate", str(path), "-o", str(out), "--no-animation"]) == 2
    err = capsys.readouterr().err
    assert "the solver failed" in err and "marked failed in metadata.json" in err
    metadata = json.loads((out / "metadata.json").read_text())
    assert metadata["status"] == "failed" and metadata["complete"] is False
    assert 0.5 < metadata["t_end"] <= 1.0  # log(1 - t) has no value from t = 1 on
    rows = np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1)
    assert rows[-1, 0] == pytest.approx(metadata["t_end"]) and np.all(np.isfinite(rows))
    assert not any(p.name.startswith(".") for p in tmp_path.iterdir())


def test_a_solver_failing_at_the_start_writes_nothing(tmp_path, capsys):
    path = _write_model(tmp_path, "benchmark_whipple.yaml", lambda s: s.replace(
        "steer_T: {type: constant, value: 0}",
        "steer_T: {type: expression, expression: 'log(0.001 - t)'}"))
    out = tmp_path / "out"
    assert main(["simulate", str(path), "-o", str(out), "--no-animation"]) == 2
    err = capsys.readouterr().err
    assert "the solver failed" in err and "nothing was written" in err
    assert not out.exists()


def test_simulate_writes_every_output(tmp_path, capsys):
    out = tmp_path / "disc"
    assert main(["simulate", str(MODELS / "rolling_disc.yaml"), "-o", str(out), "--json"]) == 0
    metadata = json.loads(capsys.readouterr().out)
    assert metadata["status"] == "complete" and metadata["max_constraint_residual"] < 1e-8
    names = {p.name for p in out.iterdir()}
    assert {"trajectory.csv", "metadata.json", "coordinates.png", "speeds.png",
            "animation.gif"} <= names
    header = (out / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert header[0] == "t" and "disc_q4" in header and "disc_u5" in header
    assert header[-3:] == ["tire_Fz", "kinetic_energy", "potential_energy"]
    rows = np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1)
    # The disc rolls on: the normal force stays near its weight, energy is conserved.
    assert np.all(np.abs(rows[:, -3] - 1.23 * 9.81) < 3.0)
    energy = rows[:, -2] + rows[:, -1]
    assert np.max(np.abs(energy - energy[0])) < 1e-6 * abs(energy[0])


SIMULATED = sorted(p for p in [*MODELS.glob("*.yaml"), *MODELS.glob("*.toml")]
                   if "simulation" in load_model_file(p).data)


@pytest.mark.parametrize("path", SIMULATED, ids=lambda p: p.name)
def test_every_bundled_simulation_runs_with_its_animation(path, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["simulate", str(path), "-o", str(out), "--duration", "0.2", "--json"]) == 0
    metadata = json.loads(capsys.readouterr().out)
    assert metadata["complete"]
    expected = {"trajectory.csv", "metadata.json", "coordinates.png", "speeds.png"}
    animated = load_model_file(path).data["simulation"].get("animation", {}).get("enabled", True)
    assert expected | ({"animation.gif"} if animated else set()) <= {p.name for p in out.iterdir()}
    assert ("animation.gif" in metadata["files"]) == animated


def test_the_benchmark_animation_leaves_out_what_has_no_values(tmp_path, capsys):
    # The Benchmark parameter set has no saddle, handlebar or bottom-bracket positions.
    out = tmp_path / "out"
    assert main(["simulate", str(MODELS / "benchmark_whipple.yaml"), "-o", str(out),
                 "--duration", "0.2", "--no-plots"]) == 0
    assert "animation: parts that need values for front_frame_d6" in capsys.readouterr().err
    notes = json.loads((out / "metadata.json").read_text())["notes"]
    assert len(notes) == 1 and "rear_frame_d4" in notes[0]


def test_outputs_are_written_atomically(tmp_path, monkeypatch):
    import brim_cli.simulation.run as run_module

    def broken(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(run_module, "csv_text", broken)
    out = tmp_path / "out"
    assert main(["simulate", str(MODELS / "rolling_disc.yaml"), "-o", str(out)]) == 1
    assert not out.exists() and list(tmp_path.iterdir()) == []  # nor the scratch folder


def test_a_failing_plot_keeps_the_simulation(tmp_path, monkeypatch, capsys):
    import brim_cli.simulation.run as run_module

    def broken(*args, **kwargs):
        raise RuntimeError("no fonts")

    monkeypatch.setattr(run_module, "_plots", broken)
    out = tmp_path / "out"
    assert main(["simulate", str(MODELS / "rolling_disc.yaml"), "-o", str(out),
                 "--no-animation"]) == 3
    assert "the plots could not be made: RuntimeError: no fonts" in capsys.readouterr().err
    # the data (trajectory.csv and its NetCDF and MATLAB copies) is kept
    assert {p.name for p in out.iterdir()} == {"trajectory.csv", "trajectory.nc",
                                               "trajectory.mat", "metadata.json"}
    metadata = json.loads((out / "metadata.json").read_text())
    assert metadata["complete"] and "no fonts" in metadata["notes"][0]


def test_plots_drawn_beside_the_animation_report_their_failure(tmp_path, monkeypatch,
                                                               capsys):
    """With the animation, the plots are drawn by a forked child: its error is reported
    as the serial path reports it, and the animation is kept."""
    import brim_cli.simulation.run as run_module

    def broken(*args, **kwargs):
        raise RuntimeError("no fonts")

    monkeypatch.setattr(run_module, "_plots", broken)
    out = tmp_path / "out"
    assert main(["simulate", str(MODELS / "rolling_disc.yaml"), "-o", str(out),
                 "--duration", "0.3"]) == 3
    assert "the plots could not be made: RuntimeError: no fonts" in capsys.readouterr().err
    assert {p.name for p in out.iterdir()} == {"trajectory.csv", "trajectory.nc",
                                               "trajectory.mat", "animation.gif",
                                               "metadata.json"}


def test_initialization_error_names_the_guess(benchmark_whipple):
    d = benchmark_whipple
    values = dict(d.values)
    for frame, key in ((d.model.rear_frame, "d1"), (d.model.front_frame, "d2"),
                       (d.model.front_frame, "d3")):
        values[frame.symbols[key]] = 0.0
    sim = Simulator(d.numeric)
    sim.constants = values
    sim.inputs = {}
    sim.initial_conditions = {d.model.q[4]: 0.3}
    with pytest.raises(InitializationError, match="bike_q5"):
        sim.initialize()


def test_simulator_needs_inputs_and_constants(benchmark_whipple):
    d = benchmark_whipple
    sim = Simulator(d.numeric)
    with pytest.raises(ValueError, match="No value for"):
        sim.initialize()
    with pytest.raises(ValueError, match="solver must be one of"):
        sim.solve((0, 1), solver="radau5")
    with pytest.raises(TypeError, match="Simulator needs"):
        Simulator(42)
    with pytest.raises(TypeError, match="must be a function"):
        sim.inputs = {sm.Symbol("x"): 3}
    _ = bc  # the package is used through the fixtures


def test_both_solvers_report_equations_that_cannot_be_evaluated(benchmark_whipple):
    # This model has no inputs; an event function that fails after 0.05 s stands in for
    # equations (or controllers) that cannot be evaluated.
    d = benchmark_whipple
    sim = Simulator(d.numeric)
    sim.constants = d.values
    sim.initial_conditions = d.model.steady_state_guess(5.0, d.values)
    sim.inputs = {}

    def breaks_after_a_while(t, x):
        return 1.0 if t < 0.05 else 1.0 / 0.0

    sim.events = [("broken", breaks_after_a_while)]
    sim.initialize()
    for solver in ("projection", "solve_ivp"):
        result = sim.solve((0, 0.2), solver=solver)
        assert result.status == "failed" and "ZeroDivisionError" in result.message, solver
        assert not result.complete and result.t[-1] < 0.2
