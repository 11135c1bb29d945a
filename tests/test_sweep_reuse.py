"""brim sweep reuses a worker's integrator set-ups: the results are those of lone runs."""

from __future__ import annotations

import json
from pathlib import Path

from brim_cli.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"

# Forward speed and the gravity value change p and the start only (one set-up); the steer
# torque is a constant in the input's expression (a set-up of its own).
GRID = ("    initial_conditions.forward_speed: {speeds}\n"
        "    g: {gravity}\n"
        "    inputs.steer_T.value: {torques}\n")


def _sweep_file(folder: Path, speeds: str = "[4.5, 6.0]", gravity: str = "[9.81, 9.5]",
                torques: str = "[0.0, 0.2]") -> Path:
    text = (MODELS / "benchmark_speed_sweep.yaml").read_text()
    text = text.replace("duration: 8.0", "duration: 1.0").replace(
        "  compute: simulation\n", "  compute: simulation\n  save_trajectories: true\n")
    text = text.replace(
        "    initial_conditions.forward_speed: {start: 1.0, stop: 8.0, count: 15}\n",
        GRID.format(speeds=speeds, gravity=gravity, torques=torques))
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "sweep.yaml"
    path.write_text(text)
    return path


def _points(folder: Path) -> dict[str, dict]:
    """The point files without what differs between runs of the same points."""
    points = {}
    for path in (folder / "points").glob("*.json"):
        record = json.loads(path.read_text())
        for key in ("wall_time_s", "index"):
            record.pop(key)
        points[path.stem] = record
    return points


def test_sweep_points_equal_lone_simulations_and_do_not_depend_on_order(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["sweep", str(_sweep_file(tmp_path / "a")), "-o", str(out), "--workers", "1",
                 "--no-plots"]) == 0
    points = _points(out)
    assert len(points) == 8 and all(p["status"] == "done" for p in points.values())
    # The same points in the opposite order, in this process: each point's set-up comes
    # from another point than before, or is made for it.
    reverse = tmp_path / "reverse"
    assert main(["sweep", str(_sweep_file(tmp_path / "b", "[6.0, 4.5]", "[9.5, 9.81]",
                                          "[0.2, 0.0]")),
                 "-o", str(reverse), "--workers", "0", "--no-plots"]) == 0
    assert _points(reverse) == points
    for name in points:
        assert (reverse / "trajectories" / f"{name}.csv").read_text() == \
            (out / "trajectories" / f"{name}.csv").read_text()
    # A point computed after others (reusing their set-up) is the lone run of brim
    # simulate with the same settings, to the last digit.
    for speed, gravity, torque in ((6.0, 9.5, 0.2), (4.5, 9.5, 0.0)):
        name, record = next((n, p) for n, p in points.items() if p["variables"] == {
            "initial_conditions.forward_speed": speed, "g": gravity,
            "inputs.steer_T.value": torque})
        text = (MODELS / "benchmark_speed_sweep.yaml").read_text().split("sweep:")[0]
        text = text.replace("duration: 8.0", "duration: 1.0").replace(
            "forward_speed: 5.0", f"forward_speed: {speed}").replace(
            "steer_T: {type: constant, value: 0}", f"steer_T: {{type: constant, value: "
            f"{torque}}}") + f"gravity: {{value: {gravity}}}\n"
        single = tmp_path / f"single-{name}.yaml"
        single.write_text(text)
        folder = tmp_path / f"simulate-{name}"
        assert main(["simulate", str(single), "-o", str(folder), "--no-animation",
                     "--no-plots"]) == 0
        assert (folder / "trajectory.csv").read_text() == \
            (out / "trajectories" / f"{name}.csv").read_text()
        metadata = json.loads((folder / "metadata.json").read_text())
        assert record["metrics"]["rhs_evaluations"] == metadata["rhs_evaluations"]
        assert record["metrics"]["max_constraint_residual"] == \
            metadata["max_constraint_residual"]
    capsys.readouterr()


def test_a_worker_makes_one_set_up_per_input_expression(tmp_path):
    from brim_cli.model_files.derive import derive
    from brim_cli.pipeline import build_model, load_model_file
    from brim_cli.simulation.run import prepare
    from brim_cli.sweeps import payload_for, plan_sweep
    from brim_cli.sweeps.work import run_point

    built = build_model(load_model_file(_sweep_file(tmp_path)))
    derived = derive(built)
    plan = plan_sweep(derived)
    payload = payload_for(derived, plan)
    outcomes = [run_point(payload, {"id": p.id, "index": p.index, "variables": p.variables,
                                    "parameters": p.parameters, "simulation": p.simulation})
                for p in plan.points]
    assert all(o["status"] == "done" for o in outcomes)
    # Eight points, two steer torques: two set-ups; speeds and gravity are inputs.
    assert len(payload.integrations) == 2
    # Another thread (a Dask worker's) has set-ups of its own: an integrator's statistics
    # are those of its last call, whichever thread made it.
    import threading

    other: list[dict] = []
    thread = threading.Thread(target=lambda: other.append(payload.integrations))
    thread.start()
    thread.join()
    assert other == [{}] and other[0] is not payload.integrations
    # brim simulate keeps nothing between runs: a run of its own makes its set-up again.
    run = prepare(derived)
    assert run.simulator.integrations is None
    assert run.solve().complete


def test_a_second_sweep_of_a_file_builds_no_model_and_resumes_the_first(
        tmp_path, capsys, monkeypatch):
    from brim_cli.model_files import build

    trail = (MODELS / "benchmark_trail_sweep.yaml").read_text().replace(
        "trail: {start: 0.0, stop: 0.16, count: 9}", "trail: [0.06, 0.08]").replace(
        "speeds: 0:10:0.25", "speeds: 3:7:1")
    files = {"trail": tmp_path / "trail.yaml", "speed": _sweep_file(tmp_path / "speed")}
    files["trail"].write_text(trail)
    first = {}
    for kind, path in files.items():
        first[kind] = tmp_path / f"first-{kind}"
        assert main(["sweep", str(path), "-o", str(first[kind]), "--workers", "0",
                     "--no-plots"]) == 0

    def no_model(*args, **kwargs):
        raise AssertionError("the model was built again")

    monkeypatch.setattr(build, "build_model", no_model)
    for kind, path in files.items():
        # the same manifest from the record: the first run's folder is this sweep, done
        assert main(["sweep", str(path), "-o", str(first[kind]), "--workers", "0",
                     "--no-plots"]) == 0
        count = len(_points(first[kind]))
        assert f"{count} point(s): {count} done before, 0 computed now" in \
            capsys.readouterr().out
        again = tmp_path / f"again-{kind}"
        assert main(["sweep", str(path), "-o", str(again), "--workers", "1",
                     "--no-plots"]) == 0
        assert _points(again) == _points(first[kind])
        assert (again / "sweep.json").read_text() == (first[kind] / "sweep.json").read_text()
    capsys.readouterr()
