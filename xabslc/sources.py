"""Reading a set of source files: the agents file and everything it includes.

Files are identified by the joined path text, not a normalised path (LANGUAGE.md section 3),
so one file reached through two spellings is read twice, as the original does.
"""

from __future__ import annotations

import errno
import os
import stat
from collections.abc import Callable
from dataclasses import dataclass, field

from . import syntax as s
from .diagnostics import Reporter
from .lexer import LexError, LineTable, tokenize
from .parser import SyntaxError_, leading_includes, parse_tokens

EXTENSIONS = (".xabsl", ".yabsl")
MAX_SOURCE_BYTES = 16 * 2**20  # one source file


def read_text(path: str) -> str:
    """Source bytes as text: latin-1 keeps every byte, so illegal ones reach the lexer.

    Only a regular file of at most ``MAX_SOURCE_BYTES`` is read (a FIFO would block, a device
    never ends); anything else is an OSError naming the reason.
    """
    info = os.stat(path)
    if not stat.S_ISREG(info.st_mode):
        kind = "a folder" if stat.S_ISDIR(info.st_mode) else "not a regular file"
        raise OSError(errno.EINVAL, f"it is {kind}")
    if info.st_size > MAX_SOURCE_BYTES:
        raise OSError(errno.EFBIG, f"it is larger than {MAX_SOURCE_BYTES // 2**20} MB")
    with open(path, "rb") as f:
        data = f.read(MAX_SOURCE_BYTES + 1)
    if len(data) > MAX_SOURCE_BYTES:
        raise OSError(errno.EFBIG, f"it is larger than {MAX_SOURCE_BYTES // 2**20} MB")
    return data.decode("latin-1")


@dataclass
class Parsed:
    """One file's parse: the syntax (None when it does not parse), its errors and includes."""

    file: s.File | None
    includes: list[s.Include]
    errors: list[tuple[str, int, int, str | None, int]] = field(default_factory=list)
    lines: LineTable | None = None  # made on first use by a run that keeps the parse

    def line_table(self, text: str) -> LineTable:
        if self.lines is None:
            self.lines = LineTable(text)
        return self.lines


class ParseCache:
    """Parses by path and text: a file whose text has not changed is not parsed again.

    An editor keeps one between runs; each path holds its latest parse only.
    """

    def __init__(self) -> None:
        self._entries: dict[str, tuple[str, Parsed]] = {}

    def parse(self, path: str, text: str) -> Parsed:
        entry = self._entries.get(path)
        if entry is not None and entry[0] == text:
            return entry[1]
        parsed = parse_file(path, text)
        self._entries[path] = (text, parsed)
        return parsed

    def latest(self, path: str) -> Parsed | None:
        """The latest parse of ``path``, if it was parsed."""
        entry = self._entries.get(path)
        return entry[1] if entry is not None else None


def load(
    agents_path: str,
    reporter: Reporter,
    read: Callable[[str], str] = read_text,
    cache: ParseCache | None = None,
) -> list[s.File]:
    """Parse the agents file and all included files, depth first in include order.

    Lexical and syntax errors are reported (the first per file, plus the first of each later
    state, agent or namespace declaration) and the file is left out; the includes at its head
    are still followed. ``read`` gives a file's text (an editor passes its unsaved buffers);
    ``cache`` keeps parses between runs.
    """
    files: list[s.File] = []
    seen: set[str] = {agents_path}
    pending: list[tuple[str, str | None, s.Pos, str]] = [(agents_path, None, 0, "")]
    while pending:
        path, parent, pos, written = pending.pop()
        try:
            text = read(path)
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
        parsed = cache.parse(path, text) if cache is not None else parse_file(path, text)
        reporter.add_source(path, text, parsed.line_table(text) if cache is not None else None)
        for message, line, column, hint, length in parsed.errors:
            reporter.report("error", message, path, line, column, hint, length)
        if parsed.file is not None:
            files.append(parsed.file)
        includes = parsed.includes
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


def parse_file(path: str, text: str) -> Parsed:
    """Tokenize and parse one file's text, keeping its errors rather than raising them."""
    try:
        tokens = tokenize(text)
    except LexError as err:
        error = (err.message, err.line, err.column, err.hint, 1)
        return Parsed(None, leading_includes(err.tokens or []), [error])
    try:
        parsed = parse_tokens(tokens, path, text)
    except SyntaxError_ as err:
        errors = [(e.message, e.line, e.column, e.hint, e.length) for e in [err, *err.later]]
        return Parsed(None, leading_includes(tokens), errors)
    return Parsed(parsed, parsed.includes)
