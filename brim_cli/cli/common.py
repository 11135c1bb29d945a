"""What every ``brim`` command shares: the typer app, errors and exit codes, outputs.

The command modules (`main`, `check`, `linear`, `sweep`) import from here and
register on `app`; nothing here imports a command module, so there is no import
circle.

Global options (the app's callback, before the command): ``--version``,
``--quiet`` (no progress or informational lines on stderr; errors still),
``--verbose`` (more detail: timings, cache hits and misses, the stores read) and
``--debug``. Every command says what it does through `progress` and `detail`, so
one switch works for all of them.

Exit codes: 0 success, 1 findings (an invalid model, a regression mismatch, a
fallen bicycle), 2 usage, configuration or I/O error, or a run that cannot start
or whose solver fails, 130 interrupted (Ctrl-C), 141 the reader of stdout went
away.

Outputs. A command writes the outputs of a run into a fresh scratch folder beside
the output folder (`StagedOutputs`) and moves them into place, one atomic rename
per file, only once the run has produced all of them; a run that fails or is
interrupted before then leaves an earlier folder's files untouched, and the
scratch folder is removed.
"""

from __future__ import annotations

import contextlib
import errno
import functools
import math
import os
import shutil
import stat
import sys
import tempfile
import time
from pathlib import Path
from typing import Annotated, Any

import typer

__all__ = ["Findings", "MetadataJson", "NoAnimation", "NoCache", "NoPlots",
           "SimulationStopped", "StagedOutputs", "UsageError", "app",
           "check_input_file", "check_output_folder", "detail", "file_problems", "finite",
           "handle_errors", "load_and_build", "open_model", "parse_speeds", "progress",
           "progress_bars", "read_file", "throwaway_cache", "write_outputs"]

app = typer.Typer(
    name="brim", help="Symbolic bicycle-rider models: equations of motion, stability.",
    no_args_is_help=True, pretty_exceptions_show_locals=False)

STATE = {"debug": False, "quiet": False, "verbose": False}

# Options that several commands share, declared once (their --help is the same everywhere).
NoCache = Annotated[bool, typer.Option(
    "--no-cache", help="Derive the equations again; read and write nothing of the cache.")]
NoAnimation = Annotated[bool, typer.Option("--no-animation", help="Skip the 3D animation.")]
NoPlots = Annotated[bool, typer.Option("--no-plots", help="Skip the PNG plots.")]
MetadataJson = Annotated[bool, typer.Option("--json", help="Print the metadata as JSON.")]


def _version(value: bool) -> None:
    if value:
        from importlib.metadata import PackageNotFoundError, version

        try:
            number = version("brim_cli")
        except PackageNotFoundError:  # pragma: no cover - run from a tree not installed
            number = "unknown (brim_cli is not installed)"
        print(f"brim {number}")
        raise typer.Exit(0)


@app.callback()
def _options(
    version: Annotated[bool, typer.Option(
        "--version", "-V", callback=_version, is_eager=True,
        help="Print the version of brim and exit.")] = False,
    quiet: Annotated[bool, typer.Option(
        "--quiet", "-q", help="No progress or informational lines on stderr (errors are "
        "still printed).")] = False,
    verbose: Annotated[bool, typer.Option(
        "--verbose", "-v", help="More detail on stderr: timings, cache hits and misses, "
        "the stores read.")] = False,
    debug: Annotated[bool, typer.Option(
        "--debug", help="Show tracebacks of errors.")] = False,
) -> None:
    if quiet and verbose:
        raise typer.BadParameter("give --quiet or --verbose, not both",
                                 param_hint="'--quiet' / '--verbose'")
    STATE.update(debug=debug, quiet=quiet, verbose=verbose)


class UsageError(Exception):
    """Bad arguments or input data, or a run that cannot start (exit code 2)."""


class Findings(Exception):
    """The input is invalid (exit code 1); the diagnostics were printed."""


class SimulationStopped(Exception):
    """The simulation stopped early (exit code 1 for a fall, 2 for a solver failure)."""

    def __init__(self, message: str, code: int) -> None:
        super().__init__(message)
        self.code = code


def _quiet_stdout() -> None:
    # The reader went away (brim ... | head): later writes and the flush at exit go nowhere.
    try:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    except (OSError, ValueError):  # pragma: no cover - stdout without a descriptor
        pass


def _say(message: str) -> None:
    # An error message on stderr; a closed stderr (brim ... 2>&1 | head) is not an error.
    try:
        print(message, file=sys.stderr, flush=True)
    except (BrokenPipeError, ValueError):
        pass


