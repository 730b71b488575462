"""The teammates' cooperative states, from the engine bytes their team messages carry.

A match decodes each distinct message once for all robots that run the same behaviour
(:class:`SharedDecodings`, owned by the match); each robot remembers the last bytes of every
teammate (:class:`TeammateStates`).
"""

from __future__ import annotations

from collections.abc import Iterable

from behaviors.message import TeamMessage
from runtime import Engine, MessageError
from runtime.coop import TeamMessage as CoopMessage


class SharedDecodings:
    """Decoded cooperative messages by behaviour fingerprint and bytes, shared by the robots of
    one match (the runtime's messages are immutable); forgotten when ``capacity`` is reached."""

    def __init__(self, capacity: int = 64) -> None:
        self.capacity = capacity
        self._decoded: dict[tuple[int, bytes], CoopMessage] = {}

    def decode(self, engine: Engine, data: bytes) -> CoopMessage:
        """``engine``'s reading of ``data``; raises ``MessageError`` for foreign bytes."""
        key = (engine.fingerprint, data)
        decoded = self._decoded.get(key)
        if decoded is None:
            decoded = engine.decode(data)
            if len(self._decoded) >= self.capacity:
                self._decoded.clear()
            self._decoded[key] = decoded
        return decoded


class TeammateStates:
    """What one robot's engine reads of its teammates' cooperative states."""

    def __init__(self, engine: Engine, shared: SharedDecodings) -> None:
        self.engine = engine
        self.shared = shared
        self.foreign_messages = 0  # messages of another behaviour (or damaged), counted
        self._last: dict[int, tuple[bytes, CoopMessage | None]] = {}  # sender -> bytes, decoded

    def of(self, mate: TeamMessage) -> CoopMessage | None:
        """A teammate's cooperative message, None when it is foreign or empty."""
        cached = self._last.get(mate.sender)
        if cached is not None and cached[0] == mate.coop:
            return cached[1]
        decoded = None
        if mate.coop:
            try:
                decoded = self.shared.decode(self.engine, mate.coop)
            except MessageError:
                self.foreign_messages += 1
        self._last[mate.sender] = (mate.coop, decoded)
        return decoded

    def by_sender(self, mates: Iterable[TeamMessage]) -> dict[int, CoopMessage]:
        """The engine's input for a cycle: teammate number -> its decodable message."""
        decoded = ((mate.sender, self.of(mate)) for mate in mates)
        return {sender: coop for sender, coop in decoded if coop is not None}

    def executes(self, mate: TeamMessage, state_index: int) -> bool:
        """The teammate's last message says it executes the cooperative state."""
        coop = self.of(mate)
        return coop is not None and state_index in coop.executing
