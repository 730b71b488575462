"""The soccer platform the XABSL behaviour runs on: symbols and basic behaviours for one robot.

``register(host, robot)`` binds every symbol and basic behaviour declared in
``behaviors/soccer/symbols/`` to a :class:`Robot` (what the agent knows this tick, in the
team frame: mm and degrees, own goal at -x). Input symbols are engine variables that the agent
sets before each engine cycle (:meth:`Inputs.apply`); basic behaviours only record what they
ask of motion and head (:class:`Requests`), which the agent turns into a command after the
cycle. Nothing here knows the simulator or the world models.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from runtime import Engine, Host

GAME_STATES = ("init", "ready", "set", "playing", "finished")
KICK_KINDS = ("forward", "left", "right", "dribble")
SIM_GAME_STATE = {
    "INITIAL": "init",
    "READY": "ready",
    "SET": "set",
    "PLAYING": "playing",
    "FINISHED": "finished",
}


@dataclass
class Inputs:
    """The values of the input variables, set by the agent each tick (team frame)."""

    game_state: str = "init"
    penalized: bool = False
    is_goalie: bool = False
    x: float = 0.0  # mm
    y: float = 0.0
    theta: float = 0.0  # deg
    localization_uncertain: bool = True
    ball_seen: bool = False
    ball_distance: float = 8000.0  # mm
    ball_angle: float = 0.0  # deg
    ball_time_since_seen: float = 1e6  # ms
    ball_x: float = 0.0
    ball_y: float = 0.0
    team_ball_valid: bool = False
    ball_distance_rank: float = 0.0
    pass_offered: bool = False
    partner_x: float = 0.0
    partner_y: float = 0.0
    partner_angle: float = 0.0
    receiver_available: bool = False
    kickoff_x: float = 0.0
    kickoff_y: float = 0.0

    def apply(self, engine: Engine) -> None:
        """Hand every value to the engine."""
        values = {
            "game.state": f"game_state.{self.game_state}",
            "robot.penalized": self.penalized,
            "robot.is_goalie": self.is_goalie,
            "robot.x": self.x,
            "robot.y": self.y,
            "robot.localization_uncertain": self.localization_uncertain,
            "ball.seen": self.ball_seen,
            "ball.distance": self.ball_distance,
            "ball.angle": self.ball_angle,
            "ball.time_since_seen": self.ball_time_since_seen,
            "ball.x": self.ball_x,
            "ball.y": self.ball_y,
            "team_ball.valid": self.team_ball_valid,
            "team.ball_distance_rank": self.ball_distance_rank,
            "team.pass_offered": self.pass_offered,
            "pass.partner.x": self.partner_x,
            "pass.partner.y": self.partner_y,
            "pass.partner.angle": self.partner_angle,
            "pass.receiver_available": self.receiver_available,
            "kickoff_position.x": self.kickoff_x,
            "kickoff_position.y": self.kickoff_y,
        }
        set_input = engine.set_input
        for name, value in values.items():
            set_input(name, value)


VARIABLES: dict[str, Any] = {
    "game.state": "game_state",
    "robot.penalized": bool,
    "robot.is_goalie": bool,
    "robot.x": float,
    "robot.y": float,
    "robot.localization_uncertain": bool,
    "ball.seen": bool,
    "ball.distance": float,
    "ball.angle": float,
    "ball.time_since_seen": float,
    "ball.x": float,
    "ball.y": float,
    "team_ball.valid": bool,
    "team.ball_distance_rank": float,
    "team.pass_offered": bool,
    "pass.partner.x": float,
    "pass.partner.y": float,
    "pass.partner.angle": float,
    "pass.receiver_available": bool,
    "kickoff_position.x": float,
    "kickoff_position.y": float,
}


@dataclass
class Requests:
    """What the basic behaviours and output symbols asked for in the last engine cycle."""

    motion: tuple[str, tuple[Any, ...]] = ("stand", ())
    head: tuple[str, tuple[Any, ...]] = ("look_at_ball", ())
    pass_intent: bool = False
    sound: bool = False
    behaviors: list[str] = field(default_factory=list)

    def clear(self) -> None:
        self.motion = ("stand", ())
        self.head = ("look_at_ball", ())
        self.behaviors.clear()


def register(host: Host, inputs: Inputs, requests: Requests) -> None:
    """Register the soccer platform's enumerations, symbols and basic behaviours on ``host``."""
    host.enumeration("game_state", GAME_STATES)
    host.enumeration("kick_kind", KICK_KINDS)
    for name, kind in VARIABLES.items():
        host.input(name, kind)

    def angle_to(fx: float, fy: float, tx: float, ty: float) -> float:
        return math.degrees(math.atan2(ty - fy, tx - fx))

    def distance_to(x: float, y: float) -> float:
        return math.hypot(x - inputs.x, y - inputs.y)

    host.input(
        "field.angle_to",
        float,
        angle_to,
        params={"from.x": float, "from.y": float, "to.x": float, "to.y": float},
    )
    host.input("distance_to", float, distance_to, params={"x": float, "y": float})

    def setter(attr: str):  # noqa: ANN202
        return lambda value: setattr(requests, attr, bool(value))

    def getter(attr: str):  # noqa: ANN202
        return lambda: getattr(requests, attr)

    host.output("pass.intent", bool, setter=setter("pass_intent"), getter=getter("pass_intent"))
    host.output("sound.request", bool, setter=setter("sound"), getter=getter("sound"))

    def motion(name: str):  # noqa: ANN202
        def run(*args: Any) -> None:
            requests.motion = (name, args)
            requests.behaviors.append(name)

        return run

    def head(name: str):  # noqa: ANN202
        def run(*args: Any) -> None:
            requests.head = (name, args)
            requests.behaviors.append(name)

        return run

    host.behavior("walk_to", motion("walk_to"), params={"x": float, "y": float, "rotation": float})
    host.behavior("approach_ball", motion("approach_ball"), params={"aim.x": float, "aim.y": float})
    host.behavior("kick", motion("kick"), params={"kind": "kick_kind", "strength": float})
    host.behavior("kick_to", motion("kick_to"), params={"x": float, "y": float, "speed": float})
    host.behavior("intercept_ball", motion("intercept_ball"))
    host.behavior("turn", motion("turn"), params={"speed": float})
    host.behavior("stand", motion("stand"))
    host.behavior("look_at_ball", head("look_at_ball"))
    host.behavior("scan_head", head("scan_head"), params={"speed": float})


__all__ = ["Inputs", "Requests", "register"]