def handle_errors(command: Any) -> Any:
    """Turn errors into a message and an exit code (a traceback only with --debug)."""

    @functools.wraps(command)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        from brim_cli import limits

        name = command.__name__.replace("_", "-")
        start = time.perf_counter()
        try:
            # a command's --max-* options last that command only; --no-cache (a
            # command's no_cache option) runs it with a cache that is thrown away
            with limits.raised(), (throwaway_cache() if kwargs.get("no_cache")
                                   else contextlib.nullcontext()):
                result = command(*args, **kwargs)
            detail(f"brim {name}: done in {time.perf_counter() - start:.2f} s")
            return result
        except UsageError as exc:
            if STATE["debug"]:
                raise
            _say(f"brim {name}: error: {exc}")
            raise typer.Exit(2) from None
        except Findings as exc:
            _say(f"brim {name}: {exc}")
            raise typer.Exit(1) from None
        except SimulationStopped as exc:
            _say(f"brim {name}: {exc}")
            raise typer.Exit(exc.code) from None
        except (typer.Exit, typer.Abort):
            raise
        except KeyboardInterrupt:
            _say(f"brim {name}: interrupted; no output of this run was written")
            raise typer.Exit(130) from None
        except BrokenPipeError:
            _quiet_stdout()
            raise typer.Exit(141) from None
        except RecursionError:
            if STATE["debug"]:
                raise
            _say(f"brim {name}: error: the input is nested too deeply to process")
            raise typer.Exit(2) from None
        except MemoryError:
            _say(f"brim {name}: error: out of memory; the input asks for too much")
            raise typer.Exit(2) from None
        except Exception as exc:
            from brim_cli import interrupts

            if interrupts.pending():  # an interrupt that CasADi turned into another error
                _say(f"brim {name}: interrupted; no output of this run was written")
                raise typer.Exit(130) from None
            if STATE["debug"]:
                raise
            _say(f"brim {name}: internal error: {type(exc).__name__}: {exc} (for the "
                 f"traceback run: brim --debug {name} ...)")
            raise typer.Exit(1) from None

    return wrapper


def progress(message: str) -> None:
    """A progress or informational line on stderr (none with ``--quiet``).

    Errors are not progress: they go through `handle_errors` and are always
    printed.
    """
    if STATE["quiet"]:
        return
    try:
        print(message, file=sys.stderr, flush=True)
    except (BrokenPipeError, ValueError):  # stderr closed; progress is not essential
        pass


def detail(message: str) -> None:
    """A line of detail on stderr, shown only with ``--verbose`` (timings, cache hits
    and misses, the stores read)."""
    if STATE["verbose"]:
        progress(message)


def progress_bars() -> bool:
    """Whether to draw rich progress bars (not with ``--quiet``); pass ``disable=not
    progress_bars()`` to `rich.progress.Progress`."""
    return not STATE["quiet"]


@contextlib.contextmanager
def throwaway_cache():
    """Run with a fresh, empty cache folder that is removed afterwards (``--no-cache``).

    Every store (derivations, prepared records, parameter values, CasADi functions,
    native libraries) then reads nothing of the user's cache and writes nothing into
    it, also in worker processes, which inherit ``$BRIM_CACHE_DIR``.
    """
    previous = {name: os.environ.get(name) for name in ("BRIM_CACHE_DIR",
                                                        "BRIM_NO_PREPARED")}
    folder = tempfile.mkdtemp(prefix="brim-no-cache-")
    os.environ["BRIM_CACHE_DIR"] = folder
    os.environ["BRIM_NO_PREPARED"] = "1"
    detail(f"--no-cache: a throwaway cache in {folder}")
    try:
        yield Path(folder)
    finally:
        for name, value in previous.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value
        shutil.rmtree(folder, ignore_errors=True)


# Numbers from the command line ---------------------------------------------------------
def finite(value: float | None, option: str, *, positive: bool = False,
           minimum: float | None = None, unit: str = "") -> float | None:
    """``value`` if it is a finite number (and positive, or at least ``minimum``).

    ``unit`` says what the number counts ("seconds", "m/s") in the message.
    """
    if value is None:
        return None
    of = f" of {unit}" if unit else ""
    if not math.isfinite(value):
        raise UsageError(f"{option} must be a finite number{of}, not {value}")
    if positive and not value > 0:
        raise UsageError(f"{option} must be a positive number{of}, not {value:g}")
    if minimum is not None and value < minimum:
        raise UsageError(f"{option} must be at least {minimum:g}{of}, not {value:g}")
    return value


def parse_speeds(text: str, option: str = "--speeds", limit: int | None = None
                 ) -> list[float]:
    """Speeds from ``start:stop:step`` (stop included) or a comma-separated list."""
    from brim_cli.speeds import parse_speeds as parse

    try:
        return parse(text, limit=limit)
    except ValueError as exc:
        raise UsageError(f"{option} {exc}") from None


