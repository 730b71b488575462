"""A point estimate inside the MCI box: a few Gauss-Newton steps on this tick's percepts.

The box is conservative, so its centre is a coarse estimate. Starting from the previous
estimate moved by odometry (a prior with its own weight), line points are matched to the nearest
field line and landmarks give bearing and distance residuals; the result is kept inside the box.
"""

from __future__ import annotations

import math

from sim2d.geometry import wrap_angle
from world.localization.box import Box
from world.localization.nearest import CIRCLE, HORIZONTAL, VERTICAL, Circles, LineGrid, Lines, scan

# (kind, distance, bearing, sigma_d, sigma_b, x, y): kind "line" (a line point; x, y unused),
# "mark" (a landmark at x, y with distance and bearing) or "bearing" (a landmark, bearing only)
Observation = tuple[str, float, float, float, float, float, float]


# a term of the least squares, fixed in the first step: (code, distance, bearing, weight, p, q,
# r) with code VERTICAL (a line point on x = p), HORIZONTAL (on y = p), CIRCLE (centre p, q,
# radius r), MARK (a landmark at p, q; weight for the bearing, r for the distance) or BEARING
MARK, BEARING = 3, 4  # after nearest's line codes
Term = tuple[int, float, float, float, float, float, float]


def refine(
    prior: tuple[float, float, float],
    prior_sigma: tuple[float, float],
    box: Box,
    observations: list[Observation],
    lines: Lines,
    circles: Circles,
    iterations: int = 2,
    gate: float = 0.15,
    grid: LineGrid | None = None,
) -> tuple[float, float, float]:
    """The pose that best explains ``observations`` near ``prior`` (weighted least squares),
    clamped into ``box``. A line point farther than ``gate`` (plus 3 sigma) from every line
    is left out. ``grid``: the same lines' ``LineGrid``, which finds them faster."""
    x, y, t = prior
    sp, st = prior_sigma
    terms = _terms(prior, box, observations, lines, circles, gate, grid)
    wp, wt = 1.0 / (sp * sp), 1.0 / (st * st)
    cos, sin, atan2, sqrt = math.cos, math.sin, math.atan2, math.sqrt
    for _ in range(iterations):
        # normal equations a * step = g with the prior (upper triangle of the symmetric a)
        a00 = a11 = wp
        a22 = wt
        a01 = a02 = a12 = 0.0
        g0, g1, g2 = wp * (prior[0] - x), wp * (prior[1] - y), wt * wrap_angle(prior[2] - t)
        for code, d, b, w, p, q, r in terms:
            if code <= CIRCLE:  # a line point: its signed distance from the line
                ox, oy = d * cos(t + b), d * sin(t + b)
                if code == VERTICAL:
                    res = -(x + ox - p)
                    wj2 = -w * oy
                    a00 += w
                    a02 += wj2
                    a22 += wj2 * -oy
                    g0 += w * res
                    g2 += wj2 * res
                    continue
                if code == HORIZONTAL:
                    res = -(y + oy - p)
                    wj2 = w * ox
                    a11 += w
                    a12 += wj2
                    a22 += wj2 * ox
                    g1 += w * res
                    g2 += wj2 * res
                    continue
                vx, vy = x + ox - p, y + oy - q
                n = math.hypot(vx, vy) or 1e-9
                j0, j1 = vx / n, vy / n
                j2 = -j0 * oy + j1 * ox
                res = -(n - r)
            else:  # a landmark: its bearing, and for a mark its distance
                dx, dy = p - x, q - y
                r2 = dx * dx + dy * dy
                dist = sqrt(r2)
                if dist < 1e-6:
                    continue
                j0, j1 = dy / r2, -dx / r2  # j2 = -1
                res = -wrap_angle(atan2(dy, dx) - t - b)
                a00 += w * j0 * j0
                a01 += w * j0 * j1
                a02 -= w * j0
                a11 += w * j1 * j1
                a12 -= w * j1
                a22 += w
                g0 += w * j0 * res
                g1 += w * j1 * res
                g2 -= w * res
                if code == BEARING:
                    continue
                w = r  # the distance: j = (-dx, -dy, 0) / dist
                j0, j1 = -dx / dist, -dy / dist
                res = -(dist - d)
                a00 += w * j0 * j0
                a01 += w * j0 * j1
                a11 += w * j1 * j1
                g0 += w * j0 * res
                g1 += w * j1 * res
                continue
            a00 += w * j0 * j0
            a01 += w * j0 * j1
            a02 += w * j0 * j2
            a11 += w * j1 * j1
            a12 += w * j1 * j2
            a22 += w * j2 * j2
            g0 += w * j0 * res
            g1 += w * j1 * res
            g2 += w * j2 * res
        step = _solve3(a00, a01, a02, a11, a12, a22, g0, g1, g2)
        if step is None:
            break
        x, y, t = x + step[0], y + step[1], t + step[2]
    # stay inside the box (the box is what the constraints guarantee)
    x = min(max(x, box[0]), box[1])
    y = min(max(y, box[2]), box[3])
    t0, t1 = box[4], box[5]
    tt = t0 + (t - t0) % (2 * math.pi)
    if tt > t1:
        tt = t1 if tt - t1 < t0 + 2 * math.pi - tt else t0
    return x, y, wrap_angle(tt)


