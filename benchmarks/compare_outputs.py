"""Every command's outputs for every bundled model file: one revision against another.

``run`` checks REV out into a detached git worktree in a temporary folder (removed
afterwards) and runs ``brim`` from it (``PYTHONPATH`` set to that worktree, the
python this script is started with, a fresh empty ``BRIM_CACHE_DIR``), writing for
each step DIR/<command>/<target>/ with ``argv`` (the command line), ``exit_code``,
``stdout``, ``stderr`` and, for commands with ``-o``, the folder ``output/``;
DIR/manifest.json records the revision, the python, the scratch folder and the wall
time of each step (it is not compared). ``diff`` compares two such trees.

The steps, in this order, with one cache for the whole run (so that the cached
routes are taken as a user meets them; the bad models have a cache of their own):

* for every file in models/ (YAML and TOML), sorted:
  ``validate``; for files with a ``simulation:`` section ``simulate -o`` twice,
  first with nothing of that file cached (``simulate-cold``: derives, unless an
  earlier file has the same equations, builds, records the file's prepared record),
  then again (``simulate-cached``: from the prepared record, the other route);
  ``derive -o`` (derived now for the files without a simulation, from the cache for
  the others); ``describe-symbols`` plain and ``--json``;
  ``eig --speeds 0:10:0.5 -o`` (every bundled file moves forward); ``check FILE``;
  for the benchmark bicycle files (``benchmark_*``) ``linearize --speed 5`` plain
  and ``--json``; for files with a ``sweep:`` section ``sweep -o`` with
  ``--workers 2`` and again into a new folder with ``--workers 0`` (in-process);
  ``optimize -o`` for paper_lane_change_1.yaml only;
* ``check models`` and ``check --json models`` (the folder of golden files),
  ``eig --bicycle Browser --rider Jason --speeds 0:10:0.5`` (plain and ``-o``),
  ``schema``, ``list-components`` plain and ``--json``;
* ``validate`` of every file in tests/bad_models/ in one command, plain and ``--json``
  (which gives each file's problems; ``--bad-models each`` runs one command per
  file instead, 170 processes, about 10 minutes more).

Skipped, and why: ``optimize`` of paper_lane_change_2..6 (10-20 s each cold, and
problem 1 already takes the whole route; the set would add about 2 minutes);
``optimize --replay``, ``plot-sweep`` and ``cache`` (not per model file; ``cache``
reports the machine's cache, which the redesign changes on purpose); ``--no-cache``
variants (the same derivation as the cold run). Everything else in the list above
runs: 152 steps, 944 files, 51 MB. The run of 6b87110 took 40 minutes on a 2-core
machine under a load of 5 to 8 (other test runs; a step's wall time was 2 to 6 times
its CPU time); about a quarter of it is ``simulate-cold``, and the steps on the
bicycle-rider files (``*rider*``, ``paper_lane_change_4..6``) take the
most. On an idle machine it should fit in the 25 minutes this was meant for; to
shorten it, select parts with ``--models`` and ``--steps`` (below).

Settings that make a run repeatable: ``BRIM_NATIVE=1`` (native code built before
each simulation: by default it is built only when a timing says it is worth it,
or in the background for the next run, so whether a run uses it depends on the
machine's load, and native and virtual-machine results may differ in the last
bits) and ``BRIM_NATIVE_BACKGROUND=0``; ``COLUMNS=80``, ``TZ=UTC``,
``MPLBACKEND=Agg``, ``TMPDIR`` inside the scratch folder; every other ``BRIM_*``
variable is removed. Commands run in the worktree with relative paths
(``models/x.yaml``, ``-o _outputs/...``, moved into DIR afterwards), so that the
paths they print are the same in every run.

``diff OLD NEW`` compares every file byte for byte, except what two runs of the
same revision do not repeat (the lists, each with its reason, are ``VOLATILE_KEYS``,
``VOLATILE_COLUMNS`` and ``TIMINGS`` below): the scratch folder's path (in the
cache paths of the progress lines) is replaced by ``<scratch>`` in every text file;
timings in stdout and stderr (``in 1.2 s``, ``(3.1 s)``, ``0.1 s to set up``) by
``<time>``; the wall-time fields of metadata.json, <name>_summary.json and a sweep's
point files and summary.csv are stripped and the rest of those files compared
exactly. PNG and GIF files are compared by bytes and reported separately. It prints
one line per differing file and a summary, and exits 1 if anything differs
(``--common``: only the steps present in both trees).

Run::

    python benchmarks/compare_outputs.py run --rev 6b87110 --out ../compare/6b87110
    python benchmarks/compare_outputs.py run --rev HEAD --out ../compare/new
    python benchmarks/compare_outputs.py diff ../compare/6b87110 ../compare/new

``--models GLOB`` and ``--steps GLOB`` (repeatable) run a part (e.g. ``--models
'rolling*' --steps 'validate' --steps 'simulate*'``); ``--bad-models none`` skips the
files of tests/bad_models/. A part gives the same outputs as the whole run only for
steps that do not depend on what earlier steps cached (validate, describe-symbols,
schema, list-components, the bad models).
"""

