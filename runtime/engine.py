"""The engine: load intermediate code against a host's registrations and execute it.

    engine = Engine(dat_text, host, clock=lambda: now_ms)
    engine.set_input("ball.distance", 812.0)
    engine.execute()                          # one cycle (ENGINE.md section 2)
    engine.outputs["head.mode"]               # "head_mode.search"

Team play: pass the teammates' messages of the previous tick to ``execute(messages=...)``
(``TeamMessage`` objects or their bytes) and send ``engine.message`` / ``message_bytes()``.
"""

from __future__ import annotations

import math
import numbers
import os
from collections.abc import Callable, Iterable
from math import isfinite
from types import CodeType
from typing import Any

from runtime.codegen import Branch, Generated, generate
from runtime.coop import (
    CoopState,
    TeamMessage,
    TeamSettings,
    check_message,
    decode_message,
    encode_message,
    fingerprint,
    message_for,
    process_message,
)
from runtime.errors import ExecutionError, MissingRegistrations, RegistrationError
from runtime.graph import Graph, Kind, Type
from runtime.host import Host, default_value
from runtime.linker import Tables, link_tables
from runtime.loops import check_loops
from runtime.reader import read_code, read_file
from runtime.trace import (
    Activation,
    BehaviorEntry,
    InputCall,
    InputRead,
    OptionEntry,
    TickRecord,
)

INACTIVE = -(10**9)  # the stamp of an option or basic behaviour that never ran
_CODE_CACHE: dict[str, CodeType] = {}


class OptionRecord:
    """Run-time state of one option: last cycle executed, activation and state times."""

    __slots__ = ("stamp", "prev", "t0", "st", "st0", "targets")

    def __init__(self, targets: tuple[bool, ...]) -> None:
        self.stamp = self.prev = INACTIVE
        self.t0 = self.st0 = 0.0
        self.st = 0
        self.targets = targets


class BehaviorRecord:
    __slots__ = ("stamp", "t0")

    def __init__(self) -> None:
        self.stamp = INACTIVE
        self.t0 = 0.0


class EnumValues(dict[Any, int]):
    """Element name (or integer value) to integer value, with a clear error for anything else."""

    def __init__(self, enum: str, values: dict[str, int]) -> None:
        super().__init__(values)
        self.update({v: v for v in values.values()})
        self.enum = enum

    def __missing__(self, key: Any) -> int:
        raise ExecutionError(f"{key!r} is not an element of enumeration {self.enum}")


