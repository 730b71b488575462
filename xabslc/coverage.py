"""Behaviour-test coverage laid over the program: for each option, which states were entered
and which leaves of each state's decision were taken.

The observations come as plain data (what ``runtime.testing.Coverage.to_json`` gives):
``{"states": [[option, state, ticks], ...], "branches": [[option, state, leaf, ticks], ...]}``,
a leaf being numbered within the state's whole decision (the common decision first), depth
first with the `then` branch before the `else`, as the engine numbers them.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

from . import model as m


@dataclass
class Leaf:
    """One `goto` or `stay` of a state's decision and how often a test took it."""

    target: str  # the state it leads to (the state itself for `stay`)
    stay: bool
    line: int | None  # where it is written
    common: bool  # in the option's common decision
    taken: int = 0

    def describe(self, state: str) -> str:
        where = f"line {self.line}" if self.line else "no line"
        if self.common:
            where = f"common decision, {where}"
        move = "stay" if self.stay else f"goto {self.target}"
        return f"{state}: {move} ({where})"


@dataclass
class StateCoverage:
    name: str
    ticks: int  # ticks the state was active after its option's decision
    leaves: list[Leaf] = field(default_factory=list)

    @property
    def entered(self) -> bool:
        return self.ticks > 0 or any(leaf.taken for leaf in self.leaves)


@dataclass
class OptionCoverage:
    name: str
    states: list[StateCoverage]

    @property
    def states_entered(self) -> int:
        return sum(s.entered for s in self.states)

    @property
    def branches(self) -> int:
        return sum(len(s.leaves) for s in self.states)

    @property
    def branches_taken(self) -> int:
        return sum(1 for s in self.states for leaf in s.leaves if leaf.taken)


def _leaves(d: m.Decision | None) -> Iterator[m.Transition]:
    """The leaves of a decision tree in the engine's order."""
    while isinstance(d, m.If):
        yield from _leaves(d.then)
        d = d.else_
    if isinstance(d, m.Transition):
        yield d


def state_leaves(option: m.Option, state: m.State) -> list[Leaf]:
    """The leaves of ``state``'s whole decision, numbered as the engine numbers them."""
    found: list[Leaf] = []
    node: m.Decision | None = option.common_decision
    while isinstance(node, m.If):  # the common chain: each `then` holds a sub-tree
        found.extend(_leaf(leaf, state, common=True) for leaf in _leaves(node.then))
        node = node.else_
    own = state.decision or m.Transition(state.name, state.span, stay=True)
    found.extend(_leaf(leaf, state, common=False) for leaf in _leaves(own))
    return found


def _leaf(t: m.Transition, state: m.State, common: bool) -> Leaf:
    target = state.name if t.stay else t.state
    return Leaf(target, t.stay, t.span.line if t.span else None, common)


def coverage(program: m.Program, observed: dict[str, Any]) -> list[OptionCoverage]:
    """The coverage of every option of ``program`` given the observations of the tests."""
    ticks = {(o, s): int(n) for o, s, n in observed.get("states", [])}
    taken = {(o, s, int(k)): int(n) for o, s, k, n in observed.get("branches", [])}
    found = []
    for option in program.options.values():
        states = []
        for state in option.states:
            leaves = state_leaves(option, state)
            for k, leaf in enumerate(leaves):
                leaf.taken = taken.get((option.name, state.name, k), 0)
            states.append(
                StateCoverage(state.name, ticks.get((option.name, state.name), 0), leaves)
            )
        found.append(OptionCoverage(option.name, states))
    return found


def report(options: list[OptionCoverage]) -> str:
    """The coverage as a text table with what was missed under each option."""
    width = max([len(o.name) for o in options] + [6])
    lines = [f"{'option':<{width}}  states  branches"]
    for o in options:
        lines.append(
            f"{o.name:<{width}}  {o.states_entered:>2}/{len(o.states):<2}   "
            f"{o.branches_taken:>3}/{o.branches:<3}"
        )
        missed = [s.name for s in o.states if not s.entered]
        if missed:
            lines.append(f"  never entered: {', '.join(missed)}")
        for s in o.states:
            if not s.entered:
                continue
            for leaf in s.leaves:
                if not leaf.taken:
                    lines.append(f"  never taken: {leaf.describe(s.name)}")
    states = sum(o.states_entered for o in options), sum(len(o.states) for o in options)
    branches = sum(o.branches_taken for o in options), sum(o.branches for o in options)
    lines.append(
        f"{'total':<{width}}  {states[0]:>2}/{states[1]:<2}   {branches[0]:>3}/{branches[1]:<3}"
        f"  ({_percent(*states)} of states, {_percent(*branches)} of decision branches)"
    )
    return "\n".join(lines)


def _percent(part: int, whole: int) -> str:
    return f"{100 * part / whole:.0f}%" if whole else "100%"
