"""brim validate, derive, describe-symbols, schema, cache: outputs, errors, exit codes."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from brim_cli.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
BAD = sorted((ROOT / "tests" / "bad_models").iterdir())
MODELS = ROOT / "models"
EXPECT = re.compile(r"^# expect: (\d+):(\d+) (\S+) (.*)$")


def _expectation(path: Path) -> tuple[int, int, str, str]:
    match = EXPECT.match(path.read_text().splitlines()[0])
    assert match, f"{path.name} needs a first line '# expect: LINE:COL KEY MESSAGE'"
    return int(match.group(1)), int(match.group(2)), match.group(3), match.group(4)


@pytest.mark.parametrize("path", BAD, ids=lambda p: p.name)
def test_each_bad_model_is_reported_where_it_is_wrong(path, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    line, column, key, message = _expectation(path)
    assert main(["validate", str(path)]) == 1
    out, err = capsys.readouterr()
    first = out.splitlines()[0]
    assert first.startswith(f"{path}:{line}:{column}: error: {key}: "), first
    assert message in first
    assert "Traceback" not in out + err
    # derive refuses as well, and writes nothing.
    assert main(["derive", str(path), "--output", str(tmp_path / "out")]) == 1
    assert not (tmp_path / "out").exists()
    assert not list(tmp_path.iterdir())  # e.g. no BRIM_PWNED from the malicious files
    capsys.readouterr()


def test_several_problems_are_reported_together(tmp_path, capsys):
    text = (MODELS / "benchmark_whipple.yaml").read_text()
    text = text.replace("type: KnifeEdgeWheel, name: rear_wheel",
                        "type: KnifeEdgeWhee, name: rear_wheel")
    text = text.replace("type: NonHolonomicTire, name: front_tire",
                        "type: NonHolonomicTire, name: front_tire, colour: red")
    bad = tmp_path / "two.yaml"
    bad.write_text(text)
    assert main(["validate", str(bad)]) == 1
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 2
    assert any("unknown type 'KnifeEdgeWhee'; did you mean 'KnifeEdgeWheel'" in x for x in lines)
    assert any("unknown key 'colour'" in x for x in lines)


def test_validate_exit_codes(capsys):
    assert main(["validate", str(MODELS / "whipple_tutorial.yaml"),
                 str(MODELS / "rolling_disc.yaml")]) == 0
    assert main(["validate", "no/such/file.yaml"]) == 2
    assert "cannot read" in capsys.readouterr().err


def test_validate_json_is_only_json(capsys):
    assert main(["validate", "--json", str(BAD[0]), str(MODELS / "rolling_disc.yaml")]) == 1
    report = json.loads(capsys.readouterr().out)
    assert [r["valid"] for r in report] == [False, True]
    assert report[0]["diagnostics"][0]["line"] >= 1


def test_derive_writes_the_forms(tmp_path, capsys):
    out = tmp_path / "disc"
    assert main(["derive", str(MODELS / "rolling_disc.yaml"), "--output", str(out)]) == 0
    stdout = capsys.readouterr().out
    assert "RollingDisc 'disc'" in stdout and "computed contact forces: tire_Fz(t)" in stdout
    assert {p.name for p in out.iterdir()} == {
        "rolling_disc_eoms.py", "rolling_disc_symbolic.json", "rolling_disc_equations.tex",
        "rolling_disc_summary.json"}
    # The module needs numpy only and reproduces the normal-force formula.
    code = (
        "import importlib.util, math, sys\n"
        f"spec = importlib.util.spec_from_file_location('m', {str(out / 'rolling_disc_eoms.py')!r})\n"
        "m = importlib.util.module_from_spec(spec); spec.loader.exec_module(m)\n"
        "assert 'sympy' not in sys.modules and 'brim_cli' not in sys.modules\n"
        "x = [0.0] * len(m.STATE_NAMES)\n"
        "print(m.reaction_forces(0.0, x)[0], m.kinetic_energy(0.0, x))\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            cwd=tmp_path, timeout=120)
    assert result.returncode == 0, result.stderr
    force, energy = map(float, result.stdout.split())
    assert force == pytest.approx(1.23 * 9.81, rel=1e-12) and energy == 0.0
    # The symbolic forms load back with sympy.
    import sympy as sm

    data = json.loads((out / "rolling_disc_symbolic.json").read_text())
    holonomic = [sm.sympify(e) for e in data["holonomic"]]
    assert holonomic == [] and len(data["qdot"]) == 5
    assert r"\section*{Kinematics}" in (out / "rolling_disc_equations.tex").read_text()


def test_derive_json_and_cache(capsys):
    path = str(MODELS / "benchmark_whipple.yaml")
    assert main(["derive", path, "--json", "--no-cache"]) == 0
    first = json.loads(capsys.readouterr().out)
    assert first["from_cache"] is False
    assert first["coordinates"]["dependent"] == ["bicycle_q5(t)"]
    assert first["inputs"] == ["steer_T(t)"]
    assert main(["derive", path, "--json"]) == 0
    assert main(["derive", path, "--json"]) == 0
    out = capsys.readouterr().out
    second = json.loads(out.split("\n}\n")[-2] + "\n}")
    assert second["from_cache"] is True and second["operations"] == first["operations"]
    assert main(["cache", "clear"]) == 0
    assert "removed" in capsys.readouterr().out
    assert main(["derive", path, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["from_cache"] is False


def test_describe_symbols(capsys):
    assert main(["describe-symbols", str(MODELS / "bicycle_rider_tutorial.yaml"), "--json"]) == 0
    rows = {r["symbol"]: r for r in json.loads(capsys.readouterr().out)}
    assert rows["seat_pitch"]["value"] == -0.7
    assert rows["seat_pitch"]["description"] == "Pitch angle of the pelvis w.r.t. the rear frame."
    assert rows["left_elbow_T(t)"]["kind"] == "input"
    assert rows["left_elbow_T(t)"]["component"] == "left_elbow"
    assert rows["bicycle_q5(t)"]["kind"] == "coordinate"
    assert rows["g"]["value"] == 9.81 and rows["g"]["component"] == "(model file)"
    assert rows["disturbance(t)"]["kind"] == "input"
    assert not [r for r in rows.values() if r["missing"]]


def test_describe_symbols_flags_missing_values(tmp_path, capsys):
    text = (MODELS / "suspension_bicycle.yaml").read_text().split("  - values:")[0]
    (tmp_path / "no_values.yaml").write_text(text)
    assert main(["describe-symbols", str(tmp_path / "no_values.yaml"), "--csv"]) == 0
    out, err = capsys.readouterr()
    assert out.splitlines()[0] == ("symbol,kind,component,description,value,source,missing,"
                                   "why_missing,unit")
    assert "3 constant(s) without a value: front_frame_c, front_frame_d9, front_frame_k" in err


def test_schema_command(tmp_path, capsys):
    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert schema["title"] == "brim_cli model file"
    stale = tmp_path / "stale.json"
    stale.write_text("{}")
    assert main(["schema", "--check", str(stale)]) == 1
    assert "regenerate it with: brim schema --output" in capsys.readouterr().err
    assert main(["schema", "--check", str(ROOT / "schemas" / "brim-model.schema.json")]) == 0


def test_derive_refuses_an_output_path_that_is_a_file_before_deriving(tmp_path, capsys):
    target = tmp_path / "taken"
    target.write_text("not a folder")
    assert main(["derive", str(MODELS / "whipple_tutorial.yaml"), "-o", str(target)]) == 2
    err = capsys.readouterr().err
    assert "is a file" in err and "building" not in err  # refused before any work
    assert target.read_text() == "not a folder"


def test_describe_symbols_takes_one_output_format(capsys):
    assert main(["describe-symbols", str(MODELS / "rolling_disc.yaml"), "--json",
                 "--csv"]) == 2
    assert "choose one of --json and --csv" in capsys.readouterr().err


def test_schema_check_names_a_stale_file(tmp_path, capsys):
    stale = tmp_path / "old.schema.json"
    stale.write_text("{}\n")
    assert main(["schema", "--check", str(stale)]) == 1
    assert f"regenerate it with: brim schema --output {stale}" in capsys.readouterr().err


def test_derive_names_the_values_the_equations_still_need(tmp_path, capsys):
    text = (MODELS / "rolling_disc.yaml").read_text()
    path = tmp_path / "disc.yaml"
    path.write_text(text.replace("      wheel_iyy: wheel_mass * wheel_r**2 / 2\n", ""))
    assert main(["derive", str(path), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["missing_values"] == {"in_equations": ["wheel_iyy"], "elsewhere": [],
                                         "why": {}}
