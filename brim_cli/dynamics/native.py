"""CasADi functions compiled to C, where it pays for itself.

`compiled_function` takes a ``casadi.Function`` (a state derivative, a
mapped one, a Jacobian) and returns an equivalent one: the native library when
it is in the cache or worth building, else the function it was given, which
CasADi's virtual machine evaluates.

How a library is made: the C code (``casadi.CodeGenerator``) is written into a
temporary folder inside the cache, compiled with the system compiler
(``$CC``, else ``cc``, ``gcc`` or ``clang`` on the ``PATH``) as
``-shared -fPIC`` with `FLAGS`, and the library is renamed into
``<cache>/native/<key>/<name>.so``, the `brim_cli.store.NATIVE` store
(atomically; concurrent builders do not see half a file). Nothing is ever
written into the current folder (CasADi's own ``jit`` option would). The key
hashes the function's serialized form, CasADi's version, the compiler's
identity and the flags, so a changed model or tool never loads an old library.
Loading uses ``casadi.external``.

When a library is built (the rule)
-----------------------------------
Measured on this project's 2-core machine (see ``benchmarks/bench_numeric.py``):
gcc ``-O1`` compiles the Whipple state derivative mapped over 1000 states
(5 650 instructions) in 1.2 s and the tutorial bicycle-rider's (31 400) in
9 s; ``-O2`` takes 10-25 % longer for no measurable speed, so `FLAGS` is
``-O1`` (``-O3 -march=native -ffast-math`` is 25 % faster on the Whipple but
ties the library to the CPU and changes rounding). Batched, native code costs
4.4 us per Whipple state against 47 us in the VM, 19 us per bicycle-rider
state against 214 us; called one state at a time from Python the gain is
smaller (each call costs 35-57 us of overhead). Hence:

1. ``BRIM_NATIVE=0`` (or ``off``/``false``/``no``): never; the VM always.
2. A library already in the cache is always used (it costs nothing).
3. ``build=True`` or ``BRIM_NATIVE=1``: build now (``brim`` commands that run
   long loops may ask for it).
4. Otherwise a library is built only when ``evaluations`` is given and the
   estimated saving ``evaluations * (VM time per call - call overhead) *
   (1 - 1/SPEEDUP)`` exceeds the estimated compile time
   (`estimated_compile_seconds`, from the function's instruction count): an
   ``eig`` sweep (a few hundred calls) or a short simulation never qualifies,
   an optimization or a long batch does.
5. `build_in_background` starts the compiler in its own session and returns at
   once; the library is in the cache for the next run (the process may exit
   before the compiler does). A simulation's ODE is built so with `QUICK_FLAGS`
   (``-O0``): for the tutorial bicycle-rider gcc then takes 1.2 s of CPU instead
   of 6.3 s, which the cold run that starts it shares its two cores with, and
   2.5 s inside CVODES take 0.18 s instead of 0.08 s (0.6 s in the VM; measured
   in one process). The optimizer's functions, evaluated thousands of times,
   keep `FLAGS`.

No compiler, a failed compile or one that exceeds ``$BRIM_NATIVE_TIMEOUT``
seconds (default 300) falls back to the VM with one line on stderr saying why.

Examples
--------
>>> import casadi
>>> from brim_cli.dynamics import native
>>> x = casadi.SX.sym("x")
>>> f = casadi.Function("square", [x], [x * x])
>>> native.compiled_function(f) is f  # not cached, not worth building
True
"""

from __future__ import annotations

import hashlib
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from brim_cli.store import NATIVE, scratch_folder

__all__ = ["FLAGS", "QUICK_FLAGS", "NativeError", "build_in_background", "compile_function",
           "compiled_function", "compiler", "enabled", "estimated_compile_seconds",
           "library_path", "native_folder"]

FLAGS = ("-O1",)
QUICK_FLAGS = ("-O0",)  # background builds of a simulation's ODE (see the rule, 5.)
SPEEDUP = 10.0  # native against the VM, the work of a call (measured 10-11x batched)
_CALL_OVERHEAD = 40e-6  # seconds of every call from Python, native or not
# gcc -O1 on CasADi's generated C: seconds = _COMPILE_BASE + instructions * _COMPILE_RATE
_COMPILE_BASE, _COMPILE_RATE = 0.5, 2.7e-4

