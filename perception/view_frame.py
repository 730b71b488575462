"""One camera frame's pose in plain floats, shared by the parts of the fast view."""

from __future__ import annotations

import math
from typing import NamedTuple

Vec = tuple[float, float, float]
# a robot's shadow: its position, the tangents from the camera's foot to its cylinder and
# their bearings from the camera's axis (``perception.shadows.wedges``)
Wedge = tuple[float, float, float, float, float, float, float, float]


class ViewFrame(NamedTuple):
    me: tuple[float, float]  # the robot's field position
    c: float  # cos and sin of its heading
    s: float
    h: float  # camera height
    pan: float
    axes: list[Vec]  # camera right, down, forward rows applied to field offsets
    rows: tuple[Vec, Vec, Vec]  # camera right, down, forward axes in the body frame
    occluders: list[tuple[float, float]]  # other robots in the body frame
    wedges: list[Wedge] | None  # their shadows (None: test points one by one)


def bearing(x: float, y: float, pan: float) -> float:
    """Bearing of a body point from the camera's axis, in [-pi, pi)."""
    return (math.atan2(y, x) - pan + math.pi) % (2 * math.pi) - math.pi


def to_body(ex: float, ey: float, c: float, s: float) -> tuple[float, float]:
    """A field-frame offset turned into the body frame of a robot heading (c, s)."""
    return c * ex + s * ey, -s * ex + c * ey
