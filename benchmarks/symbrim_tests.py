"""Run SymBRiM 0.1.0's own test suite against ``brim_cli.symbrim``.

The tests are exported from a git copy of mechmotum/symbrim at a tag (default
``v0.1.0``) into a temporary folder; every ``symbrim`` import is rewritten to
``brim_cli.symbrim`` and nothing else is touched. pytest then runs them (with
pytest-xdist if installed) and this script prints the passed / failed / error
counts and the most frequent failure reasons, grouped by exception message.
SymBRiM's tests are never copied into this repository.

The issue's target is counted exactly against ``symbrim_exclusions.toml`` (next to
this script): every SymBRiM test that fails *because* it asserts on a private
attribute or on a deliberate difference documented in docs/from_symbrim.md is
listed there by node id, with its category and reason. The countable denominator
is the number of tests SymBRiM collects minus the listed ones; a listed test is
out of numerator and denominator whatever its outcome, and one that passes is
reported as stale (remove it from the file). A test SymBRiM collects that does not
collect here counts as failing.

``--data DIR`` (a BicycleParameters ``data`` folder, or a git copy of
moorepants/BicycleParameters) puts the parametrization data where SymBRiM's
``tests/test_utilities/test_parametrize.py`` looks for it, as SymBRiM's CI does;
without it those tests skip, for SymBRiM too.

Usage::

    python benchmarks/symbrim_tests.py [--repo GIT_DIR] [--tag v0.1.0]
        [-n 2] [--timeout 120] [--top 25] [-k EXPR] [--keep DIR] [--json FILE]
        [--data DIR] [--exclusions FILE]

``--repo`` is a clone (bare or not) of https://github.com/mechmotum/symbrim;
without it the script uses ``$SYMBRIM_REPO``, else clones into a temporary folder.
The brim_cli imported is the one of this checkout (``PYTHONPATH`` is set to it).
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import re
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_REPOS = [os.environ.get("SYMBRIM_REPO", "")]
URL = "https://github.com/mechmotum/symbrim.git"
# Tests SymBRiM itself collects at a tag: the denominator while some of our modules
# still fail to collect (a collection error counts as one case, hiding its tests).
SYMBRIM_COLLECTS = {"v0.1.0": 486}

_IMPORT = re.compile(r"^(\s*)(from|import)\s+symbrim\b", re.MULTILINE)

EXCLUSIONS = Path(__file__).with_name("symbrim_exclusions.toml")
GUIDE = ROOT / "docs" / "from_symbrim.md"
CATEGORIES = ("private", "difference")

# A per-test time limit without pytest-timeout: SIGALRM in the test's process. The
# outcome of every test by node id (phases merged) goes to $BRIM_SYMBRIM_RESULTS,
# written by the controlling process only (pytest-xdist forwards the reports).
_CONFTEST = '''
import json
import os
import signal
import pytest

LIMIT = {timeout}
_RESULTS = {{}}


def _message(report):
    crash = getattr(report.longrepr, "reprcrash", None)
    if crash is not None:
        return crash.message
    if isinstance(report.longrepr, tuple):  # a skip: (path, line, reason)
        return str(report.longrepr[-1])
    return str(report.longrepr or "")


def pytest_runtest_logreport(report):
    entry = _RESULTS.setdefault(report.nodeid, {{"outcome": "passed", "message": ""}})
    if report.failed:
        if entry["outcome"] in ("passed", "skipped"):
            entry["outcome"] = "failed" if report.when == "call" else "error"
            entry["message"] = _message(report)
    elif report.skipped and entry["outcome"] == "passed":
        entry["outcome"], entry["message"] = "skipped", _message(report)


def pytest_collectreport(report):
    if report.failed or report.skipped:
        _RESULTS[report.nodeid] = {{"outcome": "error" if report.failed else "skipped",
                                   "message": _message(report), "collection": True}}


def pytest_sessionfinish(session):
    if hasattr(session.config, "workerinput"):
        return
    with open(os.environ["BRIM_SYMBRIM_RESULTS"], "w") as stream:
        json.dump(_RESULTS, stream, indent=1, sort_keys=True)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_call(item):
    def _expired(signum, frame):
        raise TimeoutError(f"test exceeded {{LIMIT}} s")
    old = signal.signal(signal.SIGALRM, _expired)
    signal.alarm(LIMIT)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
'''


def rewrite(source: str) -> str:
    """Point ``symbrim`` imports at ``brim_cli.symbrim``; change nothing else.

    ``from symbrim.x import y`` becomes ``from brim_cli.symbrim.x import y``;
    ``import symbrim`` becomes ``from brim_cli import symbrim`` (same bound name).
    """
    source = re.sub(r"^(\s*)import\s+symbrim\s*$", r"\1from brim_cli import symbrim",
                    source, flags=re.MULTILINE)
    return _IMPORT.sub(lambda m: f"{m.group(1)}{m.group(2)} brim_cli.symbrim", source)


def find_repo(given: str | None, workdir: Path) -> Path:
    for candidate in [given or "", *DEFAULT_REPOS]:
        if candidate and Path(candidate).exists():
            return Path(candidate)
    target = workdir / "symbrim.git"
    subprocess.run(["git", "clone", "--bare", "--quiet", URL, str(target)], check=True)
    return target


def export_tests(repo: Path, tag: str, dest: Path, timeout: int) -> Path:
    tests = dest / "tests"
    archive = subprocess.run(["git", "-C", str(repo), "archive", tag, "tests"],
                             check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(dest)], input=archive, check=True)
    for path in tests.rglob("*.py"):
        path.write_text(rewrite(path.read_text()))
    (dest / "conftest.py").write_text(_CONFTEST.format(timeout=timeout))
    (dest / "pytest.ini").write_text("[pytest]\naddopts = -p no:cacheprovider\n")
    return tests


def export_data(source: Path, dest: Path) -> None:
    """Put BicycleParameters' ``data`` folder at ``dest/data`` (SymBRiM's CI does so).

    ``source`` is that folder itself or a git copy of moorepants/BicycleParameters.
    """
    target = dest / "data"
    if target.exists():
        return
    if (source / "bicycles").is_dir():
        target.symlink_to(source.resolve(), target_is_directory=True)
        return
    archive = subprocess.run(["git", "-C", str(source), "archive", "HEAD", "data"],
                             check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(dest)], input=archive, check=True)


def has_xdist() -> bool:
    try:
        import xdist  # noqa: F401
    except ImportError:
        return False
    return True


def _slug(heading: str) -> str:
    """GitHub's anchor of a Markdown heading."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def guide_anchors(guide: Path = GUIDE) -> set[str]:
    return {_slug(line.lstrip("#")) for line in guide.read_text().splitlines()
            if line.startswith("#")}


