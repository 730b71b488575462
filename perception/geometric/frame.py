"""One geometric frame in one kernel call: what the camera sees, then the fitted errors."""

from __future__ import annotations

import numpy as np

from perception.geometric.errors import MAX_SPURIOUS, add_noise
from perception.jit import kernel
from perception.kernel_tools import unpack
from perception.visibility.camera_pose import camera_pose
from perception.visibility.fast_view import (
    COLUMNS,
    CROSSINGS,
    GOAL_POSTS,
    LANDMARKS,
    SEGMENTS,
    camera_ok,
    look_from,
)
from perception.visibility.view_objects import SIGHTING

# ``frame_percepts``'s tables after the view's (``fast_view.COLUMNS`` and on)
OBJECT_KINDS, MATRIX, EDGES = range(5, 8)


@kernel
def frame_percepts(
    frame: np.ndarray, robots: np.ndarray, view_settings: np.ndarray, tables: np.ndarray,
    settings: np.ndarray, state: np.ndarray, memory: np.ndarray, objects_out: np.ndarray,
    crossings_out: np.ndarray, points_out: np.ndarray,
) -> tuple[int, int, int]:  # fmt: skip
    """``fast_view.look`` of a frame's ``FRAME`` and ``ROBOT`` records, then
    ``errors.add_noise`` on what it saw: one kernel call a frame (-1 objects: a camera
    ``fast_view.camera_ok`` refuses). ``tables`` packs (``kernel_tools.pack``) the
    view's tables and the noise model's; ``settings`` is a ``NOISE_SETTINGS`` record;
    ``memory`` keeps the slow parts of the errors (``errors.recalled``), its record 0 the
    frame's view. Writes ``OBJECT`` and ``CROSSING`` records and the line points' x and y
    rows; returns their counts (-2 objects: the outputs are too short for them)."""
    t = np.int64(0)  # table numbers t + i are no literals: one compiled unpack for all
    s = settings[0]
    matrix = unpack(tables, t + MATRIX).reshape(
        (int(s.matrix_kinds), int(s.matrix_bins), int(s.matrix_columns))
    )
    landmarks, crossings = unpack(tables, t + LANDMARKS), unpack(tables, t + CROSSINGS)
    objects = np.empty(1 + len(landmarks) + len(robots), SIGHTING)
    seen_crossings = np.empty((len(crossings), 3))
    points = np.empty((3, int(s.point_room)))
    goal_posts, segments = unpack(tables, t + GOAL_POSTS), unpack(tables, t + SEGMENTS)
    f = frame[0]
    if not camera_ok(f.camera_height, f.pan, f.tilt):
        return -1, 0, 0
    fr = camera_pose(f.x, f.y, f.theta, f.camera_height, f.pan, f.tilt, 0.0)
    n_obj, n_cross, n_pts = look_from(
        fr, f.ball_x, f.ball_y, robots, view_settings, landmarks, goal_posts, crossings,
        segments, unpack(tables, t + COLUMNS)[0], objects, seen_crossings, points,
    )  # fmt: skip
    if (
        n_obj > len(objects_out)
        or n_cross + MAX_SPURIOUS > len(crossings_out)
        or n_pts > points_out.shape[1]
    ):
        return -2, 0, 0  # (the callers size the outputs for this never to happen)
    view = memory[0]
    view.x, view.y, view.heading, view.tilt = f.x, f.y, f.theta + f.pan, f.tilt
    return add_noise(
        n_obj, objects, unpack(tables, t + OBJECT_KINDS)[0], n_cross, seen_crossings, n_pts,
        points, matrix, unpack(tables, t + EDGES)[0], settings, state, memory, objects_out,
        crossings_out, points_out,
    )  # fmt: skip
