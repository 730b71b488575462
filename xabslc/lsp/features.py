"""What the language server answers: diagnostics, hover, navigation, completion, outline,
rename and quick fixes, computed from a :class:`~xabslc.lsp.workspace.Workspace`.

Positions are the protocol's (0-based lines and characters); files are paths here and URIs
only in the protocol types returned.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable

from lsprotocol import types as t
from pygls.uris import from_fs_path

from .. import model as m
from .. import syntax as s
from ..diagnostics import Diagnostic
from ..lexer import KEYWORDS, LineTable
from ..sarif import suggestion
from .index import Index, Key, Occurrence
from .workspace import Workspace

SOURCE = "xabslc"
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.]*\Z")
_RENAMED = {"state": "state", "option": "option", "symbol": "symbol"}
_SEVERITY = {"error": t.DiagnosticSeverity.Error, "warning": t.DiagnosticSeverity.Warning}


class RenameRefused(Exception):
    """A rename that would break the program; the message says why."""


def uri(path: str) -> str:
    found: str | None = from_fs_path(os.path.abspath(path))
    assert found is not None
    return found


# ---- diagnostics ---------------------------------------------------------------------------


def to_protocol(d: Diagnostic) -> t.Diagnostic:
    """The compiler's diagnostic as the protocol's: range, severity, code, hint and fix."""
    start = t.Position(max(0, d.line - 1), max(0, d.column - 1))
    end = t.Position(start.line, start.character + max(1, d.length))
    message = d.message if not d.hint else f"{d.message}\nhint: {d.hint}"
    name = suggestion(d.hint)
    return t.Diagnostic(
        range=t.Range(start, end),
        message=message,
        severity=_SEVERITY.get(d.severity, t.DiagnosticSeverity.Information),
        code=d.code,
        source=SOURCE,
        data={"suggestion": name} if name else None,
    )


def quick_fixes(document: str, diagnostics: Iterable[t.Diagnostic]) -> list[t.CodeAction]:
    """A "did you mean" hint becomes an edit writing the suggested name."""
    actions = []
    for d in diagnostics:
        name = d.data.get("suggestion") if isinstance(d.data, dict) else None
        if d.source != SOURCE or not isinstance(name, str):
            continue
        edit = t.WorkspaceEdit(changes={document: [t.TextEdit(d.range, name)]})
        actions.append(
            t.CodeAction(
                title=f"Change to `{name}`",
                kind=t.CodeActionKind.QuickFix,
                diagnostics=[d],
                edit=edit,
                is_preferred=True,
            )
        )
    return actions


# ---- navigation ----------------------------------------------------------------------------


def _found(ws: Workspace, path: str, line: int, character: int) -> tuple[Index, Occurrence] | None:
    index = ws.index_for(path)
    if index is None:
        return None
    path = os.path.normpath(path)
    hit = index.at(path, index.offset(path, line, character))
    return (index, hit) if hit is not None else None


def _range(index: Index, o: Occurrence) -> t.Range:
    line, character = index.position(o.file, o.start)
    end_line, end_character = index.position(o.file, o.end)
    return t.Range(t.Position(line, character), t.Position(end_line, end_character))


def _location(index: Index, o: Occurrence) -> t.Location:
    if o.key.kind == "file" and not o.definition:
        return t.Location(uri(o.key.name), t.Range(t.Position(0, 0), t.Position(0, 0)))
    return t.Location(uri(o.file), _range(index, o))


def definition(ws: Workspace, path: str, line: int, character: int) -> list[t.Location]:
    found = _found(ws, path, line, character)
    if found is None:
        return []
    index, hit = found
    if hit.key.kind == "file":
        return [_location(index, hit)]
    return [_location(index, o) for o in index.definitions(hit.key)]


def references(
    ws: Workspace, path: str, line: int, character: int, declaration: bool = True
) -> list[t.Location]:
    found = _found(ws, path, line, character)
    if found is None:
        return []
    index, hit = found
    return [
        t.Location(uri(o.file), _range(index, o))
        for o in index.references(hit.key)
        if declaration or not o.definition
    ]


# ---- hover ---------------------------------------------------------------------------------


def hover(ws: Workspace, path: str, line: int, character: int) -> t.Hover | None:
    found = _found(ws, path, line, character)
    if found is None:
        return None
    index, hit = found
    text = describe(index.program, hit.key)
    if text is None:
        return None
    content = t.MarkupContent(kind=t.MarkupKind.Markdown, value=text)
    return t.Hover(contents=content, range=_range(index, hit))


def _type(x: m.Type) -> str:
    return (
        f"enum {x.enum}"
        if x.kind is m.Kind.ENUM
        else ("float" if x.kind is m.Kind.DECIMAL else "bool")
    )


def _unit(range_: str | None, measure: str | None) -> str:
    return (f" {range_}" if range_ else "") + (f' "{measure}"' if measure else "")


def _code(*lines: str) -> str:
    return "```xabsl\n" + "\n".join(lines) + "\n```"


def _parameter_line(p: m.Parameter, prefix: str = "") -> str:
    return f"{_type(p.type)} {prefix}{p.short}{_unit(p.range, p.measure)};"


def _parts(*parts: str | None) -> str:
    return "\n\n".join(p for p in parts if p)


def _where(span: m.Span | None) -> str | None:
    return f"declared in `{os.path.basename(span.file)}:{span.line}`" if span else None


def describe(p: m.Program, key: Key) -> str | None:
    """A name's hover text (Markdown): its declaration, doc comment, type, range and unit."""
    kind, name = key.kind, key.name
    if kind == "symbol":
        texts = []
        for sym in (x for x in p.symbols if x.name == name):
            head = f"{_type(sym.type)} {sym.kind.value} {sym.name}{_unit(sym.range, sym.measure)}"
            params = [f"  {_parameter_line(q)}" for q in sym.parameters]
            shown = _code(head + (" (" if params else ";"), *params, *([");"] if params else []))
            namespace = f"namespace `{sym.namespace}`" if sym.namespace else None
            texts.append(_parts(shown, sym.doc, namespace, _where(sym.span)))
        return "\n\n---\n\n".join(texts) or None
    if kind == "constant" and name in p.constants:
        c = p.constants[name]
        shown = _code(f"const {c.name} = {c.text}{_unit(None, c.measure)};")
        return _parts(shown, c.doc, _where(c.span))
    if kind == "enum" and name in p.enumerations:
        e = p.enumerations[name]
        values = ", ".join(v[len(name) + 1 :] for v in e.values)
        shown = _code(f"enum {name}{' internal' if e.internal else ''} {{ {values} }};")
        return _parts(shown, e.doc, _where(e.span))
    if kind == "value":
        enum_name, _, short = name.rpartition(".")
        owner = p.enumerations.get(enum_name)
        return _parts(
            f"`{short}`: a value of enumeration `{enum_name}`", owner.doc if owner else None
        )
    if kind == "option" and name in p.options:
        return _option_text(p.options[name])
    if kind == "behavior" and name in p.behaviors:
        b = p.behaviors[name]
        shown = _code(
            f"behavior {name} {{", *(f"  {_parameter_line(q)}" for q in b.parameters), "}"
        )
        return _parts(shown, b.doc, _where(b.span))
    if kind == "state" and key.owner in p.options:
        option = p.options[key.owner]
        state = next((x for x in option.states if x.name == name), None)
        return _state_text(option, state) if state is not None else None
    if kind == "parameter":
        return _parameter_text(p, key)
    if kind == "file":
        declares = [
            f"option `{o.name}`"
            for o in p.options.values()
            if o.file and os.path.normpath(o.file) == name
        ]
        declares += [
            f"namespace `{n.name}` ({n.title})"
            for n in p.namespaces
            if n.span and os.path.normpath(n.span.file) == name
        ]
        said = "declares " + ", ".join(declares) if declares else None
        return _parts(f"included file `{name}`", said)
    if kind == "agent":
        agent = next((a for a in p.agents if a.name == name), None)
        if agent is None:
            return None
        return _parts(_code(f'agent {agent.name}("{agent.title}", {agent.root});'), agent.doc)
    return None


