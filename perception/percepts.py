"""Percepts: what perception tells the world models, all in the robot's body frame.

Body frame: x forward, y left, bearings in radians counter-clockwise from x, distances in
metres. Both camera modes (image and geometric) and the acoustic detector produce these types.
They are plain slotted dataclasses, not frozen ones: a frame makes a dozen and a frozen
dataclass takes three times as long to make.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from functools import partial
from typing import NamedTuple, overload


@dataclass(slots=True)
class BallPercept:
    distance: float
    bearing: float
    distance_from_size: float | None = None
    distance_from_geometry: float | None = None


@dataclass(slots=True)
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


@dataclass(slots=True)
class LineCrossing:
    x: float
    y: float
    kind: str = "unknown"  # "L", "T", "X" or "unknown"


@dataclass(slots=True)
class RobotPercept:
    team: str  # "red" or "blue"
    distance: float
    bearing: float


@dataclass(slots=True)
class AcousticDetection:
    sender: int  # teammate number
    bearing: float
    distance: float | None  # None without synchronised clocks
    score: float = 0.0  # normalised correlation peak


_new_line_point = partial(tuple.__new__, LinePoint)


class LinePoints(Sequence[LinePoint]):
    """One frame's line points, held as two coordinate lists.

    A frame has a hundred or more and the world models read a handful, so a ``LinePoint``
    is made only when one is read (by index, slice or iteration). Equal to any sequence of
    the same points.
    """

    __slots__ = ("xs", "ys")

    def __init__(self, xs: list[float], ys: list[float]) -> None:
        if len(xs) != len(ys):
            raise ValueError(f"line points: {len(xs)} x but {len(ys)} y coordinates")
        self.xs, self.ys = xs, ys

    def __len__(self) -> int:
        return len(self.xs)

    @overload
    def __getitem__(self, i: int) -> LinePoint: ...
    @overload
    def __getitem__(self, i: slice) -> LinePoints: ...
    def __getitem__(self, i: int | slice) -> LinePoint | LinePoints:
        if isinstance(i, slice):
            return LinePoints(self.xs[i], self.ys[i])
        return _new_line_point((self.xs[i], self.ys[i]))

    def __iter__(self) -> Iterator[LinePoint]:
        return map(_new_line_point, zip(self.xs, self.ys, strict=True))

    def __eq__(self, other: object) -> bool:
        if isinstance(other, LinePoints):
            return self.xs == other.xs and self.ys == other.ys
        if isinstance(other, Sequence):
            return list(self) == list(other)
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]  # mutable, like a list

    def __repr__(self) -> str:
        return f"LinePoints({list(self)!r})"


@dataclass(slots=True)
class Percepts:
    time: float
    ball: BallPercept | None = None
    landmarks: list[LandmarkPercept] = field(default_factory=list)
    line_points: Sequence[LinePoint] = field(default_factory=list)
    crossings: list[LineCrossing] = field(default_factory=list)
    robots: list[RobotPercept] = field(default_factory=list)
    acoustic: list[AcousticDetection] = field(default_factory=list)


def line_points(xs: Iterable[float], ys: Iterable[float]) -> LinePoints:
    """Many ``LinePoint``s at once, equal to ``LinePoint(x, y)`` each (each made when read)."""
    return LinePoints(xs if type(xs) is list else list(xs), ys if type(ys) is list else list(ys))