class Engine:
    """One agent's XABSL engine running intermediate code with a host's registrations."""

    def __init__(
        self,
        code: str | bytes | Graph,
        host: Host,
        *,
        clock: Callable[[], float] | None = None,
        source: str = "<code>",
        agent: str | None = None,
    ) -> None:
        self.host = host
        self.clock = clock
        self.team = TeamSettings()
        self._tracing = False
        self._explaining = False
        self.activation: Activation | None = None  # the last traced cycle
        self.warnings: list[str] = []
        self._cycle = 0
        self._load(code if isinstance(code, Graph) else read_code(code, source))
        self.select_agent(agent or self.agents[0])

    @classmethod
    def from_file(cls, path: str | os.PathLike[str], host: Host, **options: Any) -> Engine:
        """An engine running the .dat file at ``path``."""
        return cls(read_file(path), host, **options)

    # ------------------------------------------------------------ loading

    def _load(self, graph: Graph) -> None:
        tables = link_tables(graph, self.host)
        generated = generate(graph, self.host, tables)
        if tables.problems:
            raise MissingRegistrations(list(tables.problems.values()), list(tables.problems))
        check_loops(graph)
        self.graph, self._tables, self._gen = graph, tables, generated
        ns = self._namespace(graph, tables, generated)
        exec(_compiled(generated.source, graph.source), ns)  # indices and numbers only
        self._ns = ns
        if self._tracing:
            exec(_compiled(generated.traced_source(), graph.source), ns)
        if self._explaining:
            exec(_compiled(generated.explained_source(), graph.source), ns)
        self._view = _View(graph, generated, self.host, tables, self._enum_values, self._enum_names)
        self.agents = [a.name for a in graph.agents]

    def _namespace(self, graph: Graph, tables: Tables, gen: Generated) -> dict[str, Any]:
        enums = tables.enums
        ns: dict[str, Any] = {"__builtins__": {}}
        self._enum_values: dict[str, EnumValues] = {}
        self._enum_names: dict[str, dict[int, str]] = {}
        for name, e in tables.enum_index.items():
            values = EnumValues(name, enums[name].values)
            names: dict[int, str] = {}
            for element, value in enums[name].values.items():
                names.setdefault(value, element)
            self._enum_values[name], self._enum_names[name] = values, names
            ns[f"EV{e}"], ns[f"EN{e}"] = values, names
        self._records = []
        for i, option in enumerate(graph.options):
            record = OptionRecord(tuple(s.target for s in option.states))
            self._records.append(record)
            ns[f"R{i}"] = record
            ns[f"P{i}"] = [default_value(p.type, enums) for p in gen.option_params[i]]
        self._inputs = [0.0] * tables.input_values
        for slot in tables.inputs.values():
            symbol = self.host.inputs[slot.name]
            if slot.function:
                ns[f"F{slot.index}"] = symbol.function
            else:
                initial = symbol.initial
                assert slot.store is not None  # a variable has a place
                self._inputs[slot.store] = (
                    default_value(slot.type, enums)
                    if initial is None
                    else self._internal(slot.type, initial, f"input symbol {slot.name}")
                )
        self._store = [None] * tables.stored_values
        for stored in tables.slots.values():
            if stored.store is not None:
                initial = stored.initial
                self._store[stored.store] = (
                    default_value(stored.type, enums)
                    if initial is None
                    else self._internal(stored.type, initial, f"output symbol {stored.name}")
                )
            else:
                output = self.host.outputs[stored.name]
                ns[f"S{stored.index}"], ns[f"G{stored.index}"] = output.setter, output.getter
        self._behavior_records = {}
        for name, k in tables.behaviors.items():
            behavior = BehaviorRecord()
            self._behavior_records[name] = behavior
            ns[f"B{k}"], ns[f"BF{k}"] = behavior, self.host.behaviors[name].function
        self._coop = []
        for info in gen.coop:
            option = graph.options[info.option]
            coop = CoopState(
                info.index,
                option.name,
                option.states[info.state].name,
                info.state,
                info.kind,
                info.number,
                self.team,
            )
            coop.record = self._records[info.option]
            self._coop.append(coop)
            ns[f"C{info.index}"] = coop
        self.fingerprint = fingerprint(self._coop)
        self._trace: list[tuple[Any, ...]] = []
        self._calls: list[tuple[Any, ...]] = []
        self._reads: list[tuple[Any, ...]] = []
        ns.update(IV=self._inputs, OV=self._store, TR=self._trace)
        ns["BN"] = tuple(gen.branch_targets)
        ns.update(_mod=self._modulo, _div=_divide, _perm=_permute, _done=_done)
        ns.update(_twice=self._twice, _ic=self._input_call, _rd=self._input_read)
        return ns

    def _input_call(self, k: int, function: Callable[..., Any], args: tuple[Any, ...]) -> Any:
        value = function(*args)
        self._calls.append((k, args, value))
        return value

    def _input_read(self, k: int, value: Any) -> Any:
        self._reads.append((k, value))
        return value

    def _modulo(self, a: float, b: float, site: int) -> float:
        option, state = self._gen.sites[site]
        try:
            dividend, divisor = math.trunc(a), math.trunc(b)
        except (ValueError, OverflowError):
            raise ExecutionError(
                f"modulo of {a!r} by {b!r} in option {option}, state {state}: not a number"
            ) from None
        if divisor == 0:
            raise ExecutionError(
                f"modulo by {b!r} (a divisor between -1 and 1) in option {option}, state {state}"
            )
        rest = abs(dividend) % abs(divisor)
        return float(-rest if dividend < 0 else rest)

    def _twice(self, option: int) -> None:
        name = self.graph.options[option].name
        self.warnings.append(f"cycle {self._cycle}: option {name} executed twice; skipped")

    def _internal(self, type_: Type, value: Any, what: str) -> Any:
        """Host form to engine form: floats, bools and integer enumeration values."""
        if type_.kind is Kind.DECIMAL:
            if _is_bool(value) or not isinstance(value, numbers.Real):
                raise RegistrationError(f"{what}: expected a decimal, got {value!r}")
            return float(value)
        if type_.kind is Kind.BOOLEAN:
            if not _is_bool(value):
                raise RegistrationError(f"{what}: expected a boolean, got {value!r}")
            return bool(value)
        values = self._enum_values[type_.enumeration]
        if value not in values or isinstance(value, bool):
            raise RegistrationError(
                f"{what}: {value!r} is not an element of enumeration {type_.enum}"
            )
        return values[value]

    def _host_form(self, type_: Type, value: Any) -> Any:
        return host_form(self._enum_values, self._enum_names, type_, value)

    # ------------------------------------------------------------ the host's controls

    @property
    def tracing(self) -> bool:
        """Record the activation tree of every cycle (``execute`` returns it)."""
        return self._tracing

    @tracing.setter
    def tracing(self, on: bool) -> None:
        if on and "T0" not in self._ns:
            exec(_compiled(self._gen.traced_source(), self.graph.source), self._ns)
            self._root_traced = self._ns[self._root_name.replace("X", "T", 1)]
        self._tracing = bool(on)

    @property
    def explaining(self) -> bool:
        """Record, besides the activation tree, which branch each option's decision ended in
        (``OptionEntry.branch``, an index into :attr:`branches`) and every input symbol read
        (``Activation.reads``). Costs more than ``tracing``; the trace lines are the same."""
        return self._explaining

    @explaining.setter
    def explaining(self, on: bool) -> None:
        if on and "E0" not in self._ns:
            exec(_compiled(self._gen.explained_source(), self.graph.source), self._ns)
            self._root_explained = self._ns[self._root_name.replace("X", "E", 1)]
        self._explaining = bool(on)

    @property
    def input_names(self) -> list[str]:
        """The input symbols in the order the raw activation numbers them."""
        return list(self._tables.inputs)

    def host_value(self, type_: Type, value: Any) -> Any:
        """An engine-form value (enumerated values as integers) in host form."""
        return self._host_form(type_, value)

    @property
    def branches(self) -> list[Branch]:
        """Every leaf of every state's decision tree, in the order ``OptionEntry.branch``
        counts them."""
        return list(self._gen.branches)

    @property
    def decisions(self) -> list[tuple[str, str, int]]:
        """The decision leaves the last explained cycle took: (option, state, leaf), with the
        leaves of a state's whole decision numbered as in :attr:`branches`."""
        if not self._explaining or self.activation is None:
            return []
        branches = self._gen.branches
        taken = (entry[6] for entry in self.activation.raw[0] if len(entry) == 7)
        return [(b.option, b.state, b.leaf) for b in (branches[k] for k in taken if k is not None)]

    def select_agent(self, name: str) -> None:
        agent = next((a for a in self.graph.agents if a.name == name), None)
        if agent is None:
            raise RegistrationError(f"no agent {name}; the code has {', '.join(self.agents)}")
        self.agent = name
        root = next(i for i, o in enumerate(self.graph.options) if o.name == agent.root)
        self._root_name = f"X{root}"
        self._root = self._ns[f"X{root}"]
        self._root_traced = self._ns.get(f"T{root}")
        self._root_explained = self._ns.get(f"E{root}")
        self._root_params = self._ns[f"P{root}"]
        self._root_defaults = list(self._root_params)

    @property
    def priority(self) -> int:
        return self.team.priority

    @priority.setter
    def priority(self, value: int) -> None:
        self.team.priority = value

    @property
    def synchronization_ticks(self) -> int:
        return self.team.synchronization_ticks

    @synchronization_ticks.setter
    def synchronization_ticks(self, value: int) -> None:
        self.team.synchronization_ticks = value

    def set_input(self, name: str, value: Any) -> None:
        """Set an input symbol registered as a variable."""
        slot = self._tables.inputs.get(name)
        if slot is None or slot.function:
            how = "not registered" if slot is None else "registered as a function"
            raise RegistrationError(f"input symbol {name} is {how}, not a variable")
        kind = type(value)
        assert slot.store is not None  # a variable has a place
        if (kind is float and slot.type.kind is Kind.DECIMAL) or (
            kind is bool and slot.type.kind is Kind.BOOLEAN
        ):
            self._inputs[slot.store] = value  # the common case, without the checks below
        else:
            self._inputs[slot.store] = self._internal(slot.type, value, f"input symbol {name}")

    def input_value(self, name: str) -> Any:
        """The current value of an input symbol without parameters, in host form."""
        slot = self._tables.inputs.get(name)
        if slot is None or slot.params:
            how = "not registered" if slot is None else "has parameters"
            raise RegistrationError(f"input symbol {name} {how}")
        function = self.host.inputs[name].function
        if slot.function and function is not None:
            return self._host_form(slot.type, function())
        assert slot.store is not None  # a variable has a place
        return self._host_form(slot.type, self._inputs[slot.store])

    @property
    def outputs(self) -> dict[str, Any]:
        """Every registered output symbol's current value, in host form."""
        return {
            name: self._slot_value(slot)
            for name, slot in self._tables.slots.items()
            if not slot.internal
        }

    @property
    def internals(self) -> dict[str, Any]:
        """Every internal symbol's current value."""
        return {
            name: self._slot_value(slot)
            for name, slot in self._tables.slots.items()
            if slot.internal
        }

    def _slot_value(self, slot: Any) -> Any:
        if slot.store is None:
            getter = self.host.outputs[slot.name].getter
            assert getter is not None  # outputs without a place have a getter
            return getter()
        return self._host_form(slot.type, self._store[slot.store])

    def execute(
        self, now: float | None = None, messages: Iterable[TeamMessage | bytes] = ()
    ) -> Activation | None:
        """One cycle; returns the activation tree when ``tracing`` is on.

        ``now`` (ms) defaults to the host clock; ``messages`` are the teammates' last messages.
        """
        if now is None:
            if self.clock is None:
                raise RegistrationError("execute() needs `now` or an engine clock")
            now = self.clock()
        now = float(now)
        if not isfinite(now):
            raise ExecutionError(f"execute(): the time must be a finite number of ms, not {now}")
        coop = self._coop
        if coop or messages:
            received = [m if isinstance(m, TeamMessage) else self.decode(m) for m in messages]
            for message in received:
                check_message(message, len(coop))
            for state in coop:
                state.prepare()
            for message in received:
                process_message(coop, message)
        self._cycle += 1
        if self._root_defaults:
            self._root_params[:] = self._root_defaults
        if not self._tracing and not self._explaining:
            self._root(now, self._cycle)
            return None
        trace: list[tuple[Any, ...]] = []
        calls: list[tuple[Any, ...]] = []
        reads: list[tuple[Any, ...]] = []
        self._ns["TR"], self._calls = trace, calls
        if self._explaining:
            self._reads = reads
            self._root_explained(now, self._cycle, 0)
        else:
            self._root_traced(now, self._cycle, 0)
        view = self._view
        self.activation = Activation(
            loader=lambda: view.entries(trace, calls, reads), raw=(trace, calls, reads)
        )
        return self.activation

    def tick_record(
        self, tick: int, time: int, agent: int = 1, received: Iterable[int] = ()
    ) -> TickRecord:
        """The trace line of the last (traced) cycle: tree, outputs, internals, message."""
        if self.activation is None:
            raise RegistrationError("tick_record() needs a traced cycle (set engine.tracing)")
        return TickRecord(
            tick,
            time,
            agent,
            list(received),
            self.activation,
            self.outputs,
            self.internals,
            self.message.to_json(),
        )

    @property
    def message(self) -> TeamMessage:
        """The outgoing team message of the last cycle."""
        return message_for(self._coop, self._cycle, self.team.priority)

    def message_bytes(self) -> bytes:
        return encode_message(self.message, self.fingerprint)

    def decode(self, data: bytes) -> TeamMessage:
        """A teammate's message bytes, checked against this behaviour's cooperative states."""
        return decode_message(data, self.fingerprint, len(self._coop))

    @property
    def coop_states(self) -> list[CoopState]:
        """The cooperative state table in message index order."""
        return list(self._coop)

    # ------------------------------------------------------------ restarting and reloading

    def reset(self) -> None:
        """Mark every option and basic behaviour inactive: the next cycle starts afresh."""
        for record in self._records:
            record.stamp = record.prev = INACTIVE
        for behavior in self._behavior_records.values():
            behavior.stamp = INACTIVE

    def reload(self, code: str | bytes | Graph, source: str = "<code>") -> None:
        """Swap in new code, keeping each active option's state where both still exist."""
        graph = code if isinstance(code, Graph) else read_code(code, source)
        old_graph, old_records = self.graph, self._records
        old_params = {o.name: list(self._ns[f"P{i}"]) for i, o in enumerate(old_graph.options)}
        old_behaviors = self._behavior_records
        old_values = {
            name: self._store[slot.store]
            for name, slot in self._tables.slots.items()
            if slot.store is not None
        }
        old_inputs = {
            name: self._inputs[slot.store]
            for name, slot in self._tables.inputs.items()
            if slot.store is not None
        }
        old_coop = {(c.option, c.state): c for c in self._coop}
        agent = self.agent
        old_types = {
            name: slot.type for name, slot in self._tables.slots.items() if slot.store is not None
        }
        self._load(graph)
        for i, option in enumerate(graph.options):
            j = next((j for j, o in enumerate(old_graph.options) if o.name == option.name), None)
            if j is None:
                continue
            old, new = old_records[j], self._records[i]
            state = option.state(old_graph.options[j].states[old.st].name)
            if state is None:
                continue
            new.stamp, new.prev, new.t0, new.st0 = old.stamp, old.prev, old.t0, old.st0
            new.st = option.states.index(state)
            old_by_name = (
                dict(
                    zip(
                        (p.name for p in old_graph.options[j].params),
                        old_params[option.name],
                        strict=True,
                    )
                )
                if option.name in old_params
                else {}
            )
            params = self._ns[f"P{i}"]
            for k, decl in enumerate(option.params):
                if decl.name in old_by_name:
                    params[k] = old_by_name[decl.name]
        for name, record in self._behavior_records.items():
            if name in old_behaviors:
                record.stamp, record.t0 = old_behaviors[name].stamp, old_behaviors[name].t0
        for name, slot in self._tables.slots.items():
            if slot.store is not None and name in old_values and old_types[name] == slot.type:
                self._store[slot.store] = old_values[name]
        for name, input_slot in self._tables.inputs.items():
            if input_slot.store is not None and name in old_inputs:
                self._inputs[input_slot.store] = old_inputs[name]
        for coop in self._coop:
            before = old_coop.get((coop.option, coop.state))
            if before is not None:
                coop.flag, coop.counter, coop.conflict = (
                    before.flag,
                    before.counter,
                    before.conflict,
                )
        self.select_agent(agent if agent in self.agents else self.agents[0])


