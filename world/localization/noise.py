"""Expected sensor noise: how wide a constraint (or how flat a likelihood) a percept gives."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class SensorNoise:
    """Standard deviations of the percepts; distance noise grows with the distance.

    ``sigmas`` is the half-width of a constraint in standard deviations: the constraints must
    be conservative, so that the true pose stays inside the box.
    """

    landmark_distance_abs: float = 0.05
    landmark_distance_rel: float = 0.08
    landmark_bearing: float = math.radians(1.5)
    line_distance_abs: float = 0.015
    line_distance_rel: float = 0.04
    line_bearing: float = math.radians(1.0)
    line_tolerance: float = 0.02  # half the line width plus map error
    ball_distance_abs: float = 0.03
    ball_distance_rel: float = 0.08
    ball_bearing: float = math.radians(2.0)
    acoustic_distance: float = 0.15
    acoustic_bearing: float = math.radians(5.0)
    sigmas: float = 3.0

    def landmark_distance(self, d: float) -> float:
        return self.landmark_distance_abs + self.landmark_distance_rel * d

    def line_distance(self, d: float) -> float:
        return self.line_distance_abs + self.line_distance_rel * d

    def ball_distance(self, d: float) -> float:
        return self.ball_distance_abs + self.ball_distance_rel * d
