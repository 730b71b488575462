"""The ball: the largest orange blob, its outline fitted by a circle.

Outline points are the ends of the blob's runs on each scan line plus the left and right
ends of a full-resolution row through its middle; points on the image border are dropped
(the ball may be cut). Distance comes two ways: from the apparent radius and from the
camera geometry (the centre's ray meeting the plane at ball-radius height); the percept's
distance weighs both by their expected errors.
"""

from __future__ import annotations

import math

from perception.colors import ColorClass
from perception.detect.context import VisionContext
from perception.percepts import BallPercept

CENTRE_PX_ERROR = 0.4  # expected error of the fitted centre, pixels
RADIUS_PX_ERROR = 0.5
_ORANGE = int(ColorClass.ORANGE)


def detect_ball(ctx: VisionContext) -> BallPercept | None:
    found = [b for b in ctx.blobs_of(ColorClass.ORANGE) if b.area >= 2]
    if not found:
        return None
    blob = found[0]
    lines, first, last = blob.lines, blob.first, blob.last
    k = ctx.camera.intrinsics
    # plain Python over the blob's few scan lines (cheaper than small array calls)
    columns, rows = ctx.lines.pixels(lines, first)
    u = [c + 0.5 for c in columns]
    top = [float(r) for r in rows]
    bottom = [r + 1.0 for r in ctx.lines.pixels(lines, last)[1]]
    pts = [(ui, ti) for ui, ti in zip(u, top, strict=True) if ti > 0]
    pts += [(ui, bi) for ui, bi in zip(u, bottom, strict=True) if bi < k.height]
    # a full-resolution row through the middle for the left and right ends
    mid = int((min(top) + max(bottom)) / 2)
    step = ctx.lines.step
    u0, u1 = int(min(u) - step - 1), int(max(u) + step + 1)
    row = ctx.row_classes(mid, u0, u1)
    if _ORANGE in row:
        first_hit = row.index(_ORANGE) + max(u0, 0)
        last_hit = len(row) - 1 - row[::-1].index(_ORANGE) + max(u0, 0)
        if first_hit > 0:
            pts.append((float(first_hit), mid + 0.5))
        if last_hit < k.width - 1:
            pts.append((last_hit + 1.0, mid + 0.5))
    circle = _fit_circle(pts) if len(pts) >= 3 else None
    if circle is None:  # too little outline: a box around the blob
        cu, cv = (min(u) + max(u)) / 2, (min(top) + max(bottom)) / 2
        radius = max((max(bottom) - min(top)) / 2, step / 2)
    else:
        cu, cv, radius = circle
    return ball_percept(ctx, cu, cv, radius)


def ball_percept(ctx: VisionContext, cu: float, cv: float, radius: float) -> BallPercept | None:
    cam, r = ctx.camera, ctx.field.ball_radius
    ray = cam.ray_point(cu, cv)
    norm = math.sqrt(ray[0] ** 2 + ray[1] ** 2 + ray[2] ** 2)
    ray = (ray[0] / norm, ray[1] / norm, ray[2] / norm)
    bearing = math.atan2(ray[1], ray[0])
    f = (cam.intrinsics.fx + cam.intrinsics.fy) / 2
    drop = cam.height - r
    # from the size: the angular radius gives the distance to the centre
    alpha = math.atan2(max(radius, 0.3), f)
    centre = r / math.sin(alpha)
    by_size = math.sqrt(max(centre * centre - drop * drop, 0.0))
    # from the geometry: the centre's ray meets the plane z = r
    by_geometry = None
    if ray[2] < -1e-6:
        t = -drop / ray[2]
        by_geometry = math.hypot(ray[0] * t, ray[1] * t)
    if by_geometry is None:
        return BallPercept(by_size, bearing, by_size, None)
    sigma_size = centre * centre / r * RADIUS_PX_ERROR / f
    sigma_geo = (by_geometry**2 + drop * drop) / max(drop, 1e-3) * CENTRE_PX_ERROR / f
    w_size, w_geo = 1 / sigma_size**2, 1 / sigma_geo**2
    distance = (w_size * by_size + w_geo * by_geometry) / (w_size + w_geo)
    return BallPercept(distance, bearing, by_size, by_geometry)


def _fit_circle(pts: list[tuple[float, float]]) -> tuple[float, float, float] | None:
    """Algebraic least-squares circle through outline points (u, v): the normal equations
    of 2 u a + 2 v b + c = u^2 + v^2, solved by Cramer's rule in plain floats."""
    n = float(len(pts))
    sx = sy = sxx = syy = sxy = rx = ry = r1 = 0.0
    for x, y in pts:
        q = x * x + y * y
        sx += x
        sy += y
        sxx += x * x
        syy += y * y
        sxy += x * y
        rx += q * x
        ry += q * y
        r1 += q
    # rows (2x, 2y, 1) . (a, b, c): A^T A and A^T r with the factors of two folded in
    m = ((4 * sxx, 4 * sxy, 2 * sx), (4 * sxy, 4 * syy, 2 * sy), (2 * sx, 2 * sy, n))
    r = (2 * rx, 2 * ry, r1)
    det = _det3(m)
    if abs(det) < 1e-12 * max(1.0, abs(m[0][0] * m[1][1] * m[2][2])):
        return None
    cu = _det3(tuple((r[i], m[i][1], m[i][2]) for i in range(3))) / det
    cv = _det3(tuple((m[i][0], r[i], m[i][2]) for i in range(3))) / det
    c = _det3(tuple((m[i][0], m[i][1], r[i]) for i in range(3))) / det
    r2 = c + cu * cu + cv * cv
    if not math.isfinite(r2) or r2 <= 0:
        return None
    return cu, cv, math.sqrt(r2)


def _det3(m: tuple[tuple[float, float, float], ...]) -> float:
    (a, b, c), (d, e, f), (g, h, i) = m
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
