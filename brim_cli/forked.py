"""Work done beside the main process by a forked copy of it.

The machine this tool is made for has two cores, and most of a cold run is one
of them doing sympy. Independent pieces of a run (the plots beside the
animation, the exported equations beside the numeric code, loading a measured
bicycle beside building the model, the bias of the equations beside their
partial velocities) are given to a forked child: it starts with everything the
parent has in memory, does its piece and sends the result back (pickled)
through a pipe. `start` returns None where there is nothing to gain or no safe
way to fork (no ``os.fork``, one core, other threads running, ``BRIM_FORK=0``),
and the caller then does the piece itself: a forked piece is an optimization,
never a different result.

Examples
--------
>>> from brim_cli import forked
>>> job = forked.start(lambda: sum(range(10)))
>>> (job.join() if job is not None else sum(range(10)))
45
"""

from __future__ import annotations

import os
import pickle
from collections.abc import Callable
from typing import Any

__all__ = ["Job", "result", "start"]


def available() -> bool:
    """Whether pieces of work may go to forked children here."""
    if os.environ.get("BRIM_FORK", "1").strip().lower() in ("0", "off", "false", "no"):
        return False
    import threading

    # forking a process with other threads (a notebook's kernel) can leave the child
    # waiting on a lock one of them held
    return hasattr(os, "fork") and (os.cpu_count() or 1) >= 2 and \
        threading.active_count() == 1


def start(work: Callable[[], Any], *, quiet: bool = False) -> Job | None:
    """Run ``work()`` in a forked child; None where that is not available.

    ``quiet`` sends the child's stdout to /dev/null (bicycleparameters prints).
    """
    if not available():
        return None
    try:
        return Job(work, quiet)
    except OSError:
        return None


def result(job: Job | None) -> Any:
    """``job``'s result; None when there is no job or it failed (the caller then does
    the work itself, where a failure shows as itself). KeyboardInterrupt passes."""
    if job is None:
        return None
    try:
        return job.join()
    except RuntimeError:
        return None


class Job:
    """A forked child doing ``work()``; `join` returns its result or raises its error."""

    def __init__(self, work: Callable[[], Any], quiet: bool = False) -> None:
        read, write = os.pipe()
        self.pid: int | None = os.fork()
        if self.pid == 0:  # the child: work, report through the pipe, and leave at once
            os.close(read)
            try:
                if quiet:
                    null = os.open(os.devnull, os.O_WRONLY)
                    os.dup2(null, 1)
                report = ("result", work())
            except BaseException as exc:  # noqa: BLE001 - reported to the parent
                report = ("error", type(exc).__name__, str(exc))
            try:
                try:
                    data = pickle.dumps(report)
                except Exception as exc:  # noqa: BLE001 - an unpicklable result
                    data = pickle.dumps(("error", type(exc).__name__, str(exc)))
                view = memoryview(data)
                while view:
                    view = view[os.write(write, view):]
            finally:
                os._exit(0)
        os.close(write)
        self._read = read

    def join(self) -> Any:
        """Wait for the child; its result, or its error raised here (KeyboardInterrupt
        as itself, anything else as a RuntimeError subclass of the same name)."""
        chunks = []
        while chunk := os.read(self._read, 1 << 16):
            chunks.append(chunk)
        os.close(self._read)
        _, status = os.waitpid(self.pid, 0)
        self.pid = None
        try:
            report = pickle.loads(b"".join(chunks))
        except Exception:  # noqa: BLE001 - the child died before it reported
            raise RuntimeError(f"the forked process stopped (status {status})") from None
        if report[0] == "result":
            return report[1]
        if report[1] == "KeyboardInterrupt":
            raise KeyboardInterrupt
        raise type(report[1], (RuntimeError,), {})(report[2])

    def stop(self) -> None:
        """End the child if it is still there (the parent failed or was interrupted)."""
        import signal

        if self.pid is not None:
            try:
                os.kill(self.pid, signal.SIGKILL)
                os.waitpid(self.pid, 0)
            except OSError:
                pass
            os.close(self._read)
            self.pid = None
