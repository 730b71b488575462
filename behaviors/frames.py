"""The team frame the XABSL behaviour reads, and the field frame the world models keep.

The behaviour always attacks towards +x (own goal at x = -3000 mm), in millimetres and degrees,
whatever half is played. The world models keep the absolute field frame of ``sim2d.field`` in
metres and radians. ``TeamFrame(attack_sign)`` converts between the two.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


def wrap(angle: float) -> float:
    """An angle in radians in [-pi, pi)."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


def wrap_deg(angle: float) -> float:
    return (angle + 180.0) % 360.0 - 180.0


@dataclass(frozen=True)
class TeamFrame:
    sign: int = 1  # +1 when the team attacks towards +x of the field

    def point_to_team(self, x: float, y: float) -> tuple[float, float]:
        """Field metres to team millimetres."""
        s = 1000.0 * self.sign
        return s * x, s * y

    def point_to_field(self, x: float, y: float) -> tuple[float, float]:
        """Team millimetres to field metres."""
        s = 0.001 * self.sign
        return s * x, s * y

    def angle_to_team(self, theta: float) -> float:
        """A field heading (rad) as a team heading (deg)."""
        return wrap_deg(math.degrees(theta) + (0.0 if self.sign > 0 else 180.0))

    def angle_to_field(self, degrees: float) -> float:
        return wrap(math.radians(degrees) + (0.0 if self.sign > 0 else math.pi))


def to_body(pose: tuple[float, float, float], x: float, y: float) -> tuple[float, float]:
    """A field point in the body frame of ``pose`` (x, y, theta)."""
    px, py, th = pose
    c, s = math.cos(th), math.sin(th)
    dx, dy = x - px, y - py
    return c * dx + s * dy, -s * dx + c * dy
