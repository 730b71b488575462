"""Bad input stops here: percepts with NaN or impossible values are dropped and counted."""

from __future__ import annotations

import math
from dataclasses import replace

from perception.percepts import Percepts
from sim2d.field import FieldGeometry

CROSSING_KINDS = frozenset({"L", "T", "X", "unknown"})


def _finite(*values: float | None) -> bool:
    return all(v is None or (isinstance(v, int | float) and math.isfinite(v)) for v in values)


def clean_percepts(percepts: Percepts, field: FieldGeometry) -> tuple[Percepts, int]:
    """The percepts whose values are possible on this field, and how many were dropped."""
    reach = field.diagonal + 2 * field.border + 1.0
    names = {m.name: m.kind for m in field.landmarks}

    def polar_ok(distance: float | None, bearing: float) -> bool:
        if not _finite(distance, bearing) or abs(bearing) > math.pi + 1e-9:
            return False
        return distance is None or 0.0 < distance <= reach

    def point_ok(x: float, y: float) -> bool:
        return _finite(x, y) and 0.0 < math.hypot(x, y) <= reach

    ball = percepts.ball
    ball_ok = ball is None or (
        polar_ok(ball.distance, ball.bearing)
        and _finite(ball.distance_from_size, ball.distance_from_geometry)
    )
    landmarks = [
        m
        for m in percepts.landmarks
        if names.get(m.name) == m.kind and polar_ok(m.distance, m.bearing)
    ]
    line_points = [p for p in percepts.line_points if point_ok(p.x, p.y)]
    crossings = [c for c in percepts.crossings if c.kind in CROSSING_KINDS and point_ok(c.x, c.y)]
    robots = [
        r
        for r in percepts.robots
        if r.team in field.team_colors and polar_ok(r.distance, r.bearing)
    ]
    acoustic = [
        a
        for a in percepts.acoustic
        if isinstance(a.sender, int) and a.sender > 0 and polar_ok(a.distance, a.bearing)
        and _finite(a.score)
    ]  # fmt: skip
    dropped = (
        (0 if ball_ok else 1)
        + len(percepts.landmarks) - len(landmarks)
        + len(percepts.line_points) - len(line_points)
        + len(percepts.crossings) - len(crossings)
        + len(percepts.robots) - len(robots)
        + len(percepts.acoustic) - len(acoustic)
    )  # fmt: skip
    if not _finite(percepts.time):
        dropped += 1
    cleaned = replace(
        percepts,
        ball=ball if ball_ok else None,
        landmarks=landmarks,
        line_points=line_points,
        crossings=crossings,
        robots=robots,
        acoustic=acoustic,
    )
    return cleaned, dropped
