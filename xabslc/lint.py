"""Checks beyond the original compiler.

``check_activation`` reports errors: the engine refuses a program in which an option or basic
behaviour could occur twice in one activation tree (ENGINE.md 1.5), subsequent-option cycles
included. ``lint_program`` reports warnings about things that are legal but probably wrong.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

from . import model as m
from .diagnostics import Reporter

Key = tuple[m.CalleeKind, str]


def _calls(option: m.Option, state: m.State) -> list[m.Call]:
    return [a for a in option.actions_of(state) if isinstance(a, m.Call)]


def _show(key: Key) -> str:
    return f"{'option' if key[0] is m.CalleeKind.OPTION else 'basic behaviour'} `{key[1]}`"


class _Activation:
    def __init__(self, program: m.Program, reporter: Reporter) -> None:
        self.options = program.options
        self.r = reporter
        self.below: dict[str, frozenset[Key]] = {}  # everything an option may activate
        self.active: list[str] = []  # the options being visited (a path from a root)

    def visit(self, name: str) -> frozenset[Key]:
        if name in self.below:
            return self.below[name]
        option = self.options[name]
        self.active.append(name)
        below: set[Key] = set()
        for state in option.states:
            seen: dict[Key, m.Call] = {}
            for call in _calls(option, state):
                key = (call.kind, call.callee)
                sub = {key}
                if call.kind is m.CalleeKind.OPTION and call.callee in self.options:
                    if call.callee in self.active:
                        path = self.active[self.active.index(call.callee) :] + [call.callee]
                        self.r.at_span(
                            "error",
                            "subsequent options form a cycle: " + " -> ".join(path),
                            call.span,
                            "the engine refuses behaviour that can activate an option inside "
                            "itself",
                            len(call.callee),
                        )
                        continue
                    sub |= self.visit(call.callee)
                twice = sorted(k for k in sub if k in seen)
                if twice:
                    first = seen[twice[0]]
                    via = "" if first.callee == twice[0][1] else f" (through `{first.callee}`)"
                    self.r.at_span(
                        "error",
                        f"{_show(twice[0])} could run twice in one activation tree: in state "
                        f"`{state.name}` of `{name}` through `{call.callee}` and{via} "
                        f"line {first.span.line if first.span else '?'}",
                        call.span,
                        "the engine refuses this; call it from one place only",
                        len(call.callee),
                    )
                for k in sub:
                    seen.setdefault(k, call)
            below |= seen.keys()
        self.active.pop()
        self.below[name] = frozenset(below)
        return self.below[name]


def check_activation(program: m.Program, reporter: Reporter) -> None:
    """Errors for anything that could occur twice in one activation tree of some agent."""
    walker = _Activation(program, reporter)
    for agent in program.agents:
        if agent.root in program.options:
            walker.visit(agent.root)


# ---- warnings --------------------------------------------------------------------------------


def walk(e: m.Expression) -> Iterator[m.Expression]:
    """``e`` and all its sub-expressions (call arguments included), parents first."""
    stack = [e]
    while stack:
        node = stack.pop()
        yield node
        t = type(node)
        if t is m.SymbolRef:
            if node.arguments:
                stack.extend(a.value for a in reversed(node.arguments))
        elif t is m.Binary:
            stack.append(node.right)
            stack.append(node.left)
        elif t is m.Logic:
            stack.extend(reversed(node.operands))
        elif t is m.Unary:
            stack.append(node.operand)
        elif t is m.Conditional:
            stack.extend((node.else_, node.then, node.condition))


def decision_expressions(d: m.Decision | None) -> Iterator[m.Expression]:
    while isinstance(d, m.If):
        yield d.condition
        yield from decision_expressions(d.then)
        d = d.else_


def action_expressions(actions: list[m.Action]) -> Iterator[m.Expression]:
    for a in actions:
        if isinstance(a, m.Assignment):
            yield a.value
        else:
            for arg in a.arguments:
                yield arg.value


def targets(d: m.Decision | None) -> Iterator[str]:
    """The states a decision tree can lead to."""
    while isinstance(d, m.If):
        yield from targets(d.then)
        d = d.else_
    if isinstance(d, m.Transition):
        yield d.state


@dataclass
class _Uses:
    """What a group of expressions reads."""

    names: set[str] = field(default_factory=set)  # symbols and constants
    parameters: set[str] = field(default_factory=set)
    conflicts: list[m.Query] = field(default_factory=list)

    def add(self, expressions: Iterator[m.Expression]) -> _Uses:
        stack = list(expressions)  # the walk of `walk`, inlined: this runs over every node
        names, parameters = self.names, self.parameters
        while stack:
            node = stack.pop()
            t = type(node)
            if t is m.SymbolRef:
                names.add(node.name)
                if node.arguments:
                    stack.extend(a.value for a in node.arguments)
            elif t is m.Binary:
                stack.append(node.left)
                stack.append(node.right)
            elif t is m.Logic:
                stack.extend(node.operands)
            elif t is m.ConstantRef:
                names.add(node.name)
            elif t is m.ParameterRef:
                parameters.add(node.name)
            elif t is m.Unary:
                stack.append(node.operand)
            elif t is m.Conditional:
                stack.extend((node.condition, node.then, node.else_))
            elif t is m.Query and node.word == "conflict":
                self.conflicts.append(node)
        return self


def _reads(decision: m.Decision | None, actions: list[m.Action]) -> _Uses:
    return _Uses().add(decision_expressions(decision)).add(action_expressions(actions))


Warning = tuple[str, m.Span | None, str | None, int]  # message, place, hint, length


@dataclass
class _OptionLint:
    """What linting one option's body found; valid while the body is (``states`` is its list:
    a body taken from the checker's memo keeps it)."""

    states: list[m.State]
    used: set[str]  # symbols (read or set) and constants
    called: set[str]  # options
    warnings: list[Warning]


