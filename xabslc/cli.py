"""Command line: ``xabslc agents.xabsl -i out.dat``, like the original compiler.

Exit status: 0 success (warnings allowed), 1 errors in the sources, 2 misuse.
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import TYPE_CHECKING, Any, NoReturn

if TYPE_CHECKING:
    from .model import Program

USAGE_EXAMPLES = """\
examples:
  xabslc agents.xabsl -i out.dat           compile, writing the intermediate code
  xabslc agents.xabsl                      check only
  xabslc agents.xabsl --diagnostics json   diagnostics as one JSON document on stdout
  xabslc agents.xabsl --doc site/          also write the documentation site
  xabslc agents.xabsl --diagnostics sarif  diagnostics as SARIF 2.1.0, for code scanning in CI
  xabslc --explain XABSL0301               what a diagnostic's code means, with an example
  xabslc lsp                               the language server for editors (stdio)
  xabslc test tests/                       run the behaviour tests (xabslc test --help)
"""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # misuse: exit status 2, short message
        self.print_usage(sys.stderr)
        print(f"xabslc: error: {message}", file=sys.stderr)
        sys.exit(2)


def _arguments() -> argparse.ArgumentParser:
    p = _Parser(
        prog="xabslc",
        description="Compile XABSL 2 behaviour (cooperative dialect) into intermediate code.",
        epilog=USAGE_EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("agents", help="the agents file; it includes all other source files")
    p.add_argument(
        "-i", "--intermediate-code", metavar="FILE", help="write the intermediate code to FILE"
    )
    p.add_argument(
        "--diagnostics",
        choices=("text", "json", "sarif"),
        default="text",
        help="text (default, on stderr), json or sarif (one document on stdout)",
    )
    p.add_argument(
        "--explain", metavar="CODE", action=_Explain, help="explain a diagnostic's code and exit"
    )
    p.add_argument("--doc", metavar="DIR", help="write the HTML documentation into DIR")
    p.add_argument("--no-lint", action="store_true", help="skip the warnings beyond the original")
    p.add_argument("-q", "--quiet", action="store_true", help="do not print warnings")
    p.add_argument("--version", action=_Version, nargs=0, help="print the version and exit")
    return p


class _Version(argparse.Action):
    def __call__(self, parser: argparse.ArgumentParser, *args: object) -> None:
        from importlib.metadata import PackageNotFoundError, version

        try:
            number = version("xabsl-soccer")
        except PackageNotFoundError:
            number = "unknown"
        print(f"xabslc {number} (XABSL 2 text language, cooperative dialect)")
        parser.exit(0)


class _Explain(argparse.Action):
    def __call__(
        self, parser: argparse.ArgumentParser, _ns: object, code: object, *_: object
    ) -> None:
        from .codes import BY_CODE, explain

        wanted = str(code).upper()
        if wanted not in BY_CODE:
            parser.error(
                f"argument --explain: no code {code}; the codes run from {min(BY_CODE)}"
                f" to {max(BY_CODE)} (docs/diagnostics.md lists them)"
            )
        print(explain(wanted))
        parser.exit(0)


def main(argv: list[str] | None = None) -> int:
    try:
        return _run(argv)
    except BrokenPipeError:  # the reader went away (``xabslc ... | head``): not an error of ours
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


def _run(argv: list[str] | None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["lsp"]:
        from .lsp import run

        return run(argv[1:])
    if argv[:1] == ["test"]:  # behaviour tests: their own command (xabslc/test_command.py)
        from .test_command import main as test_main

        return test_main(argv[1:])
    args = _arguments().parse_args(argv)
    from . import compile_file
    from .diagnostics import render_all, to_json

    if os.path.isdir(args.agents):
        print(
            f"xabslc: error: {args.agents} is a folder; give its agents file "
            f"(e.g. {os.path.join(args.agents, 'agents.xabsl')})",
            file=sys.stderr,
        )
        return 2
    if not os.path.isfile(args.agents):
        print(f"xabslc: error: no such file: {args.agents}", file=sys.stderr)
        return 2
    if args.doc and _doc_folder_refused(args.doc):  # checked before the compilation
        return 2
    if args.intermediate_code and os.path.isdir(args.intermediate_code):
        print(f"xabslc: error: {args.intermediate_code} is a directory", file=sys.stderr)
        return 2
    try:
        result = compile_file(args.agents, write=args.intermediate_code, lint=not args.no_lint)
    except OSError as err:
        print(f"xabslc: error: cannot write {args.intermediate_code}: {err}", file=sys.stderr)
        return 2
    shown = [d for d in result.diagnostics if d.is_error or not args.quiet]
    if args.diagnostics == "json":
        print(to_json(shown))
    elif args.diagnostics == "sarif":
        from .sarif import to_sarif

        print(to_sarif(shown))
    elif shown:
        errors = len(result.errors)
        summary = f"{errors} error{'s' * (errors != 1)}"
        warnings = sum(d.severity == "warning" for d in shown)
        if warnings:
            summary += f", {warnings} warning{'s' * (warnings != 1)}"
        print(render_all(shown) + "\n" + summary, file=sys.stderr)
    if not result.ok:
        return 1
    if args.doc:
        assert result.model is not None  # a compile without errors has its model
        return write_doc(result.model, args.doc)
    return 0


def _doc_folder_refused(folder: str) -> bool:
    from pathlib import Path

    try:
        from .docs.site import DocsError, check_target
    except ImportError:
        return False  # reported by _doc, after the compilation's own diagnostics
    try:
        check_target(Path(folder))
    except DocsError as err:
        print(f"xabslc: error: {err}", file=sys.stderr)
        return True
    return False


def write_doc(model: Program, folder: str, **extra: Any) -> int:
    """Write the documentation site of ``model`` into ``folder``; the exit status."""
    from pathlib import Path

    try:
        from .docs import write_site
        from .docs.site import DocsError
    except ImportError as err:
        print(f"xabslc: error: documentation generator unavailable ({err})", file=sys.stderr)
        return 2
    try:
        write_site(model, Path(folder), **extra)
    except DocsError as err:  # a folder the site may not be written into: misuse
        print(f"xabslc: error: {err}", file=sys.stderr)
        return 2
    except OSError as err:
        print(
            f"xabslc: error: cannot write the documentation into {folder}: {err}", file=sys.stderr
        )
        return 2
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
