"""Percepts: what perception tells the world models, all in the robot's body frame.

Body frame: x forward, y left, bearings in radians counter-clockwise from x, distances in
metres. Both camera modes (image and geometric) and the acoustic detector produce these types.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import partial
from typing import NamedTuple


@dataclass(frozen=True)
class BallPercept:
    distance: float
    bearing: float
    distance_from_size: float | None = None
    distance_from_geometry: float | None = None


@dataclass(frozen=True)
class LandmarkPercept:
    """A goal, goal post or beacon; ``name`` is a ``sim2d.field.Landmark`` name."""

    name: str
    kind: str  # "goal", "post", "beacon"
    distance: float
    bearing: float
    distance_reliable: bool = True  # False when the object is cut by the image border


class LinePoint(NamedTuple):
    """A point on a field line. A named tuple, not a dataclass: a frame has a hundred or
    more, and a tuple is made several times faster."""

    x: float
    y: float


@dataclass(frozen=True)
class LineCrossing:
    x: float
    y: float
    kind: str = "unknown"  # "L", "T", "X" or "unknown"


@dataclass(frozen=True)
class RobotPercept:
    team: str  # "red" or "blue"
    distance: float
    bearing: float


@dataclass(frozen=True)
class AcousticDetection:
    sender: int  # teammate number
    bearing: float
    distance: float | None  # None without synchronised clocks
    score: float = 0.0  # normalised correlation peak


@dataclass
class Percepts:
    time: float
    ball: BallPercept | None = None
    landmarks: list[LandmarkPercept] = field(default_factory=list)
    line_points: list[LinePoint] = field(default_factory=list)
    crossings: list[LineCrossing] = field(default_factory=list)
    robots: list[RobotPercept] = field(default_factory=list)
    acoustic: list[AcousticDetection] = field(default_factory=list)


_new_line_point = partial(tuple.__new__, LinePoint)


def line_points(xs: Iterable[float], ys: Iterable[float]) -> list[LinePoint]:
    """Many ``LinePoint``s at once, equal to ``LinePoint(x, y)`` each (made without a Python
    call per point)."""
    return list(map(_new_line_point, zip(xs, ys, strict=True)))
