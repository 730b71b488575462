"""xabslc: the XABSL 2 compiler (cooperative dialect), byte-compatible with the original.

>>> result = compile_file("agents.xabsl", write="out.dat")
>>> result.ok, result.code, result.model, result.diagnostics
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from .diagnostics import Diagnostic, Reporter, TooManyErrors
from .model import Program
from .syntax import File

if TYPE_CHECKING:
    from .session import Session

__all__ = ["CompileResult", "Diagnostic", "compile_file", "write_atomically"]

_RECURSION_LIMIT = 20_000


@dataclass
class CompileResult:
    code: str | None  # intermediate code (CRLF line ends); None when there are errors
    model: Program | None  # the checked program; None when the sources do not parse
    diagnostics: list[Diagnostic] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not any(d.is_error for d in self.diagnostics)

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.is_error]

    @property
    def warnings(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if not d.is_error]


def compile_file(
    path: str | os.PathLike[str],
    *,
    write: str | os.PathLike[str] | None = None,
    lint: bool = True,
    session: Session | None = None,
    code: bool = True,
) -> CompileResult:
    """Compile the agents file ``path`` and everything it includes.

    With ``write``, the intermediate code is written there (atomically) when there are no
    errors. Files with syntax errors are left out and the rest is still checked. ``model``
    is returned whenever every file parsed, even with semantic errors, so
    tools can still show what was declared. The warnings beyond the original compiler's come
    only for error-free programs; ``lint=False`` skips them (the activation-tree checks, which
    are errors, always run). An editor passes the ``session`` it keeps between runs, and
    ``code=False`` when it needs no intermediate code (``code`` is then None).
    """
    import gc

    # The compiler allocates many small objects and no cycles worth collecting while it runs;
    # pausing the cyclic collector makes a run about 15% faster.
    paused = gc.isenabled()
    gc.disable()
    # Long `a + b + ...` chains are checked by recursion (pure Python frames, cheap in 3.11).
    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, _RECURSION_LIMIT))
    reporter = Reporter()
    try:
        return _compile(os.fspath(path), write, lint, reporter, session, code or write is not None)
    except TooManyErrors:
        return CompileResult(None, None, reporter.diagnostics)
    except RecursionError:
        return _too_deep(os.fspath(path))
    finally:
        sys.setrecursionlimit(limit)
        if paused:
            gc.enable()


def _compile(
    agents: str,
    write: str | os.PathLike[str] | None,
    lint: bool,
    reporter: Reporter,
    session: Session | None,
    code: bool,
) -> CompileResult:
    from .checker import check
    from .codegen import generate
    from .limits import check_limits
    from .lint import check_activation, lint_program
    from .platform import mark_platform
    from .session import Session
    from .sources import load

    session = session or Session()
    memo = session.bodies
    files = load(agents, reporter, session.read, session.parses)
    if reporter.errors:  # still check what parsed, leaving out errors about unknown names
        _note_left_out(files, reporter)
        left_out = _names_left_out(files, reporter)
        check(files, reporter, agents, complete=False, memo=memo, elsewhere=left_out)
        return CompileResult(None, None, reporter.diagnostics)
    program = check(files, reporter, agents, memo=memo)
    mark_platform(program, agents, reporter.texts)
    if not reporter.errors:
        check_activation(program, reporter)
    if not reporter.errors:
        check_limits(program, reporter, session.limits)
    if reporter.errors:  # warnings about a broken program would only be noise
        return CompileResult(None, program, reporter.diagnostics)
    if lint:
        lint_program(program, reporter, session.lint)
    if not code:
        return CompileResult(None, program, reporter.diagnostics)
    text = generate(program)
    if write is not None:
        write_atomically(os.fspath(write), text)
    return CompileResult(text, program, reporter.diagnostics)


def _note_left_out(parsed: list[File], reporter: Reporter) -> None:
    """A note after the errors of each file that did not parse: the rest is checked without it."""
    parsed_paths = {f.path for f in parsed}
    found = reporter.diagnostics
    broken = {d.file for d in found if d.is_error and d.file not in parsed_paths}
    for file in broken & set(reporter.texts):
        last = max(i for i, d in enumerate(found) if d.file == file)
        message = (
            "the other files were checked without this file's declarations "
            "(errors about names it declares are left out until it parses)"
        )
        first = next(d for d in found if d.file == file)
        found.insert(last + 1, Diagnostic("note", message, file, first.line, first.column))


def _names_left_out(parsed: list[File], reporter: Reporter) -> frozenset[str] | None:
    """Every name written in the files that were read but did not parse (parameters without
    their `@`); None when a file could not be read."""
    from .lexer import LexError, tokenize

    if reporter.unread:
        return None
    parsed_paths = {f.path for f in parsed}
    names: set[str] = set()
    for path, text in reporter.texts.items():
        if path in parsed_paths:
            continue
        try:
            tokens = tokenize(text)
        except LexError as err:
            tokens = err.tokens or []
        for kind, value, _ in tokens:
            if kind == "IDENT":
                names.add(value.lstrip("@"))
    return frozenset(names)


def _too_deep(agents: str) -> CompileResult:
    message = "an expression or decision tree is nested too deeply to compile"
    hint = "split long chains such as `a + b + c + ...` over internal symbols"
    return CompileResult(None, None, [Diagnostic("error", message, agents, 1, 1, hint)])


def write_atomically(target: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``target`` through a temporary file and a rename."""
    import tempfile

    target = os.fspath(target)
    directory, name = os.path.split(target)
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", dir=directory or ".")
    try:
        with os.fdopen(fd, "w", encoding="latin-1", newline="") as f:
            f.write(text)
        umask = os.umask(0o022)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, target)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
