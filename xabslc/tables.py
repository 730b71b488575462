"""The LALR(1) tables of ``xabsl.lark``, prebuilt so that compiling needs no grammar analysis.

lark analyses the grammar (:func:`lark_analysis`, the one function that reaches into lark);
the result (actions, gotos and how each rule shapes its children) is stored as
``xabsl_tables.json`` beside the grammar, tagged with the grammar's hash. When the file is
missing or stale the tables are rebuilt in memory with lark. Regenerate the file after editing
the grammar with ``python -m xabslc.tables``.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
from collections import deque
from dataclasses import dataclass
from typing import Any

GRAMMAR = os.path.join(os.path.dirname(__file__), "xabsl.lark")
STORED = os.path.join(os.path.dirname(__file__), "xabsl_tables.json")
# Start symbols: whole files, and the parts a file with a syntax error is re-read in.
STARTS = ("file", "state", "agent", "ns_item")
_VERSION = "2"  # of the stored format, part of the tag


def grammar_hash(text: str) -> str:
    return hashlib.sha256((_VERSION + " ".join(STARTS) + text).encode()).hexdigest()


@dataclass(frozen=True)
class LarkRule:
    """One grammar rule as lark analysed it (see :func:`lark_analysis`)."""

    origin: str  # the rule's name
    alias: str | None  # the name after `->`
    expansion: tuple[tuple[str, bool], ...]  # (symbol name, is a terminal) per child
    expand1: bool  # a `?rule`: one child is inlined
    empty_indices: tuple[bool, ...]  # where maybe_placeholders left out an optional


@dataclass(frozen=True)
class LarkTables:
    """lark's LALR(1) analysis as plain data: per state and symbol, the next state (a shift,
    or a goto for a rule name) or the rule reduced."""

    states: dict[int, dict[str, int | LarkRule]]
    start: dict[str, int]  # start symbol -> state
    end: dict[str, int]


class LarkTablesError(Exception):
    """lark's tables are not laid out as :func:`lark_analysis` expects (another lark)."""


def lark_analysis(text: str, starts: tuple[str, ...] = STARTS) -> LarkTables:
    """The grammar's LALR(1) tables from lark: the only place the project reaches into lark.

    lark has no public API for its parse table, so this reads ``parse_table`` behind the
    parser frontend; pyproject.toml pins lark's minor version, and a lark that lays the table
    out differently raises :class:`LarkTablesError` naming its version and what is missing.
    """
    import lark
    from lark.parsers.lalr_analysis import Reduce, Shift

    parser = lark.Lark(
        text, start=list(starts), parser="lalr", lexer="basic", maybe_placeholders=True
    )
    try:
        table = parser.parser.parser.parser.parse_table
        states: dict[int, dict[str, int | LarkRule]] = {}
        for state, row in table.states.items():
            out: dict[str, int | LarkRule] = states.setdefault(_number(state), {})
            for symbol, (action, arg) in row.items():
                if action is Shift:
                    out[str(symbol)] = _number(arg)
                elif action is Reduce:
                    out[str(symbol)] = _lark_rule(arg)
                else:
                    raise TypeError(f"action {action!r} is neither Shift nor Reduce")
        start = {name: _number(table.start_states[name]) for name in starts}
        end = {name: _number(table.end_states[name]) for name in starts}
    except (AttributeError, KeyError, TypeError, ValueError) as exc:
        raise LarkTablesError(
            f"lark {lark.__version__}: its LALR tables are laid out differently from what "
            f"xabslc/tables.py reads ({type(exc).__name__}: {exc}); install the lark version "
            "pyproject.toml pins"
        ) from None
    return LarkTables(states, start, end)


def _number(value: object) -> int:
    if type(value) is not int:
        raise TypeError(f"a state number is {type(value).__name__}, not int: {value!r}")
    return value


def _lark_rule(rule: Any) -> LarkRule:  # a lark.grammar.Rule
    options = rule.options
    return LarkRule(
        origin=str(rule.origin.name),
        alias=None if rule.alias is None else str(rule.alias),
        expansion=tuple((str(sym.name), bool(sym.is_term)) for sym in rule.expansion),
        expand1=bool(options.expand1),
        empty_indices=tuple(bool(b) for b in options.empty_indices or ()),
    )


