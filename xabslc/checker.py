"""Names, types and the rules of LANGUAGE.md: syntax objects in, the checked program out.

All semantic errors are collected; a part that fails yields ``None`` and its parents stay
silent, so one mistake gives one error.
"""

from __future__ import annotations

import re
from collections import Counter
from dataclasses import dataclass, field

from . import model as m
from . import syntax as s
from .diagnostics import Diagnostic, Reporter, did_you_mean

_TITLE = re.compile(r"title:([^\r\n]*)", re.IGNORECASE)
_KIND_WORDS = {
    m.SymbolKind.INPUT: "an input symbol",
    m.SymbolKind.OUTPUT: "an output symbol",
    m.SymbolKind.INTERNAL: "an internal symbol",
}


def title_of(header: str | None) -> str:
    """The ``Title:`` field of an initial comment (LANGUAGE.md 2.3), or ``""``."""
    found = _TITLE.search(header) if header else None
    return found.group(1).strip(" \t\r\n\f\v") if found else ""


@dataclass
class _Body:
    """A checked option body and its diagnostics, valid while its ``context`` holds."""

    context: tuple[object, ...]
    states: list[m.State]
    initial: str
    common_decision: m.If | None
    common_action: list[m.Action]
    diagnostics: list[Diagnostic]


@dataclass
class _Declared:
    """What the namespace files declare, checked, and the diagnostics they gave: valid while
    the namespace files are the same syntax objects (their texts unchanged)."""

    key: tuple[object, ...]  # whether every file parsed (and what the others write), the files
    enum_diagnostics: list[Diagnostic]  # the first pass over the enumerations
    file_diagnostics: list[list[Diagnostic]]  # each namespace file's, in order
    enumerations: dict[str, m.Enumeration]
    values: dict[str, dict[str, str]]
    enum_types: dict[str, m.Type]
    namespaces: list[m.Namespace]
    constants: dict[str, m.Constant]
    symbols: list[m.Symbol]
    tables: tuple[dict[str, m.Symbol], dict[str, m.Symbol], dict[str, m.Symbol]]
    behaviors: dict[str, m.Behavior]


@dataclass
class BodyMemo:
    """What the checker keeps between runs over one program (an editor's): the namespaces'
    declarations while their files are unchanged, and the checked option bodies by the syntax
    object of their declaration: a body is checked again only when its file changed (a new
    object) or when something it may refer to did (the namespaces or the options' signatures).
    """

    bodies: dict[s.OptionDecl, _Body] = field(default_factory=dict)
    declared: _Declared | None = None