_FALSE = ("0", "off", "false", "no")
_TRUE = ("1", "on", "true", "yes", "always")
_NOTED: set[str] = set()
_SCRATCH = ".build-"  # the prefix of a compiler's scratch folder (see _build_under_way)
_KEYS: dict[int, tuple[Any, str]] = {}


class NativeError(RuntimeError):
    """C code could not be generated, compiled or loaded (the message says why)."""


def enabled() -> bool:
    """False when ``$BRIM_NATIVE`` turns native code off."""
    return os.environ.get("BRIM_NATIVE", "").strip().lower() not in _FALSE


def _forced() -> bool:
    return os.environ.get("BRIM_NATIVE", "").strip().lower() in _TRUE


def compiler() -> list[str] | None:
    """The C compiler command: ``$CC`` (split like a shell would), else cc, gcc, clang."""
    given = os.environ.get("CC", "").strip()
    if given:
        words = shlex.split(given)
        return words if shutil.which(words[0]) else None
    for name in ("cc", "gcc", "clang"):
        found = shutil.which(name)
        if found:
            return [found]
    return None


_IDENTITY: dict[tuple[str, ...], str] = {}


def _compiler_identity(command: list[str]) -> str:
    key = tuple(command)
    if key not in _IDENTITY:
        try:
            out = subprocess.run([*command, "--version"], capture_output=True, text=True,
                                 timeout=30).stdout.splitlines()
        except (OSError, subprocess.SubprocessError):
            out = []
        _IDENTITY[key] = " ".join(command) + " | " + (out[0] if out else "?")
    return _IDENTITY[key]


def native_folder() -> Path:
    """``<cache>/native``: the folder of the `brim_cli.store.NATIVE` store."""
    return NATIVE.folder()


def _key(function: Any, command: list[str], flags: tuple[str, ...]) -> str:
    import casadi

    memo = _KEYS.get(id(function))
    if memo is not None and memo[0] is function:
        serialized_hash = memo[1]
    else:
        serialized_hash = hashlib.sha256(function.serialize().encode()).hexdigest()
        _KEYS[id(function)] = (function, serialized_hash)
    text = "\n".join([serialized_hash, casadi.__version__, _compiler_identity(command),
                      " ".join(flags), sys.platform])
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def library_path(function: Any, flags: tuple[str, ...] = FLAGS) -> Path | None:
    """Where the library of ``function`` is (or would be) cached; None without a compiler."""
    command = compiler()
    if command is None:
        return None
    return NATIVE.path(key=_key(function, command, flags), name=function.name())


def estimated_compile_seconds(function: Any) -> float:
    """gcc -O1 time for ``function``'s C code, from its instruction count."""
    return _COMPILE_BASE + _COMPILE_RATE * _instructions(function)


def _instructions(function: Any) -> int:
    try:
        return int(function.n_instructions())
    except RuntimeError:  # a Map or an External: count the function inside
        try:
            inner = function.info().get("f")
            count = int(inner.n_instructions()) if inner is not None else 10_000
        except (RuntimeError, AttributeError):
            count = 10_000
        return count


def _note(reason: str, say: Callable[[str], None] | None) -> None:
    if reason in _NOTED:
        return
    _NOTED.add(reason)
    (say or (lambda text: print(text, file=sys.stderr)))(
        f"native code: {reason}; using CasADi's virtual machine")


def _load(function: Any, path: Path) -> Any:
    import casadi

    # the library has no derivative code: where a solver asks for one (a Newton
    # iteration's Jacobian) CasADi takes finite differences of the native function
    return casadi.external(function.name(), str(path), {"enable_fd": True})


def _generate(function: Any, folder: Path) -> Path:
    import casadi

    base = "brim_native"
    generator = casadi.CodeGenerator(base + ".c", {"with_header": False})
    generator.add(function)
    generator.generate(str(folder) + os.sep)
    return folder / (base + ".c")


def _command(command: list[str], flags: tuple[str, ...], source: Path, target: Path
             ) -> list[str]:
    return [*command, *flags, "-shared", "-fPIC", "-o", str(target), str(source), "-lm"]


