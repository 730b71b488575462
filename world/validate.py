"""Bad input stops here: percepts with NaN or impossible values are dropped and counted.

Every value checked has bounds, and a chained comparison such as ``0 < d <= reach`` is false
for NaN and for infinities: the bounds are the finiteness check. Values that are no numbers
make the comparison raise (``TypeError``, or ``ValueError`` for an array) and are dropped too.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from functools import lru_cache

from perception.percepts import LineCrossing, LinePoint, LinePoints, Percepts
from sim2d.field import FieldGeometry

CROSSING_KINDS = frozenset({"L", "T", "X", "unknown"})
MAX_BEARING = math.pi + 1e-9


@dataclass(frozen=True)
class Limits:
    """What is possible on one field, derived once per geometry."""

    reach: float  # m: nothing seen is farther away
    kinds: dict[str, str]  # landmark name -> kind
    teams: tuple[str, ...]


@lru_cache(maxsize=8)
def limits(field: FieldGeometry) -> Limits:
    reach = field.diagonal + 2 * field.border + 1.0
    return Limits(reach, {m.name: m.kind for m in field.landmarks}, field.team_colors)


def _finite(*values: float | None) -> bool:
    return all(v is None or (isinstance(v, int | float) and math.isfinite(v)) for v in values)


def _polar_ok(distance: float | None, bearing: float, reach: float) -> bool:
    try:
        return -MAX_BEARING <= bearing <= MAX_BEARING and (
            distance is None or 0.0 < distance <= reach
        )
    except (TypeError, ValueError):
        return False


def _point_ok(x: float, y: float, reach: float) -> bool:
    try:
        return 0.0 < math.hypot(x, y) <= reach
    except (TypeError, ValueError):
        return False


def _points(points: Sequence[LinePoint], reach: float) -> Sequence[LinePoint]:
    """The points at a possible distance; the sequence itself when all are (the usual case).

    A camera's ``LinePoints`` are checked on their coordinate lists, without making a point
    of each."""
    hypot = math.hypot
    pairs = zip(points.xs, points.ys, strict=True) if isinstance(points, LinePoints) else points
    try:
        if all(0.0 < hypot(x, y) <= reach for x, y in pairs):
            return points
    except (TypeError, ValueError):  # some coordinate is no number
        pass
    return [p for p in points if _point_ok(p[0], p[1], reach)]


def _crossing_ok(c: LineCrossing, reach: float) -> bool:
    return c.kind in CROSSING_KINDS and _point_ok(c.x, c.y, reach)


def clean_percepts(percepts: Percepts, field: FieldGeometry) -> tuple[Percepts, int]:
    """The percepts whose values are possible on this field, and how many were dropped (the
    same object when none was)."""
    lim = limits(field)
    reach, kinds = lim.reach, lim.kinds
    ball = percepts.ball
    ball_ok = ball is None or (
        _polar_ok(ball.distance, ball.bearing, reach)
        and _finite(ball.distance_from_size, ball.distance_from_geometry)
    )
    landmarks = [
        m
        for m in percepts.landmarks
        if kinds.get(m.name) == m.kind and _polar_ok(m.distance, m.bearing, reach)
    ]
    line_points = _points(percepts.line_points, reach)
    crossings = [c for c in percepts.crossings if _crossing_ok(c, reach)]
    robots = [
        r
        for r in percepts.robots
        if r.team in lim.teams and _polar_ok(r.distance, r.bearing, reach)
    ]
    acoustic = [
        a
        for a in percepts.acoustic
        if isinstance(a.sender, int) and a.sender > 0 and _polar_ok(a.distance, a.bearing, reach)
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
    if dropped == 0:
        return percepts, 0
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
