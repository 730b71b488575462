"""The fast view's ball, landmarks, robots and line crossings: which the image shows.

Objects are rows of a table: field x, y, the lowest and highest coloured heights, half width,
the height occlusion is tested at, and whether both sides must be in the image (goals, posts
and beacons: the image mode needs their edges). Row 0 is the ball, then the landmarks, then
the other robots.
"""

from __future__ import annotations

import numpy as np

from perception.camera import NEAR, pinhole
from perception.jit import kernel
from perception.kernel_tools import set_row
from perception.visibility.camera_pose import CameraPose, Lens, to_body
from perception.visibility.object_images import (
    box_in_view,
    box_is_cut,
    farthest_first,
    goal_span,
    image_box,
    occlusion_rows,
)
from perception.visibility.shadows import Shadows, hidden

CROSSING_MARGIN = 4.0  # px: a crossing nearer the border than this is not recognised

# columns of an object table row
X, Y, Z_BOTTOM, Z_TOP, HALF, MID, BOTH_SIDES = range(7)
# What the camera sees of the ball, a landmark or a robot: its row (of the object table), the
# body x, y of its foot, its image box, reference pixel (the ball's centre, else the image of
# its foot) and apparent half width, and flags: cut by the image border, hidden behind a
# nearer robot, found by its edges (both sides in the image where the image mode needs them:
# goals, posts and beacons), its foot in the image (a distance from it is sound)
SIGHTING = np.dtype(
    [
        (name, np.float64)
        for name in (
            "row",
            "x",
            "y",
            "u0",
            "v0",
            "u1",
            "v1",
            "u",
            "v",
            "size",
            "cut",
            "hidden",
            "edges_seen",
            "foot_in_image",
        )  # fmt: skip
    ]
)


@kernel
def visible_objects(
    fr: CameraPose, k: Lens, sh: Shadows, items: np.ndarray, goal_posts: np.ndarray,
    out: np.ndarray,
) -> int:  # fmt: skip
    """Write into ``out`` (``SIGHTING`` records) the objects of ``items`` in front of the
    camera that reach into the image, farthest first (the order a painter draws them), each
    flagged hidden when behind a robot of ``sh``; returns how many. ``goal_posts`` rows are
    (goal, left post, right post) item rows (as floats: it travels in a float table)."""
    n = len(items)
    boxes = np.full((n, 8), np.nan)  # u0, v0, u1, v1, u, v, size, depth; nan: not imaged
    ax, dx, gx = fr.axes[0], fr.axes[1], fr.axes[2]
    h = fr.h
    for i in range(n):
        ex, ey = items[i, X] - fr.px, items[i, Y] - fr.py
        f0 = gx[0] * ex + gx[1] * ey
        hb, ht = items[i, Z_BOTTOM] - h, items[i, Z_TOP] - h
        zcb, zct = f0 + gx[2] * hb, f0 + gx[2] * ht
        if zcb <= NEAR or zct <= NEAR:  # (partly) behind the camera: not drawn
            continue
        r0, d0 = ax[0] * ex + ax[1] * ey, dx[0] * ex + dx[1] * ey
        bottom = (r0 + ax[2] * hb, d0 + dx[2] * hb, zcb)
        top = (r0 + ax[2] * ht, d0 + dx[2] * ht, zct)
        set_row(boxes, i, image_box(*bottom, *top, items[i, HALF], k.fx, k.fy, k.cx, k.cy, i == 0))
    for j in range(len(goal_posts)):  # a goal spans its two posts
        g, left, right = int(goal_posts[j, 0]), int(goal_posts[j, 1]), int(goal_posts[j, 2])
        if np.isnan(boxes[left, 0]) or np.isnan(boxes[right, 0]):
            boxes[g] = np.nan
        elif not np.isnan(boxes[g, 0]):
            boxes[g, 0], boxes[g, 2], boxes[g, 6] = goal_span(
                boxes[left, 0], boxes[left, 2], boxes[right, 0], boxes[right, 2]
            )
    # the objects in view, then their records farthest first
    depth = np.empty(n)
    in_view = np.empty(n, dtype=np.int64)
    m = np.int64(0)  # (not a literal: see perception.kernel_tools)
    for i in range(n):
        u0, v0, u1, v1, size = boxes[i, 0], boxes[i, 1], boxes[i, 2], boxes[i, 3], boxes[i, 6]
        if np.isnan(u0) or not box_in_view(u0, v0, u1, v1, size, k.width, k.height):
            continue
        in_view[m] = i
        depth[m] = boxes[i, 7]
        m += 1
    order = farthest_first(depth, m)
    for j in range(m):
        i = in_view[order[j]]
        u0, v0, u1, v1 = boxes[i, 0], boxes[i, 1], boxes[i, 2], boxes[i, 3]
        s = out[j]
        s.row = i
        s.x, s.y = to_body(items[i, X] - fr.px, items[i, Y] - fr.py, fr.c, fr.s)
        s.u0, s.v0, s.u1, s.v1 = u0, v0, u1, v1
        s.u, s.v, s.size = boxes[i, 4], boxes[i, 5], boxes[i, 6]
        s.cut = box_is_cut(u0, v0, u1, v1, k.width, k.height)
        s.hidden = _hidden(fr, sh, items, goal_posts, i)
        s.edges_seen = not (items[i, BOTH_SIDES] and (u0 < 0 or u1 > k.width))
        s.foot_in_image = v1 <= k.height
    return m  # type: ignore[return-value]  # numba boxes the int64 count as int


