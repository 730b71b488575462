"""Which kick sends the ball towards a point, and how hard: the robot's model of its kicks.

The motion of ``sim2d`` has a forward kick (2.5 m/s at full strength) and two sideways kicks
(1.5 m/s, to the left or right of the robot); each can be angled a little (``Kick.direction``),
and the ball slows down by a constant rolling deceleration. From these figures (the robot's
calibration, read from the match configuration) a kick towards a body-frame aim point is
chosen so that the ball still rolls at a wanted speed when it gets there: a shot wants it
fast, a pass slow enough for the receiver to stop it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sim2d.config import MatchConfig
from sim2d.controller import Kick
from sim2d.geometry import wrap_angle

MAX_ANGLE = math.radians(30)  # how far a kick can be angled off its nominal direction
MIN_STRENGTH = 0.25  # softer kicks barely move the ball out of the robot's feet
NOMINAL = {"forward": 0.0, "left": math.pi / 2, "right": -math.pi / 2}


@dataclass(frozen=True)
class KickModel:
    forward_speed: float = 2.5  # m/s at strength 1
    side_speed: float = 1.5
    deceleration: float = 0.5  # m/s^2 of the rolling ball

    @classmethod
    def of(cls, config: MatchConfig) -> KickModel:
        robot = config.robot
        return cls(
            robot.forward_kick_speed, robot.side_kick_speed, config.ball.rolling_deceleration
        )

    def kick_towards(
        self, ball: tuple[float, float], aim: tuple[float, float], speed_there: float
    ) -> Kick | None:
        """The kick that sends the ball (body frame) towards ``aim`` (body frame) arriving at
        ``speed_there`` m/s (as hard as possible when out of reach); None when no kick of the
        robot points that way (the robot has to turn first)."""
        dx, dy = aim[0] - ball[0], aim[1] - ball[1]
        angle = math.atan2(dy, dx)
        for kind, nominal in NOMINAL.items():
            off = wrap_angle(angle - nominal)
            if abs(off) <= MAX_ANGLE:
                full = self.forward_speed if kind == "forward" else self.side_speed
                needed = math.sqrt(speed_there**2 + 2.0 * self.deceleration * math.hypot(dx, dy))
                strength = min(1.0, max(MIN_STRENGTH, needed / full))
                return Kick(kind, strength, off)
        return None