def _terms(
    pose: tuple[float, float, float],
    box: Box,
    observations: list[Observation],
    lines: Lines,
    circles: Circles,
    gate: float,
    grid: LineGrid | None,
) -> list[Term]:
    """The observations as least-squares terms; each line point matched, seen from ``pose``,
    to its nearest line near the box, or left out when even that is farther than ``gate`` + 3
    sigma."""
    x, y, t = pose
    farthest = max((o[1] for o in observations if o[0] == "line"), default=0.0)
    margin = gate + 0.5  # beyond the farthest point seen: the box's neighbourhood
    near: tuple[Lines, Circles] | None = None
    terms: list[Term] = []
    for kind, d, b, sd, sb, lx, ly in observations:
        if kind != "line":
            code = MARK if kind == "mark" else BEARING
            terms.append((code, d, b, 1.0 / (sb * sb), lx, ly, 1.0 / (sd * sd)))
            continue
        qx, qy = x + d * math.cos(t + b), y + d * math.sin(t + b)
        var = sd * sd + (d * sb) ** 2
        hit = grid.nearest(qx, qy) if grid is not None else None
        if hit is None or hit[0] > margin - 1e-6:  # not for certain a line near the box
            if near is None:
                near = _near_box(box, farthest + margin, lines, circles)
            hit = scan(qx, qy, *near)
        term = hit[1]
        if term is None or term[1] > gate + 3.0 * math.sqrt(var):
            continue
        code, _, p, q, r = term
        terms.append((code, d, b, 1.0 / var, p, q, r))
    return terms


def _solve3(
    a00: float,
    a01: float,
    a02: float,
    a11: float,
    a12: float,
    a22: float,
    g0: float,
    g1: float,
    g2: float,
) -> tuple[float, float, float] | None:
    """Solve the symmetric 3x3 system a * d = g (Cramer's rule)."""
    m0 = a11 * a22 - a12 * a12
    m1 = a01 * a22 - a12 * a02
    m2 = a01 * a12 - a11 * a02
    det = a00 * m0 - a01 * m1 + a02 * m2
    if abs(det) < 1e-18:
        return None
    h1 = g1 * a22 - a12 * g2
    h2 = g1 * a12 - a11 * g2
    d0 = g0 * m0 - a01 * h1 + a02 * h2
    d1 = a00 * h1 - g0 * m1 + a02 * (a01 * g2 - g1 * a02)
    d2 = a00 * (a11 * g2 - g1 * a12) - a01 * (a01 * g2 - g1 * a02) + g0 * m2
    return d0 / det, d1 / det, d2 / det


def _near_box(box: Box, reach: float, lines: Lines, circles: Circles) -> tuple[Lines, Circles]:
    """The lines a point seen at most ``reach`` away from somewhere in the box can lie on."""
    x0, x1, y0, y1 = box[0] - reach, box[1] + reach, box[2] - reach, box[3] + reach
    near = tuple(
        ln
        for ln in lines
        if (
            (x0 <= ln[1] <= x1 and ln[2] <= y1 and ln[3] >= y0)
            if ln[0]
            else (y0 <= ln[1] <= y1 and ln[2] <= x1 and ln[3] >= x0)
        )
    )
    round_ = tuple(
        c for c in circles if c[0] - c[2] <= x1 and c[0] + c[2] >= x0 and c[1] - c[2] <= y1
        and c[1] + c[2] >= y0
    )  # fmt: skip
    return near, round_
