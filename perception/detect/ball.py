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

from perception.colors import ColorClass
from perception.detect.context import VisionContext
from perception.percepts import BallPercept

CENTRE_PX_ERROR = 0.4  # expected error of the fitted centre, pixels
RADIUS_PX_ERROR = 0.5


def detect_ball(ctx: VisionContext) -> BallPercept | None:
    found = [b for b in ctx.blobs_of(ColorClass.ORANGE) if b.area >= 2]
    if not found:
        return None
    blob = found[0]
    lines, first, last = blob.per_line()
    k = ctx.camera.intrinsics
    u = ctx.lines.u[lines, first] + 0.5
    top = ctx.lines.v[lines, first].astype(float)
    bottom = ctx.lines.v[lines, last] + 1.0
    pts = [(u[i], top[i]) for i in range(len(u)) if top[i] > 0]
    pts += [(u[i], bottom[i]) for i in range(len(u)) if bottom[i] < k.height]
    # a full-resolution row through the middle for the left and right ends
    mid = int((top.min() + bottom.max()) / 2)
    step = ctx.lines.step
    u0, u1 = int(u.min() - step - 1), int(u.max() + step + 1)
    row = ctx.row_classes(mid, u0, u1) == ColorClass.ORANGE
    if row.any():
        hit = np.nonzero(row)[0] + max(u0, 0)
        if hit[0] > 0:
            pts.append((float(hit[0]), mid + 0.5))
        if hit[-1] < k.width - 1:
            pts.append((hit[-1] + 1.0, mid + 0.5))
    circle = _fit_circle(np.array(pts)) if len(pts) >= 3 else None
    if circle is None:  # too little outline: a box around the blob
        cu, cv = (u.min() + u.max()) / 2, (top.min() + bottom.max()) / 2
        radius = max((bottom.max() - top.min()) / 2, step / 2)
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


def _fit_circle(pts: np.ndarray) -> tuple[float, float, float] | None:
    """Algebraic least-squares circle through outline points (u, v)."""
    x, y = pts[:, 0], pts[:, 1]
    a = np.column_stack([2 * x, 2 * y, np.ones(len(x))])
    try:
        sol = np.linalg.solve(a.T @ a, a.T @ (x * x + y * y))
    except np.linalg.LinAlgError:
        return None
    cu, cv, c = sol
    r2 = c + cu * cu + cv * cv
    if not np.isfinite(r2) or r2 <= 0:
        return None
    return float(cu), float(cv), math.sqrt(r2)
