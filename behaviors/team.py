"""What a robot knows of its teammates from their last team messages."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from behaviors.message import MessageError, TeamMessage
from sim2d.controller import Message


@dataclass(frozen=True)
class Heard:
    message: TeamMessage
    time: float  # s (match clock) when it arrived


class TeamView:
    """The newest message of every teammate; messages older than ``max_age`` s are forgotten."""

    def __init__(self, number: int, max_age: float = 0.6) -> None:
        self.number = number
        self.max_age = max_age
        self.heard: dict[int, Heard] = {}
        self.bad_messages = 0

    def receive(self, messages: Iterable[Message], now: float) -> list[TeamMessage]:
        """Store the messages that arrived this tick and return them decoded."""
        fresh: list[TeamMessage] = []
        for m in messages:
            try:
                decoded = TeamMessage.decode(m.payload)
            except MessageError:
                self.bad_messages += 1
                continue
            if decoded.sender == self.number or decoded.sender != m.sender:
                self.bad_messages += 1
                continue
            self.heard[decoded.sender] = Heard(decoded, now)
            fresh.append(decoded)
        self.heard = {n: h for n, h in self.heard.items() if now - h.time <= self.max_age}
        return fresh

    def mates(self) -> list[TeamMessage]:
        return [h.message for _, h in sorted(self.heard.items())]

    def field_players(self) -> list[TeamMessage]:
        """Teammates in play that are not the goalie."""
        return [m for m in self.mates() if m.sender != 1 and not m.penalized]


def ball_distance(mate: TeamMessage, ball: tuple[float, float]) -> float:
    """A teammate's distance to the ball: its own estimate when it sees the ball."""
    x, y, _ = mate.pose
    bx, by = mate.ball if mate.ball_seen else ball
    return math.hypot(bx - x, by - y)