# Files ---------------------------------------------------------------------------------
def check_input_file(path: str, what: str = "model file") -> None:
    """Refuse, before reading, a path that is not a regular file (a folder, a FIFO)."""
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        raise UsageError(f"{path}: cannot read: no such file") from None
    except OSError as exc:
        raise UsageError(f"{path}: cannot read: {exc.strerror or exc}") from None
    except ValueError:  # a NUL byte in the name
        raise UsageError(f"{path!r}: not a file name (it holds a NUL byte)") from None
    if stat.S_ISDIR(mode):
        raise UsageError(f"{path}: is a folder, not a {what}")
    if not stat.S_ISREG(mode):
        raise UsageError(f"{path}: is not a regular file (a pipe or a device); give a {what}")


def load_and_build(path: str, with_parameters: bool = True):
    """Validate a model file and build its model (`brim_cli.pipeline.build`); problems
    as `UsageError` (unreadable) or `Findings` (every problem of the file printed)."""
    from brim_cli.pipeline import build

    check_input_file(path)
    with file_problems(path):
        return build(path, with_parameters=with_parameters)


def open_model(file: Any, need: str = "symbolic", *, use_cache: bool = True):
    """A model file's `ModelArtifact` (`brim_cli.pipeline.open_model`; ``file`` a path, or
    a `read_file` result), with progress on stderr; problems as in `load_and_build`."""
    from brim_cli.pipeline import open_model as open_

    if isinstance(file, str):
        check_input_file(file)  # a read_file result was checked when it was read
    path = file if isinstance(file, str) else str(file.path)
    with file_problems(path):
        return open_(file, need=need, use_cache=use_cache, progress=progress, detail=detail)


def read_file(path: str):
    """Read a model file and resolve its includes, not yet validated (see
    `brim_cli.model_files.loader.read_model_file`); problems as in `load_and_build`."""
    from brim_cli.model_files.loader import read_model_file

    check_input_file(path)
    with file_problems(path):
        return read_model_file(path)


@contextlib.contextmanager
def file_problems(path: str):
    from brim_cli.model_files.sources import FileError

    try:
        yield
    except FileNotFoundError:
        raise UsageError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise UsageError(f"{path}: is a folder, not a model file") from None
    except OSError as exc:
        raise UsageError(f"{path}: cannot read: {exc.strerror or exc}") from None
    except FileError as exc:
        for diagnostic in exc.diagnostics:
            print(diagnostic)
        raise Findings(f"{path}: {len(exc.diagnostics)} problem(s)") from None


def _nearest_existing(path: Path) -> Path:
    return next((p for p in [path, *path.parents] if p.exists()), Path("."))


def check_output_folder(folder: str, *, option: str = "--output",
                        inputs: tuple[str, ...] = ()) -> None:
    """Fail before slow work if ``folder`` cannot hold the outputs.

    ``inputs`` are the files the command reads; an output folder that is one of
    them (or a file under one) is refused.
    """
    if not folder or "\0" in folder:
        raise UsageError(f"{option}: give a folder name")
    path = Path(folder)
    for given in inputs:
        try:
            if path.exists() and Path(given).exists() and path.samefile(given):
                raise UsageError(f"{option} {folder} is the input file {given}; give a folder "
                                 "for the outputs")
        except OSError:
            pass
    try:
        is_dir = path.is_dir()
        exists = path.exists() or path.is_symlink()
    except OSError as exc:
        raise UsageError(f"{option} {folder}: {exc.strerror or exc}") from None
    if exists and not is_dir:
        kind = "a file" if path.is_file() else "not a folder (a device, a pipe or a " \
                                               "broken link)"
        raise UsageError(f"the output folder {folder} is {kind}; give a folder "
                         f"({option})")
    if is_dir and not os.access(path, os.W_OK | os.X_OK):
        raise UsageError(f"cannot write in the output folder {folder}; choose another "
                         f"({option})")
    existing = _nearest_existing(path)
    if not existing.is_dir():
        raise UsageError(f"the output folder {folder} is under {existing}, which is a file, "
                         f"not a folder ({option})")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise UsageError(f"cannot write in {existing}; choose another output folder "
                         f"({option})")
    # Permissions do not tell everything (root, read-only or virtual file systems such
    # as /proc): make and remove an empty folder where the outputs' scratch folder goes.
    probe_in = path if is_dir else existing
    try:
        os.rmdir(tempfile.mkdtemp(dir=probe_in, prefix=".brim-probe-"))
    except OSError as exc:
        raise UsageError(f"cannot write the output folder {folder} (in {probe_in}: "
                         f"{exc.strerror or exc}); choose another ({option})") from None


