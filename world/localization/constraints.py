"""Percepts as constraints in pose space (x, y, theta), each narrowing an interval box.

Every constraint answers one question cheaply: given the box D, what is the minimal
conservative box holding D intersected with the constraint (None when that is empty)?

- ``RingConstraint``: the robot lies at a distance interval from a known point.
- ``BearingConstraint``: a known point is seen at a bearing interval (narrows theta).
- ``PolarConstraint``: a point seen at (distance, bearing) intervals in the body frame lies in a
  known field region (a union of axis boxes and rings): landmarks, line points, crossings.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from perception.percepts import LandmarkPercept, Percepts
from sim2d.field import FieldGeometry
from world.localization.angles import TAU, cos_sin_range, intersect, restrict_cos, restrict_sin
from world.localization.box import Box
from world.localization.nearest import Circles, LineGrid, Lines
from world.localization.noise import SensorNoise

# A field region: ("box", x0, x1, y0, y1) or ("ring", cx, cy, r0, r1)
Region = tuple[str, float, float, float, float]
# A region with its bounding box in front: (x0, x1, y0, y1, region)
Bounded = tuple[float, float, float, float, Region]


def region_bounds(regions: tuple[Region, ...]) -> tuple[Bounded, ...]:
    out = []
    for region in regions:
        kind, a, b, c, d = region
        out.append((a, b, c, d, region) if kind == "box" else (a - d, a + d, b - d, b + d, region))
    return tuple(out)


def _ring_axis(
    lo: float, hi: float, c: float, o_lo: float, o_hi: float, oc: float, r0: float, r1: float
) -> tuple[float, float] | None:
    """Hull of the coordinates in [lo, hi] that a ring (centre c, oc) allows, the other axis in
    [o_lo, o_hi]."""
    a, b = o_lo - oc, o_hi - oc
    aa, bb = a * a, b * b
    near = 0.0 if a <= 0.0 <= b else (aa if aa < bb else bb)
    far = aa if aa > bb else bb
    outer_sq = r1 * r1 - near
    if outer_sq < 0.0:
        return None
    outer = math.sqrt(outer_sq)
    inner_sq = r0 * r0 - far
    inner = math.sqrt(inner_sq) if inner_sq > 0.0 else 0.0
    # the allowed set is [c - outer, c - inner] and [c + inner, c + outer]: clip, take the hull
    u0, v0 = c - outer, c - inner
    u1, v1 = c + inner, c + outer
    left = u0 if u0 > lo else lo, v0 if v0 < hi else hi
    right = u1 if u1 > lo else lo, v1 if v1 < hi else hi
    if left[0] <= left[1]:
        return (left[0], right[1]) if right[0] <= right[1] else left
    return right if right[0] <= right[1] else None


def clip_ring(
    x0: float, x1: float, y0: float, y1: float, cx: float, cy: float, r0: float, r1: float
) -> tuple[float, float, float, float] | None:
    """Minimal conservative box of the axis box intersected with an annulus."""
    xs = _ring_axis(x0, x1, cx, y0, y1, cy, r0, r1)
    if xs is None:
        return None
    ys = _ring_axis(y0, y1, cy, xs[0], xs[1], cx, r0, r1)
    if ys is None:
        return None
    return xs[0], xs[1], ys[0], ys[1]


class RingConstraint:
    __slots__ = ("cx", "cy", "r0", "r1")

    def __init__(self, cx: float, cy: float, r0: float, r1: float) -> None:
        self.cx, self.cy, self.r0, self.r1 = cx, cy, max(0.0, r0), r1

    def apply(self, box: Box) -> Box | None:
        got = clip_ring(box[0], box[1], box[2], box[3], self.cx, self.cy, self.r0, self.r1)
        return None if got is None else (*got, box[4], box[5])


class BearingConstraint:
    """The known point (cx, cy) appears at a body bearing in [b0, b1]."""

    __slots__ = ("cx", "cy", "b0", "b1")

    def __init__(self, cx: float, cy: float, b0: float, b1: float) -> None:
        self.cx, self.cy, self.b0, self.b1 = cx, cy, b0, b1

    def apply(self, box: Box) -> Box | None:
        x0, x1, y0, y1, t0, t1 = box
        cx, cy = self.cx, self.cy
        if x0 <= cx <= x1 and y0 <= cy <= y1:
            return box
        first = math.atan2(cy - y0, cx - x0)
        lo = hi = first
        for px, py in ((x1, y0), (x0, y1), (x1, y1)):
            a = math.atan2(cy - py, cx - px)
            a = first + (a - first + math.pi) % TAU - math.pi
            lo, hi = min(lo, a), max(hi, a)
        got = intersect(t0, t1, lo - self.b1, hi - self.b0)
        return None if got is None else (x0, x1, y0, y1, got[0], got[1])


class PolarConstraint:
    """A body point at distance [d0, d1] (d0 > 0) and bearing [b0, b1] lies in ``regions``."""

    __slots__ = ("d0", "d1", "b0", "b1", "regions", "bounds")

    def __init__(
        self,
        d0: float,
        d1: float,
        b0: float,
        b1: float,
        regions: tuple[Region, ...],
        bounds: tuple[Bounded, ...] | None = None,
    ) -> None:
        """``bounds``: ``region_bounds(regions)`` when the caller has it at hand."""
        self.d0, self.d1, self.b0, self.b1 = max(d0, 1e-3), d1, b0, b1
        self.regions = regions
        self.bounds = bounds

    def gate(
        self,
        box: Box,
        centre: tuple[float, float, float] | None = None,
        reach: float = 0.0,
        reach_rel: float = 0.0,
    ) -> PolarConstraint:
        """Keep only the regions the box can reach (boxes only shrink during propagation, so
        the others can never matter) and, given a ``centre`` pose, those within
        ``reach + reach_rel * distance`` of the point as seen from there. Returns self."""
        x0, x1, y0, y1, t0, t1 = box
        c0, c1, s0, s1 = cos_sin_range(t0 + self.b0, t1 + self.b1)
        d0, d1 = self.d0, self.d1
        qx0 = x0 + (d0 * c0 if c0 >= 0.0 else d1 * c0)
        qx1 = x1 + (d1 * c1 if c1 >= 0.0 else d0 * c1)
        qy0 = y0 + (d0 * s0 if s0 >= 0.0 else d1 * s0)
        qy1 = y1 + (d1 * s1 if s1 >= 0.0 else d0 * s1)
        if centre is not None:
            d, a = 0.5 * (d0 + d1), centre[2] + 0.5 * (self.b0 + self.b1)
            px, py = centre[0] + d * math.cos(a), centre[1] + d * math.sin(a)
            r = reach + reach_rel * d + 0.5 * (d1 - d0)
            if px - r > qx0:
                qx0 = px - r
            if px + r < qx1:
                qx1 = px + r
            if py - r > qy0:
                qy0 = py - r
            if py + r < qy1:
                qy1 = py + r
        bounds = self.bounds if self.bounds is not None else region_bounds(self.regions)
        self.regions = tuple(
            [
                region
                for u0, u1, v0, v1, region in bounds
                if u0 <= qx1 and u1 >= qx0 and v0 <= qy1 and v1 >= qy0
            ]
        )
        self.bounds = None
        return self

    def apply(self, box: Box) -> Box | None:
        x0, x1, y0, y1, t0, t1 = box
        d0, d1 = self.d0, self.d1
        a0, a1 = t0 + self.b0, t1 + self.b1  # direction of the point in the field frame
        c0, c1, s0, s1 = cos_sin_range(a0, a1)
        dx0, dx1 = (d0 * c0 if c0 >= 0.0 else d1 * c0), (d1 * c1 if c1 >= 0.0 else d0 * c1)
        dy0, dy1 = (d0 * s0 if s0 >= 0.0 else d1 * s0), (d1 * s1 if s1 >= 0.0 else d0 * s1)
        qx0, qx1, qy0, qy1 = x0 + dx0, x1 + dx1, y0 + dy0, y1 + dy1
        hx0 = hy0 = math.inf
        hx1 = hy1 = -math.inf
        for kind, a, b, c, d in self.regions:  # hull of the seen point's box within the regions
            if kind == "box":
                u0 = qx0 if qx0 > a else a
                u1 = qx1 if qx1 < b else b
                v0 = qy0 if qy0 > c else c
                v1 = qy1 if qy1 < d else d
                if u0 > u1 or v0 > v1:
                    continue
            else:
                got = clip_ring(qx0, qx1, qy0, qy1, a, b, c, d)
                if got is None:
                    continue
                u0, u1, v0, v1 = got
            if u0 < hx0:
                hx0 = u0
            if u1 > hx1:
                hx1 = u1
            if v0 < hy0:
                hy0 = v0
            if v1 > hy1:
                hy1 = v1
        if hx0 > hx1:
            return None
        if hx0 - dx1 > x0:
            x0 = hx0 - dx1
        if hx1 - dx0 < x1:
            x1 = hx1 - dx0
        if hy0 - dy1 > y0:
            y0 = hy0 - dy1
        if hy1 - dy0 < y1:
            y1 = hy1 - dy0
        if x0 > x1 or y0 > y1:
            return None
        # cos(a) = (qx - x) / d  and  sin(a) = (qy - y) / d  narrow the direction a (nothing
        # to narrow when all of [a0, a1] already fits, the usual case)
        n0, n1 = hx0 - x1, hx1 - x0
        k0, k1 = n0 / (d1 if n0 >= 0.0 else d0), n1 / (d0 if n1 >= 0.0 else d1)
        narrowed = not (k0 <= c0 and c1 <= k1)
        if narrowed:
            arc = restrict_cos(a0, a1, k0, k1)
            if arc is None:
                return None
            a0, a1 = arc
        n0, n1 = hy0 - y1, hy1 - y0
        k0, k1 = n0 / (d1 if n0 >= 0.0 else d0), n1 / (d0 if n1 >= 0.0 else d1)
        if narrowed or not (k0 <= s0 and s1 <= k1):  # (s0, s1: the sines before narrowing)
            arc = restrict_sin(a0, a1, k0, k1)
            if arc is None:
                return None
            a0, a1 = arc
        # the narrowed direction lies in [t0 + b0, t1 + b1]: same unwrapped frame as theta
        g0, g1 = a0 - self.b1, a1 - self.b0
        if t1 - t0 >= TAU:  # the whole circle: narrowed in a frame of its own
            return (x0, x1, y0, y1, g0, g1)
        t0, t1 = (g0 if g0 > t0 else t0), (g1 if g1 < t1 else t1)
        if t0 > t1:
            return None
        return (x0, x1, y0, y1, t0, t1)


Constraint = RingConstraint | BearingConstraint | PolarConstraint


@dataclass(frozen=True)
class FieldFeatures:
    """The field's features as regions, computed once per geometry."""

    lines: tuple[Region, ...]  # thickened straight lines and the centre circle ring
    line_bounds: tuple[Bounded, ...]  # region_bounds(lines)
    crossings: dict[str, tuple[tuple[float, float], ...]]  # kind -> positions
    landmarks: dict[str, tuple[float, float]]  # name -> position
    straight: Lines  # (vertical?, coordinate, lo, hi)
    circles: Circles  # (cx, cy, r)
    line_grid: LineGrid  # the nearest of straight and circles, fast


