"""Where the ball, landmarks and robots appear in the image: boxes from two points each.

An object is known by the camera coordinates of its lowest and highest coloured points on its
axis and its half width; the ball is a sphere seen as a circle: kernels of plain numbers
(``image_box``, ``box_in_view``, ``box_is_cut``, ``goal_span``) for ``view_objects``.
``farthest_first`` orders objects as a painter draws them; ``occlusion_rows`` says which
rows' occlusion hides an object (a goal's: its posts').
"""

from __future__ import annotations

import math

import numpy as np

from perception.camera import NEAR, pinhole
from perception.jit import kernel


@kernel
def image_box(
    xb: float,
    yb: float,
    zb: float,
    xt: float,
    yt: float,
    zt: float,
    half: float,
    fx: float,
    fy: float,
    cx: float,
    cy: float,
    ball: bool,
) -> tuple[float, float, float, float, float, float, float, float]:
    """``(u0, v0, u1, v1, u, v, size, depth)`` of an object whose lowest and highest points
    are (xb, yb, zb) and (xt, yt, zt) in camera coordinates, both in front of the lens."""
    depth = zb if zb < zt else zt
    if ball:  # a sphere: its centre and the box of its circle
        x, y, z = (xb + xt) / 2, (yb + yt) / 2, (zb + zt) / 2
        u, v = pinhole(fx, cx, x, z), pinhole(fy, cy, y, z)
        size = fx * half / math.sqrt(max(z * z - half * half, NEAR * NEAR))
        return u - size, v - size, u + size, v + size, u, v, size, depth
    ub, vb = pinhole(fx, cx, xb, zb), pinhole(fy, cy, yb, zb)
    ut, vt = pinhole(fx, cx, xt, zt), pinhole(fy, cy, yt, zt)
    size = fx * half / depth
    return min(ub, ut) - size, min(vb, vt), max(ub, ut) + size, max(vb, vt), ub, vb, size, depth


@kernel
def goal_span(a_u0: float, a_u1: float, b_u0: float, b_u1: float) -> tuple[float, float, float]:
    """A goal's sides and half width from its two posts' box sides."""
    u0, u1 = min(a_u0, b_u0), max(a_u1, b_u1)
    return u0, u1, (u1 - u0) / 2


@kernel
def occlusion_rows(goal_posts: np.ndarray, i: int, offset: int) -> tuple[int, int]:
    """The object rows whose occlusion decides whether row i is hidden: a goal's two posts
    (the image mode finds a goal by them, its middle may be hidden), else row i itself.
    ``goal_posts`` rows are (goal, left post, right post), ``offset`` less than object
    rows."""
    for j in range(len(goal_posts)):
        if int(goal_posts[j, 0]) + offset == i:
            return int(goal_posts[j, 1]) + offset, int(goal_posts[j, 2]) + offset
    return i, i


@kernel
def box_in_view(
    u0: float, v0: float, u1: float, v1: float, size: float, width: float, height: float
) -> bool:
    """Large enough to be seen (half a pixel) and reaching into the image."""
    return not (size < 0.5 or u1 < 0 or u0 > width or v1 < 0 or v0 > height)


@kernel
def box_is_cut(u0: float, v0: float, u1: float, v1: float, width: float, height: float) -> bool:
    """Partly outside the image."""
    return u0 < 0 or u1 > width or v0 < 0 or v1 > height


@kernel
def farthest_first(depth: np.ndarray, n: int | np.integer) -> np.ndarray:
    """The order of ``depth[:n]``'s entries by decreasing depth, ties in their order (an
    insertion sort: a frame has a dozen objects, and numba's sorts take seconds to
    compile)."""
    order = np.arange(n)
    for i in range(1, n):
        j = i
        while j > 0 and depth[order[j - 1]] < depth[order[j]]:
            order[j - 1], order[j] = order[j], order[j - 1]
            j -= 1
    return order
