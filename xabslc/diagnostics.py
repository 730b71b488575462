"""Diagnostics: what went wrong, where, and what to do about it; as text or JSON."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import asdict, dataclass
from typing import Any

from .lexer import LineTable
from .model import Span


@dataclass
class Diagnostic:
    severity: str  # "error" | "warning" | "note" (context for the diagnostics around it)
    message: str
    file: str
    line: int
    column: int
    hint: str | None = None
    source: str | None = None  # the source line, without its line end
    length: int = 1  # how many characters the caret marks

    def __str__(self) -> str:
        return self.render()

    @property
    def is_error(self) -> bool:
        return self.severity == "error"

    @property
    def code(self) -> str | None:
        """The diagnostic's stable code (``XABSL0301``), from the table in codes.py."""
        from .codes import code_of

        return code_of(self.message)

    def render(self) -> str:
        """``file:line:col: severity: message [CODE]``, the source line, a caret and the hint."""
        code = self.code
        tag = f" [{code}]" if code else ""
        lines = [f"{self.file}:{self.line}:{self.column}: {self.severity}: {self.message}{tag}"]
        if self.source is not None:
            shown = self.source.replace("\t", " ")
            lines.append(f"  {shown}")
            width = max(1, min(self.length, len(shown) - self.column + 1))
            lines.append("  " + " " * (self.column - 1) + "^" + "~" * (width - 1))
        if self.hint:
            lines.append(f"  hint: {self.hint}")
        return "\n".join(lines)

    def to_json(self) -> dict[Any, Any]:
        data = asdict(self)
        data.pop("length")
        data["end_column"] = self.column + self.length
        data["code"] = self.code
        return data


def render_all(diagnostics: Iterable[Diagnostic]) -> str:
    return "\n".join(d.render() for d in diagnostics)


def to_json(diagnostics: list[Diagnostic]) -> str:
    """One JSON document: ``{"errors": n, "warnings": n, "diagnostics": [...]}``."""
    import json

    errors = sum(d.is_error for d in diagnostics)
    return json.dumps(
        {
            "errors": errors,
            "warnings": sum(d.severity == "warning" for d in diagnostics),
            "diagnostics": [d.to_json() for d in diagnostics],
        },
        indent=2,
    )


def did_you_mean(name: str, candidates: Iterable[str]) -> str | None:
    """A hint naming the closest candidate, if one is close enough."""
    import difflib

    found = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return f"did you mean `{found[0]}`?" if found else None


MAX_ERRORS = 100  # a compilation stops at this many errors


class TooManyErrors(Exception):
    """Raised by :class:`Reporter` at its ``MAX_ERRORS``-th error to stop the compilation."""


class Reporter:
    """Collects diagnostics, attaching the source line each one points at; stops the
    compilation (:class:`TooManyErrors`) at the ``MAX_ERRORS``-th error."""

    def __init__(self) -> None:
        self.diagnostics: list[Diagnostic] = []
        self.error_count = 0
        self._texts: dict[str, str] = {}
        self._tables: dict[str, LineTable] = {}
        self.unread: set[str] = set()  # source files that could not be read

    def add_source(self, path: str, text: str, lines: LineTable | None = None) -> None:
        """A file's text, and its line table if already made (an editor keeps them)."""
        self._texts[path] = text
        if lines is not None:
            self._tables[path] = lines

    @property
    def texts(self) -> dict[str, str]:
        """The text of every source file read, by path."""
        return self._texts

    def source_line(self, path: str, line: int) -> str | None:
        text = self._texts.get(path)
        if text is None:
            return None
        starts = self.lines(path).starts
        if not 0 < line <= len(starts):
            return None
        end = starts[line] - 1 if line < len(starts) else len(text)
        return text[starts[line - 1] : end].rstrip("\r")

    def report(
        self,
        severity: str,
        message: str,
        file: str,
        line: int,
        column: int,
        hint: str | None = None,
        length: int = 1,
    ) -> None:
        source = self.source_line(file, line)
        if source is not None:  # a mark ends with its line
            length = max(1, min(length, len(source) - column + 1))
        self.diagnostics.append(
            Diagnostic(severity, message, file, line, column, hint, source, length)
        )
        if severity == "error":
            self.error_count += 1
            if self.error_count >= MAX_ERRORS:
                raise TooManyErrors(f"stopped after {MAX_ERRORS} errors")

    def replay(self, diagnostics: list[Diagnostic]) -> None:
        """Diagnostics an earlier run made of unchanged sources (an editor's), counted as if
        reported again."""
        for d in diagnostics:
            self.diagnostics.append(d)
            if d.is_error:
                self.error_count += 1
                if self.error_count >= MAX_ERRORS:
                    raise TooManyErrors(f"stopped after {MAX_ERRORS} errors")

    def lines(self, file: str) -> LineTable:
        """The offset-to-line table of a source file."""
        table = self._tables.get(file)
        if table is None:
            table = self._tables[file] = LineTable(self._texts.get(file, ""))
        return table

    def where(self, file: str, offset: int) -> tuple[int, int]:
        """Line and column of a character offset in a source file."""
        return self.lines(file)(offset)

    def error(
        self, message: str, file: str, offset: int, hint: str | None = None, length: int = 1
    ) -> None:
        self.report("error", message, file, *self.where(file, offset), hint, length)

    def warning(
        self, message: str, file: str, offset: int, hint: str | None = None, length: int = 1
    ) -> None:
        self.report("warning", message, file, *self.where(file, offset), hint, length)

    def at_span(
        self,
        severity: str,
        message: str,
        span: Span | None,
        hint: str | None = None,
        length: int = 1,
    ) -> None:
        if span is None:
            self.report(severity, message, "", 1, 1, hint, length)
        else:
            self.report(severity, message, span.file, span.line, span.column, hint, length)

    @property
    def errors(self) -> int:
        return self.error_count
