"""Which ground points nearer robots hide from the camera (the fast view's occlusion).

A robot is a cylinder. A point hides behind it when the ray from the camera passes through the
cylinder before reaching the point; with the camera below the robots' tops this is, on the
ground, the wedge of the robot's tangents from the camera's foot beyond the robot.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from perception.jit import kernel
from perception.kernel_tools import set_row
from perception.visibility.camera_pose import bearing


class Shadows(NamedTuple):
    """The robots that may hide points from the camera, in the body frame."""

    occluders: np.ndarray  # (n, 2) their positions
    # (n, 8) per robot: its position, the directions of its two tangents from the camera's
    # foot, their bearings from the camera's axis (a little widened)
    wedges: np.ndarray
    by_wedge: bool  # the wedge test holds (see ``shadows``)
    h: float  # camera height
    pan: float
    radius: float  # of the robots' cylinders
    top: float  # their height


@kernel
def shadows(occluders: np.ndarray, h: float, pan: float, radius: float, top: float) -> Shadows:
    """The shadows of robots at ``occluders``. The wedge test does not hold for a camera
    above the robots' tops, whose rays may pass over them, or with a robot over the foot:
    then points are tested against every robot."""
    n = len(occluders)
    wedges = np.empty((n, 8))
    by_wedge = h < top
    for i in range(n if by_wedge else 0):
        qx, qy = occluders[i, 0], occluders[i, 1]
        dist = math.hypot(qx, qy)
        if dist <= radius:
            by_wedge = False
            break
        sw = radius / dist
        cw = math.sqrt(1.0 - sw * sw)
        ux, uy = qx / dist, qy / dist
        axis, half = bearing(qx, qy, pan), math.asin(sw) + 1e-6
        set_row(wedges, i, (qx, qy, ux * cw + uy * sw, uy * cw - ux * sw,
                     ux * cw - uy * sw, uy * cw + ux * sw, axis - half, axis + half))  # fmt: skip
    return Shadows(occluders, wedges, by_wedge, h, pan, radius, top)


@kernel
def hides(
    qx: float, qy: float, x: float, y: float, z: float, dist: float, h: float, radius: float,
    top: float,
) -> bool:  # fmt: skip
    """Whether the robot at (qx, qy) hides body point (x, y, z), ``dist`` from the camera's
    foot at height h (plain numbers: a kernel called this often does not take a tuple)."""
    along = (x * qx + y * qy) / dist
    if along <= 0 or along >= dist or abs(x * qy - y * qx) / dist >= radius:
        return False
    return h + (z - h) * max(along - radius, 0.0) / dist < top  # not passing over


@kernel
def hidden_by(
    robots: np.ndarray, x: float, y: float, z: float, h: float, radius: float, top: float
) -> bool:
    """Whether body point (x, y, z) hides behind one of ``robots`` (body x, y in the first
    two columns), cylinders of ``radius`` and height ``top``, from a camera at height h. The
    one occlusion test of the package."""
    dist = math.sqrt(x * x + y * y)  # (hypot costs three times as much)
    if dist < 1e-9:
        return False
    for i in range(len(robots)):
        if hides(robots[i, 0], robots[i, 1], x, y, z, dist, h, radius, top):
            return True
    return False


@kernel
def hidden(sh: Shadows, x: float, y: float, z: float) -> bool:
    """Whether body point (x, y, z) hides behind a nearer robot's cylinder."""
    return hidden_by(sh.occluders, x, y, z, sh.h, sh.radius, sh.top)


@kernel
def shadowed(sh: Shadows, x: float, y: float) -> bool:
    """``hidden`` for a ground point, by the robots whose shadow's bearings hold it."""
    if not sh.by_wedge:
        return hidden(sh, x, y, 0.0)
    dist = math.sqrt(x * x + y * y)  # (hypot costs three times as much)
    if dist < 1e-9:
        return False
    w = sh.wedges
    at = math.nan  # the point's bearing, computed only for a robot that would hide it
    for i in range(len(w)):
        if hides(w[i, 0], w[i, 1], x, y, 0.0, dist, sh.h, sh.radius, sh.top):
            if math.isnan(at):
                at = bearing(x, y, sh.pan)
            if w[i, 6] <= at <= w[i, 7]:
                return True
    return False


@kernel
def unshadowed(
    sh: Shadows,
    ts: np.ndarray,
    n: int,
    t0: float,
    t1: float,
    x0: float,
    y0: float,
    dx: float,
    dy: float,
) -> int:
    """Keep in ``ts[:n]`` (in order) the parameters t of points x0 + t dx (body frame, on the
    ground, t0 <= t <= t1) no robot hides; returns how many.

    A robot at q hides the ground points p seen past it: those in the wedge of its
    tangents from the camera's foot, |p x q| < r |p| with p . q > 0, and beyond it,
    p . q < |p|^2. Along the line the wedge is an interval of t and the second condition
    a quadratic, so each robot hides at most two intervals.
    """
    if not sh.by_wedge:
        kept = 0
        for i in range(n):
            if not hidden(sh, x0 + ts[i] * dx, y0 + ts[i] * dy, 0.0):
                ts[kept] = ts[i]
                kept += 1
        return kept
    # only robots whose shadow's bearings meet the bearings of this part of the line
    a0 = bearing(x0 + t0 * dx, y0 + t0 * dy, sh.pan)
    a1 = bearing(x0 + t1 * dx, y0 + t1 * dy, sh.pan)
    left, right = (a0, a1) if a0 < a1 else (a1, a0)
    first, last = math.inf, -math.inf
    for i in range(n):
        first, last = min(first, ts[i]), max(last, ts[i])
    w = sh.wedges
    for i in range(len(w)):
        if w[i, 7] < left or w[i, 6] > right:
            continue
        qx, qy, e1x, e1y, e2x, e2y = w[i, 0], w[i, 1], w[i, 2], w[i, 3], w[i, 4], w[i, 5]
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
            n = _cut(ts, n, lo, hi, first, last)
            continue
        root = math.sqrt(disc)
        r1, r2 = (-qb - root) / (2 * qa), (-qb + root) / (2 * qa)
        n = _cut(ts, n, lo, min(hi, r1), first, last)
        n = _cut(ts, n, max(lo, r2), hi, first, last)
    return n


@kernel
def _cut(ts: np.ndarray, n: int, a: float, b: float, first: float, last: float) -> int:
    """Drop from ``ts[:n]`` (all within [first, last]) the values strictly between a and b,
    in place; returns the count."""
    if a >= b or a >= last or b <= first:
        return n  # none between
    kept = 0
    for i in range(n):
        if not a < ts[i] < b:
            ts[kept] = ts[i]
            kept += 1
    return kept
