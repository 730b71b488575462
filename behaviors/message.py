"""The team message one soccer robot sends its teammates, and its byte layout.

Layout (little endian), version 1:

| field | type | meaning |
|---|---|---|
| magic, version | 2 x uint8 | ``0x58`` ('X'), 1 |
| sender | uint8 | robot number |
| flags | uint8 | bits: 0 ball seen, 1 pass intent, 2 penalised, 3 pose trusted, 4 open for a pass |
| pose | 3 x float32 | x, y (m), theta (rad) in field coordinates |
| ball | 2 x float32 | ball mean (m, field) |
| ball covariance | 3 x float32 | xx, xy, yy (m^2) |
| ball age | uint16 | ms since the ball was last seen (saturating) |
| pass target | uint8 | number of the teammate a pass is meant for (0: none) |
| coop length | uint8 | length of the engine's cooperative message that follows |
| coop | bytes | the runtime's encoded team message |
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

MAGIC = 0x58
VERSION = 1
_HEAD = struct.Struct("<BBBB3f2f3fHBB")


class SoccerMessageError(ValueError):
    """A received message that cannot be read; says which field is wrong."""


@dataclass(frozen=True)
class TeamMessage:
    sender: int
    pose: tuple[float, float, float]
    ball: tuple[float, float]
    ball_covariance: tuple[float, float, float]
    ball_age_ms: int
    ball_seen: bool = False
    pass_intent: bool = False
    pass_target: int = 0
    penalized: bool = False
    localization_trusted: bool = True
    open_for_pass: bool = True
    coop: bytes = b""

    def encode(self) -> bytes:
        flags = (
            self.ball_seen
            | self.pass_intent << 1
            | self.penalized << 2
            | self.localization_trusted << 3
            | self.open_for_pass << 4
        )
        if len(self.coop) > 255:
            raise SoccerMessageError(f"coop: {len(self.coop)} bytes, at most 255 fit")
        head = _HEAD.pack(
            MAGIC,
            VERSION,
            self.sender,
            flags,
            *self.pose,
            *self.ball,
            *self.ball_covariance,
            min(max(int(self.ball_age_ms), 0), 0xFFFF),
            self.pass_target,
            len(self.coop),
        )
        return head + self.coop

    @classmethod
    def received(cls, data: bytes) -> TeamMessage:
        """``decode``, once for all the teammates that receive the same bytes in a tick."""
        message = _RECEIVED.get(data)
        if message is None:
            if len(_RECEIVED) >= 64:
                _RECEIVED.clear()
            message = _RECEIVED[data] = cls.decode(data)
        return message

    @classmethod
    def decode(cls, data: bytes) -> TeamMessage:
        if len(data) < _HEAD.size:
            raise SoccerMessageError(
                f"length: {len(data)} bytes, a message has at least {_HEAD.size}"
            )
        values = _HEAD.unpack_from(data)
        magic, version, sender, flags = values[:4]
        if magic != MAGIC:
            raise SoccerMessageError(f"magic: 0x{magic:02x}, expected 0x{MAGIC:02x}")
        if version != VERSION:
            raise SoccerMessageError(f"version: {version}, this build reads version {VERSION}")
        floats = values[4:12]
        total = sum(floats)  # NaN or infinity in any of them makes the sum not finite
        if total - total != 0.0:
            raise SoccerMessageError("pose/ball: not a finite number")
        age, target, coop_length = values[12:15]
        coop = data[_HEAD.size :]
        if len(coop) != coop_length:
            raise SoccerMessageError(
                f"coop: {len(coop)} bytes follow, the header says {coop_length}"
            )
        return cls(
            sender=sender,
            pose=tuple(floats[0:3]),
            ball=tuple(floats[3:5]),
            ball_covariance=tuple(floats[5:8]),
            ball_age_ms=age,
            ball_seen=bool(flags & 1),
            pass_intent=bool(flags & 2),
            pass_target=target,
            penalized=bool(flags & 4),
            localization_trusted=bool(flags & 8),
            open_for_pass=bool(flags & 16),
            coop=bytes(coop),
        )


_RECEIVED: dict[bytes, TeamMessage] = {}  # the last messages decoded (they are immutable)
