"""The programs of an editor's workspace: which agents files there are, which files each one
reads, and their diagnostics after each edit.

Each agents file is a program with a :class:`~xabslc.session.Session` of its own (its checked
option bodies); all share one parse cache, so a file included by several programs is parsed
once per text. Open documents are read from their buffers, other files from disk (kept while
their modification time and size are unchanged).
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from functools import cache

from .. import CompileResult, compile_file
from .. import model as m
from .. import syntax as s
from ..checker import check
from ..diagnostics import Diagnostic, Reporter
from ..session import Session
from ..sources import EXTENSIONS, ParseCache, read_text
from . import index as ix


@cache
def normal(path: str) -> str:
    """A path as the workspace keys files (normalised once per spelling: every run asks)."""
    return os.path.normpath(path)


_SKIPPED_FOLDERS = frozenset({"node_modules", "__pycache__", "site", "out", "build"})
_AGENT = re.compile(r"^\s*agent\s+[A-Za-z_]", re.MULTILINE)
_DEPTH = 6  # how deep below a workspace folder agents files are looked for


@dataclass
class Program:
    """One agents file and what its last run read and found."""

    agents: str
    session: Session
    files: list[str] = field(default_factory=list)  # the paths the last run read, in order
    result: CompileResult | None = None
    index: ix.Index | None = None  # made on the first request that needs it after a run
    model: m.Program | None = None  # the checked program, also where some file does not parse
    occurrences: ix.Kept = field(default_factory=dict)  # each file's, between index builds


class Workspace:
    def __init__(self, roots: Iterable[str] = ()) -> None:
        self.roots = [normal(r) for r in roots]
        self.buffers: dict[str, str] = {}
        self.parses = ParseCache()
        self.programs: dict[str, Program] = {}
        self._disk: dict[str, tuple[int, int, str]] = {}
        self._scanned: set[str] = set()
        self._good: dict[str, s.File] = {}  # each file's latest parse without errors

    # ---- texts ---------------------------------------------------------------------------

    def read(self, path: str) -> str:
        """A file's text: its open buffer, else the disk's (raises OSError like a read)."""
        key = normal(path)
        if key in self.buffers:
            return self.buffers[key]
        stat = os.stat(key)
        kept = self._disk.get(key)
        if kept is not None and kept[:2] == (stat.st_mtime_ns, stat.st_size):
            return kept[2]
        text = read_text(key)
        self._disk[key] = (stat.st_mtime_ns, stat.st_size, text)
        return text

    def open(self, path: str, text: str) -> None:
        self.buffers[normal(path)] = text

    def close(self, path: str) -> None:
        self.buffers.pop(normal(path), None)

    # ---- programs ------------------------------------------------------------------------

    def discover(self, near: str | None = None) -> None:
        """Find the agents files in the workspace folders (once each), and in the folder of
        ``near`` and the folders above it when it lies outside them."""
        folders = list(self.roots)
        if near is not None and not any(_inside(near, r) for r in self.roots):
            here = os.path.dirname(normal(near))
            folders += [here, os.path.dirname(here)]
        for folder in folders:
            if folder in self._scanned:
                continue
            self._scanned.add(folder)
            deep = _DEPTH if folder in self.roots else 1
            for path in _sources(folder, deep):
                if self.is_agents_file(path):
                    self.add_program(path)

    def is_agents_file(self, path: str) -> bool:
        try:
            text = self.read(path)
        except OSError:
            return False
        parsed = self.parses.parse(path, text).file
        if parsed is not None:
            return isinstance(parsed.body, list)
        return _AGENT.search(text) is not None

    def add_program(self, agents: str) -> Program:
        agents = normal(agents)
        program = self.programs.get(agents)
        if program is None:
            program = Program(agents, Session(parses=self.parses))
            self.programs[agents] = program
        return program

    def containing(self, path: str) -> list[Program]:
        key = normal(path)
        return [p for p in self.programs.values() if key in p.files or p.agents == key]

    def run(self, program: Program) -> None:
        """Check the program again: files whose text changed are parsed, the rest reused."""
        read_paths: list[str] = []

        def read(path: str) -> str:
            read_paths.append(normal(path))
            return self.read(path)

        program.session.read = read
        program.result = compile_file(program.agents, session=program.session, code=False)
        program.files = read_paths
        program.index = None
        program.model = None
        for path in read_paths:
            parsed = self.parses.latest(path)
            if parsed is not None and parsed.file is not None:
                self._good[path] = parsed.file

    def ensure_run(self) -> None:
        for program in self.programs.values():
            if program.result is None:
                self.run(program)

    # ---- diagnostics ---------------------------------------------------------------------

    def diagnostics(self, programs: Iterable[Program]) -> dict[str, list[Diagnostic]]:
        """Every file of ``programs`` with its diagnostics from all programs that read it."""
        files = {f for p in programs for f in p.files}
        found: dict[str, list[Diagnostic]] = {f: [] for f in files}
        sources = [
            p
            for p in self.programs.values()
            if p.result is not None and files.intersection(p.files)
        ]
        seen: set[tuple[str, str, str, int, int]] = set()  # a file read by two programs
        for program in sources:
            assert program.result is not None
            for d in program.result.diagnostics:
                path = normal(d.file) if d.file else program.agents
                if path not in found:
                    continue
                if len(sources) > 1:
                    key = (path, d.severity, d.message, d.line, d.column)
                    if key in seen:
                        continue
                    seen.add(key)
                found[path].append(d)
        return found

    def syntax_only(self, path: str) -> list[Diagnostic]:
        """The lexical and syntax errors of a file that no program reads."""
        try:
            text = self.read(path)
        except OSError:
            return []
        reporter = Reporter()
        reporter.add_source(path, text)
        for message, line, column, hint, length in self.parses.parse(path, text).errors:
            reporter.report("error", message, path, line, column, hint, length)
        return reporter.diagnostics

    # ---- navigation ----------------------------------------------------------------------

    def index(self, program: Program) -> ix.Index:
        """The program's occurrence index, made from its last run."""
        if program.index is None:
            texts, parsed = self._parsed(program)
            model = self.model(program)
            program.index = ix.build(model, parsed, texts, program.occurrences)
        return program.index

    def model(self, program: Program) -> m.Program:
        """The program as last checked; where some file does not parse, the others checked
        with that file as it last parsed (so completion knows its option while it is typed)."""
        if program.model is None:
            program.model = program.result.model if program.result is not None else None
        if program.model is None:
            texts, parsed = self._parsed(program)
            reporter = Reporter()
            for path, text in texts.items():
                reporter.add_source(path, text)
            program.model = check(parsed, reporter, program.agents, complete=False)
        return program.model

    def option_of(self, path: str) -> str | None:
        """The option a file declares (as it last parsed)."""
        key = normal(path)
        try:
            syntax = self.parses.parse(key, self.read(key)).file or self._good.get(key)
        except OSError:
            return None
        return syntax.body.name.text if syntax and isinstance(syntax.body, s.OptionDecl) else None

    def _parsed(self, program: Program) -> tuple[dict[str, str], list[s.File]]:
        """The texts of the program's files, and their syntax: a file that does not parse now
        as it last parsed."""
        texts: dict[str, str] = {}
        parsed = []
        for path in dict.fromkeys(program.files):
            try:
                texts[path] = self.read(path)
            except OSError:
                continue
            syntax = self.parses.parse(path, texts[path]).file
            if syntax is not None:
                self._good[path] = syntax
            else:  # while a file is being typed: its declarations as they last parsed
                syntax = self._good.get(path)
            if syntax is not None:
                parsed.append(syntax)
        return texts, parsed

    def index_for(self, path: str) -> ix.Index | None:
        """The index of the first program reading ``path``."""
        programs = self.containing(path)
        return self.index(programs[0]) if programs else None

    def model_for(self, path: str) -> m.Program | None:
        """The checked program of the first program reading ``path``."""
        programs = self.containing(path)
        return self.model(programs[0]) if programs else None


def _inside(path: str, folder: str) -> bool:
    path = normal(path)
    return path == folder or path.startswith(folder.rstrip(os.sep) + os.sep)


def _sources(folder: str, depth: int) -> Iterator[str]:
    """The source files below ``folder`` (hidden and build folders left out)."""
    base = folder.rstrip(os.sep).count(os.sep)
    for here, subfolders, names in os.walk(folder):
        if here.count(os.sep) - base >= depth:
            subfolders[:] = []
        subfolders[:] = sorted(
            d for d in subfolders if not d.startswith(".") and d not in _SKIPPED_FOLDERS
        )
        for name in sorted(names):
            if name.endswith(EXTENSIONS):
                yield os.path.join(here, name)
