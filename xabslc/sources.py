"""Reading a set of source files: the agents file and everything it includes.

Files are identified by the joined path text, not a normalised path (LANGUAGE.md section 3),
so one file reached through two spellings is read twice, as the original does.
"""

from __future__ import annotations

import os

from . import syntax as s
from .diagnostics import Reporter
from .lexer import LexError, tokenize
from .parser import SyntaxError_, leading_includes, parse_tokens

EXTENSIONS = (".xabsl", ".yabsl")


def read_text(path: str) -> str:
    """Source bytes as text: latin-1 keeps every byte, so illegal ones reach the lexer."""
    with open(path, "rb") as f:
        return f.read().decode("latin-1")


def load(agents_path: str, reporter: Reporter) -> list[s.File]:
    """Parse the agents file and all included files, depth first in include order.

    Lexical and syntax errors are reported (the first per file, plus the first of each later
    state, agent or namespace declaration) and the file is left out; the includes at its head
    are still followed.
    """
    files: list[s.File] = []
    seen: set[str] = {agents_path}
    pending: list[tuple[str, str | None, s.Pos, str]] = [(agents_path, None, 0, "")]
    while pending:
        path, parent, pos, written = pending.pop()
        try:
            text = read_text(path)
        except (OSError, ValueError) as err:  # ValueError: a NUL byte in the path
            reason = getattr(err, "strerror", None) or str(err)
            reporter.unread.add(path)
            if parent is None:
                reporter.report("error", f"cannot read `{path}`: {reason}", path, 1, 1)
            else:
                reporter.error(
                    f"cannot read included file `{written}`: {reason}",
                    parent,
                    pos,
                    f"the path is relative to the including file's folder: {path}",
                    len(written) + 2,
                )
            continue
        reporter.add_source(path, text)
        includes = _parse(path, text, reporter, files)
        here: set[str] = set()
        found: list[tuple[str, str, s.Pos, str]] = []
        for inc in includes:
            if inc.path in here:
                reporter.error(f"`{inc.path}` is included twice", path, inc.pos)
                continue
            here.add(inc.path)
            if not inc.path.endswith(EXTENSIONS):
                reporter.error(
                    f"included file `{inc.path}` does not end in `.xabsl`", path, inc.pos
                )
                continue
            joined = os.path.join(os.path.dirname(path), inc.path)
            if joined not in seen:
                seen.add(joined)
                found.append((joined, path, inc.pos, inc.path))
        pending.extend(reversed(found))
    return files


def _parse(path: str, text: str, reporter: Reporter, files: list[s.File]) -> list[s.Include]:
    try:
        tokens = tokenize(text)
    except LexError as err:
        reporter.report("error", err.message, path, err.line, err.column, err.hint)
        return leading_includes(err.tokens or [])
    try:
        parsed = parse_tokens(tokens, path, text)
    except SyntaxError_ as err:
        for e in [err, *err.later]:
            reporter.report("error", e.message, path, e.line, e.column, e.hint, e.length)
        return leading_includes(tokens)
    files.append(parsed)
    return parsed.includes