from __future__ import annotations

import argparse
import csv
import fnmatch
import io
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from dataclasses import dataclass
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
OUTPUT = "{output}"  # stands for the step's output folder in an argv
TIMEOUT = 1200.0  # seconds for one step; a step that takes longer is recorded as such
OPTIMIZED = ("paper_lane_change_1.yaml",)
# Environment variables that change what a run does; set or removed for every step.
FIXED_ENVIRONMENT = {"BRIM_NATIVE": "1", "BRIM_NATIVE_BACKGROUND": "0", "COLUMNS": "80",
                     "LINES": "25", "TZ": "UTC", "MPLBACKEND": "Agg",
                     "PYTHONDONTWRITEBYTECODE": "1"}
REMOVED_ENVIRONMENT = ("FORCE_COLOR", "NO_COLOR", "PY_COLORS", "CLICOLOR_FORCE", "TERM_PROGRAM")

# What differs between two runs of the same revision, and is stripped before comparing
# (found by running 6b87110 twice; every other byte was the same both times).
# Keys of JSON files, by a glob on the file's path in DIR; each value is replaced by
# "<stripped>" wherever the key occurs (its presence and place are still compared):
VOLATILE_KEYS = {
    # brim simulate: "wall_time_s" (simulation, outputs, form, numeric, restore);
    # brim optimize: "wall_times" (model, initial_guess, compile, ipopt, figures, ...)
    "*/metadata.json": ("wall_time_s", "wall_times"),
    # brim derive -o: <name>_summary.json, "timings_s" (form, numeric, restore)
    "derive/*_summary.json": ("timings_s",),
    # brim sweep: one file per point under points/, "wall_time_s" of the point
    "sweep*/points/*.json": ("wall_time_s",),
}
# Columns of CSV files, by a glob on the path (the column is dropped from every row):
VOLATILE_COLUMNS = {
    # brim sweep: summary.csv, the wall time of each point
    "sweep*/summary.csv": ("wall_time_s",),
}
# Timings in stdout and stderr, replaced by "<time>": the progress lines of every
# command ("defined ... (3.1 s)", "linearized at 21 speed(s) (2.2 s)", "evaluations
# in 0.3 s", "(0.1 s to set up)", "native code: compiled ... in 1.2 s"), brim check's
# "file: ok (4.1 s)", brim sweep's "computed now ... in 1.2 s" and brim optimize's
# "1.5 s in IPOPT".
_SECONDS = r"\d+(?:\.\d+)?(?:e[-+]?\d+)? ?(?:s|ms|us|min)\b"
TIMINGS = (
    re.compile(_SECONDS + r"(?= to set up| in IPOPT)"),
    re.compile(r"(?<=\bin )" + _SECONDS),
    re.compile(r"(?<=\()" + _SECONDS + r"(?=\))"),
)
_NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")
BINARY = (".png", ".gif")


@dataclass
class Step:
    """One ``brim`` command: its folder DIR/<command>/<target> and its arguments."""

    command: str
    target: str
    argv: list[str]
    cache: str = "main"  # the name of the cache folder it runs with

    @property
    def folder(self) -> str:
        return f"{self.command}/{self.target}"