@lru_cache(maxsize=8)
def field_features(field: FieldGeometry, tolerance: float) -> FieldFeatures:
    regions: list[Region] = []
    for (ax, ay), (bx, by) in field.lines:
        regions.append(
            ("box", min(ax, bx) - tolerance, max(ax, bx) + tolerance,
             min(ay, by) - tolerance, max(ay, by) + tolerance)
        )  # fmt: skip
    for (cx, cy), r in field.circles:
        regions.append(("ring", cx, cy, r - tolerance, r + tolerance))
    marks = {m.name: m.position for m in field.landmarks}
    straight = tuple(
        (True, ax, min(ay, by), max(ay, by)) if abs(ax - bx) < 1e-9
        else (False, ay, min(ax, bx), max(ax, bx))
        for (ax, ay), (bx, by) in field.lines
    )  # fmt: skip
    circles = tuple((c[0], c[1], r) for c, r in field.circles)
    lines = tuple(regions)
    hl, hw = field.half_length + field.border + 1.5, field.half_width + field.border + 1.5
    grid = LineGrid(straight, circles, (-hl, hl, -hw, hw))
    return FieldFeatures(
        lines, region_bounds(lines), _crossings(field), marks, straight, circles, grid
    )


def _crossings(field: FieldGeometry) -> dict[str, tuple[tuple[float, float], ...]]:
    eps = 1e-6
    found: dict[str, list[tuple[float, float]]] = {"L": [], "T": [], "X": []}
    horizontal = [s for s in field.lines if abs(s[0][1] - s[1][1]) < eps]
    vertical = [s for s in field.lines if abs(s[0][0] - s[1][0]) < eps]
    for (hx0, hy), (hx1, _) in horizontal:
        for (vx, vy0), (_, vy1) in vertical:
            lo_x, hi_x, lo_y, hi_y = min(hx0, hx1), max(hx0, hx1), min(vy0, vy1), max(vy0, vy1)
            if not (lo_x - eps <= vx <= hi_x + eps and lo_y - eps <= hy <= hi_y + eps):
                continue
            h_end = abs(vx - lo_x) < eps or abs(vx - hi_x) < eps
            v_end = abs(hy - lo_y) < eps or abs(hy - hi_y) < eps
            kind = "L" if h_end and v_end else ("X" if not (h_end or v_end) else "T")
            if (vx, hy) not in found[kind]:
                found[kind].append((vx, hy))
    for (cx, cy), r in field.circles:
        for (vx, vy0), (_, vy1) in vertical:
            if abs(vx - cx) < eps and min(vy0, vy1) < cy - r and max(vy0, vy1) > cy + r:
                found["X"] += [(cx, cy - r), (cx, cy + r)]
    return {k: tuple(v) for k, v in found.items()}


