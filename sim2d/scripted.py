"""Scripted controllers for tests, examples and the benchmark.

These are test scripts, not behaviour: they read the ground truth in ``observation.sensors``
(which real behaviour must never do) so that a match can run without perception and world
models.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from sim2d.controller import Command, Kick, Observation
from sim2d.geometry import bearing_from, to_body, wrap_angle

if TYPE_CHECKING:
    from sim2d.config import MatchConfig


@dataclass
class StandStill:
    """Does nothing at all."""

    def step(self, observation: Observation) -> Command:
        return Command()


def _clamp(value: float, limit: float) -> float:
    return -limit if value < -limit else limit if value > limit else value


@dataclass
class ChaseBall:
    """Walks behind the ball (seen from the opponent goal) and kicks it forward.

    The goalie (number 1) stays on its goal line and follows the ball sideways. During READY
    every robot walks to a spot in its own half and stops there.
    """

    field_half_length: float = 3.0
    field_half_width: float = 2.0
    kick: str = "forward"
    speak_every: int = 0  # emit the acoustic code every n ticks (0: never)
    talk: bool = False  # send the own position to teammates each tick

    def step(self, observation: Observation) -> Command:
        game, me = observation.game, observation.sensors.pose
        bx, by = observation.sensors.ball
        sign = game.attack_sign
        hl = self.field_half_length
        sound = bool(self.speak_every) and observation.tick % self.speak_every == 0
        message = f"{me.x:.2f},{me.y:.2f}".encode() if self.talk else None
        pan = _clamp(bearing_from((me.x, me.y, me.theta), bx, by), 1.5)
        command = Command(head_pan=pan, head_tilt=0.4, sound=sound, message=message)
        number = observation.robot.number
        if game.state == "READY":
            depth = hl - 0.3 if number == 1 else min(hl - 0.5, 0.5 + 0.45 * number)
            side = self.field_half_width - 0.3
            gx, gy = -sign * depth, max(-side, min(side, (number - 2.5) * 0.6))
            command.walk = _go_to(me.x, me.y, me.theta, gx, gy, 0.0 if sign > 0 else math.pi)
            return command
        if game.state != "PLAYING" or game.penalized:
            return command
        if number == 1:
            gx, gy = -sign * (hl - 0.25), max(-0.6, min(0.6, by))
            command.walk = _go_to(me.x, me.y, me.theta, gx, gy, 0.0 if sign > 0 else math.pi)
            return command
        # aim from the ball at the opponent goal; approach a point behind the ball
        goal_x = sign * hl
        aim = math.atan2(-by, goal_x - bx)
        behind = 0.22
        tx, ty = bx - behind * math.cos(aim), by - behind * math.sin(aim)
        lx, ly = hl + 0.05, self.field_half_width + 0.05  # stay inside the leaving margin
        tx, ty = max(-lx, min(lx, tx)), max(-ly, min(ly, ty))
        dist = math.hypot(tx - me.x, ty - me.y)
        facing = abs(wrap_angle(aim - me.theta))
        if dist < 0.06 and facing < 0.35:
            command.kick = Kick(self.kick, 1.0)
            command.walk = (0.1, 0.0, 0.0)
        else:
            command.walk = _go_to(me.x, me.y, me.theta, tx, ty, aim)
        return command


def chase_team(config: MatchConfig, **options: Any) -> dict[str, ChaseBall]:
    """A :class:`ChaseBall` for every robot of both teams (``options`` go to each of them)."""
    hl, hw = config.field.half_length, config.field.half_width
    return {
        f"{team}{n}": ChaseBall(hl, hw, **options)
        for team in config.teams
        for n in range(1, config.robots_per_team + 1)
    }


def _go_to(
    x: float, y: float, theta: float, tx: float, ty: float, heading: float
) -> tuple[float, float, float]:
    """Omnidirectional walk towards a target pose (robot frame velocities)."""
    dx, dy = tx - x, ty - y
    dist = math.hypot(dx, dy)
    fx, fy = to_body((x, y, theta), tx, ty)
    if dist < 0.03:
        turn = wrap_angle(heading - theta)
        return (0.0, 0.0, _clamp(3.0 * turn, 2.0)) if abs(turn) > 0.05 else (0.0, 0.0, 0.0)
    speed = min(0.35, 1.5 * dist)
    far = dist > 0.4
    turn = wrap_angle((math.atan2(dy, dx) if far else heading) - theta)
    return (speed * fx / dist, speed * fy / dist, _clamp(3.0 * turn, 2.0))


SCRIPTS: dict[str, type] = {"ChaseBall": ChaseBall, "StandStill": StandStill}


def scripted_settings(controllers: Mapping[str, object | None]) -> dict[str, Any]:
    """Class name and settings of every scripted controller (written into the log header)."""
    out: dict[str, Any] = {}
    for key, controller in controllers.items():
        if type(controller) in SCRIPTS.values():
            out[key] = {"class": type(controller).__name__, **dataclasses.asdict(controller)}
    return out


def scripted_from_settings(settings: Mapping[str, Any]) -> dict[str, object]:
    """Rebuild scripted controllers from :func:`scripted_settings` (registered names only)."""
    out: dict[str, object] = {}
    for key, entry in settings.items():
        if not isinstance(entry, dict) or entry.get("class") not in SCRIPTS:
            raise ValueError(f"scripted.{key}: not a known scripted controller")
        cls = SCRIPTS[entry["class"]]
        names = {f.name for f in dataclasses.fields(cls)}
        params = {k: v for k, v in entry.items() if k != "class"}
        for name, value in params.items():
            if name not in names or not isinstance(value, int | float | str | bool):
                raise ValueError(f"scripted.{key}.{name}: not a setting of {entry['class']}")
        out[key] = cls(**params)
    return out