@kernel
def _hidden(fr: CameraPose, sh: Shadows, items: np.ndarray, goal_posts: np.ndarray, i: int) -> bool:
    """Whether object row i hides behind a robot of ``sh`` (a goal: either of its posts)."""
    a, b = occlusion_rows(goal_posts, i, 0)
    return _hidden_row(fr, sh, items, a) or (b != a and _hidden_row(fr, sh, items, b))


@kernel
def _hidden_row(fr: CameraPose, sh: Shadows, items: np.ndarray, r: int) -> bool:
    bx, by = to_body(items[r, X] - fr.px, items[r, Y] - fr.py, fr.c, fr.s)
    return hidden(sh, bx * (1 - 1e-3), by * (1 - 1e-3), items[r, MID])


@kernel
def reaches_image(fr: CameraPose, k: Lens, qx: float, qy: float, radius: float, top: float) -> bool:
    """Whether a robot's cylinder at field (qx, qy) may cover some pixel (conservatively):
    only such a robot can hide anything the image shows."""
    ax, dx, gx = fr.axes[0], fr.axes[1], fr.axes[2]
    ex, ey = qx - fr.px, qy - fr.py
    r0, d0, f0 = ax[0] * ex + ax[1] * ey, dx[0] * ex + dx[1] * ey, gx[0] * ex + gx[1] * ey
    umin, umax, vmin, vmax = np.inf, -np.inf, np.inf, -np.inf
    for z in (-fr.h, top - fr.h):
        depth: float = f0 + gx[2] * z
        if depth <= radius + NEAR:
            return depth >= -radius  # too near to bound: kept, unless wholly behind the camera
        grow = 2 + 1.5 * max(k.fx, k.fy) * radius / (depth - radius)
        u, v = (
            pinhole(k.fx, k.cx, r0 + ax[2] * z, depth),
            pinhole(k.fy, k.cy, d0 + dx[2] * z, depth),
        )
        umin, umax = min(umin, u - grow), max(umax, u + grow)
        vmin, vmax = min(vmin, v - grow), max(vmax, v + grow)
    return umax >= 0 and umin <= k.width and vmax >= 0 and vmin <= k.height


@kernel
def visible_crossings(
    fr: CameraPose, k: Lens, sh: Shadows, crossings: np.ndarray, out: np.ndarray
) -> int:
    """Write into ``out`` the line crossings (field x, y rows) the image shows clear of its
    border and of robots: body x, y and the crossing's row; returns how many."""
    m, margin = 0, CROSSING_MARGIN
    ax, dx, gx = fr.axes[0], fr.axes[1], fr.axes[2]
    h = fr.h
    for i in range(len(crossings)):
        ex, ey = crossings[i, 0] - fr.px, crossings[i, 1] - fr.py
        z = gx[0] * ex + gx[1] * ey - gx[2] * h
        if z <= NEAR:
            continue
        u = pinhole(k.fx, k.cx, ax[0] * ex + ax[1] * ey - ax[2] * h, z)
        if u < margin or u > k.width - margin:
            continue
        v = pinhole(k.fy, k.cy, dx[0] * ex + dx[1] * ey - dx[2] * h, z)
        if v < margin or v > k.height - margin:
            continue
        bx, by = to_body(ex, ey, fr.c, fr.s)
        if hidden(sh, bx, by, 0.0):
            continue
        out[m, 0], out[m, 1], out[m, 2] = bx, by, i
        m += 1
    return m