@dataclass
class LintMemo:
    """The lint of each option's body, kept between runs over one program (an editor's)."""

    options: dict[str, _OptionLint] = field(default_factory=dict)


def lint_program(program: m.Program, reporter: Reporter, memo: LintMemo | None = None) -> None:
    def warn(message: str, span: m.Span | None, hint: str | None = None, length: int = 1) -> None:
        reporter.at_span("warning", message, span, hint, length)

    used: set[str] = set()  # symbols (read or set) and constants
    called: set[str] = {a.root for a in program.agents}
    kept: dict[str, _OptionLint] = {}
    for option in program.options.values():
        facts = memo.options.get(option.name) if memo is not None else None
        if facts is None or facts.states is not option.states:
            facts = _lint_option(option)
        kept[option.name] = facts
        used |= facts.used
        called |= facts.called
        for warning in facts.warnings:
            warn(*warning)
    if memo is not None:
        memo.options = kept
    for option in program.options.values():
        if option.name not in called:
            warn(
                f"option `{option.name}` is never used",
                option.span,
                "no agent or option calls it",
                len(option.name),
            )
    platform = {ns.name for ns in program.namespaces if ns.platform}

    def own(namespace: str | None) -> bool:  # the platform's declarations may go unused
        return namespace not in platform

    for symbol in program.symbols:
        if symbol.name not in used and own(symbol.namespace):
            message = f"{symbol.kind.value} symbol `{symbol.name}` is never used"
            warn(message, symbol.span, length=len(symbol.name))
    for constant in program.constants.values():
        if constant.name not in used and own(constant.namespace):
            warn(
                f"constant `{constant.name}` is never used",
                constant.span,
                length=len(constant.name),
            )


def _lint_option(option: m.Option) -> _OptionLint:
    found = _OptionLint(option.states, set(), set(), [])
    used, called = found.used, found.called

    def warn(message: str, span: m.Span | None, hint: str | None = None, length: int = 1) -> None:
        found.warnings.append((message, span, hint, length))

    common = _reads(option.common_decision, option.common_action)
    has_capacity = any(s.coop and s.coop.kind == "capacity" for s in option.states)
    if not has_capacity:
        for q in common.conflicts:
            message = "`conflict` in an option without capacity states is always false"
            warn(message, q.span, length=8)
    parameters = set(common.parameters)
    used |= common.names
    for state in option.states:
        own = _reads(state.decision, state.actions)
        if not (state.coop and state.coop.kind == "capacity"):
            for q in own.conflicts:
                warn(
                    f"`conflict` outside a capacity state is always false (state `{state.name}`)",
                    q.span,
                    length=8,
                )
        parameters |= own.parameters
        used |= own.names
    for a in [*option.common_action, *(a for st in option.states for a in st.actions)]:
        if isinstance(a, m.Assignment):
            used.add(a.symbol)
        elif a.kind is m.CalleeKind.OPTION:
            called.add(a.callee)
    for p in option.parameters:
        if p.name not in parameters:
            message = f"parameter `@{p.short}` of option `{option.name}` is never read"
            warn(message, p.span, length=len(p.short) + 1)
    _states(option, warn)
    return found


def _states(option: m.Option, warn: Callable[..., None]) -> None:
    leads = {s.name: set(targets(option.decision_of(s))) for s in option.states}
    reached: set[str] = set()
    todo = [option.initial] if option.initial in leads else []
    while todo:
        name = todo.pop()
        if name not in reached:
            reached.add(name)
            todo.extend(leads[name] - reached)
    for s in option.states:
        if s.name not in reached and option.initial:
            warn(
                f"state `{s.name}` of option `{option.name}` can never be reached",
                s.span,
                f"no transition from `{option.initial}` leads there",
                len(s.name),
            )
        elif not s.target and len(option.states) > 1 and leads[s.name] <= {s.name}:
            warn(
                f"state `{s.name}` of option `{option.name}` can never be left",
                s.span,
                "add a decision that leaves it, or mark it `target state`",
                len(s.name),
            )
