"""Where the ball, landmarks and robots appear in the image: boxes from two points each.

An object is known by the camera coordinates of its lowest and highest coloured points on its
axis and its half width; the ball is a sphere seen as a circle. Shared by ``Scene`` (which the
renderer draws) and the geometric mode's ``FastView``, so both see the same boxes.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from perception.camera import NEAR, CameraIntrinsics

Vec = tuple[float, float, float]
Box = tuple[float, float, float, float]  # u0, v0, u1, v1


class ObjectImage(NamedTuple):
    box: Box
    u: float  # the reference point: the ball's centre, else the image of the lowest point
    v: float
    size: float  # apparent half width, pixels
    depth: float  # the nearer of the two points' depths


def object_image(
    bottom: Vec, top: Vec, half: float, k: CameraIntrinsics, ball: bool = False
) -> ObjectImage | None:
    """The image of one object, or None when part of it is behind the near plane."""
    (xb, yb, zb), (xt, yt, zt) = bottom, top
    if zb <= NEAR or zt <= NEAR:
        return None
    fx, fy, cx, cy = k.fx, k.fy, k.cx, k.cy
    depth = zb if zb < zt else zt
    if ball:  # a sphere: its centre and the box of its circle
        x, y, z = (xb + xt) / 2, (yb + yt) / 2, (zb + zt) / 2
        u, v = cx + fx * x / z, cy + fy * y / z
        size = fx * half / math.sqrt(max(z * z - half * half, NEAR * NEAR))
        return ObjectImage((u - size, v - size, u + size, v + size), u, v, size, depth)
    ub, vb = cx + fx * xb / zb, cy + fy * yb / zb
    ut, vt = cx + fx * xt / zt, cy + fy * yt / zt
    size = fx * half / depth
    box = (min(ub, ut) - size, min(vb, vt), max(ub, ut) + size, max(vb, vt))
    return ObjectImage(box, ub, vb, size, depth)


def span_goals(
    images: list[ObjectImage | None], goal_posts: tuple[tuple[int, int, int], ...], first: int
) -> None:
    """A goal spans its two posts: its box from their boxes, in place (``goal_posts`` holds
    (goal, left post, right post) landmark rows; ``first`` is the list index of landmark 0)."""
    for g, left, right in goal_posts:
        goal, a, b = images[first + g], images[first + left], images[first + right]
        if goal is None or a is None or b is None:
            images[first + g] = None
            continue
        u0, u1 = min(a.box[0], b.box[0]), max(a.box[2], b.box[2])
        box = (u0, goal.box[1], u1, goal.box[3])
        images[first + g] = goal._replace(box=box, size=(u1 - u0) / 2)


def in_view(image: ObjectImage | None, k: CameraIntrinsics) -> bool:
    """Large enough to be seen (half a pixel) and reaching into the image."""
    if image is None or image.size < 0.5:
        return False
    u0, v0, u1, v1 = image.box
    return not (u1 < 0 or u0 > k.width or v1 < 0 or v0 > k.height)


def is_cut(box: Box, k: CameraIntrinsics) -> bool:
    """Partly outside the image."""
    return box[0] < 0 or box[2] > k.width or box[1] < 0 or box[3] > k.height
