"""The soccer platform the XABSL behaviour runs on: symbols and basic behaviours for one robot.

``register(host, inputs, requests)`` binds every symbol and basic behaviour declared in
``behaviors/soccer/symbols/``: input symbols read the fields of :class:`Inputs` (what the agent
knows this tick, in the team frame: mm and degrees, own goal at -x) when the engine needs them;
basic behaviours only record what they ask of motion and head (:class:`Requests`), which the
agent turns into a command after the cycle. Nothing here knows the simulator or the world models.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import partial
from operator import attrgetter
from typing import Any, Protocol

from runtime import Host

GAME_STATES = ("init", "ready", "set", "playing", "finished")
KICK_KINDS = ("forward", "left", "right", "dribble")
SIM_GAME_STATE = {
    "INITIAL": "init",
    "READY": "ready",
    "SET": "set",
    "PLAYING": "playing",
    "FINISHED": "finished",
}
NO_BALL_DISTANCE = 8000.0  # mm: ball.distance while no ball is known
NEVER_MS = 1e6  # ms: ball.time_since_seen of a ball never seen


class SymbolValues(Protocol):
    """Values of some input symbols, named by their fields of :class:`Inputs`."""

    def _asdict(self) -> dict[str, Any]: ...


@dataclass
class Inputs:
    """The values of the input symbols, set by the agent each tick (team frame).

    The engine reads them itself while it runs (each symbol is registered as a function
    returning its field), so nothing is copied into the engine before a cycle."""

    game_state: str = "init"
    penalized: bool = False
    is_goalie: bool = False
    x: float = 0.0  # mm
    y: float = 0.0
    theta: float = 0.0  # deg
    localization_uncertain: bool = True
    ball_seen: bool = False
    ball_distance: float = NO_BALL_DISTANCE  # mm
    ball_angle: float = 0.0  # deg
    ball_time_since_seen: float = NEVER_MS  # ms
    ball_x: float = 0.0
    ball_y: float = 0.0
    team_ball_valid: bool = False
    ball_distance_rank: float = 0.0
    pass_offered: bool = False
    partner_x: float = 0.0
    partner_y: float = 0.0
    partner_angle: float = 0.0
    receiver_available: bool = False
    opponent_near_ball: bool = False
    kickoff_x: float = 0.0
    kickoff_y: float = 0.0

    def assign(self, values: SymbolValues) -> None:
        """Set the fields a group of values names (the named tuples of ``behaviors.inputs``)."""
        vars(self).update(values._asdict())


# input symbol -> (type, field of Inputs)
VARIABLES: dict[str, tuple[Any, str]] = {
    "robot.penalized": (bool, "penalized"),
    "robot.is_goalie": (bool, "is_goalie"),
    "robot.x": (float, "x"),
    "robot.y": (float, "y"),
    "robot.localization_uncertain": (bool, "localization_uncertain"),
    "ball.seen": (bool, "ball_seen"),
    "ball.distance": (float, "ball_distance"),
    "ball.angle": (float, "ball_angle"),
    "ball.time_since_seen": (float, "ball_time_since_seen"),
    "ball.x": (float, "ball_x"),
    "ball.y": (float, "ball_y"),
    "team_ball.valid": (bool, "team_ball_valid"),
    "team.ball_distance_rank": (float, "ball_distance_rank"),
    "team.pass_offered": (bool, "pass_offered"),
    "pass.partner.x": (float, "partner_x"),
    "pass.partner.y": (float, "partner_y"),
    "pass.partner.angle": (float, "partner_angle"),
    "pass.receiver_available": (bool, "receiver_available"),
    "ball.opponent_near": (bool, "opponent_near_ball"),
    "kickoff_position.x": (float, "kickoff_x"),
    "kickoff_position.y": (float, "kickoff_y"),
}
GAME_STATE_ELEMENTS = {state: f"game_state.{state}" for state in GAME_STATES}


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
    for name, (kind, attr) in VARIABLES.items():
        host.input(name, kind, partial(attrgetter(attr), inputs))  # C calls, no Python frame
    host.input("game.state", "game_state", lambda: GAME_STATE_ELEMENTS[inputs.game_state])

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
