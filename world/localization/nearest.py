"""Which field line a seen point lies nearest, by a scan of the lines or, faster, from a grid.

A point's distance from a straight line is its distance across the line plus the gap beyond the
nearer end of the segment; from a circle, its distance from the rim. Over a grid cell both have
exact lower and upper bounds, so a line whose least distance over a cell exceeds another line's
greatest one can never be the nearest there: each cell keeps only the other lines, in the field's
order, and scanning them gives what a scan of all lines gives, ties included.
"""

from __future__ import annotations

import math

# straight lines as (vertical?, coordinate, lo, hi); circles as (cx, cy, r)
Lines = tuple[tuple[bool, float, float, float], ...]
Circles = tuple[tuple[float, float, float], ...]
# a match: (code, the point's distance from the line itself, p, q, r) with code VERTICAL (the line
# x = p), HORIZONTAL (y = p) or CIRCLE (centre p, q, radius r)
Match = tuple[int, float, float, float, float]
VERTICAL, HORIZONTAL, CIRCLE = range(3)


def scan(qx: float, qy: float, lines: Lines, circles: Circles) -> tuple[float, Match | None]:
    """The nearest line's distance and match (inf and None without lines); the first of equals
    wins, straight lines before circles."""
    best, found = math.inf, None
    for vertical, c, lo, hi in lines:
        along, off = (qy, qx - c) if vertical else (qx, qy - c)
        gap = lo - along if along < lo else (along - hi if along > hi else 0.0)
        off = abs(off)
        if off + gap < best:
            best = off + gap
            found = (VERTICAL if vertical else HORIZONTAL, off, c, 0.0, 0.0)
    for cx, cy, r in circles:
        off = abs(math.hypot(qx - cx, qy - cy) - r)
        if off < best:
            best, found = off, (CIRCLE, off, cx, cy, r)
    return best, found


def _span(c: float, lo: float, hi: float) -> tuple[float, float]:
    """Least and greatest |v - c| for v in [lo, hi]."""
    far = max(abs(lo - c), abs(hi - c))
    return (0.0 if lo <= c <= hi else min(abs(lo - c), abs(hi - c))), far


def _gap(lo: float, hi: float, v0: float, v1: float) -> tuple[float, float]:
    """Least and greatest gap beyond the segment [lo, hi] for v in [v0, v1]."""

    def gap(v: float) -> float:
        return lo - v if v < lo else (v - hi if v > hi else 0.0)

    return max(0.0, lo - v1, v0 - hi), max(gap(v0), gap(v1))


def _bounds(
    cell: tuple[float, float, float, float], line: tuple[float, ...], straight: bool
) -> tuple[float, float]:
    """Least and greatest distance from ``line`` of a point in the cell (u0, u1, v0, v1)."""
    u0, u1, v0, v1 = cell
    if straight:
        vertical, c, lo, hi = line
        if not vertical:
            u0, u1, v0, v1 = v0, v1, u0, u1
        off, gap = _span(c, u0, u1), _gap(lo, hi, v0, v1)
        return off[0] + gap[0], off[1] + gap[1]
    cx, cy, r = line
    near_x, far_x = _span(cx, u0, u1)
    near_y, far_y = _span(cy, v0, v1)
    rho0, rho1 = math.hypot(near_x, near_y), math.hypot(far_x, far_y)
    least = 0.0 if rho0 <= r <= rho1 else min(abs(rho0 - r), abs(rho1 - r))
    return least, max(abs(rho0 - r), abs(rho1 - r))


class LineGrid:
    """The candidate lines of each square cell over ``extent`` (x0, x1, y0, y1)."""

    def __init__(
        self,
        lines: Lines,
        circles: Circles,
        extent: tuple[float, float, float, float],
        cell: float = 0.25,
    ) -> None:
        self.x0, x1, self.y0, y1 = extent
        self.inv = 1.0 / cell
        self.nx, self.ny = math.ceil((x1 - self.x0) / cell), math.ceil((y1 - self.y0) / cell)
        self.cells: list[tuple[Lines, Circles]] = []
        for i in range(self.nx):
            for j in range(self.ny):
                box = (
                    self.x0 + i * cell,
                    self.x0 + (i + 1) * cell,
                    self.y0 + j * cell,
                    self.y0 + (j + 1) * cell,
                )
                straight = [_bounds(box, ln, True) for ln in lines]
                round_ = [_bounds(box, c, False) for c in circles]
                limit = (
                    min((hi for _, hi in straight + round_), default=math.inf) + 1e-9
                )  # rounding
                self.cells.append(
                    (
                        tuple(
                            ln for ln, (lo, _) in zip(lines, straight, strict=True) if lo <= limit
                        ),
                        tuple(c for c, (lo, _) in zip(circles, round_, strict=True) if lo <= limit),
                    )
                )

    def nearest(self, qx: float, qy: float) -> tuple[float, Match | None] | None:
        """``scan`` over all lines, or None for a point outside the grid."""
        i = (qx - self.x0) * self.inv
        j = (qy - self.y0) * self.inv
        if not (0.0 <= i < self.nx and 0.0 <= j < self.ny):
            return None
        lines, circles = self.cells[int(i) * self.ny + int(j)]
        return scan(qx, qy, lines, circles)
