"""Cooperative states and the team message (ENGINE.md sections 3 and 4).

A ``TeamMessage`` is plain data. Its byte form is compact and versioned::

    byte 0        format version (1)
    bytes 1-4     fingerprint of the cooperative state table (CRC-32, big endian)
    varint        priority, zigzag-encoded (any integer of up to 64 bits)
    3 lists       executing, entering, in_option: a varint count, then the ascending
                  indices as varints of the gaps (first index, then difference - 1)

so the message of a robot near two cooperative states takes about a dozen bytes. Decoding rejects
truncated or trailing bytes, another version, another behaviour (fingerprint) and indices
beyond the table, with a ``MessageError`` that says which.
"""

from __future__ import annotations

import zlib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import lru_cache

from runtime.errors import MessageError

VERSION = 1
_MAX_VARINT_BYTES = 10


@dataclass(frozen=True)
class TeamMessage:
    """What one robot tells its team after a cycle: cooperative state indices, ascending."""

    executing: tuple[int, ...] = ()
    entering: tuple[int, ...] = ()
    in_option: tuple[int, ...] = ()
    priority: int = 0

    def to_json(self) -> dict:
        return {
            "executing": list(self.executing),
            "entering": list(self.entering),
            "in_option": list(self.in_option),
            "priority": self.priority,
        }

    @classmethod
    def from_json(cls, data: dict) -> TeamMessage:
        return cls(
            tuple(data["executing"]),
            tuple(data["entering"]),
            tuple(data["in_option"]),
            data["priority"],
        )


@dataclass
class TeamSettings:
    """The agent's priority and the synchronization ticks T; both may change at any time."""

    priority: int = 0
    synchronization_ticks: int = 0


class CoopState:
    """One capacity or synchronized state: its enter flag, counter and what the team said."""

    __slots__ = (
        "index",
        "option",
        "state",
        "state_index",
        "kind",
        "number",
        "team",
        "record",
        "flag",
        "counter",
        "executing",
        "entering",
        "in_option",
        "top_priority",
        "conflict",
    )

    def __init__(
        self,
        index: int,
        option: str,
        state: str,
        state_index: int,
        kind: str,
        number: int,
        team: TeamSettings,
    ) -> None:
        self.index, self.option, self.state, self.state_index = index, option, state, state_index
        self.kind, self.number = kind, number
        self.team = team
        self.record = None  # the option's run-time record, set by the engine
        self.flag = False
        self.counter = 0
        self.executing = self.entering = self.in_option = 0
        self.top_priority = 0
        self.conflict = False

    def prepare(self) -> None:
        self.executing = self.entering = self.in_option = 0
        self.counter = self.counter + 1 if self.flag else 0
        self.flag = False

    def update_conflict(self) -> None:
        self.conflict = self.executing >= self.number

    def check(self) -> bool:
        """May this agent enter (or stay in) the state now? Sets the enter flag as 4.3/4.4 say."""
        executing, entering = self.executing, self.entering
        ticks = self.team.synchronization_ticks
        if self.kind == "synchronized":
            self.flag = True
            return (
                self.in_option >= self.number
                and executing + entering == self.in_option
                and self.counter > ticks // 2
            )
        own = self.team.priority
        if executing >= self.number:
            self.flag = True
            return False
        if executing + entering >= self.number:
            if self.top_priority > own:
                self.flag = True
                return False
            if self.top_priority == own:
                return False
        self.flag = True
        return self.counter >= ticks


def fingerprint(states: Iterable[CoopState]) -> int:
    """CRC-32 of the cooperative state table, so robots running other code are told apart."""
    text = ";".join(f"{s.option}/{s.state}/{s.kind}/{s.number}" for s in states)
    return zlib.crc32(text.encode("utf-8"))


def encode_message(message: TeamMessage, table: int = 0) -> bytes:
    """The byte form of ``message`` for a behaviour whose coop table has fingerprint ``table``."""
    out = bytearray([VERSION])
    out += table.to_bytes(4, "big")
    priority = message.priority
    if not -(2**63) <= priority < 2**63:
        raise MessageError(f"priority {priority} does not fit in 64 bits")
    _varint(out, (priority << 1) ^ (priority >> 63))
    for name in ("executing", "entering", "in_option"):
        indices = getattr(message, name)
        if any(b <= a for a, b in zip(indices, indices[1:], strict=False)) or (
            indices and indices[0] < 0
        ):
            raise MessageError(f"{name} must hold ascending non-negative indices: {indices}")
        _varint(out, len(indices))
        previous = -1
        for index in indices:
            _varint(out, index - previous - 1)
            previous = index
    return bytes(out)


def decode_message(data: bytes, table: int | None = None, states: int | None = None) -> TeamMessage:
    """Read a message; check the fingerprint and the index range when given."""
    if not isinstance(data, bytes | bytearray | memoryview):
        raise MessageError(f"a team message is bytes, not {type(data).__name__}")
    return _decode(bytes(data), table, states)