class _View:
    """The names behind the indices of one loaded program, for building activation trees."""

    def __init__(
        self,
        graph: Graph,
        gen: Generated,
        host: Host,
        tables: Tables,
        values: dict[str, EnumValues],
        names: dict[str, dict[int, str]],
    ) -> None:
        self.graph, self.gen = graph, gen
        self.behaviors = list(host.behaviors.values())
        self.inputs = list(tables.inputs.values())
        self.enum_values, self.enum_names = values, names

    def entries(
        self,
        trace: list[tuple[Any, ...]],
        calls: list[tuple[Any, ...]],
        reads: list[tuple[Any, ...]],
    ) -> tuple[list[Any], list[Any], list[Any]]:
        """Activation entries from the raw tuples the generated code recorded."""
        graph, gen, behaviors = self.graph, self.gen, self.behaviors
        tree: list[OptionEntry | BehaviorEntry] = []
        for entry in trace:
            if len(entry) != 4:
                depth, i, values, st, state_time, option_time = entry[:6]
                option = graph.options[i]
                params = {
                    p.name: host_form(self.enum_values, self.enum_names, p.type, v)
                    for p, v in zip(gen.option_params[i], values, strict=True)
                }
                state = option.states[st]
                tree.append(
                    OptionEntry(
                        depth,
                        option.name,
                        params,
                        state.name,
                        state.target,
                        int(state_time),
                        int(option_time),
                        entry[6] if len(entry) == 7 else None,
                    )
                )
            else:
                depth, k, values, time = entry
                behavior = behaviors[~k]
                params = {
                    p.name: float(v) if p.type.kind is Kind.DECIMAL else v
                    for p, v in zip(behavior.params, values, strict=True)
                }
                tree.append(BehaviorEntry(depth, behavior.name, params, int(time)))
        inputs = self.inputs
        shown_calls = []
        for k, args, value in calls:
            slot = inputs[k]
            shown = {
                p.name: float(v) if p.type.kind is Kind.DECIMAL else v
                for p, v in zip(slot.params, args, strict=True)
            }
            shown_calls.append(
                InputCall(
                    slot.name, shown, host_form(self.enum_values, self.enum_names, slot.type, value)
                )
            )
        shown_reads = [
            InputRead(
                inputs[k].name, host_form(self.enum_values, self.enum_names, inputs[k].type, v)
            )
            for k, v in reads
        ]
        return tree, shown_calls, shown_reads


