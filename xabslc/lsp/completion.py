"""Completion: what may be written at the cursor, from the text before it and the program.

The text being typed seldom parses, so the place is told from the text before the cursor:
after `goto` the option's states, after `@` its parameters, inside a call's parentheses the
callee's parameters, after `==`, `!=` or an assignment to an enumerated symbol the values of
that enumeration; anywhere else symbols (and the name prefixes that group them), constants,
options and basic behaviours as calls with their parameters, and keywords.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from lsprotocol import types as t

from .. import model as m
from ..lexer import KEYWORDS

_WORD = r"[A-Za-z0-9_.]*"
_GOTO = re.compile(rf"\bgoto\s+{_WORD}\Z")
_PARAMETER = re.compile(rf"@{_WORD}\Z")
_COMPARED = re.compile(rf"(@?[A-Za-z_][A-Za-z0-9_.]*)\s*(?:==|!=)\s*{_WORD}\Z")
_ASSIGNED = re.compile(rf"(?:^|[;{{])\s*([A-Za-z_][A-Za-z0-9_.]*)\s*=(?!=)\s*{_WORD}\Z")
_ARGUMENT_VALUE = re.compile(rf"([A-Za-z_][A-Za-z0-9_.]*)\s*=(?!=)\s*{_WORD}\Z")
_STATES = re.compile(r"\bstate\s+([A-Za-z_][A-Za-z0-9_.]*)")
_CALLEE = re.compile(r"([A-Za-z_][A-Za-z0-9_.]*)\s*(?:option|behavior)?\s*\Z")


def complete(
    program: m.Program | None, option_name: str | None, text: str, offset: int
) -> t.CompletionList:
    """What may be written at ``offset`` of ``text``, a file of ``program`` declaring the
    option ``option_name`` (if it declares one)."""
    before = text[:offset]
    p = program or m.Program(title="")
    option = p.options.get(option_name or "")
    if _GOTO.search(before):
        return _list(_item(n, t.CompletionItemKind.EnumMember, "state") for n in _states(text))
    if _PARAMETER.search(before):
        params = option.parameters if option is not None else []
        return _list(
            _item(f"@{q.short}", t.CompletionItemKind.Field, _type(q.type), q.doc) for q in params
        )
    call = _open_call(before)
    if call is not None:
        callee, written = call
        parameters = _parameters_of(p, callee)
        value = _ARGUMENT_VALUE.search(written)
        if value is None:
            return _list(
                _item(q.short, t.CompletionItemKind.Field, _type(q.type), q.doc, f"{q.short} = ")
                for q in parameters
            )
        wanted = next((q.type.enum for q in parameters if q.short == value.group(1)), None)
        return _values(p, wanted, option)
    compared = _COMPARED.search(before)
    if compared is not None:
        return _values(p, _enum_of(p, option, compared.group(1)), option)
    assigned = _ASSIGNED.search(before)
    if assigned is not None:
        return _values(p, _enum_of(p, option, assigned.group(1)), option)
    return _values(p, None, option)


def _list(items: Iterable[t.CompletionItem]) -> t.CompletionList:
    return t.CompletionList(is_incomplete=False, items=list(items))


def _type(x: m.Type) -> str:
    return (
        f"enum {x.enum}"
        if x.kind is m.Kind.ENUM
        else ("float" if x.kind is m.Kind.DECIMAL else "bool")
    )


def _item(
    label: str,
    kind: t.CompletionItemKind,
    detail: str | None = None,
    doc: str | None = None,
    insert: str | None = None,
    snippet: bool = False,
    rank: int = 5,
) -> t.CompletionItem:
    return t.CompletionItem(
        label=label,
        kind=kind,
        detail=detail,
        documentation=t.MarkupContent(kind=t.MarkupKind.Markdown, value=doc) if doc else None,
        insert_text=insert,
        insert_text_format=t.InsertTextFormat.Snippet if snippet else None,
        sort_text=f"{rank}{label}",
    )


def _states(text: str) -> list[str]:
    return list(dict.fromkeys(_STATES.findall(text)))


def _open_call(before: str) -> tuple[str, str] | None:
    """The callee and the argument text written so far, when the cursor is inside a call."""
    depth = 0
    for i in range(len(before) - 1, -1, -1):
        c = before[i]
        if c in ";{}":
            return None
        if c == ")":
            depth += 1
        elif c == "(":
            if depth == 0:
                found = _CALLEE.search(before[:i])
                if found is None or found.group(1) in KEYWORDS:
                    return None
                last = before[i + 1 :].rsplit(",", 1)[-1]
                return found.group(1), last
            depth -= 1
    return None


def _parameters_of(p: m.Program, callee: str) -> list[m.Parameter]:
    owner = p.options.get(callee) or p.behaviors.get(callee)
    if owner is not None:
        return owner.parameters
    symbol = next((x for x in p.symbols if x.name == callee), None)
    return symbol.parameters if symbol is not None else []


def _enum_of(p: m.Program, option: m.Option | None, name: str) -> str | None:
    if name.startswith("@"):
        params = option.parameters if option is not None else []
        q = next((x for x in params if x.short == name[1:]), None)
        return q.type.enum if q is not None else None
    symbol = next((x for x in p.symbols if x.name == name), None)
    return symbol.type.enum if symbol is not None else None


def _values(p: m.Program, enum: str | None, option: m.Option | None) -> t.CompletionList:
    """Enumeration values first where one is expected, then everything an expression or an
    action may name."""
    items: list[t.CompletionItem] = []
    if enum is not None and enum in p.enumerations:
        e = p.enumerations[enum]
        for full in e.values:
            short = full[len(enum) + 1 :]
            items.append(_item(short, t.CompletionItemKind.EnumMember, f"enum {enum}", rank=0))
    groups: dict[str, int] = {}
    for sym in p.symbols:
        if enum is not None and sym.type.enum != enum:
            continue
        detail = f"{_type(sym.type)} {sym.kind.value}" + (f" {sym.range}" if sym.range else "")
        detail += f' "{sym.measure}"' if sym.measure else ""
        detail += f" ({sym.namespace})" if sym.namespace else ""
        kind = t.CompletionItemKind.Variable
        if sym.parameters:
            args = ", ".join(f"{q.short} = ${{{i}}}" for i, q in enumerate(sym.parameters, 1))
            items.append(
                _item(sym.name, kind, detail, sym.doc, f"{sym.name}({args})", True, rank=1)
            )
        else:
            items.append(_item(sym.name, kind, detail, sym.doc, rank=1))
        head = sym.name.rsplit(".", 1)[0] if "." in sym.name else None
        if head:
            groups[head] = groups.get(head, 0) + 1
    if enum is not None:
        return _list(items)
    for head, count in groups.items():
        label = f"{head}."
        detail = f"{count} symbol{'s' * (count != 1)}"
        items.append(_item(label, t.CompletionItemKind.Module, detail, rank=2))
    for ns in p.namespaces:
        items.append(
            _item(ns.name, t.CompletionItemKind.Module, f"namespace: {ns.title}", ns.doc, rank=8)
        )
    for c in p.constants.values():
        unit = f' "{c.measure}"' if c.measure else ""
        items.append(
            _item(c.name, t.CompletionItemKind.Constant, f"const = {c.text}{unit}", c.doc, rank=1)
        )
    callees: list[tuple[str, list[m.Parameter], str | None, str]] = [
        *((o.name, o.parameters, o.doc, "option") for o in p.options.values()),
        *((b.name, b.parameters, b.doc, "basic behaviour") for b in p.behaviors.values()),
    ]
    for name, parameters, doc, what in callees:
        args = ", ".join(f"{q.short} = ${{{i}}}" for i, q in enumerate(parameters, 1))
        signature = ", ".join(f"{_type(q.type)} {q.short}" for q in parameters)
        items.append(
            _item(
                name,
                t.CompletionItemKind.Function,
                f"{what}({signature})",
                doc,
                f"{name}({args});",
                True,
                rank=3,
            )
        )
    if option is not None:
        for q in option.parameters:
            items.append(
                _item(f"@{q.short}", t.CompletionItemKind.Field, _type(q.type), q.doc, rank=1)
            )
    for word in sorted(KEYWORDS):
        items.append(_item(word, t.CompletionItemKind.Keyword, rank=9))
    return _list(items)