def _spread(items: Sequence[Any], limit: int) -> Sequence[Any]:
    """At most ``limit`` items, evenly spread over the list."""
    if len(items) <= limit:
        return items
    step = len(items) / limit
    return [items[int(i * step)] for i in range(limit)]


def landmark_constraints(
    mark: LandmarkPercept, position: tuple[float, float], radius: float, noise: SensorNoise
) -> list[Constraint]:
    d, d_half, b_half = noise.widths(mark.kind, mark.distance)
    b0, b1 = mark.bearing - b_half, mark.bearing + b_half
    px, py = position
    out: list[Constraint] = [BearingConstraint(px, py, b0, b1)]
    if mark.distance_reliable:
        d_half += radius
        out.append(RingConstraint(px, py, d - d_half, d + d_half))
        region = ("box", px - radius, px + radius, py - radius, py + radius)
        out.append(PolarConstraint(d - d_half, d + d_half, b0, b1, (region,)))
    return out


def point_constraint(
    x: float,
    y: float,
    regions: tuple[Region, ...],
    noise: SensorNoise,
    kind: str = "line_point",
    bounds: tuple[Bounded, ...] | None = None,
) -> PolarConstraint:
    d, d_half, b_half = noise.widths(kind, math.hypot(x, y))
    b = math.atan2(y, x)
    return PolarConstraint(d - d_half, d + d_half, b - b_half, b + b_half, regions, bounds)