def _option_text(option: m.Option) -> str:
    params = [f"  {_parameter_line(q, '@')}" for q in option.parameters]
    shown = _code(f"option {option.name} {{", *params, "  ...", "}")
    states = ", ".join(
        f"`{x.name}`" + (" (initial)" if x.name == option.initial else "") for x in option.states
    )
    return _parts(shown, option.doc, f"states: {states}" if states else None, _where(option.span))


def _state_text(option: m.Option, state: m.State) -> str:
    from ..docs.transitions import edges

    words = [
        w for w, on in (("initial", state.name == option.initial), ("target", state.target)) if on
    ]
    if state.coop is not None:
        words += [
            "state",
            state.name,
            state.coop.kind,
            *([state.coop.number] if state.coop.number else []),
        ]
    else:
        words += ["state", state.name]
    head = " ".join(words)
    lines = []
    for edge in edges(option, state):
        what = "stays" if edge.self_loop else f"goes to `{edge.target}`"
        when = f"when `{edge.condition}`" if edge.condition else "always"
        lines.append(f"- {what} {when}" + (" (common decision)" if edge.common else ""))
    calls = [a.callee for a in option.actions_of(state) if isinstance(a, m.Call)]
    sets = [a.symbol for a in option.actions_of(state) if isinstance(a, m.Assignment)]
    does = []
    if calls:
        does.append("activates " + ", ".join(f"`{c}`" for c in calls))
    if sets:
        does.append("sets " + ", ".join(f"`{x}`" for x in sets))
    return _parts(
        _code(head) + f"\n\nof option `{option.name}`",
        "Decision:\n" + "\n".join(lines) if lines else None,
        "Action: " + "; ".join(does) if does else None,
    )


