"""A small LALR(1) driver over the tables lark computes for ``xabsl.lark``.

The rule callbacks reproduce lark's tree shaping (``None`` for absent optionals, repetition
helpers spliced into their parent, ``?rule`` with one child inlined) but call the builder's
methods directly, so no parse tree is made. Chains of unit reductions are memoised into one
step, which keeps the loop short.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from .lexer import Tok


@dataclass
class Tables:
    actions: list[dict[str, object]]  # state -> terminal -> next state (int) or reduction
    gotos: list[dict[str, int]]  # state -> rule name -> next state
    start: dict[str, int]  # start symbol -> state
    end: dict[str, int]
    units: dict[tuple[int, int, str], int]  # memo of unit-reduction chains
    after: dict[tuple[int, str, str], int]  # memo: (state below, rule, lookahead) -> state


def callback(
    build: object, method: str, shape: list | None, expand1: bool, helper: bool
) -> Callable[[list], object]:
    """How one rule turns its children into a value (lark's tree-shaping rules).

    ``shape`` says where absent optionals get ``None`` and which children are repetition
    helpers whose lists are spliced in; a helper rule's value is its list of children; an
    ``?rule`` with one child left is that child.
    """
    # a helper's list is its (fresh) children: kept, not copied, so repetitions stay linear
    target = _same if helper else getattr(build, method)
    if expand1:
        inner = target

        def target(c: list) -> object:
            return c[0] if len(c) == 1 else inner(c)

    if shape is None:
        return target
    positions, trailing = shape

    def shaped(children: list) -> object:
        out: list = []
        for (nones, inline), child in zip(positions, children, strict=True):
            if nones:
                out.extend([None] * nones)
            if inline:
                if out:
                    out.extend(child)
                else:  # a left-recursive repetition grows its own fresh list
                    out = child
            else:
                out.append(child)
        if trailing:
            out.extend([None] * trailing)
        return target(out)

    return shaped


def _same(children: list) -> list:
    return children


def drive(t: Tables, tokens: list[Tok], start: str = "file") -> object:
    """Run the LALR(1) automaton; raises :class:`Stuck` at the first token not accepted."""
    actions, gotos, units, after = t.actions, t.gotos, t.units, t.after
    end = t.end[start]
    state = t.start[start]
    states = [state]
    values: list = []
    append, push = states.append, values.append
    for index, token in enumerate([*tokens, _END]):
        kind = token[0]
        while True:
            act = actions[state].get(kind)
            if type(act) is int:  # shift
                append(act)
                push(token)
                state = act
                break
            if act is None:
                if kind == "$END" and state == end:
                    return values[-1]
                raise Stuck(index, state)
            size, callback, origin = act
            if callback is None:  # a chain of unit reductions keeps the value: one step
                key = (states[-2], state, kind)
                top = units.get(key)
                if top is None:
                    top = units[key] = _unit_chain(t, states[-2], state, kind)
                states[-1] = state = top
                continue
            if size:
                children = values[-size:]
                del values[-size:]
                del states[-size:]
            else:
                children = []
            push(callback(children))
            key = (states[-1], origin, kind)  # goto, then any unit reductions, in one step
            state = after.get(key)
            if state is None:
                below = states[-1]
                state = after[key] = _unit_chain(t, below, gotos[below][origin], kind)
            append(state)
    raise AssertionError("unreachable: $END ends the loop")  # pragma: no cover


_END: Tok = ("$END", "", 0)


def _unit_chain(t: Tables, below: int, top: int, kind: str) -> int:
    """The state reached from ``top`` over ``below`` after all unit reductions on ``kind``."""
    while True:
        act = t.actions[top].get(kind)
        if type(act) is not tuple or act[1] is not None:
            return top
        top = t.gotos[below][act[2]]


def build_tables(data: dict, build: object) -> Tables:
    """The stored tables (see tables.py) with ``build``'s rule methods attached."""
    reductions = []
    for origin, method, size, unit, shape, expand1 in data["rules"]:
        helper = origin.startswith("_")
        call = None if unit else callback(build, method, shape, expand1, helper)
        reductions.append((size, call, origin))
    count = 1 + max(int(k) for k in (*data["actions"], *data["gotos"]))
    actions: list[dict[str, object]] = [{} for _ in range(count)]
    gotos: list[dict[str, int]] = [{} for _ in range(count)]
    for state, row in data["actions"].items():
        actions[int(state)] = {
            k: (v if type(v) is int else reductions[v[0]]) for k, v in row.items()
        }
    for state, row in data["gotos"].items():
        gotos[int(state)] = row
    return Tables(actions, gotos, data["start"], data["end"], {}, {})


@dataclass
class Stuck(Exception):
    """The automaton accepts no action for ``tokens[index]`` in ``state``."""

    index: int
    state: int