def load_exclusions(path: Path = EXCLUSIONS) -> dict[str, tuple[str, str]]:
    """Node id -> (category, reason); checks every category against the guide."""
    anchors = guide_anchors()
    listed: dict[str, tuple[str, str]] = {}
    for group in tomllib.loads(path.read_text())["group"]:
        category, why = group["category"], group["reason"]
        kind, _, anchor = category.partition(":")
        if kind not in CATEGORIES or (kind == "difference") != bool(anchor):
            raise ValueError(f"{path.name}: unknown category {category!r}")
        if anchor and anchor not in anchors:
            raise ValueError(f"{path.name}: {category!r} names no heading of {GUIDE.name}")
        for node in group["tests"]:
            if node in listed:
                raise ValueError(f"{path.name}: {node} is listed twice")
            listed[node] = (category, why)
    return listed


def account(results: dict[str, dict], reference: int,
            listed: dict[str, tuple[str, str]]) -> list[str]:
    """The exact accounting of the target, as printable lines."""
    collections_out = {k for k, v in results.items() if v.get("collection")}
    tests = {k: v["outcome"] for k, v in results.items() if not v.get("collection")}
    passed = sum(o == "passed" for o in tests.values())
    absent = reference - len(tests)
    excluded = {k: v for k, v in listed.items() if k in tests}
    stale = sorted(k for k in excluded if tests[k] == "passed")
    uncollected = sorted(k for k in listed if k not in tests
                         and any(k.startswith(c + "::") for c in collections_out))
    missing = sorted(k for k in listed if k not in tests and k not in uncollected)
    countable = reference - len(excluded) - len(uncollected)
    counted_passes = passed - len(stale)
    per_category = collections.Counter(c for c, _ in excluded.values())
    per_category.update(listed[k][0] for k in uncollected)
    lines = [f"Raw: {passed} passed of the {reference} tests SymBRiM collects "
             f"({100 * passed / reference:.1f}%); {len(tests)} collected here, "
             f"{max(absent, 0)} not collected (counted as failing)",
             f"Excluded ({EXCLUSIONS.name}): {len(excluded) + len(uncollected)}  "
             + ", ".join(f"{c}: {n}" for c, n in sorted(per_category.items())),
             f"Target: {counted_passes} passed of {countable} countable "
             f"({100 * counted_passes / max(countable, 1):.1f}%)"]
    if stale:
        lines.append(f"\n!!! {len(stale)} excluded tests PASS (out of both counts; "
                     f"remove them from {EXCLUSIONS.name}):")
        lines += [f"    {k}" for k in stale]
    if missing:
        lines.append(f"\n!!! {len(missing)} listed ids NOT FOUND among the tests run:")
        lines += [f"    {k}" for k in missing]
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repo")
    parser.add_argument("--tag", default="v0.1.0")
    parser.add_argument("-n", "--workers", type=int, default=2)
    parser.add_argument("--timeout", type=int, default=120)
    parser.add_argument("--top", type=int, default=25)
    parser.add_argument("-k", dest="keyword")
    parser.add_argument("--keep", help="export the tests here and keep them")
    parser.add_argument("--json", help="write the outcome and message of every test here")
    parser.add_argument("--data", default=os.environ.get("BICYCLEPARAMETERS_DATA"),
                        help="BicycleParameters' data folder or a git copy of its repo")
    parser.add_argument("--exclusions", default=str(EXCLUSIONS))
    parser.add_argument("paths", nargs="*", help="test files relative to tests/")
    args = parser.parse_args(argv)
    listed = load_exclusions(Path(args.exclusions))

    # No "tests" in the folder name: SymBRiM finds its data folder by that word.
    with tempfile.TemporaryDirectory(prefix="symbrim_run_") as tmp:
        work = Path(args.keep) if args.keep else Path(tmp)
        work.mkdir(parents=True, exist_ok=True)
        repo = find_repo(args.repo, Path(tmp))
        tests = export_tests(repo, args.tag, work, args.timeout)
        if args.data:
            export_data(Path(args.data), work)
        report = Path(tmp) / "results.json"
        command = [sys.executable, "-m", "pytest", "-c", str(work / "pytest.ini"),
                   "--rootdir", str(work), "-q", "-p", "no:cacheprovider"]
        if args.workers > 1 and has_xdist():
            command += ["-n", str(args.workers)]
        if args.keyword:
            command += ["-k", args.keyword]
        command += [str(tests / p) for p in args.paths] or [str(tests)]
        env = {**os.environ, "PYTHONPATH": os.pathsep.join(
            [str(ROOT), str(work), os.environ.get("PYTHONPATH", "")]),
            "MPLBACKEND": "Agg", "BRIM_SYMBRIM_RESULTS": str(report)}
        proc = subprocess.run(command, cwd=work, env=env, capture_output=True, text=True)
        if not report.exists():
            print(proc.stdout[-5000:], proc.stderr[-5000:], sep="\n", file=sys.stderr)
            return 2
        results = json.loads(report.read_text())
    counts = collections.Counter(v["outcome"] for v in results.values())
    reasons = collections.Counter(
        re.sub(r"0x[0-9a-f]+", "0x..", (v["message"].strip().splitlines() or [""])[0])[:160]
        for v in results.values() if v["outcome"] in ("failed", "error"))
    total = sum(counts.values())
    print(f"SymBRiM {args.tag} tests on brim_cli.symbrim: "
          f"{counts['passed']} passed, {counts['failed']} failed, {counts['error']} errors, "
          f"{counts['skipped']} skipped, of {total} reported")
    reference = SYMBRIM_COLLECTS.get(args.tag)
    if reference and not args.paths and not args.keyword:
        print("\n".join(account(results, reference, listed)))
    if reasons:
        print(f"\nTop failure reasons (of {len(reasons)} distinct):")
        for message, n in reasons.most_common(args.top):
            print(f"{n:5d}  {message}")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1, sort_keys=True))
    return 0


if __name__ == "__main__":
    sys.exit(main())
