"""The Python blocks of docs/tutorial.md run, in order, as a researcher would paste them."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[1] / "docs"


def _python_blocks(path: Path) -> list[str]:
    return re.findall(r"```python\n(.*?)```", path.read_text(), flags=re.S)


@pytest.mark.slow
def test_tutorial_python_route_runs(tmp_path, monkeypatch, capsys):
    blocks = _python_blocks(DOCS / "tutorial.md")
    assert len(blocks) >= 6
    monkeypatch.chdir(tmp_path)
    namespace: dict = {"__name__": "tutorial"}
    for i, block in enumerate(blocks):
        exec(compile(block, f"docs/tutorial.md, python block {i + 1}", "exec"), namespace)
    printed = capsys.readouterr().out
    # The six symbols the tutorial's cell 20 lists, with descriptions.
    for name in ("front_frame_c", "front_frame_d9", "front_frame_k", "left_elbow_T(t)",
                 "right_elbow_T(t)", "seat_pitch"):
        assert f"{name} - " in printed
    sim_def, sim_br = namespace["sim_def"], namespace["sim_br"]
    assert sim_def.t[-1] == pytest.approx(2.49) and sim_br.t[-1] == pytest.approx(2.49)
    assert (tmp_path / "bicycle_rider.gif").stat().st_size > 10_000


def test_tutorial_pictures_exist():
    text = (DOCS / "tutorial.md").read_text()
    pictures = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    assert pictures
    for picture in pictures:
        assert (DOCS / picture).is_file(), picture


def test_optimal_control_python_example_runs(capsys):
    """The Python block of docs/optimal_control.md: a problem on a model built in Python."""
    blocks = _python_blocks(DOCS / "optimal_control.md")
    assert len(blocks) == 1
    namespace: dict = {"__name__": "optimal_control"}
    exec(compile(blocks[0], "docs/optimal_control.md, python block", "exec"), namespace)
    solution = namespace["solution"]
    assert solution.status == "solved"
    assert solution.trajectory("bicycle_q1")[-1] == pytest.approx(18.0, abs=1e-8)
    assert solution.trajectory("bicycle_q2")[-1] == pytest.approx(1.0, abs=1e-8)
    # the same lane change as the paper's problem 1 on 60 nodes, the start at node 0:
    # docs/optimal_control.md gives its cost as 2.1e-3 (two digits, so within 0.05e-3)
    assert solution.objective == pytest.approx(2.1e-3, abs=0.05e-3)
