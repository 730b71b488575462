"""The load-time loop check (ENGINE.md 1.5).

No behaviour, option or basic behaviour, may occur twice in any potential activation tree of an
agent: not below itself (recursion) and not in two subtrees called by the same state. The walk
is iterative so deep call chains cannot exhaust Python's recursion.
"""

from __future__ import annotations

from runtime.errors import LoadError
from runtime.graph import Call, Graph, Option

Ref = tuple[bool, str]  # (is option, name)
MAX_DEPTH = 400  # options on one activation path; each is a Python call when executing


def check_loops(graph: Graph) -> None:
    """Raise LoadError when an agent's option graph contains loops."""
    options = {o.name: o for o in graph.options}
    reach: dict[str, frozenset[Ref]] = {}  # option -> every behaviour possibly below it
    depth: dict[str, int] = {}  # option -> the longest chain of options from it down
    for agent in graph.agents:
        _reach_from(agent.root, options, reach, depth)
        if depth[agent.root] > MAX_DEPTH:
            raise LoadError(
                f"the activation tree of agent {agent.name} can be {depth[agent.root]} options "
                f"deep; at most {MAX_DEPTH} are supported"
            )
        for name in _reachable(agent.root, options):
            _check_states(options[name], reach, agent.name)


def _calls(option: Option) -> list[list[Call]]:
    return [[a for a in state.actions if isinstance(a, Call)] for state in option.states]


def _reachable(root: str, options: dict[str, Option]) -> list[str]:
    seen, pending = {root}, [root]
    while pending:
        for calls in _calls(options[pending.pop()]):
            for call in calls:
                if call.option and call.name not in seen:
                    seen.add(call.name)
                    pending.append(call.name)
    return sorted(seen)


def _reach_from(
    root: str, options: dict[str, Option], reach: dict[str, frozenset[Ref]], depth: dict[str, int]
) -> None:
    """Post-order walk computing ``reach``; a call back into the current path is a loop."""
    on_path: set[str] = set()
    stack: list[tuple[str, bool]] = [(root, False)]
    while stack:
        name, done = stack.pop()
        if done:
            on_path.discard(name)
            below: set[Ref] = set()
            deepest = 0
            for calls in _calls(options[name]):
                for call in calls:
                    below.add((call.option, call.name))
                    if call.option:
                        below |= reach[call.name]
                        deepest = max(deepest, depth[call.name])
            reach[name] = frozenset(below)
            depth[name] = deepest + 1
            continue
        if name in reach:
            continue
        on_path.add(name)
        stack.append((name, True))
        for calls in _calls(options[name]):
            for call in calls:
                if not call.option:
                    continue
                if call.name in on_path:
                    raise LoadError(
                        f"the option graph contains loops: option {call.name} can be called "
                        f"below itself (from option {name}, line {call.line})"
                    )
                if call.name not in reach:
                    stack.append((call.name, False))


def _check_states(option: Option, reach: dict[str, frozenset[Ref]], agent: str) -> None:
    for state, calls in zip(option.states, _calls(option), strict=True):
        seen: dict[Ref, Call] = {}
        for call in calls:
            below = {(call.option, call.name)}
            if call.option:
                below |= reach[call.name]
            for ref in below:
                if ref in seen:
                    kind = "option" if ref[0] else "basic behaviour"
                    raise LoadError(
                        f"the option graph of agent {agent} contains loops: {kind} {ref[1]} "
                        f"can occur twice in one activation tree (calls of state {state.name} "
                        f"of option {option.name}, lines {seen[ref].line} and {call.line})"
                    )
                seen[ref] = call