def _parameter_text(p: m.Program, key: Key) -> str | None:
    owner: m.Option | m.Behavior | m.Symbol | None = p.options.get(key.owner) or p.behaviors.get(
        key.owner
    )
    if owner is None:
        owner = next((x for x in p.symbols if x.name == key.owner), None)
    if owner is None:
        return None
    q = next((x for x in owner.parameters if x.short == key.name), None)
    if q is None:
        return None
    what = {m.Option: "option", m.Behavior: "basic behaviour", m.Symbol: "input symbol"}
    prefix = "@" if isinstance(owner, m.Option) else ""
    return _parts(
        _code(_parameter_line(q, prefix)),
        q.doc,
        f"parameter of {what[type(owner)]} `{key.owner}`",
    )


# ---- rename --------------------------------------------------------------------------------


def prepare_rename(ws: Workspace, path: str, line: int, character: int) -> t.Range | None:
    found = _found(ws, path, line, character)
    if found is None or found[1].key.kind not in _RENAMED:
        return None
    return _range(*found)


def rename(ws: Workspace, path: str, line: int, character: int, new: str) -> t.WorkspaceEdit:
    """Every occurrence of the state, option or symbol at the position, renamed to ``new``."""
    found = _found(ws, path, line, character)
    if found is None:
        raise RenameRefused("there is no state, option or symbol here to rename")
    index, hit = found
    key = hit.key
    if key.kind not in _RENAMED:
        raise RenameRefused(f"only states, options and symbols can be renamed, not a {key.kind}")
    if not _NAME.match(new) or new in KEYWORDS:
        raise RenameRefused(f"`{new}` is not a name (a keyword, or not letters, digits, _ and .)")
    clash = _clash(index.program, key, new)
    if clash:
        raise RenameRefused(f"cannot rename `{key.name}` to `{new}`: {clash}")
    edits: dict[str, list[t.TextEdit]] = {}
    seen: set[tuple[str, int]] = set()
    for program in ws.containing(path):
        other = ws.index(program)
        for o in other.references(key):
            if (o.file, o.start) not in seen:
                seen.add((o.file, o.start))
                edits.setdefault(uri(o.file), []).append(t.TextEdit(_range(other, o), new))
    return t.WorkspaceEdit(changes=edits)


