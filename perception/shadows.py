"""Which ground points nearer robots hide from the camera (the fast view's occlusion).

A robot is a cylinder. A point hides behind it when the ray from the camera passes through the
cylinder before reaching the point; with the camera below the robots' tops this is, on the
ground, the wedge of the robot's tangents from the camera's foot beyond the robot.
"""

from __future__ import annotations

import math

from perception.scene import RobotLook
from perception.view_frame import ViewFrame, Wedge, bearing


def hidden(fr: ViewFrame, look: RobotLook, x: float, y: float, z: float) -> bool:
    """Whether body point (x, y, z) hides behind a nearer robot's cylinder."""
    dist = math.hypot(x, y)
    if dist < 1e-9:
        return False
    rad, h, top = look.radius, fr.h, look.height
    for qx, qy in fr.occluders:
        along = (x * qx + y * qy) / dist
        if along <= 0 or along >= dist or abs(x * qy - y * qx) / dist >= rad:
            continue
        if h + (z - h) * max(along - rad, 0.0) / dist < top:  # not passing over it
            return True
    return False


def wedges(
    robots: list[tuple[float, float]], h: float, pan: float, look: RobotLook
) -> list[Wedge] | None:
    """Each robot's position, the two tangents from the camera's foot to its cylinder and
    their bearings from the camera's axis, a little widened (None where the interval test
    does not hold: a camera above the robots' tops, whose rays may pass over them, or a
    robot over the foot)."""
    rad = look.radius
    if h >= look.height:
        return None
    out = []
    for qx, qy in robots:
        dist = math.hypot(qx, qy)
        if dist <= rad:
            return None
        sw = rad / dist
        cw = math.sqrt(1.0 - sw * sw)
        ux, uy = qx / dist, qy / dist
        axis, half = bearing(qx, qy, pan), math.asin(sw) + 1e-6
        e1 = (ux * cw + uy * sw, uy * cw - ux * sw)
        e2 = (ux * cw - uy * sw, uy * cw + ux * sw)
        out.append((qx, qy, *e1, *e2, axis - half, axis + half))
    return out


def shadowed(fr: ViewFrame, look: RobotLook, x: float, y: float) -> bool:
    """``hidden`` for a ground point, trying only robots whose shadow's bearings hold it."""
    if fr.wedges is None:
        return hidden(fr, look, x, y, 0.0)
    at = bearing(x, y, fr.pan)
    near = [w[:2] for w in fr.wedges if w[6] <= at <= w[7]]
    return bool(near) and hidden(fr._replace(occluders=near), look, x, y, 0.0)


def unshadowed(
    fr: ViewFrame,
    look: RobotLook,
    ts: list[float],
    t0: float,
    t1: float,
    x0: float,
    y0: float,
    dx: float,
    dy: float,
) -> list[float]:
    """The parameters t of points x0 + t dx (body frame, on the ground) no robot hides.

    A robot at q hides the ground points p seen past it: those in the wedge of its
    tangents from the camera's foot, |p x q| < r |p| with p . q > 0, and beyond it,
    p . q < |p|^2. Along the line the wedge is an interval of t and the second condition
    a quadratic, so each robot hides at most two intervals.
    """
    if fr.wedges is None:
        return [t for t in ts if not hidden(fr, look, x0 + t * dx, y0 + t * dy, 0.0)]
    # only robots whose shadow's bearings meet the bearings of this part of the line
    a0 = bearing(x0 + t0 * dx, y0 + t0 * dy, fr.pan)
    a1 = bearing(x0 + t1 * dx, y0 + t1 * dy, fr.pan)
    left, right = (a0, a1) if a0 < a1 else (a1, a0)
    shadows: list[tuple[float, float]] = []
    for qx, qy, e1x, e1y, e2x, e2y, b0, b1 in fr.wedges:
        if b1 < left or b0 > right:
            continue
        # inside both tangents: cross(e1, p) > 0 and cross(p, e2) > 0, linear in t
        lo, hi = -math.inf, math.inf
        for c0, c1 in ((e1x * y0 - e1y * x0, e1x * dy - e1y * dx),
                       (e2y * x0 - e2x * y0, e2y * dx - e2x * dy)):  # fmt: skip
            if c1 == 0.0:
                if c0 <= 0:
                    lo, hi = 1.0, 0.0
            elif c1 > 0:
                lo = max(lo, -c0 / c1)
            else:
                hi = min(hi, -c0 / c1)
        if lo >= hi:
            continue
        # beyond the robot: |p|^2 - p . q > 0, a quadratic A t^2 + B t + C
        qa = dx * dx + dy * dy
        qb = 2 * (x0 * dx + y0 * dy) - (dx * qx + dy * qy)
        qc = x0 * x0 + y0 * y0 - (x0 * qx + y0 * qy)
        disc = qb * qb - 4 * qa * qc
        if disc <= 0:
            shadows.append((lo, hi))
            continue
        root = math.sqrt(disc)
        r1, r2 = (-qb - root) / (2 * qa), (-qb + root) / (2 * qa)
        shadows += [(lo, min(hi, r1)), (max(lo, r2), hi)]
    lo, hi = min(ts), max(ts)
    for a, b in shadows:
        if a < hi and b > lo:  # a shadow over some of the points
            ts = [t for t in ts if not a < t < b]
    return ts