def _sections(path: Path) -> set[str]:
    """The top-level keys of a model file (empty when it cannot be read)."""
    try:
        text = path.read_text()
        data = tomllib.loads(text) if path.suffix == ".toml" else yaml.safe_load(text)
    except Exception:  # noqa: BLE001 - a file brim rejects still gets its steps
        return set()
    return set(data) if isinstance(data, dict) else set()


def model_steps(tree: Path, name: str) -> list[Step]:
    """Every step of one file of models/, in the order they run."""
    file = f"models/{name}"
    sections = _sections(tree / file)
    steps = [Step("validate", name, ["validate", file])]
    if "simulation" in sections:
        steps += [Step("simulate-cold", name, ["simulate", file, "-o", OUTPUT]),
                  Step("simulate-cached", name, ["simulate", file, "-o", OUTPUT])]
    steps += [Step("derive", name, ["derive", file, "-o", OUTPUT]),
              Step("describe-symbols", name, ["describe-symbols", file]),
              Step("describe-symbols-json", name, ["describe-symbols", file, "--json"]),
              Step("eig", name, ["eig", file, "--speeds", "0:10:0.5", "-o", OUTPUT]),
              Step("check", name, ["check", file])]
    if name.startswith("benchmark_"):
        speed = ["linearize", file, "--speed", "5"]
        steps += [Step("linearize", name, speed),
                  Step("linearize-json", name, [*speed, "--json"])]
    if "sweep" in sections:
        steps += [Step("sweep", name, ["sweep", file, "-o", OUTPUT, "--workers", "2"]),
                  Step("sweep-in-process", name,
                       ["sweep", file, "-o", OUTPUT, "--workers", "0"])]
    if name in OPTIMIZED and "optimization" in sections:
        steps.append(Step("optimize", name, ["optimize", file, "-o", OUTPUT]))
    return steps


def all_steps(tree: Path, bad_models: str) -> list[Step]:
    """The steps of a whole run (module docstring), in order."""
    names = sorted(p.name for p in (tree / "models").iterdir()
                   if p.suffix in (".yaml", ".yml", ".toml") and p.is_file())
    steps = [step for name in names for step in model_steps(tree, name)]
    browser = ["eig", "--bicycle", "Browser", "--rider", "Jason", "--speeds", "0:10:0.5"]
    steps += [Step("check-folder", "models", ["check", "models"]),
              Step("check-folder-json", "models", ["check", "--json", "models"]),
              Step("eig-bundled", "Browser-Jason", browser),
              Step("eig-bundled-output", "Browser-Jason", [*browser, "-o", OUTPUT]),
              Step("schema", "-", ["schema"]),
              Step("list-components", "-", ["list-components"]),
              Step("list-components-json", "-", ["list-components", "--json"])]
    bad = [f"tests/bad_models/{p.name}" for p in sorted((tree / "tests" / "bad_models").iterdir())]
    if bad_models == "each":
        steps += [Step("validate-bad", Path(path).name, ["validate", path],
                       cache=f"bad/{Path(path).name}") for path in bad]
    elif bad_models == "together":
        steps += [Step("validate-bad", "all", ["validate", *bad], cache="bad"),
                  Step("validate-bad-json", "all", ["validate", "--json", *bad], cache="bad")]
    return steps


def _environment(tree: Path, cache: Path, scratch: Path) -> dict[str, str]:
    environment = {key: value for key, value in os.environ.items()
                   if not key.startswith("BRIM_") and key not in REMOVED_ENVIRONMENT}
    environment.update(FIXED_ENVIRONMENT, PYTHONPATH=str(tree), BRIM_CACHE_DIR=str(cache),
                       TMPDIR=str(scratch / "tmp"))
    return environment


