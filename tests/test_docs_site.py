"""The documentation site builds with ``mkdocs build --strict``: every page, every link
between pages, the notebooks and the API reference from the docstrings."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_every_guide_is_in_the_site():
    """A new guide in docs/ that the navigation leaves out would build but not be found."""
    config = (ROOT / "mkdocs.yml").read_text()
    for page in sorted((ROOT / "docs").glob("*.md")):
        assert f": {page.name}" in config, f"{page.name} is not in mkdocs.yml's nav"
    for notebook in sorted((ROOT / "docs" / "notebooks").glob("*.py")):
        assert f"notebooks/{notebook.stem}.md" in config, notebook.name


@pytest.mark.slow
def test_the_site_builds_strictly(tmp_path):
    pytest.importorskip("mkdocs", reason="mkdocs is not installed (pip install '.[docs]')")
    pytest.importorskip("mkdocstrings", reason="mkdocstrings is not installed "
                                               "(pip install '.[docs]')")
    pytest.importorskip("material", reason="mkdocs-material is not installed "
                                           "(pip install '.[docs]')")
    pytest.importorskip("jupytext", reason="jupytext is not installed (pip install '.[docs]')")
    site = tmp_path / "site"
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1",
           "PYTHONPATH": os.pathsep.join([str(ROOT), *filter(None, [
               os.environ.get("PYTHONPATH")])])}
    done = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-d", str(site)],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=600,
                          check=False)
    assert done.returncode == 0, done.stdout + done.stderr
    for page in ("index.html", "tutorial/index.html", "notebooks/tutorial/index.html",
                 "notebooks/optimal_control/index.html", "api/dynamics/index.html"):
        assert (site / page).is_file(), page
    api = (site / "api" / "dynamics" / "index.html").read_text()
    assert "form_eoms" in api and "EquationsOfMotion" in api
    notebook = (site / "notebooks" / "tutorial" / "index.html").read_text()
    assert "WhippleBicycle" in notebook and "animation_html" in notebook
    shutil.rmtree(site)
