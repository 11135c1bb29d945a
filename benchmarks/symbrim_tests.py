"""Run SymBRiM 0.1.0's own test suite against ``brim_cli.symbrim``.

The tests are exported from a git copy of mechmotum/symbrim at a tag (default
``v0.1.0``) into a temporary folder; every ``symbrim`` import is rewritten to
``brim_cli.symbrim`` and nothing else is touched. pytest then runs them (with
pytest-xdist if installed) and this script prints the passed / failed / error
counts and the most frequent failure reasons, grouped by exception message.
SymBRiM's tests are never copied into this repository.

Usage::

    python benchmarks/symbrim_tests.py [--repo GIT_DIR] [--tag v0.1.0]
        [-n 2] [--timeout 120] [--top 25] [-k EXPR] [--keep DIR] [--json FILE]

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
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_REPOS = [os.environ.get("SYMBRIM_REPO", "")]
URL = "https://github.com/mechmotum/symbrim.git"
# Tests SymBRiM itself collects at a tag: the denominator while some of our modules
# still fail to collect (a collection error counts as one case, hiding its tests).
SYMBRIM_COLLECTS = {"v0.1.0": 486}

_IMPORT = re.compile(r"^(\s*)(from|import)\s+symbrim\b", re.MULTILINE)

# A per-test time limit without pytest-timeout: SIGALRM in the test's process.
_CONFTEST = '''
import signal
import pytest

LIMIT = {timeout}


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


def has_xdist() -> bool:
    try:
        import xdist  # noqa: F401
    except ImportError:
        return False
    return True


def reason(case: ET.Element) -> tuple[str, str] | None:
    for tag in ("failure", "error"):
        node = case.find(tag)
        if node is not None:
            message = (node.get("message") or node.text or "").strip().splitlines()
            first = message[0] if message else tag
            first = re.sub(r"0x[0-9a-f]+", "0x..", first)[:160]
            return tag, first
    return None


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repo")
    parser.add_argument("--tag", default="v0.1.0")
    parser.add_argument("-n", "--workers", type=int, default=2)
    parser.add_argument("--timeout", type=int, default=120)
    parser.add_argument("--top", type=int, default=25)
    parser.add_argument("-k", dest="keyword")
    parser.add_argument("--keep", help="export the tests here and keep them")
    parser.add_argument("--json", help="write the outcome of every test to this file")
    parser.add_argument("paths", nargs="*", help="test files relative to tests/")
    args = parser.parse_args(argv)

    with tempfile.TemporaryDirectory(prefix="symbrim_tests_") as tmp:
        work = Path(args.keep) if args.keep else Path(tmp)
        work.mkdir(parents=True, exist_ok=True)
        repo = find_repo(args.repo, Path(tmp))
        tests = export_tests(repo, args.tag, work, args.timeout)
        junit = Path(tmp) / "junit.xml"
        command = [sys.executable, "-m", "pytest", "-c", str(work / "pytest.ini"),
                   "--rootdir", str(work), "-q", "-p", "no:cacheprovider",
                   f"--junitxml={junit}", "-o", "junit_family=xunit1"]
        if args.workers > 1 and has_xdist():
            command += ["-n", str(args.workers)]
        if args.keyword:
            command += ["-k", args.keyword]
        command += [str(tests / p) for p in args.paths] or [str(tests)]
        env = {**os.environ, "PYTHONPATH": os.pathsep.join(
            [str(ROOT), str(work), os.environ.get("PYTHONPATH", "")]),
            "MPLBACKEND": "Agg"}
        proc = subprocess.run(command, cwd=work, env=env, capture_output=True, text=True)
        if not junit.exists():
            print(proc.stdout[-5000:], proc.stderr[-5000:], sep="\n", file=sys.stderr)
            return 2
        counts: collections.Counter[str] = collections.Counter()
        reasons: collections.Counter[str] = collections.Counter()
        outcome: dict[str, str] = {}
        for case in ET.parse(junit).iter("testcase"):
            name = f"{case.get('classname')}::{case.get('name')}"
            if case.find("skipped") is not None:
                kind = "skipped"
            elif (found := reason(case)) is not None:
                kind, message = found
                kind = "failed" if kind == "failure" else "error"
                reasons[message] += 1
            else:
                kind = "passed"
            counts[kind] += 1
            outcome[name] = kind
    total = sum(counts.values())
    print(f"SymBRiM {args.tag} tests on brim_cli.symbrim: "
          f"{counts['passed']} passed, {counts['failed']} failed, {counts['error']} errors, "
          f"{counts['skipped']} skipped, of {total} "
          f"({100 * counts['passed'] / max(total, 1):.0f}% passed)")
    reference = SYMBRIM_COLLECTS.get(args.tag)
    if reference and not args.paths and not args.keyword:
        print(f"Against the {reference} tests SymBRiM collects: {counts['passed']} passed "
              f"({100 * counts['passed'] / reference:.0f}%)")
    if reasons:
        print(f"\nTop failure reasons (of {len(reasons)} distinct):")
        for message, n in reasons.most_common(args.top):
            print(f"{n:5d}  {message}")
    if args.json:
        Path(args.json).write_text(json.dumps(outcome, indent=1, sort_keys=True))
    return 0


if __name__ == "__main__":
    sys.exit(main())
