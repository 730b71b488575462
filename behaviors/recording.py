"""Behaviour records for the match log: what one robot's XABSL engine did in each cycle.

A :class:`BehaviourRecorder` turns on the engine's explaining mode and makes, after every
cognition cycle, one JSON-ready mapping (format ``xabsl-behaviour``, documented in
``docs/match_log.md``) that the agent hands to the simulator as ``Command.record``: the
activation tree (written once, then referred to by id), its times and parameter values, the
branch each decision ended in, the transitions taken, the input symbols read, the outputs and
the cooperative state, the last three only when they changed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from behaviors.sources import BranchSource, Key
from runtime import Activation, Engine, TeamMessage
from runtime.graph import Type

FORMAT = "xabsl-behaviour"
VERSION = 1
DECIMALS = 1  # decimals are rounded to 0.1 (the soccer symbols are in mm, degrees and ms)
_MISSING = object()


def plain_value(value: Any) -> Any:
    """A symbol or parameter value as the log holds it: decimals rounded (whole ones as
    integers, the shortest text), ``None`` for a decimal that is not finite."""
    if isinstance(value, float):
        if not math.isfinite(value):
            return None
        value = round(value, DECIMALS)
        return int(value) if value.is_integer() and abs(value) < 2**53 else value
    return value


def branch_table(engine: Engine, sources: Mapping[Key, BranchSource]) -> list[dict[str, Any]]:
    """The ``branches`` table of the behaviour record: the engine's branches, in its order,
    with their place in the sources when the compiler's model gave one."""
    table = []
    for branch in engine.branches:
        source = sources.get((branch.option, branch.state, branch.leaf))
        table.append(
            {
                "option": branch.option,
                "state": branch.state,
                "to": branch.target,
                "leaf": branch.leaf,
                "file": source.file if source else None,
                "line": source.line if source else 0,
                "common": source.common if source else False,
                "path": [list(step) for step in source.path] if source else [],
            }
        )
    return table


