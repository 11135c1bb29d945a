"""Feature sections of model files as plug-ins (`brim_cli.model_files.sections`)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from brim_cli.model_files import FileError
from brim_cli.model_files import build as build_module
from brim_cli.model_files import derive, loader
from brim_cli.model_files.sections import Section
from brim_cli.pipeline import SECTIONS, derivation_key, load_model_file

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"
FEATURES = ("brim_cli.simulation", "brim_cli.sweeps", "brim_cli.optimal_control",
            "brim_cli.pipeline", "brim_cli.cli")


def test_model_files_import_no_feature():
    """model_files reads, validates and builds the model only: none of its modules
    imports a feature (the features plug their sections in from above)."""
    modules = sorted(p.stem for p in (ROOT / "brim_cli" / "model_files").glob("*.py"))
    code = ("import sys\n"
            + "".join(f"import brim_cli.model_files.{m}\n" for m in modules)
            + f"print([m for m in sys.modules if m.startswith({FEATURES!r})])")
    found = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           check=True, cwd=ROOT, timeout=300).stdout.strip()
    assert found == "[]", found


def test_model_files_name_no_feature_even_inside_functions():
    """No import of a feature anywhere in model_files, also not inside a function."""
    import ast

    found = []
    for path in sorted((ROOT / "brim_cli" / "model_files").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            found += [f"{path.name}:{node.lineno}: {n}" for n in names
                      if n.startswith(FEATURES)]
    assert not found, found


def test_the_sections_in_the_schema_order():
    assert [s.key for s in SECTIONS] == ["simulation", "sweep", "optimization"]
    assert not any(s.affects_equations for s in SECTIONS)


def test_an_optimization_edit_keeps_the_derivation_key():
    data = load_model_file(MODELS / "paper_lane_change_1.yaml").data
    key = derivation_key(data)
    edited = {**data, "optimization": {**data["optimization"], "objective": [
        {**term, "weight": 0.5} for term in data["optimization"]["objective"]]}}
    assert edited["optimization"] != data["optimization"]
    assert derivation_key(edited) == key
    simulation = {**data.get("simulation", {}), "duration": 123.0}
    assert derivation_key({**data, "simulation": simulation}) == key
    model = {**data["model"], "name": "other_name"}
    assert derivation_key({**data, "model": model}) != key


def test_a_section_that_affects_the_equations_is_in_the_key():
    data = load_model_file(MODELS / "paper_lane_change_1.yaml").data
    shaping = Section("optimization", model=dict, affects_equations=True)
    edited = {**data, "optimization": {**data["optimization"], "nodes": 7}}
    assert derive.derivation_key(edited, [shaping]) != derive.derivation_key(data, [shaping])
    assert derive.derivation_key(edited, SECTIONS) == derive.derivation_key(data, SECTIONS)


def test_without_its_section_a_key_is_unknown():
    read = loader.read_model_file(MODELS / "whipple_tutorial.yaml")
    assert "simulation" in read.data
    with pytest.raises(FileError) as info:
        loader.validate(read, ())
    [problem] = [d for d in info.value.diagnostics if d.key == "simulation"]
    assert problem.message.startswith("unknown key 'simulation'")
    assert problem.location.line == read.locate(("simulation",)).line
    loader.validate(read, SECTIONS)  # with the sections it is valid


def test_a_plugged_in_section_is_validated_checked_and_kept(tmp_path):
    """A new feature's section: its schema, its message hook and its check, which
    reports on the same collector as the model and the other sections (one located
    report) and whose result the built model keeps."""
    from pydantic import BaseModel, ConfigDict

    class Notes(BaseModel):
        model_config = ConfigDict(extra="forbid")
        text: str
        speed: str = "disc_u4"

    def message(kind, ctx, path):
        return "notes need text" if kind == "missing" else None

    def check(context):
        speed = context.loaded.data["notes"].get("speed", "disc_u4")
        if speed not in context.known:
            context.add(("notes", "speed"), f"{speed!r} is not a speed of the model")
        return {"speed": context.known.get(speed)}

    sections = [*SECTIONS, Section("notes", model=lambda: Notes, affects_equations=False,
                                   check=check, message=message)]
    text = (MODELS / "rolling_disc.yaml").read_text()
    path = tmp_path / "disc.yaml"
    path.write_text(text + "notes: {speed: disc_u4}\n")
    with pytest.raises(FileError) as info:
        loader.load_model_file(path, sections)
    assert [(d.key, d.message) for d in info.value.diagnostics] == \
        [("notes.text", "notes need text")]
    path.write_text(text.replace("disc_u4: 0.2", "disc_u99: 0.2")
                    + "notes: {text: a disc, speed: disc_u9}\n")
    with pytest.raises(FileError) as info:
        build_module.build_model(loader.load_model_file(path, sections), sections,
                                 with_parameters=False)
    problems = [(d.key, d.location.line) for d in info.value.diagnostics]
    assert problems == [("simulation.initial_conditions.disc_u99", 26),
                        ("notes.speed", text.count("\n") + 1)]
    path.write_text(text + "notes: {text: a disc}\n")
    built = build_module.build_model(loader.load_model_file(path, sections), sections,
                                     with_parameters=False)
    assert str(built.section_data["notes"]["speed"]) == "disc_u4(t)"
    assert built.sections == tuple(sections)