def _clash(p: m.Program, key: Key, new: str) -> str | None:
    if key.kind == "state":
        option = p.options.get(key.owner)
        if option is not None and any(x.name == new for x in option.states):
            return f"option `{key.owner}` already has a state `{new}`"
    elif key.kind == "option":
        if new in p.options:
            return f"there is already an option `{new}`"
        if new in p.behaviors:
            return f"there is a basic behaviour `{new}`, so calls would be ambiguous"
    elif key.kind == "symbol":
        if any(x.name == new for x in p.symbols):
            return f"there is already a symbol `{new}`"
        if new in p.constants:
            return f"there is a constant `{new}`"
    return None


# ---- outline -------------------------------------------------------------------------------


def outline(ws: Workspace, path: str) -> list[t.DocumentSymbol]:
    """The options and states, namespaces and their declarations, or agents of one file."""
    try:
        text = ws.read(path)
    except OSError:
        return []
    parsed = ws.parses.parse(os.path.normpath(path), text).file
    if parsed is None or parsed.body is None:
        return []
    lines = LineTable(text)
    end = len(text)

    def place(start: int, stop: int, name: s.Name) -> tuple[t.Range, t.Range]:
        def pos(offset: int) -> t.Position:
            line, column = lines(offset)
            return t.Position(line - 1, column - 1)

        selection = t.Range(pos(name.pos), pos(name.pos + len(name.text)))
        return t.Range(pos(start), pos(max(stop, name.pos + len(name.text)))), selection

    def symbol(
        name: s.Name,
        kind: t.SymbolKind,
        start: int,
        stop: int,
        detail: str | None = None,
        children: list[t.DocumentSymbol] | None = None,
    ) -> t.DocumentSymbol:
        whole, selection = place(start, stop, name)
        return t.DocumentSymbol(
            name.text, kind, whole, selection, detail=detail, children=children or None
        )

    body = parsed.body
    if isinstance(body, s.OptionDecl):
        starts = [st.name.pos for st in body.states]
        states = [
            symbol(
                st.name,
                t.SymbolKind.Method,
                st.name.pos,
                (starts[i + 1] - 1 if i + 1 < len(starts) else end),
                " ".join(w for w, on in (("initial", st.initial), ("target", st.target)) if on)
                or None,
            )
            for i, st in enumerate(body.states)
        ]
        params = [symbol(q.name, t.SymbolKind.Field, q.name.pos, q.name.pos) for q in body.params]
        return [symbol(body.name, t.SymbolKind.Class, 0, end, "option", params + states)]
    if isinstance(body, s.NamespaceDecl):
        items = []
        for item in body.items:
            if isinstance(item, s.EnumDecl):
                values = [symbol(v, t.SymbolKind.EnumMember, v.pos, v.pos) for v in item.values]
                stop = item.values[-1].pos if item.values else item.name.pos
                items.append(
                    symbol(item.name, t.SymbolKind.Enum, item.name.pos, stop, None, values)
                )
            elif isinstance(item, s.ConstDecl):
                items.append(symbol(item.name, t.SymbolKind.Constant, item.name.pos, item.name.pos))
            elif isinstance(item, s.SymbolDecl):
                items.append(
                    symbol(
                        item.name, t.SymbolKind.Variable, item.name.pos, item.name.pos, item.kind
                    )
                )
            else:
                items.append(
                    symbol(
                        item.name, t.SymbolKind.Function, item.name.pos, item.name.pos, "behavior"
                    )
                )
        return [symbol(body.name, t.SymbolKind.Namespace, 0, end, "namespace", items)]
    return [symbol(a.name, t.SymbolKind.Object, a.name.pos, a.root.pos, "agent") for a in body]