def host_form(values: dict[Any, Any], names: dict[Any, Any], type_: Type, value: Any) -> Any:
    """Engine form to host form: decimals as floats, enumerated values as element names."""
    if type_.kind is Kind.DECIMAL:
        return float(value)
    if type_.kind is Kind.ENUM:
        return names[type_.enum][values[type_.enum][value]]
    return value


def _compiled(source: str, name: str) -> CodeType:
    """Compile generated source once per distinct text (robots of a team share it)."""
    code = _CODE_CACHE.get(source)
    if code is None:
        code = compile(source, f"<xabsl {name}>", "exec")
        _CODE_CACHE[source] = code
    return code


def _is_bool(value: Any) -> bool:
    """``bool`` or numpy's ``bool_`` (world models hand those over)."""
    kind = type(value)
    return kind is bool or (kind.__module__ == "numpy" and kind.__name__ in ("bool", "bool_"))


def _divide(divisor: float, dividend: float) -> float:
    """Division with the divisor evaluated first (it is the first argument)."""
    return dividend / (divisor or 1e-07)


def _permute(values: tuple[Any, ...], positions: tuple[Any, ...]) -> tuple[Any, ...]:
    """Arguments evaluated in assignment order, handed over in declaration order."""
    return tuple(values[p] for p in positions)


def _done(cycle: int, *records: OptionRecord) -> bool:
    """action_done: a sub option active in the previous cycle is in a target state."""
    for r in records:
        was = r.prev == cycle - 1 if r.stamp == cycle else r.stamp == cycle - 1
        if was and r.targets[r.st]:
            return True
    return False
