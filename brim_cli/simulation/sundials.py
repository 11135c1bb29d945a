"""SUNDIALS' messages: kept from the terminal, and read for when and why it failed.

CVODES and IDAS (inside CasADi) print their errors; the compiled integration
captures them (`captured_stderr`), takes the time of a failure from them
(`failure_time`) and reports the solver's own words (`solver_message`).
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import tempfile
from collections.abc import Iterator

__all__ = ["captured_stderr", "failure_time", "solver_message"]


@contextlib.contextmanager
def captured_stderr() -> Iterator[list[str]]:
    """SUNDIALS' errors, kept from the terminal and given to the caller (the lines are
    in the list after the block).

    CasADi writes them to Python's ``sys.stderr``, which is not file descriptor 2
    in a notebook or a pytest-xdist worker (there the failure time was lost and
    the block stepping bisected, 24 s for one failing attempt on the rider); what
    C code writes to the descriptor itself is captured as well."""
    lines: list[str] = []
    text = io.StringIO()
    try:
        saved = os.dup(2)
    except OSError:  # no file descriptor 2 (an embedded interpreter): Python's stream only
        with contextlib.redirect_stderr(text):
            yield lines
        lines.extend(text.getvalue().splitlines())
        return
    with tempfile.TemporaryFile(mode="w+b") as sink:
        os.dup2(sink.fileno(), 2)
        try:
            with contextlib.redirect_stderr(text):
                yield lines
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            lines.extend(sink.read(100_000).decode("utf-8", "replace").splitlines())
            lines.extend(text.getvalue().splitlines())


_FAILED_AT = re.compile(r"At t\s*=\s*([-+0-9.eE]+)")


def failure_time(lines: list[str]) -> float | None:
    """The earliest time at which SUNDIALS said it failed, in the lines it printed."""
    times = [float(m.group(1)) for line in lines for m in [_FAILED_AT.search(line)] if m]
    return min(times) if times else None


def solver_message(exc: Exception) -> str:
    """What went wrong, in SUNDIALS' words, from the error CasADi raised."""
    text = str(exc)
    for marker in ("returned ", "Error in"):
        if marker in text:
            tail = text.rsplit(marker, 1)[-1].strip()
            return tail.split(". Consult")[0].strip().strip('"') if marker == "returned " \
                else text.splitlines()[-1].strip()
    return text.splitlines()[-1].strip() if text else type(exc).__name__