def build(text: str) -> dict[str, Any]:
    """Analyse the grammar with lark and return plain, JSON-ready tables."""
    table = lark_analysis(text)
    rules: list[list[Any]] = []
    index: dict[LarkRule, int] = {}
    actions: dict[int, dict[str, int | list[int]]] = {}
    gotos: dict[int, dict[str, int]] = {}
    for state, row in table.states.items():
        for symbol, arg in row.items():
            if isinstance(arg, int) and not symbol.isupper():
                gotos.setdefault(state, {})[symbol] = arg
            elif isinstance(arg, int):
                actions.setdefault(state, {})[symbol] = arg
            else:
                if arg not in index:
                    index[arg] = len(rules)
                    rules.append(_rule(arg))
                actions.setdefault(state, {})[symbol] = [index[arg]]
    start, end = table.start, table.end
    state_no, rule_no = _canonical_numbers(start, actions, gotos)
    return {
        "grammar": grammar_hash(text),
        "start": {name: state_no[s] for name, s in start.items()},
        "end": {name: state_no[s] for name, s in end.items()},
        "rules": [rules[old] for old in sorted(rule_no, key=rule_no.__getitem__)],
        "actions": {
            str(state_no[s]): {
                sym: [rule_no[a[0]]] if isinstance(a, list) else state_no[a]
                for sym, a in sorted(actions[s].items())
            }
            for s in sorted(actions, key=state_no.__getitem__)
        },
        "gotos": {
            str(state_no[s]): {sym: state_no[g] for sym, g in sorted(gotos[s].items())}
            for s in sorted(gotos, key=state_no.__getitem__)
        },
    }


def _canonical_numbers(
    start: dict[str, int], actions: dict[int, dict], gotos: dict[int, dict[str, int]]
) -> tuple[dict[int, int], dict[int, int]]:
    """New numbers for lark's states and rules that do not depend on the run.

    lark numbers states in the iteration order of sets, which Python's string hashing varies
    from run to run; numbering them breadth first from the start states, symbols in sorted
    order, makes the stored file the same for the same grammar. Rules are numbered in order of
    first use in that walk.
    """
    state_no: dict[int, int] = {}
    queue = deque(start[name] for name in STARTS)
    while queue:
        state = queue.popleft()
        if state in state_no:
            continue
        state_no[state] = len(state_no)
        row = actions.get(state, {})
        queue.extend(row[sym] for sym in sorted(row) if not isinstance(row[sym], list))
        queue.extend(gotos.get(state, {})[sym] for sym in sorted(gotos.get(state, {})))
    for state in sorted({*actions, *gotos}):  # unreachable ones (none in a sound grammar)
        state_no.setdefault(state, len(state_no))
    rule_no: dict[int, int] = {}
    for state in sorted(actions, key=state_no.__getitem__):
        for _, action in sorted(actions[state].items()):
            if isinstance(action, list):
                rule_no.setdefault(action[0], len(rule_no))
    return state_no, rule_no


def _rule(rule: LarkRule) -> list[Any]:
    """[origin, method, size, unit, shape, expand1]: shape is [[nones before, splice], ...] +
    trailing nones, or None when the children pass as they are."""
    size = len(rule.expansion)
    unit = bool(size == 1 and rule.expand1 and not rule.alias)
    empty = rule.empty_indices or (False,) * size
    nones = [len(ones) for ones in "".join(str(int(b)) for b in empty).split("0")]
    shape = [
        [nones[i], not is_term and name.startswith("_")]
        for i, (name, is_term) in enumerate(rule.expansion)
    ]
    plain = not any(n or x for n, x in shape) and not nones[size]
    name = rule.alias or rule.origin
    expand1 = bool(rule.expand1 and not rule.alias)
    return [rule.origin, name, size, unit, None if plain else [shape, nones[size]], expand1]


def _read(path: str) -> str:
    with open(path, encoding="utf-8") as f:
        return f.read()


def load() -> dict[str, Any]:
    """The stored tables when they match the grammar, else freshly built ones."""
    text = _read(GRAMMAR)
    try:
        stored = json.loads(_read(STORED))
        if stored.get("grammar") == grammar_hash(text):
            return stored
    except (OSError, ValueError):
        pass
    return build(text)


def main() -> int:
    tables = build(_read(GRAMMAR))
    partial = STORED + ".partial"  # written whole, then put in place: never a half file
    with open(partial, "w", encoding="utf-8") as f:
        f.write(json.dumps(tables, separators=(",", ":")) + "\n")
    os.replace(partial, STORED)
    print(f"wrote {STORED} ({len(tables['rules'])} rules, {len(tables['actions'])} states)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
