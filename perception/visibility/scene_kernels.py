"""Compiled loops of ``Scene``: field points into the robot's body and camera frames, and
the table of the objects the image shows (boxes from ``object_images``, border cuts,
occlusion by nearer robots), farthest first."""

from __future__ import annotations

import math

import numpy as np

from perception.camera import NEAR
from perception.jit import kernel
from perception.visibility.object_images import (
    box_in_view,
    box_is_cut,
    farthest_first,
    goal_span,
    image_box,
    occlusion_rows,
)
from perception.visibility.shadows import hidden_by

# ``object_table`` compiles object_images' kernels in, and camera's NEAR into all of them
# (``perception.kernel_cache`` drops them from the disk cache when those modules change)

# columns of ``object_table``'s rows
INDEX, BODY_X, BODY_Y, U0, V0, U1, V1, U, V, SIZE, CUT, HIDDEN = range(12)


@kernel
def scene_points(
    points: np.ndarray,
    dynamic: np.ndarray,
    x: float,
    y: float,
    theta: float,
    rot: np.ndarray,
    height: float,
    out: np.ndarray,
) -> None:
    """Field points (``points`` then ``dynamic``, N in all) in the body frame of a robot at
    (x, y, theta), then in the coordinates of its camera (axes ``rot`` as rows, at
    ``height``), then the field-to-camera map (a, b: camera point = a @ field point + b),
    as the rows of ``out`` (2 N + 4, 3)."""
    c, s = math.cos(theta), math.sin(theta)
    rb = np.array(((c, s, 0.0), (-s, c, 0.0), (0.0, 0.0, 1.0)))  # field -> body rotation
    tx, ty = -c * x - s * y, s * x - c * y  # field -> body offset
    n_s = len(points)
    n = n_s + len(dynamic)
    body, cam, a, b = out[:n], out[n : 2 * n], out[2 * n : 2 * n + 3], out[2 * n + 3]
    for i in range(n):
        p = points[i] if i < n_s else dynamic[i - n_s]
        bx, by, bz = c * p[0] + s * p[1] + tx, -s * p[0] + c * p[1] + ty, p[2]
        body[i, 0], body[i, 1], body[i, 2] = bx, by, bz
        for j in range(3):
            r = rot[j]
            cam[i, j] = r[0] * bx + r[1] * by + r[2] * bz - r[2] * height
    for i in range(3):
        b[i] = rot[i, 0] * tx + rot[i, 1] * ty - rot[i, 2] * height
        for j in range(3):
            a[i, j] = rot[i, 0] * rb[0, j] + rot[i, 1] * rb[1, j] + rot[i, 2] * rb[2, j]


@kernel
def _hides(
    robots: np.ndarray, point: np.ndarray, z: float, camera_height: float, robot_radius: float,
    robot_height: float,
) -> bool:  # fmt: skip
    """Whether a body point (a hair nearer than it is) at height z hides behind a robot."""
    x, y = point[0] * (1 - 1e-3), point[1] * (1 - 1e-3)
    return hidden_by(robots, x, y, z, camera_height, robot_radius, robot_height)


@kernel
def object_table(
    body: np.ndarray,
    cam: np.ndarray,
    first_dynamic: int,
    n_robots: int,
    half: np.ndarray,
    mid: np.ndarray,
    goal_posts: np.ndarray,
    k: np.ndarray,
    robot_radius: float,
    robot_height: float,
    robot_mid: float,
    camera_height: float,
    out: np.ndarray,
) -> int:
    """The objects reaching into the image, farthest first, into ``out`` (at least one row
    per object); how many. Row columns: ``INDEX`` (0 the ball, then the landmarks, then the
    robots), body x, y, box, reference pixel, apparent half width, cut by the border,
    hidden behind a nearer robot (1.0 for true).

    ``body`` and ``cam`` are a scene's points (landmark feet, landmark tops, ..., then from
    ``first_dynamic`` the ball's foot and top, the robots' jersey bottoms and tops);
    ``half`` and ``mid`` are the ball's and each landmark's half width and the height its
    occlusion is tested at; ``goal_posts`` rows are (goal, left post, right post) landmark
    rows; ``k`` holds ``fx, fy, cx, cy, width, height``; robots are cylinders of
    ``robot_radius`` and ``robot_height`` tested for occlusion at ``robot_mid``.
    """
    n_l = len(half) - 1
    n = n_l + 1 + n_robots
    d = first_dynamic
    boxes = np.full((n, 8), np.nan)  # u0, v0, u1, v1, u, v, size, depth; nan: not imaged
    rows = np.empty(n, np.int64)  # each object's foot in ``body`` and ``cam``
    for i in range(n):
        if i == 0:
            low, high = d, d + 1
        elif i <= n_l:
            low, high = i - 1, n_l + i - 1
        else:
            low = d + 1 + i - n_l
            high = low + n_robots
        rows[i] = low
        zb, zt = cam[low, 2], cam[high, 2]
        if zb <= NEAR or zt <= NEAR:
            continue
        w = half[i] if i <= n_l else robot_radius
        image = image_box(cam[low, 0], cam[low, 1], zb, cam[high, 0], cam[high, 1], zt,
                          w, k[0], k[1], k[2], k[3], i == 0)  # fmt: skip
        for c in range(8):
            boxes[i, c] = image[c]
    for row in range(len(goal_posts)):  # a goal spans its two posts
        g, left, right = goal_posts[row, 0] + 1, goal_posts[row, 1] + 1, goal_posts[row, 2] + 1
        if np.isnan(boxes[left, 0]) or np.isnan(boxes[right, 0]):
            boxes[g] = np.nan
        elif not np.isnan(boxes[g, 0]):
            boxes[g, 0], boxes[g, 2], boxes[g, 6] = goal_span(
                boxes[left, 0], boxes[left, 2], boxes[right, 0], boxes[right, 2]
            )
    robots = body[d + 2 : d + 2 + n_robots]
    depth = np.empty(n)
    m = 0
    for i in range(n):
        box = boxes[i]
        u0, v0, u1, v1, size = box[0], box[1], box[2], box[3], box[6]
        if np.isnan(u0) or not box_in_view(u0, v0, u1, v1, size, k[4], k[5]):
            continue
        x, y = body[rows[i], 0], body[rows[i], 1]
        row = out[m]
        row[INDEX], row[BODY_X], row[BODY_Y] = i, x, y
        row[U0], row[V0], row[U1], row[V1] = u0, v0, u1, v1
        row[U], row[V], row[SIZE] = box[4], box[5], size
        row[CUT] = box_is_cut(u0, v0, u1, v1, k[4], k[5])
        a, b = occlusion_rows(goal_posts, i, 1)
        za = mid[a] if a <= n_l else robot_mid
        hid = _hides(robots, body[rows[a]], za, camera_height, robot_radius, robot_height)
        if not hid and b != a:  # a goal's second post
            hid = _hides(robots, body[rows[b]], mid[b], camera_height, robot_radius, robot_height)
        row[HIDDEN] = hid
        depth[m] = box[7]
        m += 1
    farthest_first(out, depth, m)
    return m
