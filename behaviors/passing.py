"""Pass selection: the teammate offering this robot a pass, or an open supporter to pass to."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from behaviors.frames import TeamFrame
from behaviors.message import TeamMessage
from behaviors.options import AgentOptions
from sim2d.controller import Pose2D


@dataclass(frozen=True)
class PassChoice:
    offer: TeamMessage | None  # a teammate that announced a pass to this robot
    receiver: TeamMessage | None  # else: the teammate this robot would pass to

    @property
    def partner(self) -> TeamMessage | None:
        return self.offer if self.offer is not None else self.receiver

    @property
    def target(self) -> int:
        """The receiver's number as the team message announces it (0: none)."""
        return 0 if self.receiver is None else self.receiver.sender


def choose_pass(
    number: int,
    pose: Pose2D,
    players: Sequence[TeamMessage],
    is_supporter: Callable[[TeamMessage], bool],
    frame: TeamFrame,
    options: AgentOptions,
) -> PassChoice:
    """A pass offered to robot ``number`` by a field player, else the best receiver."""
    offer = next((m for m in players if m.pass_intent and m.pass_target == number), None)
    if offer is not None:
        return PassChoice(offer, None)
    return PassChoice(None, best_receiver(pose, players, is_supporter, frame, options))


def best_receiver(
    pose: Pose2D,
    players: Sequence[TeamMessage],
    is_supporter: Callable[[TeamMessage], bool],
    frame: TeamFrame,
    options: AgentOptions,
) -> TeamMessage | None:
    """The most advanced open supporter ahead of ``pose`` at a passing distance."""
    mx, _ = frame.point_to_team(pose.x, pose.y)
    min_x = mx + 1000.0 * options.pass_min_advance  # team frame, mm
    best, best_x = None, -math.inf
    for m in players:
        if not is_supporter(m):
            continue
        x, y, _ = m.pose
        tx, _ = frame.point_to_team(x, y)
        d = math.hypot(x - pose.x, y - pose.y)
        passing = options.pass_min_distance < d < options.pass_max_distance
        if m.open_for_pass and tx > min_x and passing and tx > best_x:
            best, best_x = m, tx
    return best