class Checker:
    def __init__(
        self,
        files: list[s.File],
        reporter: Reporter,
        complete: bool = True,
        memo: BodyMemo | None = None,
        elsewhere: frozenset[str] | None = None,
    ) -> None:
        self.files = files
        self.memo = memo
        self.r = reporter
        # False when some file did not parse: names it declares are then unknown, so errors
        # about missing names could be wrong and are left out; ``elsewhere`` (when known) holds
        # the names written in those files, and only errors about these are left out.
        self.complete = complete
        self.elsewhere = elsewhere
        self.program = m.Program(title="")
        self.inputs: dict[str, m.Symbol] = {}
        self.outputs: dict[str, m.Symbol] = {}
        self.internals: dict[str, m.Symbol] = {}
        self.values: dict[str, dict[str, str]] = {}  # enum -> {short and full -> full}
        self.option_decls: list[tuple[s.File, s.OptionDecl]] = []
        self._file = ""
        self._where = reporter.lines("")
        self._readable: dict[str, tuple[m.Symbol | m.Constant, ...]] | None = None
        self._enum_types: dict[str, m.Type] = {}

    def enum_type(self, name: str) -> m.Type:
        """One shared Type object per enumeration (type checks compare by identity first)."""
        t = self._enum_types.get(name)
        if t is None:
            t = self._enum_types[name] = m.Type(m.Kind.ENUM, name)
        return t

    def readable(self) -> dict[str, tuple[m.Symbol | m.Constant, ...]]:
        """Every name an expression may read: constants, inputs, outputs, internals."""
        if self._readable is None:
            found: dict[str, tuple[m.Symbol | m.Constant, ...]] = {}
            tables = (self.program.constants, self.inputs, self.outputs, self.internals)
            for table in tables:
                for name, item in table.items():
                    found[name] = (*found.get(name, ()), item)
            self._readable = found
        return self._readable

    # ---- helpers -------------------------------------------------------------------------

    @property
    def file(self) -> str:
        """The file being checked; positions are offsets into it."""
        return self._file

    @file.setter
    def file(self, path: str) -> None:
        self._file = path
        self._where = self.r.lines(path)

    def span(self, pos: s.Pos) -> m.Span:
        return m.Span(self._file, *self._where(pos))

    def error(self, message: str, pos: s.Pos, hint: str | None = None, length: int = 1) -> None:
        self.r.error(message, self.file, pos, hint, length)

    def warning(self, message: str, pos: s.Pos, hint: str | None = None) -> None:
        self.r.warning(message, self.file, pos, hint)

    def name_error(self, message: str, name: s.Name, hint: str | None = None) -> None:
        self.error(message, name.pos, hint, len(name.text))

    def missing(self, message: str, name: s.Name, hint: str | None = None) -> None:
        """An unknown name: an error unless a file that did not parse may declare it."""
        known = self.elsewhere
        if self.complete or (known is not None and not _written(name.text, known)):
            self.name_error(message, name, hint)

    # ---- the whole program ---------------------------------------------------------------

    def run(self, agents_path: str) -> m.Program:
        p = self.program
        p.files = [f.path for f in self.files]
        first = self.files[0] if self.files and self.files[0].path == agents_path else None
        p.title = title_of(first.header) if first else ""
        namespace_files = [f for f in self.files if isinstance(f.body, s.NamespaceDecl)]
        key = (self.complete, self.elsewhere, *namespace_files)
        kept = self.memo.declared if self.memo is not None else None
        start = len(self.r.diagnostics)
        if kept is not None and kept.key == key:
            self._restore(kept)
        else:
            kept = None
            for f in namespace_files:  # enumerations first: used before their declaration
                assert isinstance(f.body, s.NamespaceDecl)
                self.file = f.path
                for item in f.body.items:
                    if isinstance(item, s.EnumDecl):
                        self._enum(item, f.body.name.text)
        enum_diagnostics = self.r.diagnostics[start:]
        file_diagnostics: list[list[Diagnostic]] = []
        agents_file: str | None = None
        for f in self.files:
            self.file = f.path
            body = f.body
            if isinstance(body, s.NamespaceDecl):
                if kept is not None:
                    self.r.replay(kept.file_diagnostics[len(file_diagnostics)])
                    file_diagnostics.append([])
                    continue
                reported = len(self.r.diagnostics)
                self._namespace(body)
                file_diagnostics.append(self.r.diagnostics[reported:])
            elif isinstance(body, s.OptionDecl):
                self.option_decls.append((f, body))
            elif isinstance(body, list):
                if agents_file is not None:
                    self.name_error(
                        f"agents are already declared in `{agents_file}`",
                        body[0].name,
                        "only the agents file may declare agents",
                    )
                    continue
                agents_file = f.path
                for agent in body:
                    self._agent_decl(agent)
            else:
                self.error(
                    "the file declares nothing",
                    f.end,
                    "a source file holds one namespace, one option or the agents",
                )
        if self.memo is not None and kept is None:
            self.memo.declared = self._declared(key, enum_diagnostics, file_diagnostics)
        for f, decl in self.option_decls:
            self.file = f.path
            self._option_signature(decl)
        self._option_bodies()
        for checked in p.agents:
            if checked.root not in p.options and self.complete:
                self.r.at_span(
                    "error",
                    f"no option `{checked.root}` for agent `{checked.name}`",
                    checked.span,
                    did_you_mean(checked.root, p.options),
                    len(checked.root),
                )
        if agents_file is None and self.files and self.complete:
            self.file = agents_path
            self.error("no agent is declared", 0, 'declare one: agent id("Title", option);')
        return p

    def _declared(
        self,
        key: tuple[object, ...],
        enum_diagnostics: list[Diagnostic],
        file_diagnostics: list[list[Diagnostic]],
    ) -> _Declared:
        p = self.program
        return _Declared(
            key,
            enum_diagnostics,
            file_diagnostics,
            p.enumerations,
            self.values,
            self._enum_types,
            p.namespaces,
            p.constants,
            p.symbols,
            (self.inputs, self.outputs, self.internals),
            p.behaviors,
        )

    def _restore(self, kept: _Declared) -> None:
        """The namespaces' declarations as an earlier run checked them (nothing changes them
        after the namespaces are checked) and, in order, the diagnostics they gave."""
        p = self.program
        p.enumerations, self.values, self._enum_types = (
            kept.enumerations,
            kept.values,
            kept.enum_types,
        )
        p.namespaces, p.constants, p.symbols = kept.namespaces, kept.constants, kept.symbols
        self.inputs, self.outputs, self.internals = kept.tables
        p.behaviors = kept.behaviors
        self.r.replay(kept.enum_diagnostics)

    def _option_bodies(self) -> None:
        """Check every option's body, or take it from the memo when nothing it reads changed."""
        context = self._context()
        count = Counter(decl.name.text for _, decl in self.option_decls)
        kept: dict[s.OptionDecl, _Body] = {}
        for f, decl in self.option_decls:
            self.file = f.path
            option = self.program.options.get(decl.name.text)
            if option is None:
                continue
            if count[option.name] > 1:  # bodies of one name all fill the first's option
                self._option_body(decl, option)
                continue
            body = self.memo.bodies.get(decl) if self.memo is not None else None
            if body is not None and body.context == context:
                option.states, option.initial = body.states, body.initial
                option.common_decision = body.common_decision
                option.common_action = body.common_action
                self.r.replay(body.diagnostics)
            else:
                first = len(self.r.diagnostics)
                self._option_body(decl, option)
                body = _Body(
                    context,
                    option.states,
                    option.initial,
                    option.common_decision,
                    option.common_action,
                    self.r.diagnostics[first:],
                )
            kept[decl] = body
        if self.memo is not None:
            self.memo.bodies = kept

    def _context(self) -> tuple[object, ...]:
        """What an option body may refer to: every namespace file (the same syntax object
        while its text is unchanged) and every option's name and parameters; and, where some
        file did not parse, the names written in it."""
        namespaces = tuple(f for f in self.files if isinstance(f.body, s.NamespaceDecl))
        signatures = tuple(
            (o.name, tuple((q.name, q.type) for q in o.parameters))
            for o in self.program.options.values()
        )
        return (self.complete, self.elsewhere, namespaces, signatures)

    # ---- namespaces ----------------------------------------------------------------------

    def _namespace(self, ns: s.NamespaceDecl) -> None:
        behaviors = bool(ns.items) and isinstance(ns.items[0], s.BehaviorDecl)
        self.program.namespaces.append(
            m.Namespace(ns.name.text, ns.title, behaviors, ns.doc, self.span(ns.name.pos))
        )
        if not ns.items:
            self.name_error(f"namespace `{ns.name.text}` declares nothing", ns.name)
        mixed = False
        for item in ns.items:
            if isinstance(item, s.BehaviorDecl) != behaviors and not mixed:
                mixed = True
                what = "symbols" if behaviors else "basic behaviours"
                self.name_error(
                    f"namespace `{ns.name.text}` mixes symbols and basic behaviours",
                    item.name,
                    f"move the {what} into a namespace of their own",
                )
            if isinstance(item, s.ConstDecl):
                self._constant(item, ns.name.text)
            elif isinstance(item, s.SymbolDecl):
                self._symbol(item, ns.name.text)
            elif isinstance(item, s.BehaviorDecl):
                self._behavior(item, ns.name.text)

    def _enum(self, decl: s.EnumDecl, namespace: str) -> None:
        name = decl.name.text
        if name in self.program.enumerations:
            self.name_error(f"enumeration `{name}` is defined more than once", decl.name)
            return
        lookup: dict[str, str] = {}  # short and full name -> full name
        for value in decl.values:
            f = f"{name}.{value.text}"
            if value.text in lookup:
                self.name_error(f"value `{value.text}` is defined more than once", value)
                continue
            lookup[value.text] = f
        full = list(lookup.values())
        for f in full:
            lookup[f] = f
        self.values[name] = lookup
        self.program.enumerations[name] = m.Enumeration(
            name, full, decl.internal, decl.doc, self.span(decl.name.pos), namespace
        )

    def _type(self, ref: s.TypeRef) -> m.Type | None:
        if ref.kind == "float":
            return m.DECIMAL
        if ref.kind == "bool":
            return m.BOOLEAN
        assert ref.enum is not None
        if ref.enum.text not in self.program.enumerations:
            self.missing(
                f"no enumeration `{ref.enum.text}`",
                ref.enum,
                did_you_mean(ref.enum.text, self.program.enumerations),
            )
            return None
        return self.enum_type(ref.enum.text)

    def _doc_only(self, t: m.Type, range_: str | None, measure: str | None, pos: s.Pos) -> None:
        if t.kind is not m.Kind.DECIMAL and (range_ or measure):
            self.warning(
                f"a range or measure on a {t.kind.value} value is ignored",
                pos,
                "ranges and measures document decimal values only",
            )

    def _parameters(self, owner: str, decls: list[s.ParamDecl]) -> list[m.Parameter]:
        params: list[m.Parameter] = []
        for d in decls:
            t = self._type(d.type)
            short = d.name.text[1:] if d.name.text.startswith("@") else d.name.text
            if any(p.short == short for p in params):
                self.name_error(f"parameter `{d.name.text}` is defined more than once", d.name)
                continue
            if t is None:
                continue
            self._doc_only(t, d.range, d.measure, d.name.pos)
            params.append(
                m.Parameter(
                    f"{owner}.{short}", short, t, d.range, d.measure, d.doc, self.span(d.name.pos)
                )
            )
        return params

    def _constant(self, decl: s.ConstDecl, namespace: str) -> None:
        name = decl.name.text
        if name in self.program.constants:
            self.name_error(f"constant `{name}` is defined more than once", decl.name)
            return
        text = ("-" if decl.negative else "") + decl.text
        self.program.constants[name] = m.Constant(
            name, text, float(text), decl.measure, decl.doc, self.span(decl.name.pos), namespace
        )

    def _symbol(self, decl: s.SymbolDecl, namespace: str) -> None:
        kind = m.SymbolKind(decl.kind)
        table = self._table(kind)
        name = decl.name.text
        if name in table:
            self.name_error(
                f"{_KIND_WORDS[kind][3:]} `{name}` is defined more than once",
                decl.name,
                f"first defined at {_where(table[name].span)}",
            )
            return
        if decl.params is not None and kind is not m.SymbolKind.INPUT:
            self.name_error(
                f"{_KIND_WORDS[kind]} cannot take parameters",
                decl.name,
                "only input symbols take parameters",
            )
            return
        t = self._type(decl.type)
        if t is None:
            return
        self._doc_only(t, decl.range, decl.measure, decl.name.pos)
        params = self._parameters(name, decl.params or [])
        symbol = m.Symbol(
            name,
            kind,
            t,
            params,
            decl.range,
            decl.measure,
            decl.doc,
            self.span(decl.name.pos),
            namespace,
        )
        table[name] = symbol
        self.program.symbols.append(symbol)

    def _table(self, kind: m.SymbolKind) -> dict[str, m.Symbol]:
        if kind is m.SymbolKind.INPUT:
            return self.inputs
        return self.outputs if kind is m.SymbolKind.OUTPUT else self.internals

    def _behavior(self, decl: s.BehaviorDecl, namespace: str) -> None:
        name = decl.name.text
        if name in self.program.behaviors:
            self.name_error(f"basic behaviour `{name}` is defined more than once", decl.name)
            return
        self.program.behaviors[name] = m.Behavior(
            name,
            self._parameters(name, decl.params),
            decl.doc,
            self.span(decl.name.pos),
            namespace,
        )

    def _agent_decl(self, decl: s.AgentDecl) -> None:
        if any(a.name == decl.name.text for a in self.program.agents):
            self.name_error(f"agent `{decl.name.text}` is defined more than once", decl.name)
            return
        self.program.agents.append(
            m.Agent(decl.name.text, decl.title, decl.root.text, decl.doc, self.span(decl.root.pos))
        )

    # ---- options -------------------------------------------------------------------------

    def _option_signature(self, decl: s.OptionDecl) -> None:
        name = decl.name.text
        if name in self.program.options:
            self.name_error(f"option `{name}` is defined more than once", decl.name)
            return
        option = m.Option(
            name,
            self._parameters(name, decl.params),
            [],
            "",
            doc=decl.doc,
            span=self.span(decl.name.pos),
            file=self.file,
        )
        self.program.options[name] = option

    def _option_body(self, decl: s.OptionDecl, option: m.Option) -> None:
        from .check_option import OptionChecker

        OptionChecker(self, decl, option).run()


def _where(span: m.Span | None) -> str:
    return f"{span.file}:{span.line}" if span else "elsewhere"


def _written(name: str, names: frozenset[str]) -> bool:
    """True when ``name`` is among ``names``, or is an element's full name (``gait.fast``)
    whose enumeration and element both are."""
    bare = name.lstrip("@")
    enum, _, element = bare.rpartition(".")
    return bare in names or (enum in names and element in names)


def check(
    files: list[s.File],
    reporter: Reporter,
    agents_path: str,
    complete: bool = True,
    memo: BodyMemo | None = None,
    elsewhere: frozenset[str] | None = None,
) -> m.Program:
    """Check the parsed ``files``; with ``complete`` false some file did not parse, and
    ``elsewhere`` (None: unknown) holds the names written in the files that did not."""
    return Checker(files, reporter, complete, memo, elsewhere).run(agents_path)
