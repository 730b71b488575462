"""Validated configuration of a match: field, robot, ball, radio, rules and timing.

Every number carries its allowed range in the field metadata; :func:`validate` checks a whole
configuration and names the offending value by its dotted path, e.g. ``robot.max_forward``.
Defaults follow the 2008 Four-Legged League (AIBO ERS-7 on a 6 m x 4 m field).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from sim2d.field import FieldGeometry


class ConfigError(ValueError):
    """A configuration value is wrong; ``path`` is its dotted name, e.g. ``radio.loss``."""

    def __init__(self, path: str, message: str) -> None:
        super().__init__(f"{path}: {message}")
        self.path = path


def _num(default: float, lo: float, hi: float) -> Any:
    """A number field allowed in the closed range [lo, hi]."""
    return field(default=default, metadata={"range": (lo, hi)})


@dataclass(frozen=True)
class RobotConfig:
    length: float = _num(0.30, 0.05, 1.0)  # body box along the robot's x axis, metres
    width: float = _num(0.18, 0.05, 1.0)
    mass: float = _num(1.6, 0.1, 50.0)  # kg
    max_forward: float = _num(0.35, 0.0, 2.0)  # walking speed limits, m/s
    max_backward: float = _num(0.2, 0.0, 2.0)
    max_sideways: float = _num(0.2, 0.0, 2.0)
    max_turn: float = _num(2.0, 0.0, 10.0)  # rad/s
    max_acceleration: float = _num(1.0, 0.01, 20.0)  # m/s^2
    max_angular_acceleration: float = _num(8.0, 0.01, 100.0)  # rad/s^2
    push_force: float = _num(12.0, 0.1, 1000.0)  # N the legs can exert against obstacles
    push_torque: float = _num(2.0, 0.01, 100.0)  # N m
    odometry_noise_translation: float = _num(0.05, 0.0, 1.0)  # std, fraction of the step
    odometry_noise_rotation: float = _num(0.05, 0.0, 1.0)  # std, fraction of the turn
    head_pan_limit: float = _num(1.53, 0.0, math.pi)  # |pan| <= limit, rad
    head_tilt_min: float = _num(-0.3, -math.pi / 2, math.pi / 2)  # positive looks down
    head_tilt_max: float = _num(1.3, -math.pi / 2, math.pi / 2)
    head_speed: float = _num(6.0, 0.01, 100.0)  # rad/s per joint
    camera_height: float = _num(0.2, 0.01, 2.0)  # metres above the ground
    kick_reach: float = _num(0.08, 0.0, 0.5)  # ball surface at most this far ahead of the front
    kick_half_width: float = _num(0.09, 0.0, 0.5)  # |y| of the ball centre in the robot frame
    forward_kick_speed: float = _num(2.5, 0.0, 10.0)  # m/s given to the ball at strength 1
    side_kick_speed: float = _num(1.5, 0.0, 10.0)
    dribble_speed: float = _num(0.6, 0.0, 10.0)
    kick_duration: float = _num(0.6, 0.0, 5.0)  # s the robot cannot walk after a kick
    dribble_duration: float = _num(0.2, 0.0, 5.0)
    kick_direction_noise: float = _num(0.1, 0.0, math.pi)  # std, rad
    kick_strength_noise: float = _num(0.1, 0.0, 1.0)  # std, fraction
    sound_duration: float = _num(1023 / 16000, 0.0, 10.0)  # s an acoustic code plays
    sound_keep: float = _num(0.25, 0.0, 10.0)  # s an emission stays in SensorFrame.sounds


@dataclass(frozen=True)
class BallConfig:
    """The ball; its radius is ``FieldGeometry.ball_radius`` (shared with perception)."""

    mass: float = _num(0.055, 0.001, 10.0)  # kg
    rolling_deceleration: float = _num(0.5, 0.0, 20.0)  # m/s^2 from rolling friction
    elasticity: float = _num(0.7, 0.0, 1.0)  # bounce off posts, walls and robots
    max_speed: float = _num(5.0, 0.1, 50.0)  # m/s, keeps the physics stable


@dataclass(frozen=True)
class RadioConfig:
    send_rate_hz: float = _num(10.0, 0.1, 1000.0)  # messages per robot and second
    latency: float = _num(0.1, 0.0, 10.0)  # s from sending to delivery
    latency_jitter: float = _num(0.0, 0.0, 10.0)  # s, uniform extra delay
    loss: float = _num(0.0, 0.0, 1.0)  # probability a teammate misses a message
    max_bytes: int = _num(256, 1, 65536)  # longer messages are rejected


@dataclass(frozen=True)
class RulesConfig:
    halves: int = _num(2, 1, 10)
    half_duration: float = _num(600.0, 1.0, 36000.0)  # s of PLAYING time per half
    initial_duration: float = _num(1.0, 0.0, 600.0)  # s in INITIAL before READY
    ready_duration: float = _num(45.0, 0.0, 600.0)  # longest READY (ends early when all stand)
    set_duration: float = _num(5.0, 0.0, 600.0)
    penalty_duration: float = _num(30.0, 0.0, 600.0)  # s a penalized robot is off the field
    pushing_duration: float = _num(3.0, 0.1, 600.0)  # s of pushing an opponent that is penalized
    leaving_margin: float = _num(0.15, 0.0, 2.0)  # robot centre this far beyond a line is out
    ball_out_distance: float = _num(1.0, 0.0, 10.0)  # replaced this far towards the kicker's goal
    ball_out_inset: float = _num(0.2, 0.0, 2.0)  # replacement point this far inside the lines
    stuck_duration: float = _num(15.0, 1.0, 600.0)  # s a ball may stay put before it is moved
    stuck_radius: float = _num(0.15, 0.01, 2.0)  # "put": not leaving a circle of this radius
    red_attacks_positive_x: bool = True  # the first team colour, in the first half; sides swap
    first_kickoff: str = "red"
    start_positions: str = "sideline"  # "sideline" (walk in during READY) or "kickoff"


@dataclass(frozen=True)
class TimingConfig:
    cognition_hz: float = _num(30.0, 1.0, 1000.0)  # controller ticks per second
    physics_substeps: int = _num(2, 1, 100)  # physics steps per cognition tick
    solver_iterations: int = _num(6, 1, 100)
    log_rate_hz: float = _num(10.0, 0.1, 1000.0)  # truth frames in the log per second


@dataclass(frozen=True)
class MatchConfig:
    field: FieldGeometry = dataclasses.field(default_factory=FieldGeometry)
    robot: RobotConfig = dataclasses.field(default_factory=RobotConfig)
    ball: BallConfig = dataclasses.field(default_factory=BallConfig)
    radio: RadioConfig = dataclasses.field(default_factory=RadioConfig)
    rules: RulesConfig = dataclasses.field(default_factory=RulesConfig)
    timing: TimingConfig = dataclasses.field(default_factory=TimingConfig)
    robots_per_team: int = _num(4, 1, 6)

    def __post_init__(self) -> None:
        validate(self)

    @property
    def teams(self) -> tuple[str, str]:
        return self.field.team_colors

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> MatchConfig:
        """Build from nested dictionaries (as in a match log); unknown keys are errors."""
        config: MatchConfig = _build(cls, data, "")
        return config

    def replace(self, **sections: Any) -> MatchConfig:
        """A copy with sections replaced: ``cfg.replace(rules=RulesConfig(halves=1))``."""
        return dataclasses.replace(self, **sections)


_FIELD_POSITIVE = (
    "length width border line_width centre_circle_radius penalty_area_depth penalty_area_width "
    "goal_width goal_depth goal_height post_radius beacon_offset beacon_height beacon_radius "
    "ball_radius"
).split()


def validate(config: MatchConfig) -> None:
    """Check every value of ``config``; raise :class:`ConfigError` naming the first bad one."""
    for name in ("robot", "ball", "radio", "rules", "timing"):
        _check_ranges(getattr(config, name), name)
    _check_ranges(config, "")
    geo = config.field
    if not isinstance(geo, FieldGeometry):
        raise ConfigError("field", f"expected a FieldGeometry, got {type(geo).__name__}")
    for name in _FIELD_POSITIVE:
        value = getattr(geo, name)
        if not _is_number(value) or not 0.0 < value <= 100.0:
            raise ConfigError(f"field.{name}", f"{value!r} is outside the allowed range (0, 100]")
    if geo.yellow_goal_x_sign not in (-1, 1):
        raise ConfigError("field.yellow_goal_x_sign", f"{geo.yellow_goal_x_sign!r} must be 1 or -1")
    colors = geo.team_colors
    if (
        not isinstance(colors, tuple)
        or len(colors) != 2
        or not all(isinstance(c, str) and c.isalpha() for c in colors)
        or colors[0] == colors[1]
    ):
        raise ConfigError("field.team_colors", f"{colors!r} must be two distinct names (letters)")
    if geo.goal_width >= geo.width:
        raise ConfigError("field.goal_width", f"{geo.goal_width} must be less than field.width")
    rob, rules = config.robot, config.rules
    if rob.head_tilt_min > rob.head_tilt_max:
        raise ConfigError("robot.head_tilt_min", "must not exceed robot.head_tilt_max")
    if rules.first_kickoff not in geo.team_colors:
        raise ConfigError(
            "rules.first_kickoff", f"{rules.first_kickoff!r} is not one of {geo.team_colors}"
        )
    if rules.start_positions not in ("sideline", "kickoff"):
        raise ConfigError(
            "rules.start_positions", f"{rules.start_positions!r} must be 'sideline' or 'kickoff'"
        )
    if not isinstance(rules.red_attacks_positive_x, bool):
        raise ConfigError("rules.red_attacks_positive_x", "must be true or false")


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def _check_ranges(section: Any, prefix: str) -> None:
    if not dataclasses.is_dataclass(section):
        raise ConfigError(prefix, f"expected a configuration section, got {type(section).__name__}")
    for f in dataclasses.fields(section):
        bounds = f.metadata.get("range")
        if bounds is None:
            continue
        value = getattr(section, f.name)
        path = f"{prefix}.{f.name}" if prefix else f.name
        lo, hi = bounds
        if isinstance(f.default, int) and not isinstance(f.default, bool):
            if not isinstance(value, int) or isinstance(value, bool):
                raise ConfigError(path, f"{value!r} must be a whole number in [{lo}, {hi}]")
        if not _is_number(value) or not lo <= value <= hi:
            raise ConfigError(path, f"{value!r} is outside the allowed range [{lo}, {hi}]")


def _build(cls: type, data: Any, prefix: str) -> Any:
    if not isinstance(data, dict):
        raise ConfigError(prefix or "config", f"expected a mapping, got {type(data).__name__}")
    known = {f.name: f for f in dataclasses.fields(cls)}
    kwargs: dict[str, Any] = {}
    for key, value in data.items():
        path = f"{prefix}.{key}" if prefix else key
        if key not in known:
            raise ConfigError(path, f"unknown setting (known: {', '.join(sorted(known))})")
        sub = _SECTIONS.get(key) if cls is MatchConfig else None
        if sub is not None:
            kwargs[key] = _build(sub, value, path)
        elif isinstance(value, list):
            kwargs[key] = tuple(value)
        else:
            kwargs[key] = value
    try:
        return cls(**kwargs)
    except TypeError as exc:  # e.g. FieldGeometry rejecting a wrongly typed value
        raise ConfigError(prefix or "config", str(exc)) from None


_SECTIONS: dict[str, type] = {
    "field": FieldGeometry,
    "robot": RobotConfig,
    "ball": BallConfig,
    "radio": RadioConfig,
    "rules": RulesConfig,
    "timing": TimingConfig,
}
