"""What a set of runs covered: the states each option was in and the decision leaves taken.

A leaf is named by its option, its state and its number in the state's whole decision (the
option's common decision first), depth first with the `then` branch before the `else`: the
numbering of ``Engine.decisions``.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

from runtime.trace import OptionEntry, TickRecord


@dataclass
class Coverage:
    states: Counter[tuple[str, str]] = field(default_factory=Counter)  # (option, state): ticks
    branches: Counter[tuple[str, str, int]] = field(default_factory=Counter)  # option, state, leaf

    def add(self, record: TickRecord, decisions: list[tuple[str, str, int]]) -> None:
        """One robot's tick: its activation tree and the decision leaves it took."""
        for entry in record.activation.tree:
            if isinstance(entry, OptionEntry):
                self.states[(entry.option, entry.state)] += 1
        self.branches.update(decisions)

    def merge(self, other: Coverage) -> None:
        self.states.update(other.states)
        self.branches.update(other.branches)

    def to_json(self) -> dict[str, list[list[object]]]:
        """Plain data for ``xabslc.coverage``: ``states`` [option, state, ticks] and
        ``branches`` [option, state, leaf, ticks]."""
        return {
            "states": [[o, s, n] for (o, s), n in sorted(self.states.items())],
            "branches": [[o, s, k, n] for (o, s, k), n in sorted(self.branches.items())],
        }
