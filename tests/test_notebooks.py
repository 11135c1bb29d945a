"""The notebooks of docs/notebooks execute top to bottom without an error cell.

Each jupytext file is converted to a notebook and run by nbclient in a fresh python3
kernel, in a temporary working folder with a temporary cache, as a user would run it.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "docs" / "notebooks").glob("*.py"))
CELL_TIMEOUT = 300  # s; a cell that takes longer than this has gone wrong


def test_there_are_notebooks():
    assert {path.stem for path in NOTEBOOKS} >= {"tutorial", "optimal_control"}


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=[path.stem for path in NOTEBOOKS])
def test_notebook_runs_without_errors(path, tmp_path, monkeypatch):
    jupytext = pytest.importorskip("jupytext", reason="the notebooks extra is not installed")
    nbclient = pytest.importorskip("nbclient", reason="the notebooks extra is not installed")
    pytest.importorskip("ipykernel", reason="the notebooks extra is not installed")
    notebook = jupytext.read(path)
    assert notebook.cells, path
    # The kernel inherits the environment: its own cache, the checkout on the path.
    monkeypatch.setenv("BRIM_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setenv("BRIM_NATIVE_BACKGROUND", "0")
    checkout = str(Path(__file__).resolve().parents[1])
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(
        [checkout, *filter(None, [os.environ.get("PYTHONPATH")])]))
    monkeypatch.setenv("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    work = tmp_path / "work"
    work.mkdir()
    client = nbclient.NotebookClient(notebook, timeout=CELL_TIMEOUT, kernel_name="python3",
                                     resources={"metadata": {"path": str(work)}})
    client.execute()  # raises CellExecutionError, with the cell and traceback, on an error
    errors = [output for cell in notebook.cells if cell.cell_type == "code"
              for output in cell.get("outputs", []) if output.get("output_type") == "error"]
    assert not errors
    shown = [output for cell in notebook.cells if cell.cell_type == "code"
             for output in cell.get("outputs", [])
             if output.get("output_type") in ("display_data", "execute_result")]
    assert shown, "the notebook displays nothing"