def run_step(step: Step, tree: Path, scratch: Path, out: Path) -> tuple[float, float]:
    """Run one step in ``tree``; write its record into ``out``; returns its wall time
    and the CPU time of its processes (the command and any workers it waited for)."""
    folder = out / step.folder
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    relative = f"_outputs/{step.folder}/output"
    argv = [relative if word == OUTPUT else word for word in step.argv]
    (tree / relative).parent.mkdir(parents=True, exist_ok=True)
    cache = scratch / "cache" / step.cache
    cache.mkdir(parents=True, exist_ok=True)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    try:
        done = subprocess.run([sys.executable, "-m", "brim_cli", *argv], cwd=tree,
                              env=_environment(tree, cache, scratch), capture_output=True,
                              stdin=subprocess.DEVNULL, timeout=TIMEOUT)
        code, stdout, stderr = str(done.returncode), done.stdout, done.stderr
    except subprocess.TimeoutExpired as exc:
        code, stdout, stderr = f"timeout after {TIMEOUT:g} s", exc.stdout or b"", exc.stderr or b""
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    (folder / "argv").write_text("brim " + " ".join(argv) + "\n")
    (folder / "exit_code").write_text(code + "\n")
    (folder / "stdout").write_bytes(stdout)
    (folder / "stderr").write_bytes(stderr)
    if (tree / relative).exists():
        shutil.move(str(tree / relative), str(folder / "output"))
    return wall, cpu


def _selected(step: Step, models: list[str], steps: list[str]) -> bool:
    return ((not models or any(fnmatch.fnmatch(step.target, m) for m in models))
            and (not steps or any(fnmatch.fnmatch(step.command, s) for s in steps)))


def run(rev: str, out: Path, models: list[str], steps: list[str], bad_models: str) -> int:
    """Run every selected step of ``rev`` into ``out``; returns 0."""
    commit = subprocess.run(["git", "rev-parse", "--verify", f"{rev}^{{commit}}"], cwd=ROOT,
                            check=True, capture_output=True, text=True).stdout.strip()
    out.mkdir(parents=True, exist_ok=True)
    manifest: dict = {"rev": rev, "commit": commit, "python": sys.executable,
                      "environment": FIXED_ENVIRONMENT, "steps": {}}
    began = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="brim-compare-") as name:
        scratch = Path(name)
        (scratch / "tmp").mkdir()
        tree = scratch / "tree"
        subprocess.run(["git", "worktree", "add", "--detach", str(tree), commit], cwd=ROOT,
                       check=True, capture_output=True)
        manifest["scratch"] = str(scratch)
        try:
            chosen = [s for s in all_steps(tree, bad_models) if _selected(s, models, steps)]
            for number, step in enumerate(chosen, 1):
                wall, cpu = run_step(step, tree, scratch, out)
                code = (out / step.folder / "exit_code").read_text().strip()
                manifest["steps"][step.folder] = {"wall_s": round(wall, 2),
                                                  "cpu_s": round(cpu, 2), "exit_code": code}
                print(f"[{number}/{len(chosen)}] {step.folder}: exit {code} ({wall:.1f} s, "
                      f"CPU {cpu:.1f} s)", file=sys.stderr, flush=True)
        finally:
            manifest["wall_s"] = round(time.perf_counter() - began, 1)
            (out / "manifest.json").write_text(json.dumps(manifest, indent=2) + "\n")
            subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=ROOT,
                           capture_output=True)
    cpu = sum(step["cpu_s"] for step in manifest["steps"].values())
    print(f"{len(manifest['steps'])} steps of {commit[:10]} in {manifest['wall_s']:.0f} s "
          f"(CPU {cpu:.0f} s) into {out}", file=sys.stderr)
    return 0


# diff ---------------------------------------------------------------------------------
def _strip_keys(value, keys: tuple[str, ...]):
    """``value`` (parsed JSON) with the values of ``keys`` at any depth replaced."""
    if isinstance(value, dict):
        return {k: "<stripped>" if k in keys else _strip_keys(v, keys)
                for k, v in value.items()}
    if isinstance(value, list):
        return [_strip_keys(v, keys) for v in value]
    return value


def _matching(table: dict[str, tuple[str, ...]], relative: Path) -> tuple[str, ...]:
    return tuple(key for pattern, keys in table.items()
                 if fnmatch.fnmatch(str(relative), pattern) for key in keys)


