"""The engine's limits, enforced at compile time with a source location.

Code the engine would refuse to load must not compile. The engine (``runtime``) and the
compiler stand alone, so each holds these numbers; ``tests/xabslc/test_limits.py`` checks that
they agree with ``runtime.reader`` and ``runtime.loops``. docs/errors.md lists them.

- ``MAX_CODE_NESTING``: items nested inside one another in one expression or decision tree of
  the intermediate code (every operator, input symbol, ``?:`` and ``if`` is one level; the
  option's common decision comes before every state's own tree);
- ``MAX_COUNT``: the largest number the engine reads as a count (a capacity, a minimum);
- ``MAX_OPTION_DEPTH``: options on one path of an agent's activation tree.
"""

from __future__ import annotations

from . import model as m
from .diagnostics import Reporter

MAX_CODE_NESTING = 200
MAX_COUNT = 1_000_000
MAX_OPTION_DEPTH = 400

_SPLIT = "split it over internal symbols (`internal float` ...) or over more states"


def check_limits(
    program: m.Program, reporter: Reporter, within: dict[str, list[m.State]] | None = None
) -> None:
    """Errors for everything in ``program`` beyond the engine's limits. ``within``, kept by an
    editor between runs, holds the option bodies found within them (each option's list of
    states, which a body taken unchanged from the checker's memo keeps): they are not walked
    again."""
    for option in program.options.values():
        if within is not None and within.get(option.name) is option.states:
            continue
        errors = reporter.errors
        for state in option.states:
            _coop(state, reporter)
            place = state.span
            decision = option.decision_of(state)
            depth = decision_depth(decision)
            if depth > MAX_CODE_NESTING:
                where = decision.span if isinstance(decision, m.If) else place
                _too_deep(reporter, f"the decision of state `{state.name}`", depth, where)
            for action in option.actions_of(state):
                if isinstance(action, m.Assignment):
                    depth = expression_depth(action.value)
                    what = f"the value of `{action.symbol}`"
                    if depth > MAX_CODE_NESTING:
                        _too_deep(reporter, what, depth, action.span or place)
                else:
                    for argument in action.arguments:
                        depth = expression_depth(argument.value)
                        what = f"argument `{argument.parameter}` of `{action.callee}`"
                        if depth > MAX_CODE_NESTING:
                            _too_deep(reporter, what, depth, argument.span or action.span or place)
        if within is not None and reporter.errors == errors:
            within[option.name] = option.states
    _option_depth(program, reporter)


def expression_depth(expression: m.Expression) -> int:
    """Levels of the intermediate code's nesting that ``expression`` takes (a leaf: 0)."""
    deepest = 0
    stack: list[tuple[m.Expression, int]] = [(expression, 0)]
    while stack:
        node, above = stack.pop()
        here = above + _levels(node)
        deepest = max(deepest, here)
        stack.extend((child, here) for child in _children(node))
    return deepest


def decision_depth(decision: m.Decision) -> int:
    """Levels a decision tree takes: one per ``if``, plus its conditions' own."""
    deepest = 0
    stack: list[tuple[m.Decision | None, int]] = [(decision, 0)]
    while stack:
        node, above = stack.pop()
        if isinstance(node, m.If):
            here = above + 1
            deepest = max(deepest, here + expression_depth(node.condition))
            stack += [(node.then, here), (node.else_, here)]
    return deepest


def _levels(node: m.Expression) -> int:
    t = type(node)
    if t is m.SymbolRef:
        return 1 if node.kind is m.SymbolKind.INPUT else 0  # type: ignore[attr-defined]
    if t is m.Binary:  # `a != b` of enumerations is written `! c a b`: two levels
        enum = node.left.type.kind is m.Kind.ENUM  # type: ignore[attr-defined]
        return 2 if enum and node.op == "!=" else 1  # type: ignore[attr-defined]
    if t in (m.Logic, m.Unary, m.Conditional):
        return 1
    return 0


def _children(node: m.Expression) -> list[m.Expression]:
    if isinstance(node, m.SymbolRef):
        return [a.value for a in node.arguments or []]
    if isinstance(node, m.Binary):
        return [node.left, node.right]
    if isinstance(node, m.Logic):
        return list(node.operands)
    if isinstance(node, m.Unary):
        return [node.operand]
    if isinstance(node, m.Conditional):
        return [node.condition, node.then, node.else_]
    return []


def _too_deep(reporter: Reporter, what: str, depth: int, where: m.Span | None) -> None:
    reporter.at_span(
        "error",
        f"{what} is too deep: it nests {depth} levels, the engine reads at most {MAX_CODE_NESTING}",
        where,
        _SPLIT,
    )


def _coop(state: m.State, reporter: Reporter) -> None:
    coop = state.coop
    if coop is None or coop.number is None:
        return
    text = coop.number
    low = 1 if coop.kind == "capacity" else 0
    if not text.isdigit() or not low <= int(text) <= MAX_COUNT:
        wanted = "a positive whole number" if low else "a whole number"
        reporter.at_span(
            "error",
            f"{coop.kind} `{text}` of state `{state.name}` must be {wanted} up to {MAX_COUNT:,}",
            state.span,
            "the number of agents of a team",
        )


def _option_depth(program: m.Program, reporter: Reporter) -> None:
    """The longest chain of option calls below each agent's root (loops are errors already)."""
    depth: dict[str, int] = {}
    for agent in program.agents:
        if agent.root not in program.options:
            continue
        stack: list[tuple[str, bool]] = [(agent.root, False)]
        on_path: set[str] = set()
        while stack:
            name, done = stack.pop()
            callees = _callees(program.options[name], program)
            if done:
                on_path.discard(name)
                depth[name] = 1 + max((depth.get(c, 0) for c in callees), default=0)
                continue
            if name in depth or name in on_path:
                continue
            on_path.add(name)
            stack.append((name, True))
            stack.extend((c, False) for c in callees if c not in depth and c not in on_path)
        if depth.get(agent.root, 0) > MAX_OPTION_DEPTH:
            reporter.at_span(
                "error",
                f"the activation tree of agent `{agent.name}` is too large: options call one "
                f"another {depth[agent.root]} deep, the engine runs at most {MAX_OPTION_DEPTH}",
                agent.span,
                "call fewer options below one another",
            )


def _callees(option: m.Option, program: m.Program) -> list[str]:
    found: dict[str, None] = {}
    for state in option.states:
        for action in option.actions_of(state):
            if isinstance(action, m.Call) and action.kind is m.CalleeKind.OPTION:
                if action.callee in program.options:
                    found[action.callee] = None
    return list(found)
