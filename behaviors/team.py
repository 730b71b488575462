"""What a robot knows of its teammates from their last team messages."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from behaviors.message import SoccerMessageError, TeamMessage
from sim2d.controller import Message


@dataclass(frozen=True)
class Heard:
    message: TeamMessage
    time: float  # s (match clock) when it arrived


class TeamView:
    """The newest message of every teammate; messages older than ``max_age`` s are forgotten."""

    def __init__(self, number: int, max_age: float = 0.6, goalie: int = 1) -> None:
        self.number = number
        self.max_age = max_age
        self.goalie = goalie  # the number of the team's goalie
        self.heard: dict[int, Heard] = {}
        self.bad_messages = 0

    def receive(self, messages: Iterable[Message], now: float) -> list[TeamMessage]:
        """Store the messages that arrived this tick and return them decoded."""
        fresh: list[TeamMessage] = []
        for m in messages:
            try:
                decoded = TeamMessage.received(m.payload)
            except SoccerMessageError:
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
        return [m for m in self.mates() if m.sender != self.goalie and not m.penalized]


DETOUR = 0.8  # m added to the way to the ball of a robot standing ahead of it


def approach_cost(robot: tuple[float, float], ball: tuple[float, float], attack_sign: int) -> float:
    """How far a robot has to walk to play the ball towards the opponent goal (m): the
    distance, plus a detour when it stands on the opponent's side of the ball."""
    d = math.hypot(ball[0] - robot[0], ball[1] - robot[1])
    ahead = attack_sign * (robot[0] - ball[0]) > -0.1
    return d + DETOUR if ahead else d


def mate_cost(mate: TeamMessage, ball: tuple[float, float], attack_sign: int) -> float:
    """A teammate's approach cost, from its own ball estimate when it sees the ball."""
    x, y, _ = mate.pose
    return approach_cost((x, y), mate.ball if mate.ball_seen else ball, attack_sign)
