"""Who uses what: callers of options and behaviours, readers and writers of symbols."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

from ..model import (
    Assignment,
    Binary,
    Call,
    CalleeKind,
    Conditional,
    ConstantRef,
    Decision,
    EnumValue,
    Expression,
    If,
    Logic,
    Option,
    Program,
    SymbolKind,
    SymbolRef,
    Unary,
)


@dataclass(frozen=True, order=True)
class Place:
    """A state of an option (``state`` is None for the option's common parts)."""

    option: str
    state: str | None = None


@dataclass
class CrossReference:
    callers: dict[str, list[Place]] = field(default_factory=dict)  # option -> calling places
    behavior_callers: dict[str, list[Place]] = field(default_factory=dict)
    users: dict[tuple[SymbolKind, str], list[Place]] = field(default_factory=dict)
    constant_users: dict[str, list[Place]] = field(default_factory=dict)
    enum_users: dict[str, list[Place]] = field(default_factory=dict)
    agents_of: dict[str, list[str]] = field(default_factory=dict)  # option -> agent names

    @classmethod
    def of(cls, program: Program) -> CrossReference:
        xref = cls()
        for option in program.options.values():
            xref._add_option(option)
        tables: tuple[dict[Any, list[Place]], ...] = (
            xref.callers,
            xref.behavior_callers,
            xref.users,
            xref.constant_users,
            xref.enum_users,
        )
        for table in tables:
            for key, places in table.items():
                table[key] = sorted(set(places), key=lambda p: (p.option, p.state or ""))
        for agent in program.agents:
            for name in reachable(program, agent.root):
                xref.agents_of.setdefault(name, []).append(agent.name)
        return xref

    def _add_option(self, option: Option) -> None:
        common = Place(option.name)
        for action in option.common_action:
            self._add_action(action, common)
        if option.common_decision is not None:
            for expression in _conditions(option.common_decision):
                self._add_expression(expression, common)
        for state in option.states:
            place = Place(option.name, state.name)
            for action in state.actions:
                self._add_action(action, place)
            if state.decision is not None:
                for expression in _conditions(state.decision):
                    self._add_expression(expression, place)

    def _add_action(self, action: Assignment | Call, place: Place) -> None:
        if isinstance(action, Assignment):
            self.users.setdefault((action.kind, action.symbol), []).append(place)
            self._add_expression(action.value, place)
            return
        table = self.callers if action.kind is CalleeKind.OPTION else self.behavior_callers
        table.setdefault(action.callee, []).append(place)
        for argument in action.arguments:
            self._add_expression(argument.value, place)

    def _add_expression(self, expression: Expression, place: Place) -> None:
        for node in subexpressions(expression):
            if isinstance(node, SymbolRef):
                self.users.setdefault((node.kind, node.name), []).append(place)
            elif isinstance(node, ConstantRef):
                self.constant_users.setdefault(node.name, []).append(place)
            elif isinstance(node, EnumValue) and node.type.enum:
                self.enum_users.setdefault(node.type.enum, []).append(place)


def subexpressions(expression: Expression) -> Iterator[Expression]:
    """``expression`` and every expression inside it, depth first."""
    yield expression
    children: list[Expression] = []
    if isinstance(expression, SymbolRef):
        children = [a.value for a in expression.arguments or []]
    elif isinstance(expression, Unary):
        children = [expression.operand]
    elif isinstance(expression, Binary):
        children = [expression.left, expression.right]
    elif isinstance(expression, Logic):
        children = list(expression.operands)
    elif isinstance(expression, Conditional):
        children = [expression.condition, expression.then, expression.else_]
    for child in children:
        yield from subexpressions(child)


def _conditions(decision: Decision | None) -> Iterator[Expression]:
    if isinstance(decision, If):
        yield decision.condition
        yield from _conditions(decision.then)
        yield from _conditions(decision.else_)


def calls(option: Option) -> Iterator[tuple[Call, str | None]]:
    """Every call of ``option`` with the state it is made in (None: the common action)."""
    for action in option.common_action:
        if isinstance(action, Call):
            yield action, None
    for state in option.states:
        for action in state.actions:
            if isinstance(action, Call):
                yield action, state.name


def reachable(program: Program, root: str) -> list[str]:
    """The options an agent with root option ``root`` can activate, in call order from the root."""
    seen: list[str] = []
    todo = [root]
    while todo:
        name = todo.pop(0)
        if name in seen or name not in program.options:
            continue
        seen.append(name)
        for call, _ in calls(program.options[name]):
            if call.kind is CalleeKind.OPTION:
                todo.append(call.callee)
    return seen
