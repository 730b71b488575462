"""Behaviour-test coverage laid over the program: for each option, which states were active
and which of each state's decision outcomes were taken.

The observations come as plain data (what ``runtime.testing.Coverage.to_json`` gives):
``{"states": [[option, state, ticks], ...], "transitions": [[option, from, to, ticks], ...]}``.
A decision outcome is a state a decision tree leads to (``stay`` leads to the state itself);
branches that lead to the same state count as one outcome, since a run shows where a robot
went, not which condition sent it there.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

from . import model as m


@dataclass
class StateCoverage:
    name: str
    ticks: int  # ticks the state was active (0: never entered)
    outcomes: dict[str, int] = field(default_factory=dict)  # target state: ticks taken

    @property
    def entered(self) -> bool:
        return self.ticks > 0


@dataclass
class OptionCoverage:
    name: str
    states: list[StateCoverage]

    @property
    def states_entered(self) -> int:
        return sum(s.entered for s in self.states)

    @property
    def outcomes(self) -> int:
        return sum(len(s.outcomes) for s in self.states)

    @property
    def outcomes_taken(self) -> int:
        return sum(1 for s in self.states for n in s.outcomes.values() if n)


def _leaves(d: m.Decision | None, state: str) -> Iterator[str]:
    while isinstance(d, m.If):
        yield from _leaves(d.then, state)
        d = d.else_
    if isinstance(d, m.Transition):
        yield state if d.stay else d.state


def coverage(program: m.Program, observed: dict[str, Any]) -> list[OptionCoverage]:
    """The coverage of every option of ``program`` given the observations of the tests."""
    ticks = {(o, s): int(n) for o, s, n in observed.get("states", [])}
    taken = {(o, a, b): int(n) for o, a, b, n in observed.get("transitions", [])}
    found = []
    for option in program.options.values():
        states = []
        for state in option.states:
            targets = dict.fromkeys(_leaves(option.decision_of(state), state.name))
            outcomes = {t: taken.get((option.name, state.name, t), 0) for t in targets}
            states.append(
                StateCoverage(state.name, ticks.get((option.name, state.name), 0), outcomes)
            )
        found.append(OptionCoverage(option.name, states))
    return found


def report(options: list[OptionCoverage]) -> str:
    """The coverage as a text table with what was missed under each option."""
    width = max([len(o.name) for o in options] + [6])
    lines = [f"{'option':<{width}}  states   outcomes"]
    for o in options:
        lines.append(
            f"{o.name:<{width}}  {o.states_entered:>2}/{len(o.states):<2}    "
            f"{o.outcomes_taken:>2}/{o.outcomes:<2}"
        )
        missed = [s.name for s in o.states if not s.entered]
        if missed:
            lines.append(f"  never entered: {', '.join(missed)}")
        untaken = [
            f"{s.name} -> {t}" if t != s.name else f"{s.name} stays"
            for s in o.states
            for t, n in s.outcomes.items()
            if not n
        ]
        if untaken:
            lines.append(f"  never taken: {', '.join(untaken)}")
    states = sum(o.states_entered for o in options), sum(len(o.states) for o in options)
    outcomes = sum(o.outcomes_taken for o in options), sum(o.outcomes for o in options)
    lines.append(
        f"{'total':<{width}}  {states[0]:>2}/{states[1]:<2}    {outcomes[0]:>2}/{outcomes[1]:<2}"
        f"  ({_percent(*states)} of states, {_percent(*outcomes)} of decision outcomes)"
    )
    return "\n".join(lines)


def _percent(part: int, whole: int) -> str:
    return f"{100 * part / whole:.0f}%" if whole else "100%"
