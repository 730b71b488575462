"""Plane geometry shared by every layer: angle wrapping and changes of frame.

A pose is ``(x, y, theta)``: a position and a heading in radians, counter-clockwise from x.
Field frame and body frame follow ``sim2d.field``. Perception, world models and behaviour
import these helpers rather than writing their own.
"""

from __future__ import annotations

import math

Pose = tuple[float, float, float]

TAU = 2.0 * math.pi


def wrap_angle(angle: float) -> float:
    """The angle (radians) in [-pi, pi)."""
    return (angle + math.pi) % TAU - math.pi


def wrap_degrees(angle: float) -> float:
    """The angle (degrees) in [-180, 180)."""
    return (angle + 180.0) % 360.0 - 180.0


def to_body(pose: Pose, x: float, y: float) -> tuple[float, float]:
    """A field point in the body frame of ``pose``."""
    px, py, theta = pose
    c, s = math.cos(theta), math.sin(theta)
    dx, dy = x - px, y - py
    return c * dx + s * dy, -s * dx + c * dy


def to_field(pose: Pose, x: float, y: float) -> tuple[float, float]:
    """A body-frame point of ``pose`` in the field frame."""
    px, py, theta = pose
    c, s = math.cos(theta), math.sin(theta)
    return px + c * x - s * y, py + s * x + c * y


def bearing_from(pose: Pose, x: float, y: float) -> float:
    """The direction (radians, body frame, wrapped) from ``pose`` to the field point."""
    return wrap_angle(math.atan2(y - pose[1], x - pose[0]) - pose[2])
