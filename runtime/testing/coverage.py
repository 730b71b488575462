"""What a set of runs covered: per option, the states that were active and the transitions
seen between two ticks of one robot (a state that stayed counts as its transition to itself).

An option's initial state decides in the tick the option starts, so an option that leaves it
at once still covers it: as entered, and with that transition."""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field

from runtime.trace import OptionEntry, TickRecord


@dataclass
class Coverage:
    states: Counter[tuple[str, str]] = field(default_factory=Counter)  # (option, state): ticks run
    transitions: Counter[tuple[str, str, str]] = field(default_factory=Counter)  # option, from, to
    activations: Counter[str] = field(default_factory=Counter)  # option: fresh activations

    @classmethod
    def of(cls, ticks: Iterable[Iterable[TickRecord]], initial: dict[str, str]) -> Coverage:
        """The coverage of a run given tick by tick (each tick: one record per robot);
        ``initial`` names each option's initial state, whose decision runs on activation."""
        found = cls()
        before: dict[int, dict[str, str]] = {}
        for records in ticks:
            for record in records:
                tree = record.activation.tree
                now = {e.option: e.state for e in tree if isinstance(e, OptionEntry)}
                previous = before.get(record.agent, {})
                for option, state in now.items():
                    found.states[(option, state)] += 1
                    if option not in previous:
                        found.activations[option] += 1
                    start = previous.get(option, initial.get(option, state))
                    if start != state and option not in previous:
                        found.states[(option, start)] += 1  # its decision ran on activation
                    found.transitions[(option, start, state)] += 1
                before[record.agent] = now
        return found

    def merge(self, other: Coverage) -> None:
        self.states.update(other.states)
        self.transitions.update(other.transitions)
        self.activations.update(other.activations)

    def to_json(self) -> dict[str, list[list[object]]]:
        return {
            "states": [[o, s, n] for (o, s), n in sorted(self.states.items())],
            "transitions": [[o, a, b, n] for (o, a, b), n in sorted(self.transitions.items())],
        }
