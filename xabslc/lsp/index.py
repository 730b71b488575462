"""Where each name of a program is declared and used: the occurrences behind navigation.

The parsed files give the positions (every name in the syntax keeps its offset); the checked
program says what a name means: a symbol, a constant, an enumeration value where the compared
or assigned type is an enumeration, a parameter of the option, behaviour or input called.
"""

from __future__ import annotations

import os
from bisect import bisect_right
from dataclasses import dataclass, field

from .. import model as m
from .. import syntax as s
from ..lexer import LineTable

KINDS = (
    "symbol",
    "constant",
    "enum",
    "value",
    "option",
    "behavior",
    "state",
    "parameter",
    "file",
    "agent",
)


@dataclass(frozen=True)
class Key:
    """What a name means: its kind, full name and, for states and parameters, their owner."""

    kind: str  # one of KINDS
    name: str
    owner: str = ""  # the option of a state; the option, behaviour or input of a parameter


@dataclass(frozen=True)
class Occurrence:
    key: Key
    file: str
    start: int  # character offset of the name in its file
    length: int
    definition: bool = False

    @property
    def end(self) -> int:
        return self.start + self.length


@dataclass
class Index:
    program: m.Program
    texts: dict[str, str]  # every file's text by path
    by_file: dict[str, list[Occurrence]] = field(default_factory=dict)
    by_key: dict[Key, list[Occurrence]] = field(default_factory=dict)
    options_of: dict[str, str] = field(default_factory=dict)  # file -> option declared in it
    _tables: dict[str, LineTable] = field(default_factory=dict)
    _starts: dict[str, list[int]] = field(default_factory=dict)

    def add(self, occurrence: Occurrence) -> None:
        self.by_file.setdefault(occurrence.file, []).append(occurrence)
        self.by_key.setdefault(occurrence.key, []).append(occurrence)

    def finish(self) -> None:
        for found in self.by_file.values():
            found.sort(key=lambda o: o.start)
        self._starts = {f: [o.start for o in found] for f, found in self.by_file.items()}

    def at(self, file: str, offset: int) -> Occurrence | None:
        """The occurrence whose name covers ``offset`` (or ends right there)."""
        found = self.by_file.get(file, [])
        i = bisect_right(self._starts.get(file, []), offset) - 1
        if i >= 0 and found[i].start <= offset <= found[i].end:
            return found[i]
        return None

    def definitions(self, key: Key) -> list[Occurrence]:
        return [o for o in self.by_key.get(key, []) if o.definition]

    def references(self, key: Key) -> list[Occurrence]:
        return self.by_key.get(key, [])

    def lines(self, file: str) -> LineTable:
        table = self._tables.get(file)
        if table is None:
            table = self._tables[file] = LineTable(self.texts.get(file, ""))
        return table

    def offset(self, file: str, line: int, character: int) -> int:
        """The offset of a 0-based line and character (the protocol's positions)."""
        starts = self.lines(file).starts
        if line >= len(starts):
            return len(self.texts.get(file, ""))
        return starts[line] + character

    def position(self, file: str, offset: int) -> tuple[int, int]:
        """0-based line and character of an offset."""
        line, column = self.lines(file)(offset)
        return line - 1, column - 1


# A file's occurrences, kept while its syntax object and the program's declarations are those
# they were found with: (syntax, declarations, occurrences).
Kept = dict[str, tuple[s.File, object, list[Occurrence]]]


def declarations(program: m.Program, files: list[s.File]) -> object:
    """What resolving a file's names depends on: the namespace files (each the same syntax
    object while unchanged) and the options' names and parameters."""
    namespaces = tuple(f for f in files if isinstance(f.body, s.NamespaceDecl))
    signatures = tuple(
        (o.name, tuple((q.name, q.type) for q in o.parameters)) for o in program.options.values()
    )
    return (namespaces, signatures)


