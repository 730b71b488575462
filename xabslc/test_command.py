"""``xabslc test PATH...``: run behaviour test files and report failures and coverage.

The tests run on the runtime (``runtime.testing``), imported here only when the command runs:
the compiler itself does not depend on the runtime. Exit status: 0 every test passed, 1 a
test failed or a behaviour does not compile, 2 misuse (a bad option or test file).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

USAGE = """\
examples:
  xabslc test behaviors/soccer/tests                  every test_*.toml below the folder
  xabslc test my_team/tests/test_roles.toml --coverage
  xabslc test my_team/tests --doc site/               the documentation with the coverage page
"""


def _arguments() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="xabslc test",
        description="Run behaviour tests (TOML files, see docs/testing.md) without a match.",
        epilog=USAGE,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("paths", nargs="+", metavar="PATH", help="test files or folders")
    p.add_argument(
        "--coverage",
        action="store_true",
        help="print the states entered and decision branches taken",
    )
    p.add_argument("--doc", metavar="DIR", help="write the behaviour's documentation with coverage")
    p.add_argument("-q", "--quiet", action="store_true", help="print failures only")
    return p


def main(argv: list[str]) -> int:
    args = _arguments().parse_args(argv)
    from runtime.testing import Coverage, TestFileError, find_test_files, run_test

    missing = [p for p in args.paths if not Path(p).exists()]
    if missing:
        print(f"xabslc test: error: no such file or folder: {missing[0]}", file=sys.stderr)
        return 2
    files = find_test_files(args.paths)
    if not files:
        print("xabslc test: error: no test files (test_*.toml) found", file=sys.stderr)
        return 2
    status = 0
    passed = 0
    covered: dict[Path, Coverage] = {}
    for path in files:
        try:
            result = run_test(path)
        except TestFileError as error:
            print(f"ERROR {error}", file=sys.stderr)
            status = max(status, 1 if error.where in ("agents", "agent") else 2)
            continue
        covered.setdefault(result.spec.agents_file, Coverage()).merge(result.coverage)
        if result.ok:
            passed += 1
            if not args.quiet:
                print(f"ok     {path}")
        else:
            status = max(status, 1)
            print(f"FAILED {path}")
            for failure in result.failures:
                print(failure)
    print(f"{passed} of {len(files)} test file(s) passed")
    if args.coverage or args.doc:
        status = max(status, _coverage(covered, args.coverage, args.doc))
    return status


def _coverage(covered: dict[Path, Any], show: bool, doc: str | None) -> int:
    from . import compile_file
    from .coverage import coverage, report

    if doc and len(covered) != 1:
        print("xabslc test: error: --doc needs tests of one behaviour", file=sys.stderr)
        return 2
    for agents_file, observed in covered.items():
        program = compile_file(agents_file, lint=False).model
        if program is None:
            continue
        options = coverage(program, observed.to_json())
        if show:
            print(f"\ncoverage of {agents_file}:")
            print(report(options))
        if doc:
            from .cli import write_doc

            return write_doc(program, doc, coverage=options)
    return 0