@lru_cache(maxsize=64)
def _decode(data: bytes, table: int | None, states: int | None) -> TeamMessage:
    """``decode_message`` for bytes; remembered, since every teammate reads the same message
    (a message is immutable, and so is what it decodes to; errors are not cached)."""
    if len(data) < 5:
        raise MessageError(f"team message of {len(data)} bytes is truncated (needs at least 5)")
    if data[0] != VERSION:
        raise MessageError(f"team message format version {data[0]}, expected {VERSION}")
    sent_table = int.from_bytes(data[1:5], "big")
    if table is not None and sent_table != table:
        raise MessageError(
            f"team message from other behaviour code (cooperative state table "
            f"{sent_table:08x}, ours {table:08x})"
        )
    reader = _Bytes(data, 5)
    raw = reader.varint("priority")
    priority = (raw >> 1) ^ -(raw & 1)
    lists: list[tuple[int, ...]] = []
    for name in ("executing", "entering", "in_option"):
        count = reader.varint(_WHAT[name, "count"])
        if count > len(data):
            raise MessageError(f"team message: count {count} of {name} exceeds the message")
        indices, previous = [], -1
        for _ in range(count):
            previous += reader.varint(_WHAT[name, "index"]) + 1
            if states is not None and previous >= states:
                raise MessageError(
                    f"team message: {name} names cooperative state {previous}, "
                    f"but the behaviour has {states}"
                )
            indices.append(previous)
        lists.append(tuple(indices))
    if reader.pos != len(data):
        raise MessageError(f"team message has {len(data) - reader.pos} trailing byte(s)")
    return TeamMessage(lists[0], lists[1], lists[2], priority)


_WHAT = {  # the parts of a message, for errors (built once, not per varint read)
    (name, part): f"the count of {name}" if part == "count" else f"an index of {name}"
    for name in ("executing", "entering", "in_option")
    for part in ("count", "index")
}


def _varint(out: bytearray, value: int) -> None:
    while True:
        byte = value & 0x7F
        value >>= 7
        if value:
            out.append(byte | 0x80)
        else:
            out.append(byte)
            return


class _Bytes:
    def __init__(self, data: bytes, pos: int) -> None:
        self.data, self.pos = data, pos

    def varint(self, what: str) -> int:
        value = shift = 0
        for _ in range(_MAX_VARINT_BYTES):
            if self.pos >= len(self.data):
                raise MessageError(f"team message is truncated in {what} (byte {self.pos})")
            byte = self.data[self.pos]
            self.pos += 1
            value |= (byte & 0x7F) << shift
            if not byte & 0x80:
                return value
            shift += 7
        raise MessageError(f"team message: {what} is longer than {_MAX_VARINT_BYTES} bytes")


def message_for(states: Sequence[CoopState], cycle: int, priority: int) -> TeamMessage:
    """generateOutgoingMessage: the states of every option executed in ``cycle``."""
    executing, entering, in_option = [], [], []
    for coop in states:
        record = coop.record
        if record.stamp != cycle:
            continue
        in_option.append(coop.index)
        if record.st == coop.state_index:
            executing.append(coop.index)
        elif coop.flag:
            entering.append(coop.index)
    return TeamMessage(tuple(executing), tuple(entering), tuple(in_option), priority)


def check_message(message: TeamMessage, size: int) -> None:
    """A message handed to ``execute`` holds what a decoded one would: an integer priority and,
    in each list, indices of ``size`` cooperative states, ascending, each at most once."""
    if not isinstance(message, TeamMessage):
        raise MessageError(
            f"a team message is a TeamMessage or bytes, not {type(message).__name__}"
        )
    priority = message.priority
    if not isinstance(priority, int) or isinstance(priority, bool):
        raise MessageError(f"team message priority {priority!r} is not an integer")
    for name in ("executing", "entering", "in_option"):
        group = getattr(message, name)
        if not isinstance(group, tuple | list):
            raise MessageError(f"team message: {name} is not a list of indices")
        previous = -1
        for index in group:
            if not isinstance(index, int) or isinstance(index, bool) or not 0 <= index < size:
                raise MessageError(
                    f"team message names cooperative state {index!r}, but the behaviour has {size}"
                )
            if index <= previous:
                problem = "twice" if index == previous else "out of ascending order"
                raise MessageError(f"team message: {name} lists state {index} {problem}")
            previous = index


def process_message(states: Sequence[CoopState], message: TeamMessage) -> None:
    """processIncomingMessage for one teammate's message (checked with ``check_message``)."""
    for index in message.executing:
        states[index].executing += 1
    for index in message.in_option:
        states[index].in_option += 1
    for index in message.entering:
        coop = states[index]
        coop.entering += 1
        if coop.entering == 1 or message.priority > coop.top_priority:
            coop.top_priority = message.priority
