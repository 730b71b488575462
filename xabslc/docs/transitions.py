"""The transitions of a state: one per target, with the condition under which it is taken."""

from __future__ import annotations

from dataclasses import dataclass

from ..model import (
    BOOLEAN,
    Binary,
    Decision,
    Expression,
    If,
    Logic,
    Option,
    State,
    Transition,
    Unary,
)

_INVERSE = {"==": "!=", "!=": "==", "<": ">=", ">=": "<", ">": "<=", "<=": ">"}


@dataclass(frozen=True)
class Edge:
    """All paths of one state's decision that lead to ``target``.

    ``common`` edges come from the option's common decision; the condition of an own edge
    holds only when no branch of the common decision was taken.
    """

    source: str
    target: str
    common: bool
    condition: str  # the full condition; "" when the transition is taken unconditionally
    label: str  # the conditions tested true on the way ("else" when none), for graphs
    paths: int

    @property
    def self_loop(self) -> bool:
        return self.source == self.target


def negate(expression: Expression) -> Expression:
    """The readable negation: ``a < b`` becomes ``a >= b``, ``!x`` becomes ``x``."""
    if isinstance(expression, Unary) and expression.op == "!":
        return expression.operand
    if isinstance(expression, Binary) and expression.op in _INVERSE:
        return Binary(_INVERSE[expression.op], expression.left, expression.right, BOOLEAN)
    return Unary("!", expression, BOOLEAN)


def conjunction(terms: list[Expression]) -> Expression | None:
    flat: list[Expression] = []
    for term in terms:
        flat.extend(term.operands if isinstance(term, Logic) and term.op == "&&" else [term])
    if not flat:
        return None
    return flat[0] if len(flat) == 1 else Logic("&&", flat)


def edges(option: Option, state: State) -> list[Edge]:
    """The transitions of ``state`` in the order their first path appears in the decision."""
    found: dict[tuple[str, bool], list[list[tuple[Expression, bool]]]] = {}

    def walk(node: Decision, path: list[tuple[Expression, bool]], common: bool) -> None:
        if isinstance(node, If):
            walk(node.then, [*path, (node.condition, True)], common)
            if node.else_ is not None:
                walk(node.else_, [*path, (node.condition, False)], common)
        else:
            target = state.name if node.stay else node.state
            found.setdefault((target, common), []).append(path)

    chain = option.common_decision
    before: list[tuple[Expression, bool]] = []
    while chain is not None:
        walk(chain.then, [*before, (chain.condition, True)], True)
        before.append((chain.condition, False))
        chain = chain.else_ if isinstance(chain.else_, If) else None
    walk(state.decision or Transition(state.name, state.span, stay=True), [], False)
    return [
        Edge(state.name, target, common, _full(paths), _deciding(paths), len(paths))
        for (target, common), paths in found.items()
    ]


def _full(paths: list[list[tuple[Expression, bool]]]) -> str:
    terms = [conjunction([c if yes else negate(c) for c, yes in path]) for path in paths]
    if any(t is None for t in terms):
        return ""
    return _either([t for t in terms if t is not None]).to_text()


def _deciding(paths: list[list[tuple[Expression, bool]]]) -> str:
    """The conditions that held on the way (what an if/else-if reader sees), or ``else``."""
    texts = []
    for path in paths:
        held = conjunction([c for c, yes in path if yes])
        texts.append(held.to_text() if held is not None else ("else" if path else ""))
    return " or ".join(dict.fromkeys(texts))


def _either(terms: list[Expression]) -> Expression:
    return terms[0] if len(terms) == 1 else Logic("||", terms)
