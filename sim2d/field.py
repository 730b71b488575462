"""Field geometry after the 2008 Four-Legged League, in metres.

Field frame: origin at the centre spot, x towards the yellow goal, y to the left when looking
along x, angles in radians counter-clockwise from x. Perception and world models read this
module (geometry only); the simulator builds its bodies from it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

Point = tuple[float, float]
Segment = tuple[Point, Point]


@dataclass(frozen=True)
class Landmark:
    """A point feature a robot can recognise: a goal post, a goal centre or a beacon."""

    name: str  # e.g. "yellow_goal", "yellow_goal_left_post", "beacon_left"
    kind: str  # "goal", "post" or "beacon"
    color: str  # "yellow" or "skyblue"; beacons have two colours: upper first
    position: Point
    second_color: str | None = None


@dataclass(frozen=True)
class FieldGeometry:
    """All dimensions of the field; change one by passing it: ``FieldGeometry(length=7.4)``."""

    length: float = 6.0  # between the goal lines
    width: float = 4.0  # between the side lines
    border: float = 0.35  # green carpet outside the lines up to the field border wall
    line_width: float = 0.025
    centre_circle_radius: float = 0.625
    penalty_area_depth: float = 0.65
    penalty_area_width: float = 2.0
    goal_width: float = 1.4  # inner distance of the posts
    goal_depth: float = 0.45
    goal_height: float = 0.3
    post_radius: float = 0.05
    beacon_offset: float = 0.3  # beacons stand this far outside the side lines on the halfway line
    beacon_height: float = 0.4
    beacon_radius: float = 0.05
    ball_radius: float = 0.04
    yellow_goal_x_sign: int = 1  # the yellow goal is at +x
    team_colors: tuple[str, str] = field(default=("red", "blue"))

    @property
    def half_length(self) -> float:
        return self.length / 2

    @property
    def half_width(self) -> float:
        return self.width / 2

    def goal_x(self, color: str) -> float:
        """x of the goal line in front of the goal of ``color`` ("yellow" or "skyblue")."""
        sign = self.yellow_goal_x_sign if color == "yellow" else -self.yellow_goal_x_sign
        return sign * self.half_length

    @cached_property
    def lines(self) -> tuple[Segment, ...]:
        """Straight white line centre segments (the centre circle is in ``circles``)."""
        hl, hw = self.half_length, self.half_width
        pd, pw = self.penalty_area_depth, self.penalty_area_width / 2
        segs: list[Segment] = [
            ((-hl, -hw), (hl, -hw)),
            ((-hl, hw), (hl, hw)),
            ((-hl, -hw), (-hl, hw)),
            ((hl, -hw), (hl, hw)),
            ((0.0, -hw), (0.0, hw)),
        ]
        for s in (-1.0, 1.0):
            x0, x1 = s * hl, s * (hl - pd)
            segs += [((x0, -pw), (x1, -pw)), ((x0, pw), (x1, pw)), ((x1, -pw), (x1, pw))]
        return tuple(segs)

    @cached_property
    def circles(self) -> tuple[tuple[Point, float], ...]:
        return (((0.0, 0.0), self.centre_circle_radius),)

    @cached_property
    def landmarks(self) -> tuple[Landmark, ...]:
        marks: list[Landmark] = []
        for color in ("yellow", "skyblue"):
            gx = self.goal_x(color)
            sign = 1.0 if gx > 0 else -1.0
            marks.append(Landmark(f"{color}_goal", "goal", color, (gx, 0.0)))
            # "left" as seen by a robot standing on the field looking into that goal
            left_y = self.goal_width / 2 if sign > 0 else -self.goal_width / 2
            marks.append(Landmark(f"{color}_goal_left_post", "post", color, (gx, left_y)))
            marks.append(Landmark(f"{color}_goal_right_post", "post", color, (gx, -left_y)))
        by = self.half_width + self.beacon_offset
        # beacon colours: the upper colour is the colour of the goal on its side of +x
        marks.append(Landmark("beacon_left", "beacon", "yellow", (0.0, by), "skyblue"))
        marks.append(Landmark("beacon_right", "beacon", "skyblue", (0.0, -by), "yellow"))
        return tuple(marks)

    def landmark(self, name: str) -> Landmark:
        for mark in self.landmarks:
            if mark.name == name:
                return mark
        raise KeyError(f"unknown landmark {name!r}")

    @property
    def diagonal(self) -> float:
        return math.hypot(self.length, self.width)

    def inside(self, p: Point, margin: float = 0.0) -> bool:
        return abs(p[0]) <= self.half_length + margin and abs(p[1]) <= self.half_width + margin
