"""The activation tree of a tick, its indented print and the JSON-lines trace file.

The trace line format is that of the conformance cases (``conformance/run/README.md``): a
header object, then one ``tick`` object per tick per robot.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from runtime.errors import LoadError
from runtime.files import MAX_TRACE_BYTES, read_bounded

Value = float | bool | str


@dataclass
class OptionEntry:
    depth: int
    option: str
    params: dict[str, Value]
    state: str
    target: bool
    state_time: int
    option_time: int
    # the branch the state's decision ended in (Engine.branches index) when the engine was
    # explaining; not part of the trace line
    branch: int | None = field(default=None, compare=False)

    def to_json(self) -> dict:
        return {
            "depth": self.depth,
            "option": self.option,
            "params": self.params,
            "state": self.state,
            "target": self.target,
            "state_time": self.state_time,
            "option_time": self.option_time,
        }


@dataclass
class BehaviorEntry:
    depth: int
    behavior: str
    params: dict[str, Value]
    time: int  # ms since the basic behaviour became active

    def to_json(self) -> dict:
        return {"depth": self.depth, "behavior": self.behavior, "params": self.params}


@dataclass
class InputCall:
    symbol: str
    args: dict[str, Value]
    value: Value

    def to_json(self) -> dict:
        return {"symbol": self.symbol, "args": self.args, "value": self.value}


@dataclass
class InputRead:
    """An input symbol without parameters read while explaining, with the value read."""

    symbol: str
    value: Value


class Activation:
    """What one ``execute()`` ran, depth first in execution order.

    The engine records raw tuples while executing and builds the entries on first access, so
    recording stays cheap when nobody looks. ``raw`` gives those tuples, for hosts that log
    every cycle (index numbers as in ``Engine.graph``, ``Engine.host.behaviors`` and
    ``Engine.input_names``):

    - tree: ``(depth, option, params, state, state_time, option_time, branch)`` for an option
      (``branch`` only when explaining; ``params`` in host form when explaining) and
      ``(depth, ~behaviour, params, time)`` for a basic behaviour;
    - calls: ``(input, args, value)`` of input symbols with parameters;
    - reads: ``(input, value)`` of the others (explaining only; the value of a variable in
      engine form: an enumerated value as its integer).
    """

    def __init__(
        self,
        tree: list[OptionEntry | BehaviorEntry] | None = None,
        input_calls: list[InputCall] | None = None,
        *,
        loader: Callable[[], tuple[list, list, list]] | None = None,
        raw: tuple[list[tuple], list[tuple], list[tuple]] = ([], [], []),
    ) -> None:
        self.raw = raw
        self._tree, self._calls, self._loader = tree, input_calls, loader
        self._reads: list[InputRead] | None = []
        if loader is None:
            self._tree, self._calls = tree or [], input_calls or []

    def _load(self) -> None:
        if self._loader is not None:
            self._tree, self._calls, self._reads = self._loader()
            self._loader = None

    @property
    def tree(self) -> list[OptionEntry | BehaviorEntry]:
        self._load()
        return self._tree

    @property
    def input_calls(self) -> list[InputCall]:
        self._load()
        return self._calls

    @property
    def reads(self) -> list[InputRead]:
        """Input symbols without parameters read, in reading order (explaining engines only;
        those with parameters are in ``input_calls``)."""
        self._load()
        return self._reads

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Activation):
            return NotImplemented
        return self.tree == other.tree and self.input_calls == other.input_calls

    def __repr__(self) -> str:
        return f"Activation(tree={self.tree!r}, input_calls={self.input_calls!r})"

    @property
    def behaviors(self) -> list[BehaviorEntry]:
        return [e for e in self.tree if isinstance(e, BehaviorEntry)]

    def pretty(self) -> str:
        """The tree as indented text, one behaviour a line."""
        lines = []
        for entry in self.tree:
            pad = "  " * entry.depth
            params = ", ".join(f"{k}={_show(v)}" for k, v in entry.params.items())
            params = f"({params})" if params else ""
            if isinstance(entry, OptionEntry):
                target = " [target]" if entry.target else ""
                lines.append(
                    f"{pad}{entry.option}{params} -> {entry.state}{target}"
                    f"  state_time={entry.state_time} option_time={entry.option_time}"
                )
            else:
                lines.append(f"{pad}{entry.behavior}{params}  (basic behaviour, {entry.time} ms)")
        return "\n".join(lines)


def _show(value: Value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return str(value)


@dataclass
class TickRecord:
    """One trace line: one robot after one tick."""

    tick: int
    time: int
    agent: int
    received: list[int]
    activation: Activation
    outputs: dict[str, Value]
    internal: dict[str, Value]
    message: dict[str, Any]

    def to_json(self) -> dict:
        return {
            "type": "tick",
            "tick": self.tick,
            "time": self.time,
            "agent": self.agent,
            "received": self.received,
            "tree": [e.to_json() for e in self.activation.tree],
            "behaviors": [
                {"name": b.behavior, "params": b.params, "time": b.time}
                for b in self.activation.behaviors
            ],
            "outputs": self.outputs,
            "internal": self.internal,
            "input_calls": [c.to_json() for c in self.activation.input_calls],
            "message": self.message,
        }

    @classmethod
    def from_json(cls, data: dict) -> TickRecord:
        times = iter(b["time"] for b in data.get("behaviors", []))
        tree: list[OptionEntry | BehaviorEntry] = []
        for e in data["tree"]:
            if "option" in e:
                tree.append(
                    OptionEntry(
                        e["depth"],
                        e["option"],
                        e["params"],
                        e["state"],
                        e["target"],
                        e["state_time"],
                        e["option_time"],
                    )
                )
            else:
                tree.append(BehaviorEntry(e["depth"], e["behavior"], e["params"], next(times, 0)))
        calls = [InputCall(c["symbol"], c["args"], c["value"]) for c in data["input_calls"]]
        return cls(
            data["tick"],
            data["time"],
            data["agent"],
            data["received"],
            Activation(tree, calls),
            data["outputs"],
            data["internal"],
            data["message"],
        )


def trace_header(
    case: str, engine: Any, team_size: int, synchronization_ticks: int, priorities: list[int]
) -> dict:
    """The first line of a trace file; ``engine`` gives the cooperative state table."""
    return {
        "type": "header",
        "format": 1,
        "case": case,
        "team_size": team_size,
        "synchronization_ticks": synchronization_ticks,
        "priorities": priorities,
        "coop_states": [
            {
                "index": c.index,
                "option": c.option,
                "state": c.state,
                "kind": c.kind,
                "number": c.number,
            }
            for c in engine.coop_states
        ],
    }


class TraceWriter:
    """Append tick records to a JSON-lines trace file as a run goes on."""

    def __init__(self, path: Path | str, header: dict) -> None:
        self.file = open(path, "w", encoding="utf-8")  # noqa: SIM115 - closed by close()
        self.file.write(json.dumps(header) + "\n")

    def write(self, record: TickRecord) -> None:
        self.file.write(json.dumps(record.to_json()) + "\n")

    def close(self) -> None:
        self.file.close()

    def __enter__(self) -> TraceWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def write_trace(path: Path | str, header: dict, records: Iterable[TickRecord]) -> None:
    with open(path, "w", encoding="utf-8") as out:
        out.write(json.dumps(header) + "\n")
        for record in records:
            out.write(json.dumps(record.to_json()) + "\n")


class TraceError(LoadError, ValueError):
    """A trace file that cannot be read: names the file and line."""


def trace_lines(path: Path | str) -> list[tuple[int, dict]]:
    """The JSON objects of a trace file with their line numbers, the header first; TraceError
    for a file that is not one (too large, not UTF-8, a line that is not a JSON object)."""
    try:
        text = read_bounded(path, MAX_TRACE_BYTES).decode("utf-8")
    except UnicodeDecodeError as error:
        raise TraceError(f"{path}: not UTF-8 text (byte {error.start})") from None
    lines = []
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        try:
            data = json.loads(line)
        except json.JSONDecodeError as error:
            raise TraceError(f"{path}:{number}:{error.colno}: not JSON ({error.msg})") from None
        except RecursionError:
            raise TraceError(f"{path}:{number}: the JSON nests too deeply") from None
        if not isinstance(data, dict):
            raise TraceError(f"{path}:{number}: not a trace line (expected a JSON object)")
        lines.append((number, data))
    if not lines or lines[0][1].get("type") != "header":
        raise TraceError(f"{path}: no header line")
    return lines


def read_trace(path: Path | str) -> tuple[dict, list[TickRecord]]:
    """Read a trace file back: its header and its tick records."""
    (_, header), *ticks = trace_lines(path)
    records = []
    for number, data in ticks:
        try:
            records.append(TickRecord.from_json(data))
        except (ValueError, KeyError, TypeError, AttributeError) as error:
            raise TraceError(f"{path}:{number}: not a trace line ({error})") from None
    return header, records
