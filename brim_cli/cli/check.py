"""``brim check``: regression of model files against their golden fingerprints."""

from __future__ import annotations

import json
import time
from typing import Annotated

import typer

from brim_cli.cli.common import NoCache, UsageError, app, check_input_file, progress, write_outputs
from brim_cli.cli.common import handle_errors as _handle_errors

__all__ = ["check"]


@app.command("check")
@_handle_errors
def check(
    paths: Annotated[list[str] | None, typer.Argument(
        help="Model files or folders of them (default: models).")] = None,
    update: Annotated[bool, typer.Option(
        "--update", help="Write (or refresh) the golden files instead of comparing.")] = False,
    no_cache: NoCache = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON only.")] = False,
) -> None:
    """Compare model files with their golden files (<file>.check.json beside each).

    A golden file holds the model's structure, parameter values, state
    derivatives at seeded consistent states and eigenvalues at a few speeds;
    the check evaluates the current equations at the stored states and prints
    every quantity that differs, with the expected value, the new value and the
    tolerance. Exit code 0 when every file matches, 1 when some differ, lack a
    golden file, have an unusable one (not JSON, the wrong shape, a folder) or
    are invalid, 2 when no model file is found or a file cannot be read or
    written.
    """
    from brim_cli.model_files import FileError
    from brim_cli.model_files.check import (
        GoldenFileError, compare, fingerprint, golden_path, model_files, read_golden)
    from brim_cli.pipeline import open_model

    files = model_files(paths or ["models"])
    if not files:
        raise UsageError("no model files (*.yaml, *.yml, *.toml) in "
                         f"{', '.join(paths or ['models'])}")
    report, failed = [], 0
    for path in files:
        start = time.perf_counter()
        golden = golden_path(path)
        entry: dict = {"file": str(path), "golden": str(golden)}
        check_input_file(str(path))
        try:
            derived = open_model(path, use_cache=not no_cache)
        except FileError as exc:
            failed += 1
            entry.update(status="invalid", diagnostics=[d.to_json() for d in exc.diagnostics])
            if not as_json:
                for diagnostic in exc.diagnostics:
                    print(diagnostic)
                print(f"{path}: invalid model file")
            report.append(entry)
            continue
        except OSError as exc:
            raise UsageError(f"{path}: cannot read: {exc.strerror or exc}") from None
        if update:
            text = json.dumps(fingerprint(derived), indent=1, sort_keys=True) + "\n"
            if golden.is_dir():
                raise UsageError(f"cannot write the golden file {golden}: a folder of that "
                                 "name is there; remove it")
            write_outputs(str(golden.parent), {golden.name: text}, inside=True)
            entry["status"] = "updated"
            if not as_json:
                print(f"{path}: wrote {golden} ({time.perf_counter() - start:.1f} s)")
            report.append(entry)
            continue
        try:
            stored = read_golden(golden)
        except FileNotFoundError:
            failed += 1
            entry["status"] = "no golden file"
            if not as_json:
                print(f"{path}: no golden file {golden}; create it with: "
                      f"brim check --update {path}")
            report.append(entry)
            continue
        except GoldenFileError as exc:
            failed += 1
            entry.update(status="unusable golden file", error=str(exc))
            if not as_json:
                print(f"{path}: the golden file {golden} is unusable: {exc}; make it again "
                      f"with: brim check --update {path}")
            report.append(entry)
            continue
        except OSError as exc:
            raise UsageError(f"{golden}: cannot read the golden file: "
                             f"{exc.strerror or exc}") from None
        try:
            differences = compare(stored, derived)
        except (KeyError, TypeError, ValueError, AttributeError, IndexError) as exc:
            failed += 1
            entry.update(status="unusable golden file", error=f"{type(exc).__name__}: {exc}")
            if not as_json:
                print(f"{path}: the golden file {golden} is unusable: it is not a golden file "
                      f"of brim check ({type(exc).__name__}: {exc}); make it again with: "
                      f"brim check --update {path}")
            report.append(entry)
            continue
        entry.update(status="differs" if differences else "ok",
                     differences=[{"quantity": d.quantity, "expected": d.expected,
                                   "got": d.got, "tolerance": d.tolerance}
                                  for d in differences])
        report.append(entry)
        if differences:
            failed += 1
        if as_json:
            continue
        made = stored.get("made_by") if isinstance(stored.get("made_by"), dict) else {}
        if differences:
            print(f"{path}: {len(differences)} difference(s) from {golden} (made by "
                  f"brim_cli {made.get('brim_cli', '?')}, sympy {made.get('sympy', '?')})")
            for difference in differences:
                print(f"  {difference}")
        else:
            print(f"{path}: ok ({time.perf_counter() - start:.1f} s)")
    if as_json:
        print(json.dumps(report, indent=1, default=str))
    elif not update:
        progress(f"{len(files) - failed} of {len(files)} model file(s) match their golden "
                 "files")
    if failed:
        raise typer.Exit(1)
