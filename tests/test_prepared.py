"""``brim eig`` reads a prepared record only for exactly the inputs that made it."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from brim_cli.cli.main import main

MODELS = Path(__file__).resolve().parents[1] / "models"


def _eig(capsys, path: Path) -> tuple[int, str, str]:
    code = main(["eig", str(path), "--speeds", "4,6", "--json"])
    out, err = capsys.readouterr()
    return code, out, err


def _records(cache: Path) -> list[Path]:
    return sorted(cache.rglob("prepared-*.json"))


def test_the_second_run_reads_the_record_and_gives_the_same_numbers(
        tmp_path, capsys, _private_cache):
    path = tmp_path / "whipple.yaml"
    shutil.copy(MODELS / "whipple_tutorial.yaml", path)
    before = set(_records(_private_cache))
    first = _eig(capsys, path)
    assert first[0] == 0
    made = set(_records(_private_cache)) - before
    assert len(made) == 1
    second = _eig(capsys, path)
    assert second[0] == 0 and second[1] == first[1]
    assert "from the cache" in second[2]
    # Another parameter value is another record, with other eigenvalues.
    path.write_text(path.read_text().replace(
        "  - bicycle: Browser\n    rider: Jason\n",
        "  - bicycle: Browser\n    rider: Jason\n  - values: {g: 9.0}\n"))
    third = _eig(capsys, path)
    assert third[0] == 0
    assert json.loads(third[1])["eigenvalues"] != json.loads(first[1])["eigenvalues"]
    assert len(set(_records(_private_cache)) - before) == 2


def test_a_record_does_not_hide_a_problem_of_the_file(tmp_path, capsys):
    path = tmp_path / "whipple.yaml"
    shutil.copy(MODELS / "whipple_tutorial.yaml", path)
    assert _eig(capsys, path)[0] == 0
    path.write_text(path.read_text().replace("forward_speed: 3.0", "forwrd_speed: 3.0"))
    code, out, _ = _eig(capsys, path)
    assert code == 1
    assert "simulation.initial_conditions.forwrd_speed" in out and "whipple.yaml:" in out


def _simulate(capsys, path: Path, out: Path, *extra: str) -> tuple[int, str]:
    code = main(["simulate", str(path), "-o", str(out), "--duration", "0.6", *extra])
    _, err = capsys.readouterr()
    return code, err


def _table(folder: Path) -> tuple[list[str], list[list[float]]]:
    rows = (folder / "trajectory.csv").read_text().splitlines()
    return rows[0].split(","), [[float(v) for v in row.split(",")] for row in rows[1:]]


def _no_model(monkeypatch) -> list[int]:
    """Count the symbolic builds of a model file from now on."""
    import brim_cli.model_files.build as build

    built: list[int] = []
    original = build.build_model

    def counted(*args, **kwargs):
        built.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr(build, "build_model", counted)
    return built


def test_simulate_from_the_record_makes_the_outputs_of_the_whole_path(
        tmp_path, capsys, monkeypatch):
    path = tmp_path / "whipple.yaml"
    shutil.copy(MODELS / "whipple_tutorial.yaml", path)
    built = _no_model(monkeypatch)
    assert _simulate(capsys, path, tmp_path / "whole")[0] == 0  # writes the record
    assert len(built) == 1
    assert _simulate(capsys, path, tmp_path / "record")[0] == 0
    assert len(built) == 1  # no model built: everything came from the record
    columns, whole = _table(tmp_path / "whole")
    assert _table(tmp_path / "record")[0] == columns
    record = _table(tmp_path / "record")[1]
    assert len(record) == len(whole)
    assert max(abs(a - b) for r, w in zip(record, whole) for a, b in zip(r, w)) <= 1e-12
    first, second = (json.loads((tmp_path / k / "metadata.json").read_text())
                     for k in ("whole", "record"))
    assert sorted(first) == sorted(second)
    for key in ("model", "model_hash", "parameters", "columns", "notes", "files",
                "initial_state", "inputs", "solver", "status", "model_file"):
        assert json.dumps(first[key]) == json.dumps(second[key]), key  # as written
    for name in ("animation.gif", "coordinates.png", "speeds.png", "inputs.png"):
        assert (tmp_path / "whole" / name).read_bytes() == \
            (tmp_path / "record" / name).read_bytes(), name
    # Without the animation the record serves too; BRIM_NO_PREPARED ignores it.
    assert _simulate(capsys, path, tmp_path / "plain", "--no-animation")[0] == 0
    assert len(built) == 1
    monkeypatch.setenv("BRIM_NO_PREPARED", "1")
    assert _simulate(capsys, path, tmp_path / "again")[0] == 0
    assert len(built) == 2


def test_a_changed_model_file_is_built_again_and_simulates_the_change(
        tmp_path, capsys, monkeypatch):
    path = tmp_path / "whipple.yaml"
    shutil.copy(MODELS / "whipple_tutorial.yaml", path)
    built = _no_model(monkeypatch)
    assert _simulate(capsys, path, tmp_path / "first")[0] == 0
    assert _simulate(capsys, path, tmp_path / "first-again")[0] == 0
    assert len(built) == 1
    path.write_text(path.read_text().replace("forward_speed: 3.0", "forward_speed: 3.5"))
    assert _simulate(capsys, path, tmp_path / "changed")[0] == 0
    assert len(built) == 2
    assert _table(tmp_path / "changed")[1] != _table(tmp_path / "first")[1]
    # The changed file now has its own record.
    assert _simulate(capsys, path, tmp_path / "changed-again")[0] == 0
    assert len(built) == 2
    assert _table(tmp_path / "changed-again") == _table(tmp_path / "changed")


def test_a_corrupt_or_stale_record_falls_back_to_the_whole_path_silently(
        tmp_path, capsys, monkeypatch, _private_cache):
    path = tmp_path / "whipple.yaml"
    shutil.copy(MODELS / "whipple_tutorial.yaml", path)
    path.write_text(path.read_text().replace("duration: 2.5", "duration: 2.4"))  # own record
    before = set(_records(_private_cache))
    built = _no_model(monkeypatch)
    assert _simulate(capsys, path, tmp_path / "whole", "--no-animation", "--no-plots")[0] == 0
    (record,) = set(_records(_private_cache)) - before
    good = json.loads(record.read_text())
    # nothing drawn (the animation and the ground track draw the model), none recorded
    assert good["simulation"]["drawing"] is None
    _, reference = _table(tmp_path / "whole")
    drawing_needed = _simulate(capsys, path, tmp_path / "drawn")
    assert drawing_needed[0] == 0 and len(built) == 2  # the animation needs the drawing
    good = json.loads(record.read_text())
    assert good["simulation"]["drawing"] is not None
    broken = {
        "not json": "{",
        "not a record": "[1, 2]",
        "other format": json.dumps({**good, "format": 0}),
        "no values": json.dumps({**good, "simulation": {**good["simulation"], "values": []}}),
        "bad value": json.dumps({**good, "simulation": {
            **good["simulation"], "values": [[n, "x"] for n, _ in
                                             good["simulation"]["values"]]}}),
        "drawing that does not compile": json.dumps({**good, "simulation": {
            **good["simulation"], "drawing": {**good["simulation"]["drawing"],
                                              "source": "def positions(x, r, p:\n"}}}),
        "drawing of other items": json.dumps({**good, "simulation": {
            **good["simulation"], "drawing": {**good["simulation"]["drawing"],
                                              "n_outputs": 1}}}),
        "no motion": json.dumps({k: v for k, v in good.items() if k != "motion"}),
    }
    for n, (why, text) in enumerate(broken.items()):
        record.write_text(text)
        code, err = _simulate(capsys, path, tmp_path / f"run-{n}", "--no-animation",
                              "--no-plots")
        assert code == 0, why
        assert "Traceback" not in err and "error" not in err.lower(), why
        assert len(built) == 3 + n, why  # the whole path ran
        assert _table(tmp_path / f"run-{n}")[1] == reference, why
        # ... and wrote a good record, which the next run reads
        assert _simulate(capsys, path, tmp_path / f"next-{n}", "--no-animation",
                         "--no-plots")[0] == 0
        assert len(built) == 3 + n, why


def test_a_recorded_file_is_not_validated_again_but_a_retyped_value_is(
        tmp_path, capsys, monkeypatch):
    """A record is found by the whole data with each value's type, so skipping the
    schema never lets through data that would not validate: ``schema_version: '1'``
    (text) where the recorded file had the number is another key, validated, and
    reported."""
    from brim_cli.model_files import loader

    path = tmp_path / "whipple.yaml"
    shutil.copy(MODELS / "whipple_tutorial.yaml", path)
    assert _eig(capsys, path)[0] == 0
    validated = []
    original = loader.validate
    monkeypatch.setattr(loader, "validate", lambda loaded, sections: validated.append(1) or
                        original(loaded, sections))
    first = _eig(capsys, path)
    assert first[0] == 0 and "from the cache" in first[2] and not validated
    path.write_text(path.read_text().replace("schema_version: 1", "schema_version: '1'"))
    code, out, _ = _eig(capsys, path)
    assert validated and code == 1
    assert "schema_version" in out and "whipple.yaml:" in out


def test_a_recorded_run_builds_no_schema(tmp_path):
    """The pydantic classes of the schema take half a second to build: a command
    served by its record does not import the schema module at all."""
    import os
    import subprocess
    import sys

    path = tmp_path / "whipple.yaml"
    shutil.copy(MODELS / "whipple_tutorial.yaml", path)
    env = {**os.environ, "BRIM_CACHE_DIR": str(tmp_path / "cache")}
    command = [sys.executable, "-c", "import sys; from brim_cli.cli.main import main; "
               f"code = main(['eig', {str(path)!r}, '--speeds', '5']); "
               "print('schema' if 'brim_cli.model_files.schema' in sys.modules else 'none'); "
               "sys.exit(code)"]
    first = subprocess.run(command, env=env, capture_output=True, text=True, timeout=300)
    second = subprocess.run(command, env=env, capture_output=True, text=True, timeout=300)
    assert first.returncode == 0 and first.stdout.split()[-1] == "schema"
    assert second.returncode == 0 and second.stdout.split()[-1] == "none", second.stderr