def build(
    program: m.Program, files: list[s.File], texts: dict[str, str], kept: Kept | None = None
) -> Index:
    """The index of a checked program over its parsed files; ``kept`` (updated) holds each
    file's occurrences from an earlier build, walked again only where something changed."""
    index = Index(program, texts)
    walker = _Walker(program)
    context = declarations(program, files)
    for f in files:
        old = kept.get(f.path) if kept is not None else None
        if old is not None and old[0] is f and old[1] == context:
            found = old[2]
        else:
            found = walker.file(f)
            if kept is not None:
                kept[f.path] = (f, context, found)
        for occurrence in found:
            index.add(occurrence)
        if isinstance(f.body, s.OptionDecl):
            index.options_of[f.path] = f.body.name.text
    index.finish()
    return index


def include_target(including: str, written: str) -> str:
    """The path an include names, as the compiler joins it."""
    return os.path.normpath(os.path.join(os.path.dirname(including), written))


class _Walker:
    def __init__(self, program: m.Program) -> None:
        self.p = program
        self.found: list[Occurrence] = []
        self.symbols: dict[str, m.Symbol] = {}
        for symbol in program.symbols:
            self.symbols.setdefault(symbol.name, symbol)
        self.owners: dict[str, list[str]] = {}  # a value's short or full name -> enumerations
        for enum in program.enumerations.values():
            for full in enum.values:
                self.owners.setdefault(full, []).append(enum.name)
                self.owners.setdefault(full[len(enum.name) + 1 :], []).append(enum.name)
        self.path = ""
        self.option: m.Option | None = None

    def add(self, key: Key, pos: int, length: int, definition: bool = False) -> None:
        self.found.append(Occurrence(key, self.path, pos, length, definition))

    def name(self, key: Key, name: s.Name, definition: bool = False) -> None:
        text = name.text
        if text.startswith("@"):
            self.add(key, name.pos + 1, len(text) - 1, definition)
        else:
            self.add(key, name.pos, len(text), definition)

    # ---- files and declarations --------------------------------------------------------

    def file(self, f: s.File) -> list[Occurrence]:
        """The occurrences of one file."""
        self.path = f.path
        self.found = []
        for inc in f.includes:
            self.add(Key("file", include_target(f.path, inc.path)), inc.pos + 1, len(inc.path))
        body = f.body
        if isinstance(body, s.NamespaceDecl):
            for item in body.items:
                self.namespace_item(item)
        elif isinstance(body, s.OptionDecl):
            self.option_decl(body)
        elif isinstance(body, list):
            for agent in body:
                self.name(Key("agent", agent.name.text), agent.name, True)
                self.name(Key("option", agent.root.text), agent.root)
        return self.found

    def type_ref(self, ref: s.TypeRef) -> None:
        if ref.enum is not None:
            self.name(Key("enum", ref.enum.text), ref.enum)

    def params(self, owner: str, params: list[s.ParamDecl] | None) -> None:
        for p in params or []:
            self.name(Key("parameter", p.name.text.lstrip("@"), owner), p.name, True)
            self.type_ref(p.type)

    def namespace_item(self, item: s.NsItem) -> None:
        if isinstance(item, s.ConstDecl):
            self.name(Key("constant", item.name.text), item.name, True)
        elif isinstance(item, s.SymbolDecl):
            self.name(Key("symbol", item.name.text), item.name, True)
            self.type_ref(item.type)
            self.params(item.name.text, item.params)
        elif isinstance(item, s.EnumDecl):
            self.name(Key("enum", item.name.text), item.name, True)
            for value in item.values:
                self.name(Key("value", f"{item.name.text}.{value.text}"), value, True)
        else:
            self.name(Key("behavior", item.name.text), item.name, True)
            self.params(item.name.text, item.params)

    def option_decl(self, decl: s.OptionDecl) -> None:
        name = decl.name.text
        self.option = self.p.options.get(name)
        self.name(Key("option", name), decl.name, True)
        self.params(name, decl.params)
        if decl.common_decision is not None:
            self.tree(decl.common_decision)
        for item in decl.common_action or []:
            self.action(item)
        for st in decl.states:
            self.name(Key("state", st.name.text, name), st.name, True)
            if st.decision is not None:
                self.tree(st.decision.tree)
            for item in st.actions:
                self.action(item)

    # ---- decisions and actions ---------------------------------------------------------

    def tree(self, t: s.Tree) -> None:
        while isinstance(t, s.IfTree):
            self.exp(t.cond, None)
            self.tree(t.then)
            if t.else_ is None:
                return
            t = t.else_
        if t.target is not None and self.option is not None:
            self.name(Key("state", t.target.text, self.option.name), t.target)

    def action(self, item: s.ActionItem) -> None:
        if isinstance(item, s.Assign):
            target = self.symbols.get(item.target.text)
            if target is not None:
                self.name(Key("symbol", target.name), item.target)
            self.exp(item.value, target.type.enum if target is not None else None)
            return
        callee = item.callee.text
        kind = "behavior"
        if item.kind != "behavior" and callee in self.p.options:
            kind = "option"
        elif callee not in self.p.behaviors:
            kind = "option" if item.kind == "option" else ""
        parameters: list[m.Parameter] = []
        if kind:
            self.name(Key(kind, callee), item.callee)
            owner = self.p.options.get(callee) if kind == "option" else self.p.behaviors.get(callee)
            parameters = owner.parameters if owner is not None else []
        self.arguments(callee, parameters, item.args)

    def arguments(self, owner: str, parameters: list[m.Parameter], args: list[s.Arg]) -> None:
        by_name = {p.short: p for p in parameters} | {p.name: p for p in parameters}
        for arg in args:
            p = by_name.get(arg.name.text)
            if p is not None:
                self.add(Key("parameter", p.short, owner), arg.name.pos, len(arg.name.text))
            self.exp(arg.value, p.type.enum if p is not None else None)

    # ---- expressions -------------------------------------------------------------------

    def exp(self, e: s.Exp, enum: str | None) -> None:
        t = type(e)
        if t is s.Ref:
            self.ref(e, enum)  # type: ignore[arg-type]
        elif t is s.Binary:
            assert isinstance(e, s.Binary)
            compared = self.enum_of(e.left) if e.op in ("==", "!=") else None
            self.exp(e.left, None)
            self.exp(e.right, compared)
        elif t is s.Cond:
            assert isinstance(e, s.Cond)
            self.exp(e.cond, None)
            self.exp(e.then, enum)
            self.exp(e.else_, enum)
        elif t is s.Unary:
            assert isinstance(e, s.Unary)
            self.exp(e.operand, None)

    def ref(self, e: s.Ref, enum: str | None) -> None:
        name = e.name.text
        if name.startswith("@"):
            if self.option is not None:
                self.name(Key("parameter", name[1:], self.option.name), e.name)
            return
        if name in self.p.constants:
            self.name(Key("constant", name), e.name)
        elif name in self.symbols:
            self.name(Key("symbol", name), e.name)
            symbol = self.symbols[name]
            if e.args is not None:
                self.arguments(name, symbol.parameters, e.args)
            return
        else:
            owners = self.owners.get(name, [])
            owner = enum if enum in owners else (owners[0] if owners else None)
            if owner is not None:
                short = name[len(owner) + 1 :] if name.startswith(owner + ".") else name
                self.name(Key("value", f"{owner}.{short}"), e.name)
        for arg in e.args or []:
            self.exp(arg.value, None)

    def enum_of(self, e: s.Exp) -> str | None:
        """The enumeration of an expression's value, where it names one."""
        if isinstance(e, s.Ref):
            name = e.name.text
            if name.startswith("@") and self.option is not None:
                p = next((q for q in self.option.parameters if q.short == name[1:]), None)
                return p.type.enum if p is not None else None
            symbol = self.symbols.get(name)
            return symbol.type.enum if symbol is not None else None
        if isinstance(e, s.Cond):
            return self.enum_of(e.then) or self.enum_of(e.else_)
        return None
