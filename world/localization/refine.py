"""A point estimate inside the MCI box: a few Gauss-Newton steps on this tick's percepts.

The box is conservative, so its centre is a coarse estimate. Starting from the previous
estimate moved by odometry (a prior with its own weight), line points are matched to the nearest
field line and landmarks give bearing and distance residuals; the result is kept inside the box.
"""

from __future__ import annotations

import math

from world.localization.angles import wrap
from world.localization.box import Box

# (kind, distance, bearing, sigma_d, sigma_b, x, y): kind "line" (a line point; x, y unused),
# "mark" (a landmark at x, y with distance and bearing) or "bearing" (a landmark, bearing only)
Observation = tuple[str, float, float, float, float, float, float]
# straight lines as (vertical?, coordinate, lo, hi); circles as (cx, cy, r)
Lines = tuple[tuple[bool, float, float, float], ...]
Circles = tuple[tuple[float, float, float], ...]


def _solve3(a: list[list[float]], g: list[float]) -> tuple[float, float, float] | None:
    """Solve the symmetric 3x3 system a * d = g (Cramer's rule)."""
    (a00, a01, a02), (_, a11, a12), (_, _, a22) = a
    det = (
        a00 * (a11 * a22 - a12 * a12)
        - a01 * (a01 * a22 - a12 * a02)
        + a02 * (a01 * a12 - a11 * a02)
    )
    if abs(det) < 1e-18:
        return None
    g0, g1, g2 = g
    d0 = g0 * (a11 * a22 - a12 * a12) - a01 * (g1 * a22 - a12 * g2) + a02 * (g1 * a12 - a11 * g2)
    d1 = a00 * (g1 * a22 - a12 * g2) - g0 * (a01 * a22 - a12 * a02) + a02 * (a01 * g2 - g1 * a02)
    d2 = a00 * (a11 * g2 - g1 * a12) - a01 * (a01 * g2 - g1 * a02) + g0 * (a01 * a12 - a11 * a02)
    return d0 / det, d1 / det, d2 / det


def refine(
    prior: tuple[float, float, float],
    prior_sigma: tuple[float, float],
    box: Box,
    observations: list[Observation],
    lines: Lines,
    circles: Circles,
    iterations: int = 2,
    gate: float = 0.15,
) -> tuple[float, float, float]:
    """The pose that best explains ``observations`` near ``prior`` (weighted least squares),
    clamped into ``box``. A line point farther than ``gate`` (plus 3 sigma) from every line
    is left out."""
    x, y, t = prior
    sp, st = prior_sigma
    reach = max((o[1] for o in observations if o[0] == "line"), default=0.0) + gate + 0.5
    lines, circles = _near_box(box, reach, lines, circles)
    wp, wt = 1.0 / (sp * sp), 1.0 / (st * st)
    matched: dict[int, tuple] = {}  # observation -> its line, chosen in the first step
    for step_no in range(iterations):
        # normal equations with the prior
        a = [[wp, 0.0, 0.0], [0.0, wp, 0.0], [0.0, 0.0, wt]]
        a0, a1, a2 = a
        g = [wp * (prior[0] - x), wp * (prior[1] - y), wt * wrap(prior[2] - t)]
        for i, (kind, d, b, sd, sb, lx, ly) in enumerate(observations):
            if kind == "line":
                c, s = math.cos(t + b), math.sin(t + b)
                qx, qy = x + d * c, y + d * s
                if step_no == 0:
                    var = sd * sd + (d * sb) ** 2
                    line = _nearest_line(qx, qy, lines, circles)
                    if (
                        line is None
                        or _residual(line, qx, qy, 0.0, 0.0)[0] ** 2
                        > (gate + 3.0 * math.sqrt(var)) ** 2
                    ):
                        continue
                    matched[i] = (line, 1.0 / var)
                elif i not in matched:
                    continue
                line, w = matched[i]
                res, (j0, j1, j2) = _residual(line, qx, qy, d * c, d * s)
                r = -res
                a0[0] += w * j0 * j0
                a0[1] += w * j0 * j1
                a0[2] += w * j0 * j2
                a1[1] += w * j1 * j1
                a1[2] += w * j1 * j2
                a2[2] += w * j2 * j2
                g[0] += w * j0 * r
                g[1] += w * j1 * r
                g[2] += w * j2 * r
            else:
                dx, dy = lx - x, ly - y
                r2 = dx * dx + dy * dy
                r = math.sqrt(r2)
                if r < 1e-6:
                    continue
                res_b = wrap(math.atan2(dy, dx) - t - b)
                _accumulate(a, g, (dy / r2, -dx / r2, -1.0), -res_b, 1.0 / (sb * sb))
                if kind == "mark":
                    _accumulate(a, g, (-dx / r, -dy / r, 0.0), -(r - d), 1.0 / (sd * sd))
        step = _solve3(a, g)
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
    return x, y, wrap(tt)


def _accumulate(
    a: list[list[float]], g: list[float], j: tuple[float, float, float], r: float, w: float
) -> None:
    """Add w * j^T j to a and w * j^T r to g (upper triangle of a is what _solve3 reads)."""
    j0, j1, j2 = j
    a[0][0] += w * j0 * j0
    a[0][1] += w * j0 * j1
    a[0][2] += w * j0 * j2
    a[1][1] += w * j1 * j1
    a[1][2] += w * j1 * j2
    a[2][2] += w * j2 * j2
    g[0] += w * j0 * r
    g[1] += w * j1 * r
    g[2] += w * j2 * r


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


def _nearest_line(qx: float, qy: float, lines: Lines, circles: Circles) -> tuple | None:
    """The field line (straight ("v"/"h", coordinate) or ("c", cx, cy, r)) nearest the point."""
    best, found = math.inf, None
    for vertical, c, lo, hi in lines:
        along, off = (qy, qx - c) if vertical else (qx, qy - c)
        gap = lo - along if along < lo else (along - hi if along > hi else 0.0)
        dist = abs(off) + gap
        if dist < best:
            best, found = dist, ("v" if vertical else "h", c)
    for cx, cy, r in circles:
        dist = abs(math.hypot(qx - cx, qy - cy) - r)
        if dist < best:
            best, found = dist, ("c", cx, cy, r)
    return found


def _residual(
    line: tuple, qx: float, qy: float, ox: float, oy: float
) -> tuple[float, tuple[float, float, float]]:
    """Signed distance of the seen point from ``line`` and its Jacobian (d/dx, d/dy,
    d/dtheta); (ox, oy) is the point's offset from the robot in the field frame."""
    if line[0] == "v":
        return qx - line[1], (1.0, 0.0, -oy)
    if line[0] == "h":
        return qy - line[1], (0.0, 1.0, ox)
    _, cx, cy, r = line
    vx, vy = qx - cx, qy - cy
    n = math.hypot(vx, vy) or 1e-9
    ux, uy = vx / n, vy / n
    return n - r, (ux, uy, -ux * oy + uy * ox)