def normalized(path: Path, relative: Path, scratch: str) -> bytes:
    """The bytes of ``path`` as compared: volatile parts replaced (module docstring).

    A JSON or CSV file with volatile fields is compared twice in one: its text with
    every number masked (the layout, the keys, every string) and its parsed content
    with those fields stripped (every other number exactly)."""
    data = path.read_bytes()
    if path.suffix.lower() in BINARY:
        return data
    try:
        text = data.decode()
    except UnicodeDecodeError:
        return data
    if scratch:
        text = text.replace(scratch, "<scratch>")
    if relative.name in ("stdout", "stderr"):
        for pattern in TIMINGS:
            text = pattern.sub("<time>", text)
    keys, columns = _matching(VOLATILE_KEYS, relative), _matching(VOLATILE_COLUMNS, relative)
    if keys:
        try:
            content = json.dumps(_strip_keys(json.loads(text), keys), indent=1)
        except ValueError:
            return text.encode()  # not JSON: compared as it is
        text = _NUMBER.sub("#", text) + "\n----\n" + content
    elif columns:
        rows = list(csv.reader(io.StringIO(text)))
        drop = {i for i, name in enumerate(rows[0] if rows else []) if name in columns}
        kept = [[v for i, v in enumerate(row) if i not in drop] for row in rows]
        text = _NUMBER.sub("#", text) + "\n----\n" + json.dumps(kept)
    return text.encode()


def _files(top: Path) -> set[Path]:
    return {p.relative_to(top) for p in top.rglob("*")
            if p.is_file() and p.relative_to(top) != Path("manifest.json")}


def _scratch(top: Path) -> str:
    try:
        return json.loads((top / "manifest.json").read_text()).get("scratch", "")
    except (OSError, ValueError):
        return ""


def diff(old: Path, new: Path, common: bool) -> int:
    """Print one line per file that differs; returns 1 when any does, else 0."""
    old_files, new_files = _files(old), _files(new)
    if common:  # only the steps (DIR/<command>/<target>) that both runs have
        def steps_of(files: set[Path]) -> set[tuple[str, ...]]:
            return {p.parts[:2] for p in files if len(p.parts) > 2}
        both = steps_of(old_files) & steps_of(new_files)
        old_files = {p for p in old_files if p.parts[:2] in both}
        new_files = {p for p in new_files if p.parts[:2] in both}
    old_scratch, new_scratch = _scratch(old), _scratch(new)
    differ, binary, missing = [], [], []
    for relative in sorted(old_files | new_files):
        if relative not in new_files:
            missing.append(f"only in {old}: {relative}")
        elif relative not in old_files:
            missing.append(f"only in {new}: {relative}")
        elif (normalized(old / relative, relative, old_scratch)
              != normalized(new / relative, relative, new_scratch)):
            (binary if relative.suffix.lower() in BINARY else differ).append(
                f"differs: {relative}")
    for line in missing + differ + binary:
        print(line)
    compared = len(old_files & new_files)
    print(f"{compared} files compared: {len(differ)} differ, {len(binary)} binary "
          f"(PNG/GIF) differ, {len(missing)} in one tree only; "
          f"{len({p.parts[:2] for p in old_files | new_files})} steps")
    return 1 if differ or binary or missing else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="action", required=True)
    running = commands.add_parser("run", help="run every command of REV into DIR")
    running.add_argument("--rev", required=True, help="git revision to check out and run")
    running.add_argument("--out", required=True, type=Path, help="folder for the outputs")
    running.add_argument("--models", action="append", default=[], metavar="GLOB",
                         help="only targets (model file names) matching GLOB")
    running.add_argument("--steps", action="append", default=[], metavar="GLOB",
                         help="only steps (command folder names) matching GLOB")
    running.add_argument("--bad-models", choices=("together", "each", "none"),
                         default="together",
                         help="validate the files of tests/bad_models/ in one command "
                              "(default), each in its own (170 processes), or not")
    comparing = commands.add_parser("diff", help="compare two output folders")
    comparing.add_argument("old", type=Path)
    comparing.add_argument("new", type=Path)
    comparing.add_argument("--common", action="store_true",
                           help="compare only the steps both folders have")
    args = parser.parse_args()
    if args.action == "run":
        return run(args.rev, args.out, args.models, args.steps, args.bad_models)
    return diff(args.old, args.new, args.common)


if __name__ == "__main__":
    sys.exit(main())
