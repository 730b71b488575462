"""The team frame the XABSL behaviour reads, and the field frame the world models keep.

The behaviour always attacks towards +x (own goal at x = -3000 mm), in millimetres and degrees,
whatever half is played. The world models keep the absolute field frame of ``sim2d.field`` in
metres and radians. ``TeamFrame(attack_sign)`` converts between the two.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sim2d.geometry import wrap_angle, wrap_degrees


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
        return wrap_degrees(math.degrees(theta) + (0.0 if self.sign > 0 else 180.0))

    def angle_to_field(self, degrees: float) -> float:
        return wrap_angle(math.radians(degrees) + (0.0 if self.sign > 0 else math.pi))