class BehaviourRecorder:
    """Makes the behaviour records of one robot; ``record()`` after each engine cycle.

    It works on the engine's raw activation tuples (``Activation.raw``) and turns them into
    names only for what changed: most cycles repeat most of the previous one."""

    def __init__(self, engine: Engine, team: str, branches: list[dict[str, Any]]) -> None:
        engine.explaining = True
        self.engine = engine
        graph = engine.graph
        self._options = [
            (o.name, [st.name for st in o.states], [st.target for st in o.states])
            for o in graph.options
        ]
        self._option_params = [[p.name for p in o.params] for o in graph.options]
        behaviors = list(engine.host.behaviors.values())
        self._behaviors = [(b.name, [p.name for p in b.params]) for b in behaviors]
        inputs = engine.input_names
        symbols = engine.host.inputs
        # per input number: None, or the type to bring an engine-form value into host form
        self._enum_inputs: list[Type | None] = [
            symbols[n].type if symbols[n].type.enum is not None else None for n in inputs
        ]
        index = {name: i for i, name in enumerate(inputs)}
        self._branch_states: list[tuple[int, int]] = []  # per branch: (state index, target index)
        for branch in engine.branches:
            option = next(o for o in graph.options if o.name == branch.option)
            names = [st.name for st in option.states]
            self._branch_states.append((names.index(branch.state), names.index(branch.target)))
        self._tables: dict[str, Any] | None = {
            "format": FORMAT,
            "version": VERSION,
            "team": team,
            "agent": engine.agent,
            "inputs": inputs,
            "input_params": {
                str(index[n]): [p.name for p in symbols[n].params]
                for n in inputs
                if symbols[n].params
            },
            "outputs": list(engine.outputs),
            "internals": list(engine.internals),
            "coop": [
                {"option": c.option, "state": c.state, "kind": c.kind, "number": c.number}
                for c in engine.coop_states
            ],
            "branches": branches,
        }
        self._trees: dict[tuple[Any, ...], int] = {}
        self._tree = -1
        self._blocked: set[int] = set()  # branches blocked in the previous cycle
        self._times: list[int] = []
        self._time = 0.0  # of the previous cycle, s
        self._raw_params: list[Any] | None = None
        self._raw_reads: list[tuple[Any, ...]] | None = None
        self._raw_calls: list[tuple[Any, ...]] | None = None
        self._raw_outputs: dict[str, list[Any]] = {"outputs": [], "internals": []}
        self._coop: tuple[Any, ...] | None = None
        self._read: list[int] = []
        self._inputs: dict[int, Any] = {}
        self._outputs: list[Any] = []
        self._internals: list[Any] = []
        self._coop_states = engine.coop_states
        self._has_internals = bool(engine.internals)
        self._last: dict[str, Any] = {}  # fields left out while they stay the same
        self.cycles = 0

    def record(
        self, activation: Activation | None, time: float, received: Mapping[int, TeamMessage]
    ) -> dict[str, Any]:
        """The record of the cycle just run at ``time`` (s); ``received``: teammate number ->
        the cooperative message the engine was given."""
        if activation is None:
            raise ValueError("the engine did not explain its cycle (explaining was turned off)")
        self.cycles += 1
        out: dict[str, Any] = {"kind": "cycle"}
        if self._tables is not None:
            out["behaviour"], self._tables = self._tables, None
        trace, calls, reads = activation.raw
        self._tree_fields(trace, round(time, 4), out)
        if reads != self._raw_reads:
            self._raw_reads = reads
            self._input_fields(reads, out)
        if calls != self._raw_calls and (calls or "calls" in self._last):
            self._raw_calls = calls
            self._unless_same(
                out,
                "calls",
                [[k, [plain_value(a) for a in args], plain_value(v)] for k, args, v in calls],
            )
        self._output_fields(out)
        engine = self.engine
        sent = engine.message
        # compared as the tuples they are; turned into lists only when they changed
        coop = (
            (sent.executing, sent.entering, sent.in_option),
            {k: (m.executing, m.entering, m.in_option) for k, m in received.items()},
            [(c.executing, c.entering, c.in_option) for c in self._coop_states],
        )
        if coop != self._coop:
            self._coop = coop
            out["coop"] = {
                "sent": _lists(sent),
                "received": {str(k): _lists(m) for k, m in sorted(received.items())},
                "engine": [list(counts) for counts in coop[2]],
            }
        # a priority decides only between robots entering a cooperative state
        if sent.entering:
            out["priority"] = sent.priority
        priorities = {str(k): m.priority for k, m in sorted(received.items()) if m.entering}
        if priorities:
            out["priorities"] = priorities
        return out

    def _unless_same(self, out: dict[str, Any], field: str, value: Any) -> None:
        """``out[field] = value`` unless the previous cycle had the same value."""
        if self._last.get(field, _MISSING) != value:
            out[field] = self._last[field] = value

    def _tree_fields(self, trace: list[tuple[Any, ...]], time: float, out: dict[str, Any]) -> None:
        shape: list[tuple[int, ...]] = []
        times: list[int] = []
        params: list[Any] = []
        fired: list[int] = []
        transitions = []
        blocked: set[int] = set()
        branch_states = self._branch_states
        for entry in trace:
            params += entry[2]
            i = entry[1]
            if i >= 0:  # an option: (depth, option, params, state, state_time, option_time, branch)
                state = entry[3]
                shape.append((entry[0], i, state))
                option_time = int(entry[5])
                times += (int(entry[4]), option_time)
                branch = entry[6]
                fired.append(branch)
                source, target = branch_states[branch]
                if target != state:  # a state the team did not allow yet: listed once a run
                    blocked.add(branch)
                    if branch in self._blocked:
                        continue
                if source != state or target != state:
                    transitions.append(
                        self._transition(i, source, state, target, branch, option_time)
                    )
            else:  # a basic behaviour: (depth, ~behaviour, params, time)
                shape.append((entry[0], i))
                times.append(int(entry[3]))
        key = tuple(shape)
        number = self._trees.get(key)
        if number is None:
            number = self._trees[key] = len(self._trees)
            out["tree"] = {"id": number, "nodes": [self._node(k) for k in key]}
        elif number != self._tree:
            out["tree"] = number
        elapsed = round(1000 * (time - self._time))
        self._time = time
        if number != self._tree or times != [t + elapsed for t in self._times]:
            out["times"] = times
        self._tree, self._times = number, times
        if params != self._raw_params:
            self._raw_params = params
            out["params"] = [plain_value(v) for v in params]
        self._unless_same(out, "branches", fired)
        if transitions:
            out["transitions"] = transitions
        self._blocked = blocked

    def _transition(
        self, option: int, source: int, state: int, target: int, branch: int, option_time: int
    ) -> dict[str, Any]:
        name, states, _ = self._options[option]
        change: dict[str, Any] = {
            "option": name,
            "from": states[source],
            "to": states[state],
            "branch": branch,
        }
        if target != state:
            change["blocked"] = states[target]
        if option_time == 0:
            change["activated"] = True
        return change

    def _node(self, key: tuple[int, ...]) -> dict[str, Any]:
        if len(key) == 3:
            depth, i, state = key
            name, states, targets = self._options[i]
            return {
                "depth": depth,
                "option": name,
                "state": states[state],
                "target": targets[state],
                "params": self._option_params[i],
            }
        depth, k = key
        name, params = self._behaviors[~k]
        return {"depth": depth, "behavior": name, "params": params}

    def _input_fields(self, reads: list[tuple[Any, ...]], out: dict[str, Any]) -> None:
        read: dict[int, Any] = {}
        for k, value in reads:
            if k not in read:
                read[k] = value
        order = list(read)
        if order != self._read:
            out["read"] = self._read = order
        known = self._inputs
        enums = self._enum_inputs
        changed = {}
        for k, value in read.items():
            enum = enums[k]
            if enum is not None:
                value = self.engine.host_value(enum, value)
            else:
                value = plain_value(value)
            if known.get(k, _MISSING) != value or type(known[k]) is not type(value):
                changed[str(k)] = known[k] = value
        if changed:
            out["inputs"] = changed

    def _output_fields(self, out: dict[str, Any]) -> None:
        engine = self.engine
        fields = [("outputs", engine.outputs, self._outputs)]
        if self._has_internals:
            fields.append(("internals", engine.internals, self._internals))
        for field, values, last in fields:
            raw = list(values.values())
            before = self._raw_outputs[field]  # the engine's values that ``last`` holds rounded
            if raw == before:
                continue
            kept = len(before)
            now = [
                last[i]
                if i < kept and before[i] == v and type(before[i]) is type(v)
                else plain_value(v)
                for i, v in enumerate(raw)
            ]
            if now == last:
                continue
            self._raw_outputs[field] = raw
            changed = {
                str(i): v
                for i, v in enumerate(now)
                if i >= len(last) or last[i] != v or type(last[i]) is not type(v)
            }
            last[:] = now
            if changed:
                out[field] = changed


def _lists(message: TeamMessage) -> list[list[int]]:
    return [list(message.executing), list(message.entering), list(message.in_option)]
