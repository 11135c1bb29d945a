"""Writing a file or a folder so that a reader sees the old one or the whole new one.

Every write goes to a scratch name beside its target (the same folder, so the
same file system), and `os.replace` puts it in place; the scratch is removed
whatever happens, so a failed or interrupted write leaves the target as it was
and no scratch behind. Concurrent writers of the same target do not disturb
each other: the last rename wins, and each rename is of a whole file.

A scratch file is made by `tempfile.mkstemp`, hence private (mode 0600); give
``mode`` (e.g. `default_file_mode`, what `open` would create) for a file that
others should read as usual.

Examples
--------
>>> import tempfile
>>> from pathlib import Path
>>> folder = Path(tempfile.mkdtemp())
>>> write_text(folder / "a" / "note.txt", "hello")
>>> (folder / "a" / "note.txt").read_text(), sorted(p.name for p in (folder / "a").iterdir())
('hello', ['note.txt'])
>>> write_folder(folder / "entry", {"x.json": "{}", "y.txt": "y"})
>>> sorted(p.name for p in (folder / "entry").iterdir())
['x.json', 'y.txt']
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

__all__ = ["default_file_mode", "scratch_folder", "write_bytes", "write_folder",
           "write_text", "write_with"]


def default_file_mode() -> int:
    """The mode `open` gives a new file under the current umask (``0o666 & ~umask``).

    Examples
    --------
    >>> default_file_mode() & 0o600
    384
    """
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def write_with(path: Path, write: Callable[[str], Any], *, mode: int | None = None,
               parents: bool = True) -> None:
    """Call ``write(name)`` to fill a scratch file beside ``path``, then rename it to ``path``.

    Parameters
    ----------
    path : Path
        The file to make or replace.
    write : callable
        Writes the whole content into the file it is given the name of (e.g.
        ``casadi.Function.save`` or ``lambda name: shutil.copyfile(source, name)``).
    mode : int, optional
        The file's mode; by default the scratch file's (0600).
    parents : bool
        Make the folders above ``path`` first (else a missing folder is an error).

    Raises
    ------
    OSError
        The folder cannot be written, or ``write`` failed; ``path`` is as it was.
    """
    if parents:
        path.parent.mkdir(parents=True, exist_ok=True)
    handle, scratch = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    os.close(handle)
    try:
        write(scratch)
        if mode is not None:
            os.chmod(scratch, mode)
        os.replace(scratch, path)
    finally:
        if os.path.exists(scratch):
            os.unlink(scratch)


def write_text(path: Path, text: str, *, mode: int | None = None, parents: bool = True
               ) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically (see `write_with`)."""
    def write(name: str) -> None:
        with open(name, "w", encoding="utf-8") as stream:
            stream.write(text)

    write_with(path, write, mode=mode, parents=parents)


def write_bytes(path: Path, data: bytes, *, mode: int | None = None, parents: bool = True
                ) -> None:
    """Write ``data`` to ``path`` atomically (see `write_with`)."""
    def write(name: str) -> None:
        with open(name, "wb") as stream:
            stream.write(data)

    write_with(path, write, mode=mode, parents=parents)


def write_folder(folder: Path, files: dict[str, str | bytes]) -> None:
    """Make ``folder`` hold exactly ``files`` (name -> text or bytes), replacing it whole.

    The files are written into a scratch folder beside ``folder`` (made by
    `tempfile.mkdtemp`: mode 0700, files as `open` makes them), an existing
    ``folder`` is removed and the scratch folder renamed to it.

    Raises
    ------
    OSError
        The parent folder cannot be written; ``folder`` is then as it was.
    """
    folder.parent.mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(dir=folder.parent, prefix=f".{folder.name}."))
    try:
        for name, content in files.items():
            if isinstance(content, bytes):
                (scratch / name).write_bytes(content)
            else:
                (scratch / name).write_text(content, encoding="utf-8")
        if folder.exists():
            shutil.rmtree(folder, ignore_errors=True)
        os.replace(scratch, folder)
    finally:
        if scratch.exists():
            shutil.rmtree(scratch, ignore_errors=True)


@contextlib.contextmanager
def scratch_folder(parent: Path, prefix: str) -> Iterator[Path]:
    """A fresh folder inside ``parent`` (made if need be), removed with all it holds at exit.

    For work whose result is then renamed into ``parent`` (a compiler's output).

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> parent = Path(tempfile.mkdtemp())
    >>> with scratch_folder(parent, ".build-") as scratch:
    ...     scratch.name.startswith(".build-")
    True
    >>> list(parent.iterdir())
    []
    """
    parent.mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(dir=parent, prefix=prefix))
    try:
        yield scratch
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
