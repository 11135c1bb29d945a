"""benchmarks/paper_legs.py: the SymBRiM paper's leg lumping into the rear frame.

The oracle is the paper's own ``src/model.py`` (mechmotum/brim-bmd-2023-paper, its
"Include missing rider mass into the rear frame" block) run with SymBRiM at the
commit the paper names (a9e0d26) on the paper repository's Browser and Jason data:
the rear frame's constants it hands to the optimizer for problems 5 and 6.
"""

from __future__ import annotations

import contextlib
import importlib.util
import io
from pathlib import Path

import pytest

from brim_cli.parameters import load_bicycle
from brim_cli.pipeline import build_model, load_model_file

ROOT = Path(__file__).resolve().parents[1]
BENCHMARKS = ROOT / "benchmarks"
# rear frame constants of the paper's model.py for Browser + Jason (problems 5 and 6)
PAPER = {"rear_frame_body_mass": 44.52943340490831,
         "rear_frame_ixx": 4.582574194363161,
         "rear_frame_iyy": 5.8732276626266655,
         "rear_frame_izz": 3.462902523667326,
         "rear_frame_izx": 1.377326892905794}


@pytest.fixture(scope="module")
def paper_legs():
    spec = importlib.util.spec_from_file_location("paper_legs", BENCHMARKS / "paper_legs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_rear_frame_values_are_those_of_the_papers_model(paper_legs):
    built = build_model(load_model_file(BENCHMARKS / "paper_lane_change_5_paper_legs.yaml"))
    with contextlib.redirect_stdout(io.StringIO()):
        bicycle = load_bicycle("Browser", rider="Jason")
    rows, pose, _ = paper_legs.paper_legs(built, bicycle)
    got = {str(symbol): own + legs for symbol, (own, legs) in rows.items()}
    assert set(got) == set(PAPER)
    # the paper poses the leg with fsolve (xtol 1.5e-8); brim_cli in closed form
    for name, value in PAPER.items():
        assert got[name] == pytest.approx(value, rel=1e-9, abs=2e-9), name
    assert not built.root.rider.pelvis.lumped_legs
    assert 0 < pose.hip_angle < pose.knee_flexion  # the knee in front


@pytest.mark.parametrize("number", [5, 6])
def test_committed_variants_are_not_stale(paper_legs, number, capsys):
    variant = BENCHMARKS / f"paper_lane_change_{number}_paper_legs.yaml"
    assert paper_legs.main([str(variant), "--check"]) == 0, capsys.readouterr().err