def compile_function(function: Any, *, flags: tuple[str, ...] = FLAGS,
                     timeout: float | None = None) -> Any:
    """Build (or load from the cache) the native library of ``function``.

    Raises
    ------
    NativeError
        No compiler, the compiler failed or timed out, or the library does not load.
    """
    command = compiler()
    if command is None:
        raise NativeError("no C compiler found (install gcc or set $CC)")
    path = library_path(function, flags)
    if path.is_file():
        return _load(function, path)
    if timeout is None:
        timeout = float(os.environ.get("BRIM_NATIVE_TIMEOUT", "300"))
    with scratch_folder(path.parent, _SCRATCH) as scratch:
        source = _generate(function, scratch)
        partial = scratch / path.name
        try:
            done = subprocess.run(_command(command, flags, source, partial), cwd=scratch,
                                  capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            raise NativeError(f"the C compiler took more than {timeout:g} s "
                              "(set $BRIM_NATIVE_TIMEOUT)") from None
        except OSError as exc:
            raise NativeError(f"cannot run the C compiler {command[0]}: {exc}") from None
        if done.returncode != 0:
            last = (done.stderr.strip().splitlines() or ["no message"])[-1]
            raise NativeError(f"the C compiler failed ({last})")
        os.replace(partial, path)
    try:
        return _load(function, path)
    except RuntimeError as exc:
        raise NativeError(f"the compiled library does not load: {exc}") from None


def build_in_background(function: Any, *, flags: tuple[str, ...] = FLAGS) -> bool:
    """Start compiling ``function`` in a session of its own; True when started.

    The compiler outlives this process if need be; its library appears in the
    cache, atomically, for the next `compiled_function` call or run.
    """
    command = compiler()
    if not enabled() or command is None:
        return False
    path = library_path(function, flags)
    if path.is_file() or _build_under_way(path.parent):
        return False
    path.parent.mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(dir=path.parent, prefix=_SCRATCH))
    source = _generate(function, scratch)
    partial = scratch / path.name
    script = (f"{shlex.join(_command(command, flags, source, partial))} "
              f"&& mv -f {shlex.quote(str(partial))} {shlex.quote(str(path))}; "
              f"rm -rf {shlex.quote(str(scratch))}")
    subprocess.Popen(["sh", "-c", script], cwd=scratch, stdin=subprocess.DEVNULL,
                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                     start_new_session=True)
    return True


def _build_under_way(folder: Path) -> bool:
    """Whether another process is compiling into ``folder`` (its scratch folder is there
    and younger than the compiler's time limit): a second run started while the
    first one's compiler works does not start a second compiler beside it."""
    limit = float(os.environ.get("BRIM_NATIVE_TIMEOUT", "300"))
    try:
        return any(time.time() - entry.stat().st_mtime < limit
                   for entry in folder.glob(_SCRATCH + "*"))
    except OSError:
        return False


def _vm_seconds_per_call(function: Any) -> float:
    import numpy as np

    arguments = [np.zeros(function.size_in(i)) for i in range(function.n_in())]
    start = time.perf_counter()
    function(*arguments)
    return time.perf_counter() - start


def compiled_function(function: Any, *, evaluations: float | None = None,
                      build: bool | None = None, flags: tuple[str, ...] = FLAGS,
                      progress: Callable[[str], None] | None = None) -> Any:
    """The native form of ``function`` when cached or worth building, else ``function``.

    ``evaluations`` is how many times the caller expects to evaluate it (for
    the rule in the module docstring); ``build=True`` builds regardless,
    ``build=False`` only loads a cached library. ``progress`` receives the
    one-line notes (default: stderr).
    """
    if not enabled():
        return function
    command = compiler()
    if command is None:
        if build or _forced():
            _note("no C compiler found (install gcc or set $CC)", progress)
        return function
    path = library_path(function, flags)
    if path.is_file():
        try:
            return _load(function, path)
        except RuntimeError:
            path.unlink(missing_ok=True)  # damaged: rebuilt below if wanted
    if build is None:
        build = _forced()
        if not build and evaluations:
            work = max(_vm_seconds_per_call(function) - _CALL_OVERHEAD, 0.0)
            saving = evaluations * work * (1 - 1 / SPEEDUP)
            build = saving > estimated_compile_seconds(function)
    if not build:
        return function
    start = time.perf_counter()
    try:
        compiled = compile_function(function, flags=flags)
    except NativeError as exc:
        _note(str(exc), progress)
        return function
    (progress or (lambda text: print(text, file=sys.stderr)))(
        f"native code: compiled {function.name()} in {time.perf_counter() - start:.1f} s "
        f"(cached in {path.parent})")
    return compiled
