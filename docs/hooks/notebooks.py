"""MkDocs hook: each jupytext notebook in ``docs/notebooks/*.py`` becomes a page.

The notebooks are kept as percent-format text files (``# %%`` cells). This hook
reads each with jupytext and adds a generated page ``notebooks/<name>.md``: the
markdown cells as they are, each code cell as a Python block. Nothing is
executed (``tests/test_notebooks.py`` executes the notebooks), so the site builds
offline and in seconds.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from mkdocs.structure.files import File, Files

__all__ = ["notebook_markdown", "on_files"]


def notebook_markdown(path: Path) -> str:
    """The markdown page of one jupytext notebook: prose, then code blocks."""
    import jupytext

    notebook = jupytext.read(path)
    parts = []
    for cell in notebook.cells:
        source = cell.source.strip("\n")
        if not source:
            continue
        if cell.cell_type == "markdown":
            parts.append(source)
        else:
            parts.append(f"```python\n{source}\n```")
    link = (f"*This page is the notebook `docs/notebooks/{path.name}` (a jupytext file: "
            f"`jupytext --to ipynb {path.name}` makes the `.ipynb`).*")
    return "\n\n".join([parts[0], link, *parts[1:]]) + "\n"


def on_files(files: Files, config: Any) -> Files:
    """Add a generated page for each notebook."""
    folder = Path(config["docs_dir"]) / "notebooks"
    for path in sorted(folder.glob("*.py")):
        files.append(File.generated(config, f"notebooks/{path.stem}.md",
                                    content=notebook_markdown(path)))
    return files
