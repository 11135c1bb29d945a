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
