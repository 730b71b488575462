"""The robot interface: what a controller receives each cognition tick and what it returns.

A controller sees what its robot may know (odometry, its head joints and camera height,
received messages, game state). ``Observation.sensors`` carries the ground truth that only
*sensor models* (perception) may read to synthesise camera images and microphone signals;
behaviour and world models must never read it directly.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol


@dataclass(frozen=True)
class Pose2D:
    x: float = 0.0
    y: float = 0.0
    theta: float = 0.0  # radians, counter-clockwise


@dataclass(frozen=True)
class RobotId:
    team: str  # "red" or "blue"
    number: int  # 1..4 (1 is the goalie)


@dataclass(frozen=True)
class HeadState:
    """The camera pose relative to the robot: what the joint sensors tell."""

    pan: float  # radians, positive to the left
    tilt: float  # radians, positive looks down
    camera_height: float  # metres above the ground


@dataclass(frozen=True)
class RobotTruth:
    id: RobotId
    pose: Pose2D
    penalized: bool = False  # then off the field: its pose is a spot beside the border


@dataclass(frozen=True)
class SoundEmission:
    """A robot emitting its acoustic code: where, and when the code started (simulation s)."""

    sender: RobotId
    position: tuple[float, float]
    start_time: float


@dataclass(frozen=True)
class SensorFrame:
    """Ground truth for sensor models only (see the module docstring)."""

    time: float
    pose: Pose2D  # this robot's true pose
    head: HeadState
    ball: tuple[float, float]
    robots: tuple[RobotTruth, ...]  # every robot on the field, this one included
    sounds: tuple[SoundEmission, ...] = ()


@dataclass(frozen=True)
class Message:
    sender: int  # teammate's number
    payload: bytes


@dataclass(frozen=True)
class GameInfo:
    state: str  # "INITIAL", "READY", "SET", "PLAYING", "FINISHED"
    team: str  # own team colour
    attack_sign: int  # +1 when the own team attacks towards +x, else -1
    kickoff_team: str | None
    score: dict[str, int]
    half: int
    seconds_remaining: float
    penalized: bool
    penalty_seconds_remaining: float = 0.0


@dataclass(frozen=True)
class Observation:
    robot: RobotId
    tick: int
    time: float  # seconds since the start of the match
    odometry: Pose2D  # accumulated, noisy, in the robot's own odometry frame
    head: HeadState
    messages: tuple[Message, ...]
    game: GameInfo
    sensors: SensorFrame


@dataclass(frozen=True)
class Kick:
    kind: str  # "forward", "left", "right" (sideways kicks) or "dribble"
    strength: float = 1.0  # 0..1
    direction: float = 0.0  # radians relative to the kind's nominal direction


@dataclass
class Command:
    """What a controller asks of its robot for the next cognition tick."""

    walk: tuple[float, float, float] = (0.0, 0.0, 0.0)  # vx, vy (m/s, robot frame), omega rad/s
    head_pan: float = 0.0
    head_tilt: float = 0.0
    kick: Kick | None = None
    sound: bool = False  # emit the own acoustic code
    message: bytes | None = None
    overlay: dict = field(default_factory=dict)  # drawing hints, keys in sim2d.render
    # the controller's own data for the match log (a JSON-ready mapping), written unchanged
    # as a "record" line; sim2d does not read it
    record: dict[str, Any] | None = None


class Controller(Protocol):
    def step(self, observation: Observation) -> Command: ...
