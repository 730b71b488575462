"""The ball: the largest orange blob, its outline fitted by a circle.

Outline points are the ends of the blob's runs on each scan line plus the left and right
ends of a full-resolution row through its middle; points on the image border are dropped
(the ball may be cut). Distance comes two ways: from the apparent radius and from the
camera geometry (the centre's ray meeting the plane at ball-radius height); the percept's
distance weighs both by their expected errors.
"""

from __future__ import annotations

import math

import numpy as np

from perception.image.colors import ColorClass
from perception.image.colortable import cell_class
from perception.image.detect.context import VisionContext
from perception.jit import kernel
from perception.percepts import BallPercept

CENTRE_PX_ERROR = 0.4  # expected error of the fitted centre, pixels
RADIUS_PX_ERROR = 0.5
_ORANGE = int(ColorClass.ORANGE)


def detect_ball(ctx: VisionContext) -> BallPercept | None:
    found = [b for b in ctx.blobs_of(ColorClass.ORANGE) if b.area >= 2]
    if not found:
        return None
    blob = found[0]
    columns, rows = ctx.lines.pixels(blob.lines, blob.first)
    bottoms = ctx.lines.pixels(blob.lines, blob.last)[1]
    cu, cv, radius = _ball_circle(
        ctx.table.flat, ctx.pixels, ctx.image.shape[1], ctx.image.shape[0],
        np.array(columns, np.float64), np.array(rows, np.float64),
        np.array(bottoms, np.float64), ctx.lines.step,
    )  # fmt: skip
    return ball_percept(ctx, cu, cv, radius)


@kernel
def _ball_circle(
    cells: np.ndarray,
    image: np.ndarray,
    width: int,
    height: int,
    columns: np.ndarray,
    rows: np.ndarray,
    bottom_rows: np.ndarray,
    step: int,
) -> tuple[float, float, float]:
    """The ball's image circle (centre u, v and radius) from the blob's first and last
    sample on each of its scan lines (``columns``, ``rows`` and ``bottom_rows``)."""
    n = columns.size
    pu = np.empty(2 * n + 2)
    pv = np.empty(2 * n + 2)
    k = 0
    for i in range(n):  # the tops, then the bottoms, that are not on the image border
        if rows[i] > 0:
            pu[k], pv[k] = columns[i] + 0.5, rows[i]
            k += 1
    for i in range(n):
        if bottom_rows[i] + 1.0 < height:
            pu[k], pv[k] = columns[i] + 0.5, bottom_rows[i] + 1.0
            k += 1
    u_min, u_max = columns.min() + 0.5, columns.max() + 0.5
    v_min, v_max = rows.min(), bottom_rows.max() + 1.0
    # a full-resolution row through the middle for the left and right ends
    mid = int((v_min + v_max) / 2)
    u0, u1 = max(int(u_min - step - 1), 0), min(int(u_max + step + 1), width)
    row = min(max(mid, 0), height - 1) * width
    first_hit = last_hit = -1
    for u in range(u0, u1):
        if cell_class(cells, image, row + u) == _ORANGE:
            last_hit = u
            if first_hit < 0:
                first_hit = u
    if first_hit > 0:
        pu[k], pv[k] = float(first_hit), mid + 0.5
        k += 1
    if 0 <= last_hit < width - 1:
        pu[k], pv[k] = last_hit + 1.0, mid + 0.5
        k += 1
    if k >= 3:
        ok, cu, cv, radius = _fit_circle(pu[:k], pv[:k])
        if ok:
            return cu, cv, radius
    # too little outline: a box around the blob
    return (u_min + u_max) / 2, (v_min + v_max) / 2, max((v_max - v_min) / 2, step / 2)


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


@kernel
def _fit_circle(us: np.ndarray, vs: np.ndarray) -> tuple[bool, float, float, float]:
    """Algebraic least-squares circle through outline points (u, v): the normal equations
    of 2 u a + 2 v b + c = u^2 + v^2, solved by Cramer's rule; whether there is one."""
    n = float(us.size)
    sx = sy = sxx = syy = sxy = rx = ry = sq = 0.0
    for i in range(us.size):
        x, y = us[i], vs[i]
        q = x * x + y * y
        sx += x
        sy += y
        sxx += x * x
        syy += y * y
        sxy += x * y
        rx += q * x
        ry += q * y
        sq += q
    # rows (2x, 2y, 1) . (a, b, c): A^T A and A^T r with the factors of two folded in
    m00, m01, m02 = 4 * sxx, 4 * sxy, 2 * sx
    m10, m11, m12 = 4 * sxy, 4 * syy, 2 * sy
    m20, m21, m22 = 2 * sx, 2 * sy, n
    b0, b1, b2 = 2 * rx, 2 * ry, sq
    det = _det3(m00, m01, m02, m10, m11, m12, m20, m21, m22)
    if abs(det) < 1e-12 * max(1.0, abs(m00 * m11 * m22)):
        return False, 0.0, 0.0, 0.0
    cu = _det3(b0, m01, m02, b1, m11, m12, b2, m21, m22) / det
    cv = _det3(m00, b0, m02, m10, b1, m12, m20, b2, m22) / det
    c = _det3(m00, m01, b0, m10, m11, b1, m20, m21, b2) / det
    r2 = c + cu * cu + cv * cv
    if not np.isfinite(r2) or r2 <= 0:
        return False, 0.0, 0.0, 0.0
    return True, cu, cv, math.sqrt(r2)


@kernel
def _det3(
    a: float, b: float, c: float, d: float, e: float, f: float, g: float, h: float, i: float
) -> float:
    """The determinant of the 3 x 3 matrix of rows (a, b, c), (d, e, f), (g, h, i)."""
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
