"""The pose interval box: what the constraint-based localisation believes."""

from __future__ import annotations

import math
from dataclasses import dataclass

from sim2d.geometry import wrap_angle
from world.localization.angles import TAU

# Internally a box is a tuple (x0, x1, y0, y1, t0, t1): plain floats keep propagation cheap.
Box = tuple[float, float, float, float, float, float]


@dataclass(frozen=True)
class PoseBox:
    """An axis-aligned box in pose space; theta is an unwrapped interval (t0 <= t1)."""

    x0: float
    x1: float
    y0: float
    y1: float
    t0: float
    t1: float

    @classmethod
    def from_tuple(cls, box: Box) -> PoseBox:
        return cls(*box)

    def as_tuple(self) -> Box:
        return (self.x0, self.x1, self.y0, self.y1, self.t0, self.t1)

    @property
    def centre(self) -> tuple[float, float, float]:
        return centre(self.as_tuple())

    @property
    def half_widths(self) -> tuple[float, float, float]:
        return half_widths(self.as_tuple())

    def contains(self, x: float, y: float, theta: float, slack: float = 1e-9) -> bool:
        return contains(self.as_tuple(), x, y, theta, slack)


def centre(box: Box) -> tuple[float, float, float]:
    x0, x1, y0, y1, t0, t1 = box
    return 0.5 * (x0 + x1), 0.5 * (y0 + y1), wrap_angle(0.5 * (t0 + t1))


def half_widths(box: Box) -> tuple[float, float, float]:
    x0, x1, y0, y1, t0, t1 = box
    return 0.5 * (x1 - x0), 0.5 * (y1 - y0), 0.5 * (t1 - t0)


def contains(box: Box, x: float, y: float, theta: float, slack: float = 1e-9) -> bool:
    x0, x1, y0, y1, t0, t1 = box
    if not (x0 - slack <= x <= x1 + slack and y0 - slack <= y <= y1 + slack):
        return False
    if t1 - t0 >= TAU:
        return True
    shifted = t0 + (theta - t0) % TAU
    return shifted <= t1 + slack or shifted >= t0 + TAU - slack


def normalise(box: Box) -> Box:
    """The same box with its theta interval's centre in [-pi, pi)."""
    x0, x1, y0, y1, t0, t1 = box
    if t1 - t0 >= TAU:
        return (x0, x1, y0, y1, -math.pi, math.pi + (t1 - t0 - TAU))
    centre = 0.5 * (t0 + t1)
    shift = wrap_angle(centre) - centre
    return (x0, x1, y0, y1, t0 + shift, t1 + shift)


def widen(box: Box, dxy: float, dtheta: float) -> Box:
    x0, x1, y0, y1, t0, t1 = box
    return (x0 - dxy, x1 + dxy, y0 - dxy, y1 + dxy, t0 - dtheta, t1 + dtheta)


def hull(a: Box, b: Box) -> Box:
    """Smallest box holding both (theta: b's interval shifted next to a's)."""
    shift = TAU * round((0.5 * (a[4] + a[5]) - 0.5 * (b[4] + b[5])) / TAU)
    t0, t1 = min(a[4], b[4] + shift), max(a[5], b[5] + shift)
    return (
        min(a[0], b[0]),
        max(a[1], b[1]),
        min(a[2], b[2]),
        max(a[3], b[3]),
        t0,
        min(t1, t0 + TAU),
    )