def observations(
    percepts: Percepts,
    field: FieldGeometry,
    noise: SensorNoise,
    max_line_points: int,
    features: FieldFeatures | None = None,
) -> list[tuple[str, float, float, float, float, float, float]]:
    """The percepts as (kind, distance, bearing, sigma_d, sigma_b, x, y) for ``refine``
    (``features``: the field's, when the caller keeps them)."""
    features = features or field_features(field, noise.line_tolerance)
    k = noise.sigmas
    out = []
    for mark in percepts.landmarks:
        d, d_half, b_half = noise.widths(mark.kind, mark.distance)
        px, py = features.landmarks[mark.name]
        kind = "mark" if mark.distance_reliable and mark.kind != "goal" else "bearing"
        out.append((kind, d, mark.bearing, d_half / k, b_half / k, px, py))
    for point in _spread(percepts.line_points, max_line_points):
        d, d_half, b_half = noise.widths("line_point", math.hypot(point.x, point.y))
        sd = d_half / k + noise.line_tolerance / 2
        out.append(("line", d, math.atan2(point.y, point.x), sd, b_half / k, 0.0, 0.0))
    return out


def build_constraints(
    percepts: Percepts,
    field: FieldGeometry,
    noise: SensorNoise,
    max_line_points: int = 6,
    crossing_spots: bool = True,
    features: FieldFeatures | None = None,
) -> list[list[Constraint]]:
    """The constraints of a (validated) percept set, one group per percept. A crossing lies at
    a crossing spot of its kind, or (``crossing_spots`` False) only on some field line
    (``features``: the field's, when the caller keeps them)."""
    features = features or field_features(field, noise.line_tolerance)
    out: list[list[Constraint]] = []
    for mark in percepts.landmarks:
        radius = field.post_radius if mark.kind == "post" else field.beacon_radius
        if mark.kind == "goal":
            radius = field.goal_width / 4  # the goal's centre is seen less precisely
        out.append(landmark_constraints(mark, features.landmarks[mark.name], radius, noise))
    tol = 3.0 * noise.line_tolerance
    all_spots = sum(features.crossings.values(), ())
    for crossing in percepts.crossings:
        if crossing_spots:
            spots = features.crossings.get(crossing.kind) or all_spots
            regions = tuple(("box", sx - tol, sx + tol, sy - tol, sy + tol) for sx, sy in spots)
            bounds = None
        else:
            regions, bounds = features.lines, features.line_bounds
        out.append([point_constraint(crossing.x, crossing.y, regions, noise, "crossing", bounds)])
    lines, bounds = features.lines, features.line_bounds
    for point in _spread(percepts.line_points, max_line_points):  # in scan order
        out.append([point_constraint(point.x, point.y, lines, noise, "line_point", bounds)])
    return out


__all__ = [
    "BearingConstraint",
    "Constraint",
    "PolarConstraint",
    "RingConstraint",
    "build_constraints",
    "clip_ring",
    "field_features",
]