class StagedOutputs:
    """The outputs of one run: made in a scratch folder, moved into place at `commit`.

    The scratch folder is beside the output folder (in its parent, or in the
    nearest folder that exists), so a run that fails never creates or touches
    the output folder; only where that is not writable is it a hidden folder
    inside the output folder. `commit` creates the output folder and moves each
    file in with one rename (atomic per file). Leaving the ``with`` block
    removes the scratch folder and whatever was not committed.

    Examples
    --------
    >>> with StagedOutputs("results") as outputs:  # doctest: +SKIP
    ...     outputs.add("trajectory.csv", text)
    ...     written = outputs.commit()
    """

    def __init__(self, folder: str | Path, option: str = "--output", *,
                 inside: bool = False) -> None:
        self.target = Path(folder)
        self.option = option
        self.inside = inside  # scratch inside an existing folder (single files beside others)
        self._scratch: Path | None = None
        self._names: list[str] = []

    @property
    def scratch(self) -> Path:
        """The scratch folder (made on first use)."""
        if self._scratch is None:
            beside = _nearest_existing(self.target.parent if not self.target.exists()
                                       else self.target.resolve().parent)
            places = [beside, self.target] if self.target.is_dir() else [beside]
            if self.inside:
                places.reverse()
            for place in places:
                if os.access(place, os.W_OK | os.X_OK):
                    try:
                        self._scratch = Path(tempfile.mkdtemp(
                            dir=place, prefix=f".{self.target.name or 'brim'}.partial-"))
                        break
                    except OSError:
                        continue
            else:
                raise UsageError(f"cannot write beside or in the output folder "
                                 f"{self.target} ({self.option})")
        return self._scratch

    def path(self, name: str) -> Path:
        """Where to make the file ``name`` (registered for `commit`)."""
        if name not in self._names:
            self._names.append(name)
        return self.scratch / name

    def add(self, name: str, content: str | bytes) -> None:
        """Write one output (text or bytes) into the scratch folder."""
        path = self.path(name)
        try:
            if isinstance(content, bytes):
                path.write_bytes(content)
            else:
                path.write_text(content, encoding="utf-8")
        except OSError as exc:
            raise UsageError(f"cannot write the outputs ({name}) beside {self.target}: "
                             f"{exc.strerror or exc}; nothing was written to "
                             f"{self.target}") from None

    def forget(self, name: str) -> None:
        """Do not commit ``name`` (an output that could not be made)."""
        if name in self._names:
            self._names.remove(name)

    def commit(self, names: list[str] | None = None) -> list[str]:
        """Move the outputs (those made, or ``names``) into the output folder."""
        from brim_cli import interrupts

        interrupts.raise_if_pending()  # an interrupt swallowed on the way: commit nothing
        try:
            self.target.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UsageError(f"cannot create the output folder {self.target}: "
                             f"{exc.strerror or exc} ({self.option})") from None
        from brim_cli.store import default_file_mode, write_with  # not at start-up (hashlib)

        mode = default_file_mode()
        names = [n for n in (self._names if names is None else names)
                 if (self.scratch / n).exists()]
        for name in names:  # all checked before any is moved: all are replaced, or none
            destination = self.target / name
            if destination.is_dir() and not destination.is_symlink():
                raise UsageError(f"cannot write {destination}: a folder of that name is "
                                 f"there; nothing was written to {self.target}")
            if destination.exists() and not destination.is_file():
                # Never replace a device (/dev/null), a pipe or a socket by a file.
                raise UsageError(f"cannot write {destination}: it is not a regular file (a "
                                 "device, a pipe or a socket) and is left as it is; nothing "
                                 f"was written to {self.target}")
        written = []
        for name in names:
            source, destination = self.scratch / name, self.target / name
            try:
                os.chmod(source, mode)
                try:
                    os.replace(source, destination)
                except OSError as exc:
                    if exc.errno != errno.EXDEV:
                        raise
                    write_with(destination, functools.partial(shutil.copyfile, source),
                               mode=mode, parents=False)
            except OSError as exc:
                raise UsageError(f"cannot write {destination}: {exc.strerror or exc}"
                                 + (f" (written before it: {', '.join(written)})"
                                    if written else "")) from None
            written.append(str(destination))
        return written

    def discard(self) -> None:
        """Remove the scratch folder and what it holds."""
        if self._scratch is not None:
            shutil.rmtree(self._scratch, ignore_errors=True)
            self._scratch = None

    def __enter__(self) -> StagedOutputs:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.discard()


def write_outputs(folder: str, files: dict[str, str | bytes], option: str = "--output",
                  *, inside: bool = False) -> list[str]:
    """Write ``files`` (name -> content) into ``folder``: all made first, then moved in."""
    with StagedOutputs(folder, option, inside=inside) as outputs:
        for name, content in files.items():
            outputs.add(name, content)
        return outputs.commit()
